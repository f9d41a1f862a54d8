#include "builtin_scenes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "trough_rig.hpp"

namespace beltlab::fullmodel::scenes {

namespace {

constexpr char kSummary[] =
    "Hettler's troughed rig without bulk (seed 001 fig. 2 a-d): belt pre-formed to the "
    "trough, weight with roll contact, then pretension; roll and bearing forces, load ratio, "
    "sag. Periodic in x over the stations (as seed 001; the last station is the first one's "
    "image), or with the belt ends held on the first and last station.";

void declare_results(io::ResultSchema& r) {
  r.add("sag_max_m", "m", "largest sag of the belt's centre line between stations");
  r.add("sag_ratio", "-", "sag_max_m / lT");
  r.add("sag_position_x_over_lT", "-", "position of the largest sag in the span");
  r.add("load_ratio", "-", "middle over side roll normal force of the measured station");
  r.add("roll_reaction_sum_N", "N", "vertical roll reactions");
  r.add("belt_weight_N", "N", "the belt's weight");
  r.add("equilibrium_error", "-", "|roll reactions - belt weight| / belt weight");
}

void declare_keys(io::SceneSchema& s) {
  declare_trough_keys(s);
}

void run(const io::SceneConfig& config, RunContext& ctx, io::RunRecord& rec) {
  const auto t_start = std::chrono::steady_clock::now();
  const auto root = config.root();
  auto rig = build_trough_rig(root);
  fem::NewtonSolver newton(read_solver(root));
  ctx.progress().begin("trough_empty");
  StaticStages forming(*rig->problem, newton, rig->x, ctx, &rec);
  add_trough_forming(*rig, forming, static_cast<int>(root.sub("solver").integer("load_steps")), ctx,
                     rec, 0.0, 1.0);
  forming.run();
  const Eigen::VectorXd& x = rig->x;
  record_trough_state(*rig, x, rec);
  const Vec3 total = total_roll_force(rig->contact->roll_forces(x));
  const double w = -rig->weight.sum();
  rec.set("roll_reaction_sum_N", -total.z(), "N");
  rec.set("belt_weight_N", w, "N");
  rec.set("equilibrium_error", std::abs(-total.z() - w) / w, "-");
  record_period(rec, *rig->model, x);
  record_belt_run_end(rec, *rig->model, x, newton, t_start, forming.earlier_counts(),
                      ctx.checkpoints().earlier_wall_time_s());
  ctx.progress().finish();
}

}  // namespace

SceneDefinition trough_empty_scene() {
  // Its solver steps are the forming's converged load increments (StaticStages).
  return {"trough_empty", kSummary, /*resumable=*/true, declare_keys, declare_results, run};
}

}  // namespace beltlab::fullmodel::scenes
