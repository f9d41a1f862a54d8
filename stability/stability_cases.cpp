// The stability case list: one table, the single source of docs/stability.md,
// `beltlab check stability` and tests/stability.
#include "stability.hpp"

namespace beltlab::stability {

namespace {

std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A small packing: 500 beads of 3-5 mm (packing.toml's distribution, E = 1e7 Pa) poured into a
// 50 mm box from at most 60 mm and settled for 0.25 s (a bead falls the 60 mm in 0.11 s; the
// rest lets the bed come to rest), a few layers deep.
const std::vector<std::string> kSmallBed = {
    "packing.particles=500", "packing.box_size=[0.05, 0.05, 0.1]", "packing.fill_top=0.06",
    "packing.settle_time=0.25", "packing.measure_time=0.01"};

// The belt cases: belt_span.toml (fabric EP 630-like belt, T = 10 kN, 300 N/m) on two spans with
// 0.2 m elements across (as tests/fem/test_fem_scenes.cpp; the sag is a centre-line figure),
// with the string formula as the reference.
const std::vector<std::string> kBelt = {"span.spans=2", "mesh.element_width=0.2"};
// 50 mm elements along (the coarsest the 108 mm rolls allow) for the slow-converging soft cases.
const std::vector<std::string> kCoarseBelt = {"span.spans=2", "mesh.element_width=0.2",
                                              "mesh.element_length=0.05"};
// The string formula q lT^2 / (8 T_eff) holds for a belt whose bending length sqrt(Dx B / T) (~2 cm
// here) is short against lT and whose sag is small; the rolls' contact spreads the support over a
// few centimetres. 0.9 ... 1.1: the FEM sag of the fabric belt is 4-5 % below it (the belt wraps
// the rolls, which shortens the free span, and its bending stiffness carries a little),
// tests/fem/test_fem_scenes.cpp allows 5 %.
Check din_sag(double lo = 0.9, double hi = 1.1, const std::string& why = "") {
  return {"sag_relative_to_din", lo, hi,
          why.empty() ? "string formula q lT^2/(8 T_eff) within 10 %: a taut belt sags as a string"
                      : why};
}
// Roll reactions = weight + load: the static equilibrium the Newton tolerance (1e-8 of the
// forces) guarantees; 1e-6 leaves room for the summation over the contact points.
const Check kEquilibrium{"equilibrium_error", 0.0, 1e-6,
                         "roll reactions equal weight + load (Newton tolerance 1e-8)"};

// Total energy in a bed with fixed walls can only fall (every contact dissipates); 1e-3 of the
// energy scale allows the velocity-Verlet error of resolved contacts (an elastic gas conserves
// energy to 1e-4 over 1e5 steps at the safe step, tests/dem/test_energy.cpp) and the sampling.
constexpr double kEnergyRise = 1e-3;

}  // namespace

const std::vector<Case>& cases() {
  static const std::vector<Case> list = [] {
    std::vector<Case> v;
    // ---- belt (FEM statics: load stepping + Newton; no time step) ----
    v.push_back({"steel_cord_belt",
                 "belt_span.toml",
                 join(kBelt, {"belt.Ex=6.3e10"}),
                 "steel-cord belt: longitudinal modulus 100x the fabric belt's (Ex t = 630 MN/m)",
                 false,
                 "",
                 {din_sag(0.9, 1.1,
                          "string formula within 10 %: a stiffer carcass stretches less, the "
                          "sag is still set by the tension"),
                  kEquilibrium},
                 -1,
                 true});
    v.push_back({"low_pretension_sag_0.05",
                 "belt_span.toml",
                 join(kCoarseBelt, {"span.pretension=975"}),
                 "very low pretension: T = 975 N makes the string sag ratio q lT/(8 T) = 0.05 "
                 "(q = 390 N/m)",
                 false,
                 "",
                 {{"sag_ratio", 0.04, 0.06,
                   "the string's 0.05 within 20 %: the formula neglects the wrap on the rolls "
                   "(the belt leaves a 108 mm roll at 4 sag/lT = 0.2 rad, each free span ~2 cm "
                   "shorter: -4 %) and the bending stiffness (8 Dx B/(T lT^2) = 3 %)"},
                  kEquilibrium},
                 -1,
                 true});
    v.push_back(
        {"belt_speed_8",
         "belt_span.toml",
         join(kBelt, {"belt.speed=8.0"}),
         "belt speed 8 m/s: the Eulerian belt carries its shape with T - m' v^2 "
         "(m' v^2 = 589 N of 10 kN)",
         false,
         "",
         {din_sag(0.9, 1.1, "string formula with the effective tension T - m' v^2 within 10 %"),
          {"effective_tension_N", 9411.0 - 1.0, 9411.0 + 1.0,
           "T - m' v^2 = 10000 - 9.2 kg/m x 64 m2/s2 = 9411 N"},
          kEquilibrium},
         -1,
         true});
    v.push_back({"idler_spacing_3m",
                 "belt_span.toml",
                 join(kBelt, {"span.idler_spacing=3.0"}),
                 "idler spacing 3 m (3 spans, 9 m of belt)",
                 false,
                 "",
                 {din_sag(), kEquilibrium},
                 -1,
                 false});
    v.push_back({"zero_gravity_belt",
                 "belt_span.toml",
                 join(kCoarseBelt, {"loads.gravity=[0.0, 0.0, 0.0]"}),
                 "no gravity: the belt carries the 300 N/m line load only",
                 false,
                 "",
                 {din_sag(), kEquilibrium},
                 -1,
                 true});
    v.push_back({"empty_belt",
                 "trough_empty.toml",
                 {"mesh.element_length=0.05", "mesh.element_width=0.05"},
                 "empty troughed belt (Hettler's rig without bulk), coarse mesh",
                 false,
                 "",
                 {{"equilibrium_error", 0.0, 1e-3,
                   "roll reactions = belt weight (the periodic rig's tolerance in docs/fem.md)"},
                  {"load_ratio", 0.1, 10.0,
                   "the centre roll carries a share of the same order as a wing roll"},
                  {"sag_ratio", 0.0, 0.01,
                   "an empty belt at 10 kN sags far less than 1 % (DIN 22101 limit for loaded "
                   "belts)"}},
                 -1,
                 true});
    v.push_back({"newton_iteration_limit",
                 "belt_span.toml",
                 join(kCoarseBelt, {"solver.max_iterations=2", "solver.load_steps=1"}),
                 "forced Newton failure (2 iterations per step): the diagnosis and the saved FEM "
                 "state",
                 true,
                 "Newton failure",
                 {},
                 -1,
                 true});
    // ---- DEM ----
    v.push_back({"real_stiffness_10GPa",
                 "impact.toml",
                 {"dem.dt=0", "materials.glass.youngs_modulus=1e10"},
                 "real stiffness E = 10 GPa, automatic step (Rayleigh / Hertz at "
                 "dem.impact_speed): oblique bead-plate and head-on bead-bead impacts",
                 false,
                 "",
                 {{"dt_fraction_hertz", 0.0, 0.05,
                   "the automatic step resolves the contact with at least 20 steps"},
                  {"contacts.0.normal_restitution", 0.88, 0.92,
                   "head-on pair: input e = 0.9 (glass-glass); the restitution damping is "
                   "calibrated for Hertz contact, exact to the step resolution"},
                  {"contacts.1.normal_restitution", 0.78, 0.82,
                   "bead on the plate: input e = 0.8 (glass-steel)"}},
                 kEnergyRise,
                 true});
    v.push_back(
        {"real_stiffness_70GPa",
         "impact.toml",
         {"dem.dt=0", "materials.glass.youngs_modulus=7e10"},
         "real stiffness E = 70 GPa (glass), automatic step",
         false,
         "",
         {{"dt_fraction_hertz", 0.0, 0.05,
           "the automatic step resolves the contact with at least 20 steps"},
          {"contacts.0.normal_restitution", 0.88, 0.92, "head-on pair: input e = 0.9"},
          {"contacts.1.normal_restitution", 0.78, 0.82, "bead on the plate: input e = 0.8"}},
         kEnergyRise,
         true});
    v.push_back({"dt_too_large_70GPa",
                 "impact.toml",
                 {"materials.glass.youngs_modulus=7e10", "dem.dt=5e-6"},
                 "real stiffness with a given step of 5e-6 s (the contact lasts ~1.3e-5 s)",
                 true,
                 "time step too large for the stiffness",
                 {},
                 -1,
                 true});
    v.push_back(
        {"real_stiffness_bed_70GPa",
         "packing.toml",
         {"materials.glass.youngs_modulus=7e10", "materials.steel.youngs_modulus=2e11",
          "packing.particles=100", "packing.box_size=[0.03, 0.03, 0.05]", "packing.fill_top=0.025",
          "packing.settle_time=0.08", "packing.measure_time=0.002"},
         "a bed of 100 real-stiffness glass beads (E = 70 GPa) on steel, no softening, "
         "automatic step",
         false,
         "",
         {{"lost_particles", 0, 0, "the box holds every bead"},
          {"series:dem.max_speed:last", 0.0, 0.5,
           "the beads have landed (free fall from 25 mm reaches 0.7 m/s)"}},
         kEnergyRise,
         false});
    v.push_back({"very_soft_particles",
                 "packing.toml",
                 join(kSmallBed,
                      {"materials.glass.youngs_modulus=1e5", "materials.steel.youngs_modulus=1e5"}),
                 "very soft beads (E = 1e5 Pa): a bead landing at 1 m/s overlaps ~0.9 R*",
                 true,
                 "overlap blow-up",
                 {},
                 -1,
                 true});
    v.push_back({"zero_gravity_dem",
                 "packing.toml",
                 join(kSmallBed, {"dem.gravity=[0.0, 0.0, 0.0]", "packing.settle_time=0.05"}),
                 "no gravity: beads inserted at rest without overlap stay at rest",
                 false,
                 "",
                 {{"kinetic_energy_J", 0.0, 0.0, "nothing accelerates the beads"},
                  {"coordination_number", 0.0, 0.0, "insertion leaves no overlap"},
                  {"lost_particles", 0, 0, "nobody moves"}},
                 kEnergyRise,
                 true});
    v.push_back({"single_particle",
                 "packing.toml",
                 {"packing.particles=1", "packing.settle_time=0.5", "packing.measure_time=0.01"},
                 "one bead dropped into the box",
                 false,
                 "",
                 {{"bed_height_m", 0.00395, 0.004,
                   "the bead (the 4 mm class: insertion rounds the class counts cumulatively) "
                   "rests on the floor, its top at 4 mm less the Hertz overlap under its weight "
                   "(2 um)"},
                  {"series:dem.max_speed:last", 0.0, 0.01, "at rest after its bounces"}},
                 kEnergyRise,
                 true});
    v.push_back({"single_particle_no_floor",
                 "impact.toml",
                 {"dem.dt=0", "materials.glass.youngs_modulus=1e7", "dem.gravity=[0.0, 0.0, -9.81]",
                  "walls.planes.0.point=[0, 0, -10]", "impact.duration=0.35", "dem.skin=0.02"},
                 "beads falling with nothing below them (the plate moved 10 m down) leave the "
                 "domain",
                 true,
                 "lost particles",
                 {},
                 -1,
                 true});
    v.push_back({"friction_mu_0",
                 "packing.toml",
                 join(kSmallBed, {"pairs.0.friction=0.0", "pairs.1.friction=0.0"}),
                 "frictionless beads (mu = 0)",
                 false,
                 "",
                 {{"packing_fraction", 0.45, 0.64,
                   "frictionless spheres pack densest, at most random close packing 0.64; the "
                   "50 mm box (10-17 diameters) and the bed height taken at the highest 2 % of "
                   "beads lower the measured value by ~0.1 (0.49 here, 0.41 at mu = 1)"},
                  {"lost_particles", 0, 0, "the box holds every bead"}},
                 kEnergyRise,
                 true});
    v.push_back({"friction_mu_1",
                 "packing.toml",
                 join(kSmallBed, {"pairs.0.friction=1.0", "pairs.1.friction=1.0"}),
                 "very rough beads (mu = 1)",
                 false,
                 "",
                 {{"packing_fraction", 0.35, 0.55,
                   "rough spheres pack loosest, below random loose packing 0.55, lowered by the "
                   "box walls and the rough top as at mu = 0"},
                  {"lost_particles", 0, 0, "the box holds every bead"}},
                 kEnergyRise,
                 true});
    v.push_back(
        {"size_ratio_10",
         "packing.toml",
         join(kSmallBed, {"packing.diameters=[0.01, 0.001]", "packing.mass_fractions=[0.5, 0.5]",
                          "packing.particles=1000", "packing.settle_time=0.15"}),
         "extreme size ratio 10 (10 mm and 1 mm, equal mass): the step from the 1 mm "
         "bead, the neighbour cells from the 10 mm one",
         false,
         "",
         {{"lost_particles", 0, 0, "no fine bead escapes between the coarse ones"},
          {"particles_inserted", 1000, 1000,
           "n_k ~ w_k / d_k^3: 1 coarse bead per 1000 fines, all inserted"},
          {"series:dem.max_speed:last", 0.0, 1.0, "landed: free fall from 60 mm reaches 1.1 m/s"}},
         kEnergyRise,
         true});
    // ---- coupled FEM/DEM ----
    v.push_back({"full_trough_100pct",
                 "trough.toml",
                 {"bulk.fill=1.0", "bulk.diameters=[0.03, 0.035, 0.04]", "run.settle_time=0.1",
                  "run.transport_time=0.04", "run.measure_time=0.02"},
                 "full DIN cross section (100 % fill) on the coupled belt at 2 m/s: 3450 coarse "
                 "particles (30-40 mm), 0.1 s loading, 0.04 s transport (about 8 min on the "
                 "loaded 2-core machine: full list only)",
                 false,
                 "",
                 {{"force_balance_error", 0.0, 1e-12,
                   "the force the DEM puts on the belt nodes reaches the control points exactly "
                   "(virtual work), to round-off"},
                  {"energy_balance_error", -0.05, 0.05,
                   "bounded energy: the coupled balance (work in = stored + dissipated) closes "
                   "within 5 % over the window, although the bed is still landing (the FEM step "
                   "automatic, docs/coupling.md)"},
                  {"roll_reaction_error", -0.1, 1.0,
                   "the rolls carry at least the belt + bulk weight (-10 %) and at most twice it: "
                   "after 0.1 s the loose bed is still landing, its impacts add to the weight "
                   "(0.52 above it here); a settled bed (0.6 s, tests/coupling) is within 0.2 %"},
                  {"particles_fallen_off", 0, 0, "the full cross section stays on the belt"},
                  {"lost_particles", 0, 0, "every particle stays in the domain"}},
                 -1,
                 false});
    return v;
  }();
  return list;
}

}  // namespace beltlab::stability
