#include "trough_scene.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "baselines/krause_hettler.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "coupled_scene_support.hpp"
#include "dem_scene_support.hpp"
#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "surcharge_angle.hpp"
#include "trough_bulk.hpp"
#include "trough_rig.hpp"
#include "trough_window.hpp"

namespace beltlab::fullmodel::scenes {

namespace {
/// Records each phase's fastest impact (m/s) and the DEM steps that resolve a Hertz contact at
/// that speed (the stiffest pair's contact time over the phase's step); warns where the
/// transport's impacts outran run.transport_impact_speed, or where a phase resolved its fastest
/// impact with fewer than 1 / dem::kMaxHertzFraction steps (the DEM's stop limit for a given
/// step).
void record_phase_impacts(const dem::DemSystem& bulk, double rayleigh_fraction,
                          const std::vector<double>& impact_speed_m_s,
                          const std::vector<double>& dem_dt_s, double transport_impact_speed_m_s,
                          io::RunRecord& rec) {
  const char* names[2] = {"loading", "transport"};
  double steps_per_impact[2] = {0, 0};
  for (int ph = 0; ph < 2; ++ph) {
    const double v = impact_speed_m_s[ph];
    rec.set(std::string("dem_max_impact_speed_") + names[ph] + "_m_s", v, "m/s");
    if (!(v > 0)) continue;
    const double t_contact = dem::time_step_report(bulk, 0.0, v, rayleigh_fraction).hertz_s;
    const double steps = steps_per_impact[ph] = t_contact / dem_dt_s[ph];
    rec.set(std::string("dem_steps_per_fastest_impact_") + names[ph], steps, "-");
    if (steps < 1.0 / dem::kMaxHertzFraction)
      rec.warn(std::string("the ") + names[ph] + "'s fastest impact, " + std::to_string(v) +
               " m/s, lasted " + std::to_string(steps) + " DEM steps (at least " +
               std::to_string(1.0 / dem::kMaxHertzFraction) +
               " resolve it): lower dem.rayleigh_fraction or raise " +
               (ph == 0 ? "dem.impact_speed" : "run.transport_impact_speed"));
  }
  if (transport_impact_speed_m_s > 0 && impact_speed_m_s[1] > transport_impact_speed_m_s)
    rec.warn(
        "the transport's fastest impact, " + std::to_string(impact_speed_m_s[1]) +
        " m/s, exceeds run.transport_impact_speed = " + std::to_string(transport_impact_speed_m_s) +
        " m/s, for which its DEM step was chosen: it lasted " +
        std::to_string(steps_per_impact[1]) +
        " DEM steps (safe: " + std::to_string(1.0 / dem::kSafeHertzFraction) +
        "); raise run.transport_impact_speed for the safe step");
}
}  // namespace

std::string TroughScene::summary() const {
  return "Hettler's troughed rig with bulk (seed 001 fig. 2 a-f): belt formed and pretensioned, "
         "loaded with DEM particles settled on the coupled belt, then run at belt speed; per-roll "
         "forces (mean, std over the window), load ratio, sag, bulk flexure resistance from the "
         "contact forces and from the dissipated power, force and energy balances.";
}

void TroughScene::declare_results(io::ResultSchema& r) const {
  r.add("load_ratio", "-", "zeta = F_middle / F_side of the measured station (seed 001 eq. 2)");
  r.add("load_ratio_std", "-", "standard deviation of the load ratio's samples in the window");
  r.add("sag_max_m", "m", "largest sag of the belt's centre line between stations");
  r.add("sag_ratio", "-", "sag_max_m / lT");
  r.add("sag_position_x_over_lT", "-", "position of the largest sag in the span");
  r.add("roll_reaction_sum_N", "N", "vertical roll reactions, window mean");
  r.add("roll_reaction_error", "-",
        "(roll reactions - belt and bed weight) / that weight: the bed's support");
  r.add("belt_weight_N", "N", "the belt's weight");
  r.add("bulk_weight_on_belt_N", "N", "weight of the particles on the belt at the end");
  r.add("bulk_load_N_per_m", "N/m", "weight per length of the inserted cross section");
  r.add("krause_hettler_middle_normal_N", "N", "Krause-Hettler middle roll load (full section)");
  r.add("krause_hettler_side_normal_N", "N", "Krause-Hettler side roll load (full section)");
  r.add("krause_hettler_load_ratio", "-", "Krause-Hettler load ratio");
  r.add("middle_normal_over_krause_hettler", "-", "middle roll load over Krause-Hettler's");
  r.add("side_inner_bearing_over_krause_hettler", "-",
        "side rolls' inner bearing load over Krause-Hettler's");
  r.add("bulk_flexure_resistance_N", "N",
        "bulk flexure resistance per idler spacing from the drive's power on the bulk, P / v",
        true);
  r.add("bulk_flexure_resistance_energy_N", "N",
        "bulk flexure resistance per idler spacing from the bulk's dissipated power, P_diss / v",
        true);
  r.add("bulk_force_x_mean_N", "N", "the bulk's x force on the belt, window mean");
  r.add("energy_balance_error", "-", "coupled energy balance error over the window");
  r.add("force_balance_error", "-", "largest force transfer error DEM -> FEM");
  r.add("balances_within_tolerance", "-",
        "1 when |roll_reaction_error| <= run.support_tolerance and |energy_balance_error| <= "
        "run.energy_tolerance, else 0");
  r.add("measure_time_reached_s", "s",
        "the window's length (longer than run.measure_time in "
        "the automatic mode)");
  r.add_with_error(
      "surcharge_angle_deg", "deg",
      "the bed's surcharge angle over the window, fitted flank by flank (none when the "
      "profile gives no flank)",
      true);
  r.add("window_met_error_target", "-",
        "automatic window: 1 when the flexure resistance's standard error met its target", true);
  r.add("flexure_relative_std_error", "-",
        "automatic window: the standard error of bulk_flexure_resistance_energy_N over its value",
        true);
  declare_trough_window_results(r);
}

void TroughScene::declare_keys(io::SceneSchema& s) const {
  declare_trough_keys(s);
  declare_dem_keys(s);
  declare_trough_bulk_keys(s, {0.015, 0.0175, 0.02}, {0.3, 0.4, 0.3},
                           "the bulk load (seed 001: Hettler's grit, 15 ... 20 mm, fines lumped)");
  conveyor::add_design_key(s, "bulk.internal_friction_angle");
  conveyor::add_design_key(s, "bulk.wall_friction_angle");
  declare_coupling_keys(s);
  declare_surcharge_fit_keys(s);
  s.describe_section("run", "phases of the coupled run (seed 001 fig. 2 e-f)");
  s.add(io::real_key("run.settle_time", "s", 0.6, 0.0, 1e4,
                     "loading (e): the inserted bulk falls and settles on the belt at rest"));
  s.add(io::real_key("run.transport_time", "s", 0.6, 0.0, 1e5,
                     "transport (f) at belt.speed, including the measuring window", false));
  s.add(io::real_key("run.measure_time", "s", 0.3, 0.0, 1e5,
                     "stationary window at the end of the transport (seed 001: 10 s, "
                     "t = 3.5 ... 13.5 s)",
                     false));
  s.add(io::real_key("run.measure_time_max", "s", 0.0, 0.0, 1e5,
                     "automatic window: 0, the window is run.measure_time; above it, the window "
                     "goes on past run.measure_time until the standard error of the bulk flexure "
                     "resistance from the dissipated power is below run.flexure_std_error_target "
                     "of its value, at most this long (the run then ends later than "
                     "run.transport_time)"));
  s.add(io::real_key("run.flexure_std_error_target", "-", 0.05, 0.0, 1.0,
                     "automatic window: the standard error of bulk_flexure_resistance_energy_N "
                     "(batch means of the dissipated power) over its value at which the window "
                     "ends",
                     false));
  // 1 %: a stationary bed on the shipped rig is carried to 1e-4 (docs/coupling.md); a bed still
  // settling after a short loading at 6 m/s and 5 kN was 3.8 % off.
  s.add(io::real_key("run.support_tolerance", "-", 0.01, 0.0, 1.0,
                     "largest absolute roll_reaction_error of a run whose balances hold "
                     "(balances_within_tolerance)",
                     false));
  // 1e-3: the shipped trough balances its energy to 1e-6 (docs/coupling.md); the tests hold 1e-3.
  s.add(io::real_key("run.energy_tolerance", "-", 1e-3, 0.0, 1.0,
                     "largest absolute energy_balance_error of a run whose balances hold", false));
  s.add(io::int_key("run.series_every", 5, 1, 1000000, "FEM steps between time-series rows"));
  s.add(io::real_key("run.transport_impact_speed", "m/s", 0.0, 0.0, 1e3,
                     "largest impact speed of the transport (f): its DEM step is chosen for it "
                     "(min(dem.rayleigh_fraction dt_R, t_contact/20), a whole number of steps "
                     "per FEM step) and the run warns if a faster impact occurs; 0: the "
                     "loading's DEM step throughout. Needs dem.dt = 0"));
}

void TroughScene::run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) const {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  check_one_gravity(root);
  const Vec3 g = root.sub("loads").vec3("gravity");
  const auto run_keys = root.sub("run");
  if (run_keys.real("measure_time") > run_keys.real("transport_time"))
    throw InputError("run.measure_time = " + std::to_string(run_keys.real("measure_time")) +
                     " s: the window lies in the transport, allowed at most run.transport_time");
  if (const double t_max = run_keys.real("measure_time_max");
      t_max > 0 && t_max < run_keys.real("measure_time"))
    throw InputError("run.measure_time_max = " + std::to_string(t_max) +
                     " s: the automatic window runs at least run.measure_time = " +
                     std::to_string(run_keys.real("measure_time")) +
                     " s; allowed 0 (a fixed window) or >= run.measure_time");
  const double transport_impact_speed = run_keys.real("transport_impact_speed");
  if (transport_impact_speed > 0 && root.sub("dem").real("dt") > 0)
    throw InputError("run.transport_impact_speed = " + std::to_string(transport_impact_speed) +
                     " m/s chooses the transport's DEM step, which dem.dt = " +
                     std::to_string(root.sub("dem").real("dt")) +
                     " s fixes: set one of them to 0 (allowed with a transport impact speed: "
                     "dem.dt = 0)");
  auto rig = build_trough_rig(root);
  const fem::BeltModel& model = *rig->model;
  const double B = rig->width_m, lT = rig->idler_spacing_m, v = root.sub("belt").real("speed");
  if (!rig->periodic)
    throw InputError(
        "trough.periodic = false: the loaded trough needs the periodic belt (the "
        "bulk runs through the seam); allowed: true");

  // Steps a-d.
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin("trough");
  form_trough(*rig, newton, static_cast<int>(root.sub("solver").integer("load_steps")), ctx, rec,
              0.0, 0.05);
  const double period = model.mesh().period(rig->x);

  // The bulk: the DIN 22101 cross section of the rig times the fill (trough_bulk.hpp).
  dem::MaterialTable mt = read_materials(root);
  // The conveyor the scene describes (conveyor/design_keys.hpp): the bulk's cross section and
  // the analytic baselines come from it.
  const conveyor::ConveyorDesign design = conveyor::read_design(config);
  const TroughBulk tb = read_trough_bulk(root, design, mt, rec);
  const double rho_bulk = tb.bulk_density_kg_m3;
  const int bm = tb.belt_material;
  const dem::SizeDistribution psd = tb.size_distribution();
  const double dmax = psd.max_diameter();

  // Where the belt is: the lowest and highest points of its top surface.
  const fem::BeltSurface surface(model.mesh());
  coupling::SurfaceTransferOptions to;
  to.offset_m = 0.5 * model.material().thickness_m;
  to.period_x_m = period;
  to.image_margin_m = 2 * dmax;
  const coupling::SurfaceTransfer transfer(surface, rig->x, to);
  std::vector<Vec3> nodes, node_v;
  transfer.dem_nodes(rig->x, Eigen::VectorXd::Zero(rig->x.size()), nodes, node_v);
  double zmin = INFINITY, zmax = -INFINITY;
  for (const auto& p : nodes) zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());

  // Insertion (step e, trough_bulk.hpp): random sequential addition in a box over the loaded
  // width; particles below the side belts are dropped.
  const double z0 = zmin + 0.5 * dmax, height = trough_insertion_height(tb);
  dem::DemOptions opt = read_dem_options(root);
  opt.gravity = g;
  opt.periodic = {true, false, false};
  opt.domain_min = Vec3(0.0, -0.5 * B - 0.2, zmin - 0.3);
  opt.domain_max = Vec3(period, 0.5 * B + 0.2, z0 + height + 0.2);
  opt.skin = skin_from(root, psd.min_diameter());
  dem::DemSystem bulk(opt, mt);
  auto wall = std::make_unique<dem::MeshWall>(nodes, transfer.triangles());
  wall->set_material(bm);
  wall->set_name("belt");
  const int wi = bulk.add_wall(std::move(wall));
  insert_trough_bulk(bulk, tb, period, 0.5 * dmax, period - 0.5 * dmax, zmin, ctx.rng(), rec);
  const double bulk_mass = bulk.particles().total_mass();
  rec.set("bulk_weight_N", bulk_mass * g.norm(), "N");
  choose_time_step(root, bulk, rec);

  // The coupled belt.
  CoupledBelt cb(root, *rig->problem, *rig->contact, rig->x, newton, transfer, bulk, wi, ctx, rec);
  const coupling::CouplingOptions& co = cb.options();
  const fem::GeneralizedAlpha& belt = cb.belt();
  coupling::BeltBulkCoupling& coupled = cb.coupling();

  // The transport's DEM step (run.transport_impact_speed): the bed moves with the belt, so its
  // fastest impacts are far slower than the loading's fall, and the Hertz contact time grows
  // as v^-1/5 (Johnson 1985, eq. 11.24). The FEM step stays; the sub-cycles are recounted.
  const int loading_subcycles = coupled.subcycles();
  int transport_subcycles = loading_subcycles;
  if (transport_impact_speed > 0) {
    // The coupling's own count (CouplingOptions::subcycles) for the transport's largest step.
    coupling::CouplingOptions transport = co;
    transport.max_dem_dt_s = dem::time_step_report(bulk, 0.0, transport_impact_speed,
                                                   root.sub("dem").real("rayleigh_fraction"))
                                 .dt_s;
    transport_subcycles = transport.subcycles();
  }
  rec.set("transport_subcycles", static_cast<long long>(transport_subcycles));
  rec.set("transport_dem_dt_s", co.fem_dt_s / transport_subcycles, "s");
  // The fastest impact of each phase (DemSystem::max_impact_speed), m/s: loading, transport.
  std::vector<double> impact_speed(2, 0.0);

  const double t_settle = run_keys.real("settle_time"),
               t_transport = run_keys.real("transport_time");
  const double t_measure = run_keys.real("measure_time");
  const long long n_settle = std::llround(t_settle / co.fem_dt_s);
  const long long n_transport = std::llround(t_transport / co.fem_dt_s);
  const long long n_measure = std::llround(t_measure / co.fem_dt_s);
  // The automatic window (run.measure_time_max > run.measure_time): it goes on past
  // run.measure_time until the flexure resistance's standard error is below
  // run.flexure_std_error_target of its value, or up to run.measure_time_max.
  const double t_measure_max = run_keys.real("measure_time_max");
  const bool automatic_window = t_measure_max > 0;
  const long long n_measure_max =
      automatic_window ? std::llround(t_measure_max / co.fem_dt_s) : n_measure;
  const double flexure_error_target = run_keys.real("flexure_std_error_target");
  const long long n_window_start = n_settle + n_transport - n_measure;
  const long long n_total = n_window_start + n_measure_max;
  const long long series_every = run_keys.integer("series_every");
  auto& series = rec.add_series(
      "coupled",
      {"time", "phase", "bulk_force_x", "bulk_force_z", "drive_power", "middle_normal",
       "side_normal", "roll_force_sum_z", "sag_max", "bulk_kinetic_energy", "newton_iterations"},
      {"s", "-", "N", "N", "W", "N", "N", "N", "m", "J", "-"});
  DemDriver vtk_frames(bulk, ctx, rec, root, t_settle + t_transport);
  const long long vtk_every = std::max<long long>(1, n_total / 50);
  const int mid = rig->measured;
  const size_t nrolls = rig->rolls.size();
  std::vector<RollForceWindow> roll_window(nrolls);
  TroughWindow window;
  // The stationary deflection: the belt's configuration (control points and period) averaged
  // over the window, for the slice scene (slice_scene.hpp).
  Eigen::VectorXd x_window = Eigen::VectorXd::Zero(rig->x.size());
  long long n_window = 0;
  long long newton_total = 0;
  // What the steps carry to the next outside the solver goes into every restart file.
  auto& checkpoints = ctx.checkpoints();
  checkpoints.bind("roll_window", roll_window);
  checkpoints.bind("window", window);
  checkpoints.bind("x_window", x_window);
  checkpoints.bind("n_window", n_window);
  checkpoints.bind("newton_total", newton_total);
  checkpoints.bind("impact_speed", impact_speed);

  // After every coupled step k (counted from the start of the coupling): window statistics,
  // series, VTK frames and progress.
  const double z_fallen = zmin - kFallenBelowBelt_m;
  SurchargeAngleWindow surcharge(root, 0.0, period, bulk.particles().radius, 0.5 * B + 0.1,
                                 z_fallen, checkpoints);
  const auto each_step = [&] {
    park_fallen_particles(bulk.particles(), z_fallen);
    const long long k = cb.steps() - 1;
    double& phase_impact = impact_speed[k < n_settle ? 0 : 1];
    phase_impact = std::max(phase_impact, bulk.max_impact_speed());
    bulk.reset_impact_speed();
    const int newton_iterations = cb.last_step().newton_iterations;
    newton_total += newton_iterations;
    const Eigen::VectorXd& x = belt.position();
    const bool measuring = k >= n_window_start;
    if (measuring) {
      x_window += x;
      ++n_window;
      surcharge.step(bulk.particles().position, bulk.particles().radius);
    }
    if (measuring || (k + 1) % series_every == 0) {
      const auto f = rig->contact->roll_forces(x);
      const auto s = measure_sag(model, x, rig->station_x, 0.5 * B);
      const double side = 0.5 * (f[3 * mid].normal_N + f[3 * mid + 2].normal_N);
      const Vec3 total = total_roll_force(f);
      if (measuring) {
        for (size_t r = 0; r < nrolls; ++r) roll_window[r].add(f[r]);
        const auto& bal = coupled.balance();
        window.add(f, mid, load_ratio(*rig, f), s.sag_max_m, s.position_over_span, -total.z(),
                   coupled.drive_power(), coupled.bulk_force().x(), bal.bulk_dissipated_J,
                   bal.belt_damping_J, co.fem_dt_s);
      }
      if ((k + 1) % series_every == 0)
        series.append({belt.time(), k < n_settle ? 0.0 : 1.0, coupled.bulk_force().x(),
                       coupled.bulk_force().z(), coupled.drive_power(), f[3 * mid + 1].normal_N,
                       side, -total.z(), s.sag_max_m, bulk.kinetic_energy(),
                       static_cast<double>(newton_iterations)});
    }
    if ((k + 1) % vtk_every == 0) vtk_frames.write_vtk_frame();
    std::ostringstream os;
    os.precision(3);
    os << (k < n_settle ? "loading" : "transport") << " t=" << belt.time() << " s";
    ctx.progress().update(0.05 + 0.95 * static_cast<double>(k + 1) / n_total, os.str());
  };
  // The phases: loading (e), transport (f) up to the window, the window. A resumed run enters
  // the phase of its restart file's cursor (docs/restart.md).
  std::vector<Phase> phases{Phase("loading", t_settle),
                            Phase("transport", (n_transport - n_measure) * co.fem_dt_s),
                            Phase("measure", n_measure_max * co.fem_dt_s)};
  if (automatic_window)
    phases[2].stop = [&] {
      const double e = window.flexure_relative_error();
      return n_window >= n_measure && e <= flexure_error_target;
    };
  for (auto& ph : phases) ph.each_step = each_step;
  phases[1].start = [&](bool resumed) {
    // Step f: the belt runs. The bed is given the belt's speed (it would be accelerated to it
    // by friction within the first spans) so that the stationary state comes sooner; once (a
    // resumed run has it in the restored bulk).
    dynamic_cast<dem::MeshWall&>(bulk.wall(wi)).set_surface_velocity(Vec3(v, 0, 0));
    if (!resumed)
      for (auto& pv : bulk.particles().velocity) pv.x() += v;
    coupled.set_subcycles(transport_subcycles);
  };
  phases[2].start = [&](bool resumed) {
    if (!resumed && n_measure_max > 0) coupled.reset_balance();
    coupled.set_subcycles(transport_subcycles);  // a run resumed in the window skips phase f
  };
  cb.run_phases(phases, vtk_frames);
  rig->x = belt.position();

  // Stationary results over the window.
  record_roll_force_windows(rig->rolls, roll_window, rec);
  rec.set("load_ratio", window.load_ratio.mean(), "-");
  // The analytic baseline of seed 001's comparison (baselines/krause_hettler.hpp), with the belt
  // weight, for the full DIN cross section (compare at bulk.fill = 1).
  baselines::KrauseHettlerInput kh = design.to_baseline_inputs().krause_hettler;
  const size_t centre = 3 * mid + 1, left = 3 * mid, right = 3 * mid + 2;
  // Records Krause-Hettler's loads for kh and the middle roll and side inner bearings over them.
  const auto record_krause_hettler = [&](const std::string& suffix) {
    const baselines::KrauseHettlerLoads k = baselines::krause_hettler_loads(kh);
    rec.set("krause_hettler_middle_normal_N" + suffix, k.middle_roll_normal_n, "N");
    rec.set("krause_hettler_side_normal_N" + suffix, k.side_roll_normal_n, "N");
    rec.set("krause_hettler_side_inner_bearing_N" + suffix, k.side_inner_bearing_n, "N");
    rec.set("krause_hettler_load_ratio" + suffix, k.load_ratio, "-");
    rec.set("middle_normal_over_krause_hettler" + suffix,
            roll_window[centre].normal.mean / k.middle_roll_normal_n, "-");
    rec.set("side_inner_bearing_over_krause_hettler" + suffix,
            0.5 * (roll_window[left].inner.mean + roll_window[right].inner.mean) /
                k.side_inner_bearing_n,
            "-");
    return k;
  };
  const double section_weight_N_per_m = record_krause_hettler("").bulk_weight_per_length_n_m;
  rec.set("load_ratio_std", window.load_ratio.std(), "-");
  rec.set("sag_max_m", window.sag_max_m.mean(), "m");
  rec.set("sag_ratio", window.sag_max_m.mean() / lT, "-");
  rec.set("sag_position_x_over_lT", window.sag_position.mean(), "-");
  rec.set("roll_reaction_sum_N", window.roll_sum_N.mean(), "N");
  rec.set("belt_weight_N", -rig->weight.sum(), "N");
  // Particles that fell off the belt edges (below the belt's lowest point) carry no load.
  double on_belt_mass = 0;
  long long fallen = 0;
  for (size_t i = 0; i < bulk.particles().size(); ++i) {
    if (bulk.particles().position[i].z() >= z_fallen)
      on_belt_mass += bulk.particles().mass[i];
    else
      ++fallen;
  }
  rec.set("particles_fallen_off", fallen);
  record_phase_impacts(bulk, root.sub("dem").real("rayleigh_fraction"), impact_speed,
                       {co.fem_dt_s / loading_subcycles, co.fem_dt_s / transport_subcycles},
                       transport_impact_speed, rec);
  const double bed_weight_N = on_belt_mass * g.norm();
  rec.set("bulk_weight_on_belt_N", bed_weight_N, "N");
  // Krause-Hettler at the bed's own load too: the bed on the belt weighs less than the DIN
  // section it was inserted into (particles not placed, fallen off, the packing), and
  // Krause-Hettler's pressures scale with rho g at a fixed section, so the section at the
  // density that gives the bed's weight per length compares the roll forces without that
  // deficit (measured on the seed001 study: the bed 11 % under the section, bench/RESULTS.md).
  const int spans = rig->stations - 1;
  const double bed_weight_N_per_m = bed_weight_N / (spans * lT);
  if (section_weight_N_per_m > 0 && bed_weight_N_per_m > 0) {
    kh.bulk.bulk_density_kg_m3 = rho_bulk * bed_weight_N_per_m / section_weight_N_per_m;
    rec.set("krause_hettler_bulk_density_at_bed_load_kg_m3", kh.bulk.bulk_density_kg_m3, "kg/m3");
    record_krause_hettler("_at_bed_load");
  }
  const double roll_reaction_error =
      (window.roll_sum_N.mean() - (bed_weight_N - rig->weight.sum())) /
      (bed_weight_N - rig->weight.sum());
  rec.set("roll_reaction_error", roll_reaction_error, "-");
  // Flexure resistance per idler spacing: the drive's power on the bulk over v (the force the
  // belt's surface motion must overcome), per span of the period; and the bulk's dissipated
  // power over v. In a stationary state they agree; their difference is the departure from it.
  const auto& bal = coupled.balance();
  const double window_s = n_window * co.fem_dt_s;
  if (v > 0) {
    rec.set("bulk_flexure_resistance_N", window.drive_power_W.mean() / v / spans, "N");
    rec.set("bulk_flexure_resistance_energy_N", bal.bulk_dissipated_J / window_s / v / spans, "N");
  } else {
    rec.warn("belt.speed = 0: no flexure resistance (it is a force against the belt's motion)");
  }
  rec.set("bulk_force_x_mean_N", window.bulk_force_x_N.mean(), "N");
  record_trough_window(window, lT, v, spans, rec);
  rec.set("measure_time_reached_s", window_s, "s");
  if (automatic_window) {
    const double e = window.flexure_relative_error();
    const bool met = e <= flexure_error_target;
    rec.set("window_met_error_target", static_cast<long long>(met ? 1 : 0));
    if (std::isfinite(e)) rec.set("flexure_relative_std_error", e, "-");
    if (!met)
      rec.warn("the window reached run.measure_time_max = " + std::to_string(t_measure_max) +
               " s with the flexure resistance's standard error at " +
               (std::isfinite(e) ? std::to_string(100 * e) + " %" : std::string("(none)")) +
               " of its value, above run.flexure_std_error_target = " +
               std::to_string(100 * flexure_error_target) + " %");
  }
  surcharge.record(rec);
  record_coupling_balances(coupled, co.fem_dt_s, newton_total, rec);
  // The balances against their tolerances: a run whose bed is not carried by the rolls (still
  // settling, particles lost) or whose energy does not balance is flagged, so that training
  // sets keep it out of a fit (rom/).
  const double support_tolerance = run_keys.real("support_tolerance");
  const double energy_tolerance = run_keys.real("energy_tolerance");
  const double energy_error = rec.real("energy_balance_error");
  const bool balanced = std::abs(roll_reaction_error) <= support_tolerance &&
                        std::abs(energy_error) <= energy_tolerance;
  rec.set("balances_within_tolerance", static_cast<long long>(balanced ? 1 : 0));
  if (std::abs(roll_reaction_error) > support_tolerance)
    rec.warn("the rolls carry " + std::to_string(100 * roll_reaction_error) +
             " % of belt and bed weight off (run.support_tolerance = " +
             std::to_string(100 * support_tolerance) +
             " %): the bed is not yet stationary on the belt; lengthen run.settle_time or "
             "run.transport_time");
  if (std::abs(energy_error) > energy_tolerance)
    rec.warn("the coupled energy balance is off by " + std::to_string(energy_error) +
             " (run.energy_tolerance = " + std::to_string(energy_tolerance) + ")");
  record_period(rec, model, rig->x);
  if (n_window > 0) {
    x_window /= static_cast<double>(n_window);
    const int ncp = model.mesh().control_points();
    rec.fields.push_back({"stationary/belt/control_points", static_cast<size_t>(ncp), 3,
                          std::vector<double>(x_window.data(), x_window.data() + 3 * ncp), "m"});
    if (model.mesh().periodic_x())
      rec.set("stationary_period_m", model.mesh().period(x_window), "m");
  }
  vtk_frames.finish();
  cb.record_run_end(rec, model, rig->x, t_start);
  ctx.progress().finish();
}

}  // namespace beltlab::fullmodel::scenes
