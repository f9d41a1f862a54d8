#pragma once
// Hettler's troughed rig as the belt scenes build it (seed 001 section 2.1, fig. 2 a-d): the
// trough.* keys, the belt over 3-roll stations (periodic in x as the seed, or with its ends
// held), and the forming steps: the flat belt pre-deformed to the troughing geometry, its weight
// with the roll contacts, the pretension. `trough_empty` stops there; `trough` loads it with
// bulk and runs it (trough_scene.cpp).
#include <memory>
#include <vector>

#include "fem_scene_support.hpp"
#include "fullmodel/fem/idler_station.hpp"
#include "scene.hpp"
#include "static_stages.hpp"

namespace beltlab::fullmodel {

struct TroughRig {
  fem::TroughedStation station;
  double width_m = 0, idler_spacing_m = 0;
  double spacing_m = 0;  // reference (stress-free) station spacing
  int stations = 0;      // stations along the belt section (the last one is the first's image
  int modelled = 0;      //   when periodic: stations - 1 are modelled)
  int measured = 0;      // the middle station
  bool periodic = true;
  std::unique_ptr<fem::BeltModel> model;
  std::vector<fem::IdlerRoll> rolls;
  std::vector<double> station_x;
  std::unique_ptr<fem::RollContact> contact;
  std::unique_ptr<fem::BeltProblem> problem;
  Eigen::VectorXd x;       // the belt's configuration
  Eigen::VectorXd pull;    // the pretension (end load or the period's conjugate force)
  Eigen::VectorXd weight;  // the belt's weight
};

/// Declares the FEM keys and trough.* (stations, spacing, troughing angle, rolls, pretension).
void declare_trough_keys(io::SceneSchema& schema);
/// The station geometry of trough.* (troughing angle, roll size, roll gap).
fem::TroughedStation trough_station(const io::SceneConfig::View& root);
/// The belt strip build_trough_rig meshes (reference length, elements, degree, periodicity),
/// for scenes that need the rig's belt geometry but no FEM (slice: a stored deflection).
fem::StripSpec trough_strip_spec(const io::SceneConfig::View& root);
/// Checks the geometry (InputError naming the keys) and builds belt, rolls and contact.
std::unique_ptr<TroughRig> build_trough_rig(const io::SceneConfig::View& root);
/// Steps a-d (seed 001 fig. 2): weight with roll contact under 1 % of the pretension, then the
/// pretension, each in `load_steps` static steps; appends the "steps" series; reports progress
/// from progress_from to progress_to. On return the problem holds the belt's own loads as
/// base_load + dead_load (weight and pretension).
void form_trough(TroughRig& rig, fem::NewtonSolver& newton, int load_steps, RunContext& context,
                 io::RunRecord& record, double progress_from, double progress_to);
/// form_trough's steps as stages of `stages` (built on the rig's problem and x; the rolls'
/// friction history kept), to run with restart files (trough_empty, docs/restart.md).
void add_trough_forming(TroughRig& rig, StaticStages& stages, int load_steps, RunContext& context,
                        io::RunRecord& record, double progress_from, double progress_to);
/// Middle over side normal force of the measured station.
double load_ratio(const TroughRig& rig, const std::vector<fem::RollForces>& forces);
/// sag_max_m, sag_ratio, sag_position_x_over_lT, roll_forces, load_ratio of configuration x.
void record_trough_state(const TroughRig& rig, const Eigen::VectorXd& x, io::RunRecord& record);

}  // namespace beltlab::fullmodel
