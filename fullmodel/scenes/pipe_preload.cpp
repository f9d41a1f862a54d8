#include "pipe_preload.hpp"

#include <cmath>

#include "dem_scene_support.hpp"
#include "scene.hpp"

namespace beltlab::fullmodel {

PipePreload::PipePreload(const io::SceneConfig::View& root, PipeRig& rig, PipeBed& bed,
                         const PipeBulkZone& zone, PipeFilling& filling, fem::NewtonSolver& newton,
                         const std::string& load_case, RunContext& ctx, io::RunRecord& rec)
    : rig_(rig),
      filling_(filling),
      ctx_(ctx),
      static_coupling_(root, rig, bed, newton, load_case, ctx, rec),
      friction_{*rig.contact},
      counts_{newton, {}} {
  const auto run_keys = root.sub("run");
  const double g = root.sub("loads").vec3("gravity").norm();
  // Twice the free-fall time across the pipe, t = sqrt(2 h / g) over h = 2 r_inner.
  const double t_fall = 2 * std::sqrt(4 * zone.inner_radius_m / g);
  filling.add_settling(phases_, static_cast<int>(run_keys.integer("insertion_rounds")),
                       run_keys.real("settle_time"), t_fall, run_keys.real("rest_speed"), g, rec);
  static_coupling_.add_phases(phases_);
}

void PipePreload::run(DemDriver& driver, bool solver_steps) {
  if (solver_steps) {
    auto& checkpoints = ctx_.checkpoints();
    checkpoints.bind("belt_x", rig_.x);
    checkpoints.bind_fields("roll_friction", friction_);
    checkpoints.bind_fields("solver_counts", counts_);
    filling_.bind(checkpoints);
    static_coupling_.bind(checkpoints);
  }
  driver.run_phases(phases_, solver_steps);
}

std::vector<fem::RollForces> PipePreload::record(io::RunRecord& rec) const {
  return static_coupling_.record(rec);
}

void PipePreload::record_as_results(const io::SceneConfig::View& root,
                                    const std::vector<fem::RollForces>& static_forces,
                                    io::RunRecord& rec) const {
  record_roll_forces(rec, rig_.rolls, static_forces);
  record_pipe_panel(rig_, middle_panel_normals_N(rig_, static_forces), root, rec);
  rec.set("roll_reaction_sum_z_N", rec.real("static_roll_reaction_sum_z_N"), "N");
  rec.set("roll_reaction_error", rec.real("static_roll_reaction_error"), "-");
}

}  // namespace beltlab::fullmodel
