#pragma once
// The pipe conveyor section as the pipe scenes build it (seed 000 section 2): a flat belt rolled
// into a pipe by closing moments on its long edges inside staggered hexagonal 6-roll panels,
// pretensioned, the moments released so that the belt opens onto the rolls, then loaded by its
// weight (VF cases) or not (ZG). `pipe_empty` stops there; `pipe` fills it with bulk
// (pipe_scene.cpp).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fem_scene_support.hpp"
#include "fullmodel/fem/belt_self_contact.hpp"
#include "fullmodel/fem/end_moment.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "scene.hpp"
#include "static_stages.hpp"

namespace beltlab::fullmodel {

struct PipeRig {
  fem::PipePanel panel;
  int panels = 0;
  int measured = 0;  // the middle panel
  double panel_spacing_m = 0;
  double mid_radius_m = 0;  // formed mid-surface radius, before release
  double width_m = 0;
  std::unique_ptr<fem::BeltModel> model;
  std::vector<fem::IdlerRoll> rolls;  // 6 per panel, panel-major
  std::unique_ptr<fem::RollContact> contact;
  // The overlap's layers: a contribution of the problem if pipe.self_contact, else only
  // measured (their distance shows where they pass through each other).
  std::unique_ptr<fem::BeltSelfContact> self_contact;
  std::unique_ptr<fem::BeltProblem> problem;
  std::unique_ptr<fem::EndMoment> close_upper, close_lower;
  Eigen::VectorXd x;       // the belt's configuration
  Eigen::VectorXd pull;    // the pretension at the belt ends
  Eigen::VectorXd weight;  // the belt's weight (zero in case ZG)
  /// The overlap of the belt's edges at the formed mid-surface radius, m.
  double overlap_m() const { return width_m - 2 * M_PI * mid_radius_m; }
  /// x of the centre of panel k, m.
  double panel_x(int k) const { return (k + 0.5) * panel_spacing_m; }
};

/// Declares the FEM keys and pipe.* with the load cases a scene offers (`cases`, the first is the
/// default), e.g. {"VF0", "ZG"} for pipe_empty.
void declare_pipe_keys(io::SceneSchema& schema, const std::vector<std::string>& cases,
                       const std::string& case_help);
/// Declares the results of every pipe case: middle_panel_normal_sum_N, overlap_m,
/// roll_reaction_sum_z_N, belt_weight_N.
void declare_pipe_results(io::ResultSchema& results);
/// Checks the geometry (InputError naming the keys) and builds belt, panels and contact.
std::unique_ptr<PipeRig> build_pipe_rig(const io::SceneConfig::View& root);
/// Forming: pretension of the rolled belt, release of the closing moments, the belt's weight if
/// `belt_weight` (every case but ZG), in `load_steps` static steps each; progress from
/// progress_from to progress_to. On return the problem's base_load + dead_load are the belt's own
/// loads (pretension and weight).
void form_pipe(PipeRig& rig, fem::NewtonSolver& newton, int load_steps, bool belt_weight,
               const Vec3& gravity, RunContext& context, double progress_from, double progress_to);
/// form_pipe's steps as stages of `stages` (built on the rig's problem and x; the rolls'
/// friction history and the closing moments' rotations kept), to run with restart files
/// (pipe_empty, docs/restart.md): pretension, release (4 load_steps solves), the rolls taking
/// the belt (one solve), weight.
void add_pipe_forming(PipeRig& rig, StaticStages& stages, int load_steps, bool belt_weight,
                      const Vec3& gravity, RunContext& context, double progress_from,
                      double progress_to);
/// The normal forces of the measured panel's six rolls (k = 0 at the bottom, counter-clockwise
/// seen along +x) among every roll's `forces`, N.
std::vector<double> middle_panel_normals_N(const PipeRig& rig,
                                           const std::vector<fem::RollForces>& forces);
/// The panel results: `middle_panel_normal_N` (the six rolls of the measured panel, k = 0 at the
/// bottom, counter-clockwise seen along +x), `middle_panel_normal_sum_N`, `overlap_m`,
/// `rotation_angle_deg`, and the overlap's `overlap_min_distance_m` (mid-surface to
/// mid-surface; one thickness when the layers just touch, below it where they pass through each
/// other), with self-contact also `overlap_contact_force_N` and `overlap_max_penetration_m`.
void record_pipe_panel(const PipeRig& rig, const std::vector<double>& middle_normals_N,
                       const io::SceneConfig::View& root, io::RunRecord& record);

/// The whole run of a pipe without bulk (cases ZG and VF0, no DEM built): forming, then
/// roll_forces, the panel results, roll_reaction_sum_z_N / _y_N, belt_weight_N,
/// equilibrium_error (VF0) and the belt's run end. `label` names the run in the progress line.
void run_pipe_without_bulk(const io::SceneConfig::View& root, RunContext& context,
                           io::RunRecord& record, const std::string& label);

}  // namespace beltlab::fullmodel
