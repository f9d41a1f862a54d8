#include "builtin_scenes.hpp"

#include <algorithm>
#include <chrono>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "coupled_scene_support.hpp"
#include "coupled_window.hpp"
#include "dem_scene_support.hpp"
#include "surcharge_angle.hpp"
#include "trough_bed.hpp"
#include "trough_bulk.hpp"
#include "trough_measurement.hpp"
#include "trough_phases.hpp"
#include "trough_results.hpp"
#include "trough_rig.hpp"
#include "trough_window.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Hettler's troughed rig with bulk (seed 001 fig. 2 a-f): belt formed and pretensioned, "
    "loaded with DEM particles settled on the coupled belt, then run at belt speed; per-roll "
    "forces (mean, std over the window), load ratio, sag, bulk flexure resistance from the "
    "contact forces and from the dissipated power, force and energy balances.";

void declare_results(io::ResultSchema& r) {
  r.add_with_error("load_ratio", "-",
                   "zeta = F_middle / F_side of the measured station (seed 001 eq. 2)");
  r.add("load_ratio_std", "-", "standard deviation of the load ratio's samples in the window");
  r.add_with_error("sag_max_m", "m", "largest sag of the belt's centre line between stations");
  r.add_with_error("sag_ratio", "-", "sag_max_m / lT");
  r.add_with_error("sag_position_x_over_lT", "-", "position of the largest sag in the span");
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
  r.add_with_error(
      "bulk_flexure_resistance_N", "N",
      "bulk flexure resistance per idler spacing from the drive's power on the bulk, P / v", true);
  r.add_with_error(
      "bulk_flexure_resistance_energy_N", "N",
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

void declare_keys(io::SceneSchema& s) {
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

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  check_one_gravity(root);
  const TroughSchedule schedule = read_trough_schedule(root);
  const double transport_impact_speed = read_transport_impact_speed(root);
  auto rig = build_trough_rig(root);
  if (!rig->periodic)
    throw InputError(
        "trough.periodic = false: the loaded trough needs the periodic belt (the "
        "bulk runs through the seam); allowed: true");
  const double v = root.sub("belt").real("speed");

  // Steps a-d.
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin("trough");
  form_trough(*rig, newton, static_cast<int>(root.sub("solver").integer("load_steps")), ctx, rec,
              0.0, 0.05);

  // Step e: the bulk, the DIN 22101 cross section of the conveyor the scene describes
  // (conveyor/design_keys.hpp) times the fill, inserted over the formed belt.
  const dem::MaterialTable materials = read_materials(root);
  const conveyor::ConveyorDesign design = conveyor::read_design(config);
  const TroughBulk tb = read_trough_bulk(root, design, materials, rec);
  TroughBed bed = build_trough_bed(root, *rig, tb, materials, ctx, rec);

  // Steps e-f coupled: loading, transport, the window.
  CoupledBelt cb(root, *rig->problem, *rig->contact, rig->x, newton, *bed.belt.transfer, *bed.bulk,
                 bed.belt_wall, ctx, rec);
  const double fem_dt_s = cb.options().fem_dt_s;
  const PhaseSubcycles subcycles = choose_phase_subcycles(
      root, *bed.bulk, cb.options(), cb.coupling().subcycles(), transport_impact_speed, rec);
  const TroughSteps steps = trough_steps(schedule, fem_dt_s);
  TroughMeasurement measurement(root, *rig, bed, cb, steps, ctx, rec);
  DemDriver vtk_frames(*bed.bulk, ctx, rec, root, schedule.settle_s + schedule.transport_s);
  const long long vtk_every = std::max<long long>(1, steps.total / 50);
  std::vector<Phase> phases =
      trough_phases(schedule, steps, fem_dt_s, bed, cb, v, subcycles.transport,
                    [&] { return measurement.window_done(schedule.flexure_error_target); });
  attach_window(phases, steps.measure_max, cb.coupling(), [&] {
    const CoupledWindow::Step step = measurement.after_step();
    if ((step.index + 1) % vtk_every == 0) vtk_frames.write_vtk_frame();
    measurement.report_progress(ctx, step, 0.05, 0.95, steps.total);
  });
  cb.run_phases(phases, vtk_frames);
  rig->x = cb.belt().position();

  // Stationary results over the window, against the weight the rolls carry.
  measurement.record(schedule, v, rec);
  rec.set("belt_weight_N", -rig->weight.sum(), "N");
  // Particles that fell off the belt edges (below the belt's lowest point) carry no load.
  const BedOnBelt on_belt = bed_on_belt(bed.bulk->particles(), bed.z_fallen_m());
  rec.set("particles_fallen_off", on_belt.fallen);
  measurement.impacts().record(*bed.bulk, root.sub("dem").real("rayleigh_fraction"), fem_dt_s,
                               subcycles, transport_impact_speed, rec);
  const double bed_weight_N = on_belt.mass_kg * root.sub("loads").vec3("gravity").norm();
  rec.set("bulk_weight_on_belt_N", bed_weight_N, "N");
  const int spans = rig->stations - 1;
  record_krause_hettler_comparison(design, measurement.rolls(), rig->measured,
                                   tb.bulk_density_kg_m3,
                                   bed_weight_N / (spans * rig->idler_spacing_m), rec);
  const double roll_reaction_error =
      (measurement.roll_sum_N() - (bed_weight_N - rig->weight.sum())) /
      (bed_weight_N - rig->weight.sum());
  rec.set("roll_reaction_error", roll_reaction_error, "-");
  record_balance_check(root, roll_reaction_error, rec);
  record_period(rec, *rig->model, rig->x);
  vtk_frames.finish();
  cb.record_run_end(rec, *rig->model, rig->x, t_start);
}

}  // namespace

SceneDefinition trough_scene() {
  // Phases loading, transport, measure (docs/restart.md).
  return {"trough", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
