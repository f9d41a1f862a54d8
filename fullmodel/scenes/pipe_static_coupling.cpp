#include "pipe_static_coupling.hpp"

#include <algorithm>
#include <cmath>

#include "fem_scene_support.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

PipeStaticCoupling::PipeStaticCoupling(const io::SceneConfig::View& root, PipeRig& rig,
                                       PipeBed& bed, fem::NewtonSolver& newton,
                                       const std::string& load_case, RunContext& ctx,
                                       io::RunRecord& rec)
    : rig_(rig), bed_(bed), newton_(newton), ctx_(ctx), rec_(rec), load_case_(load_case) {
  const auto run_keys = root.sub("run");
  const dem::DemSystem& bulk = *bed.bulk;
  n_avg_ =
      std::max<long long>(1, std::llround(run_keys.real("preload_window") / bulk.options().dt));
  window_s_ = static_cast<double>(n_avg_) * bulk.options().dt;
  iterations_ = static_cast<int>(run_keys.integer("static_iterations"));
  load_steps_ = static_cast<int>(root.sub("solver").integer("load_steps"));
  support_tolerance_ = run_keys.real("static_support_tolerance");
  max_windows_ = static_cast<int>(run_keys.integer("static_max_windows"));
  const Vec3 g = root.sub("loads").vec3("gravity");
  down_ = g.normalized();
  gravity_m_s2_ = g.norm();
}

void PipeStaticCoupling::start_window() {
  mean_.assign(bed_.belt.nodes.size(), Vec3::Zero());
  window_steps_ = 0;
}

void PipeStaticCoupling::add_window_step() {
  if (supported_) return;  // the stop rule is checked every 100 steps: the mean is kept
  const auto& belt_wall = dynamic_cast<const dem::MeshWall&>(bed_.bulk->wall(bed_.belt_wall));
  const auto& f = belt_wall.nodal_forces();
  for (size_t n = 0; n < mean_.size(); ++n) mean_[n] += f[n] / static_cast<double>(n_avg_);
  if (++window_steps_ < n_avg_) return;
  ++windows_;
  Vec3 total = Vec3::Zero();
  for (const auto& m : mean_) total += m;
  const double weight = bed_.bulk->particles().total_mass() * gravity_m_s2_;
  support_error_ = (total.dot(down_) - weight) / weight;
  supported_ = std::abs(support_error_) <= support_tolerance_;
  // Another window unless this one held or it was the last: the last is kept either way.
  if (!supported_ && windows_ < max_windows_) start_window();
}

void PipeStaticCoupling::solve_belt(const std::string& label) {
  if (!supported_)
    rec_.warn(label + ": the bed's mean forces on the belt carry its weight to " +
              std::to_string(100 * support_error_) + " % after " + std::to_string(windows_) +
              " windows of run.preload_window (run.static_support_tolerance " +
              std::to_string(100 * support_tolerance_) +
              " %): the bed is still moving; raise run.static_max_windows or "
              "run.preload_window");
  rec_.set("static_bed_support_error", support_error_, "-");
  rec_.set("static_bed_windows", static_cast<long long>(windows_));
  fem::BeltProblem& prob = *rig_.problem;
  prob.base_load = rig_.pull + rig_.weight;
  prob.dead_load = bed_.belt.transfer->belt_loads(*rig_.model, mean_);
  prob.solve_static(newton_, rig_.x, load_steps_, label + " (" + load_case_ + ")");
  prob.base_load = rig_.pull;
  prob.dead_load = rig_.weight;
  const auto f = rig_.contact->roll_forces(rig_.x);
  const std::vector<double> m = middle_panel_normals_N(rig_, f);
  double sum_mid = 0;
  for (int r = 0; r < 6; ++r) sum_mid += m[r];
  if (!last_mid_.empty()) {
    change_ = 0;
    for (int r = 0; r < 6; ++r)
      change_ = std::max(change_, std::abs(m[r] - last_mid_[r]) / sum_mid);
  }
  last_mid_ = m;
  // The bed follows the belt's change of shape (re-settles) in the next phase.
  bed_.belt.place_at_rest(rig_.x);
  dynamic_cast<dem::MeshWall&>(bed_.bulk->wall(bed_.belt_wall))
      .set_nodes(bed_.belt.nodes, bed_.belt.node_velocities);
  bed_.bulk->invalidate();
}

void PipeStaticCoupling::add_phases(std::vector<Phase>& phases) {
  for (int it = 0; it < iterations_; ++it) {
    const std::string label = "static coupling " + std::to_string(it + 1);
    Phase forces(label + ": bed forces", window_s_ * max_windows_, [this] { return supported_; });
    forces.start = [this](bool resumed) {
      if (resumed) return;
      start_window();
      windows_ = 0;
      supported_ = false;
    };
    forces.each_step = [this] { add_window_step(); };
    forces.end = [this, label](double) { solve_belt(label); };
    Phase resettle(label + ": re-settling", window_s_);
    resettle.end = [this, it](double) {
      ctx_.progress().update(0.1 + 0.1 * (it + 1) / iterations_, "static coupling");
    };
    phases.push_back(std::move(forces));
    phases.push_back(std::move(resettle));
  }
}

void PipeStaticCoupling::bind(Checkpointer& checkpoints) {
  checkpoints.bind("mean_node_forces", mean_);
  checkpoints.bind("static_window_steps", window_steps_);
  checkpoints.bind("static_windows", windows_);
  checkpoints.bind("static_supported", supported_);
  checkpoints.bind("static_support_error", support_error_);
  checkpoints.bind("static_last_middle_N", last_mid_);
  checkpoints.bind("static_change", change_);
}

std::vector<fem::RollForces> PipeStaticCoupling::record(io::RunRecord& rec) const {
  // The rolls carry the belt and the bed's mean contact forces; equal to belt + bulk weight
  // where the bed is at rest. The roll forces are those of the last static solve: a function of
  // x and the committed friction history, which the re-settling leaves alone.
  auto static_forces = rig_.contact->roll_forces(rig_.x);
  const double sum_z = -total_roll_force(static_forces).z();
  const double carried = -rig_.weight.sum() + bed_.bulk->particles().total_mass() * gravity_m_s2_;
  toml::array sm;
  for (double f : last_mid_) sm.push_back(f);
  rec.set_node("static_middle_panel_normal_N", std::move(sm), {{"", "N"}});
  rec.set("static_roll_reaction_sum_z_N", sum_z, "N");
  rec.set("static_roll_reaction_error", (sum_z - carried) / carried, "-");
  if (iterations_ > 1) rec.set("static_coupling_change", change_, "-");
  rec.set("static_iterations", static_cast<long long>(iterations_));
  return static_forces;
}

}  // namespace beltlab::fullmodel
