#include "builtin_scenes.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "coupled_scene_support.hpp"
#include "coupled_window.hpp"
#include "dem_scene_support.hpp"
#include "pipe_bed.hpp"
#include "pipe_measurement.hpp"
#include "pipe_preload.hpp"
#include "pipe_rig.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Seed 000's pipe conveyor: a belt formed into a pipe by hexagonal 6-roll panels, cases "
    "ZG and VF0 (belt only, no DEM) and VF40 / VF80 (bulk filled to that fraction of the "
    "pipe's inner cross section over the middle panel, settled, coupled to the belt); "
    "per-roll forces (mean, std over the window) against the pipe rotation angle, roll "
    "reactions against belt + bulk weight, force and energy balances.";

void declare_results(io::ResultSchema& r) {
  declare_pipe_results(r);
  r.add("roll_reaction_error", "-",
        "(vertical roll reactions - belt and bulk weight) / that weight (cases with bulk)", true);
}

void declare_keys(io::SceneSchema& s) {
  declare_pipe_keys(s, {"VF40", "ZG", "VF0", "VF80"},
                    "ZG: zero gravity; VF0: belt weight; VF40, VF80: bulk filled to 40 % / 80 % "
                    "of the pipe's inner cross section");
  declare_dem_keys(s);
  declare_bulk_keys(s, {0.015, 0.0175, 0.02}, {0.3, 0.4, 0.3},
                    "the bulk in the VF cases (over the middle panel, between two frictionless "
                    "planes at the half spacings: mirror planes of a long, uniformly filled pipe)");
  declare_coupling_keys(s);
  s.describe_section("run", "phases of the filled pipe (VF40, VF80)");
  s.add(io::int_key("run.insertion_rounds", 8, 1, 50,
                    "rounds of insertion, each followed by a settling on the formed belt held "
                    "still (a closed pipe cannot take a dense fill in one loose insertion)"));
  s.add(io::real_key("run.settle_time", "s", 4.0, 0.0, 1e4,
                     "longest DEM-only settling on the belt held still, over all rounds (each "
                     "round stops once the bed is at rest)",
                     false));
  s.add(io::real_key("run.rest_speed", "m/s", 0.01, 0.0, 10.0,
                     "the bed is at rest when its rms particle speed is below this", false));
  s.add(io::real_key("run.preload_window", "s", 0.05, 0.0, 10.0,
                     "DEM time over which the settled bed's forces on the still belt are averaged "
                     "for each static coupling round (and the bed re-settles after it)"));
  s.add(io::int_key("run.static_iterations", 3, 1, 100,
                    "rounds of static coupling (bed forces -> static belt -> bed re-settles)"));
  s.add(io::real_key("run.static_support_tolerance", "-", 0.005, 1e-6, 0.5,
                     "a static coupling window's mean bed forces on the belt count once they "
                     "carry the bed's weight to this fraction (a bed still re-settling after the "
                     "belt moved carries less or more); otherwise the next window is taken"));
  s.add(io::int_key("run.static_max_windows", 8, 1, 1000,
                    "most run.preload_window windows a static coupling round takes to find a "
                    "bed that carries its weight (then it warns and takes the last)"));
  s.add(io::real_key("run.couple_time", "s", 0.1, 0.0, 1e4,
                     "coupled belt and bulk before the window (the belt takes the bulk load)"));
  s.add(io::real_key("run.measure_time", "s", 0.05, 0.0, 1e4,
                     "coupled window of the mean and std of the roll forces; 0: no dynamic "
                     "coupling, the static coupling's roll forces are the results"));
  s.add(io::int_key("run.series_every", 5, 1, 1000000, "FEM steps between time-series rows"));
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto root = config.root();
  const std::string load_case = root.sub("pipe").string("case");
  if (load_case == "ZG" || load_case == "VF0") {
    // A scene builds only what it needs: no particles in the empty pipe.
    run_pipe_without_bulk(root, ctx, rec, "pipe " + load_case);
    return;
  }
  const auto t_start = std::chrono::steady_clock::now();
  check_one_gravity(root);
  const Vec3 g = root.sub("loads").vec3("gravity");
  if (!(g.norm() > 0))
    throw InputError("loads.gravity = 0 in case " + load_case +
                     ": the filled cases carry the bulk's weight; use case ZG for zero gravity");
  const auto run_keys = root.sub("run");
  auto rig = build_pipe_rig(root);
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin("pipe " + load_case);
  form_pipe(*rig, newton, static_cast<int>(root.sub("solver").integer("load_steps")), true, g, ctx,
            0.0, 0.1);

  // The bulk over the middle panel (pipe_bed.hpp). The first round's particles are inserted
  // here, before the phases: every size class is in them (largest first, all classes by volume),
  // so the time step chosen for them holds for the later rounds too, and the driver needs it.
  const PipeBulkZone zone = pipe_bulk_zone(root, *rig, load_case, rec);
  PipeBed bed = build_pipe_bed(root, *rig, zone);
  PipeFilling filling(bed, zone, ctx.rng());
  if (!filling.insert()) throw std::logic_error("pipe: no particles inserted");
  choose_time_step(root, *bed.bulk, rec);
  DemDriver settle(*bed.bulk, ctx, rec, root, run_keys.real("settle_time"));

  // The preload, the settling and static coupling rounds on the belt held still
  // (pipe_preload.hpp): the run's solver steps if no coupled steps follow (run.measure_time = 0).
  const bool coupled_steps = run_keys.real("measure_time") > 0;
  PipePreload preload(root, *rig, bed, zone, filling, newton, load_case, ctx, rec);
  preload.run(settle, !coupled_steps);
  const auto static_forces = preload.record(rec);
  const double belt_weight = -rig->weight.sum(), bulk_weight = rec.real("bulk_weight_N");
  rec.set("belt_weight_N", belt_weight, "N");
  if (!coupled_steps) {
    preload.record_as_results(root, static_forces, rec);
    settle.finish();
    record_coupled_run_end(rec, *rig->model, rig->x, newton, t_start, *bed.bulk,
                           preload.earlier_counts(), ctx.checkpoints().earlier_wall_time_s());
    ctx.progress().finish();
    return;
  }

  // The coupled belt and bulk: the coupling (the belt takes the bulk load), the window. A
  // resumed run repeats the forming and the preload above (deterministic at one thread: the
  // belt's assembly adds with atomics) and enters the phase of its restart file's cursor
  // (docs/restart.md).
  CoupledBelt cb(root, *rig->problem, *rig->contact, rig->x, newton, *bed.belt.transfer, *bed.bulk,
                 bed.belt_wall, ctx, rec);
  const double fem_dt_s = cb.options().fem_dt_s;
  const long long n_couple = std::llround(run_keys.real("couple_time") / fem_dt_s);
  const long long n_measure = std::llround(run_keys.real("measure_time") / fem_dt_s);
  PipeCoupledMeasurement measurement(*rig, *bed.bulk, cb, n_couple,
                                     run_keys.integer("series_every"), ctx.checkpoints(), rec);
  std::vector<Phase> phases{Phase("couple", n_couple * fem_dt_s),
                            Phase("measure", n_measure * fem_dt_s)};
  attach_window(phases, n_measure, cb.coupling(), [&] {
    const CoupledWindow::Step step = measurement.after_step();
    measurement.window().report_progress(ctx, step, step.measuring ? "window" : "coupling", 0.1,
                                         0.9, n_couple + n_measure);
  });
  cb.run_phases(phases, settle);
  rig->x = cb.belt().position();

  measurement.record(root, belt_weight + bulk_weight, rec);
  record_coupling_balances(cb.coupling(), fem_dt_s, measurement.window().newton_iterations(), rec);
  settle.finish();
  cb.record_run_end(rec, *rig->model, rig->x, t_start);
}

}  // namespace

SceneDefinition pipe_scene() {
  // In the coupled steps of cases VF40 and VF80 (run.measure_time > 0); the other runs have no
  // coupled steps and refuse --checkpoint-every and --resume.
  return {"pipe", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
