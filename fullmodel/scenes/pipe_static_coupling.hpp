#pragma once
// Static coupling of the filled pipe (the bed at rest on the belt at rest, as seed 000's load
// cases): the belt takes the settled bed's mean contact forces (over run.preload_window) in a
// static solve, the DEM belt moves to that shape, the bed re-settles on it for another window,
// and again, for run.static_iterations rounds (a staggered fixed-point iteration of the two
// static equilibria): two phases a round. The dynamic coupling, if any, then starts from this
// loaded equilibrium instead of from the empty belt's.
//
// The mean of the forces on the belt is the bed's weight less its rate of change of momentum
// over the window: a bed still falling onto (or rebounding from) the belt's new shape does not
// carry its weight, and its forces would load the belt by that much less (measured on VF80 with
// the overlap at 180 deg: -4.8 % of the belt + bulk weight from one 0.05 s window, 4e-4 from
// 0.15 s). So a round takes windows until one carries the weight to
// run.static_support_tolerance, at most run.static_max_windows.
#include <string>
#include <vector>

#include "fullmodel/fem/newton_solver.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "phase.hpp"
#include "pipe_bed.hpp"
#include "pipe_rig.hpp"

namespace beltlab::fullmodel {

class Checkpointer;
class RunContext;

class PipeStaticCoupling {
 public:
  /// The DEM step must be chosen (the window is a whole number of DEM steps). References must
  /// outlive it.
  PipeStaticCoupling(const io::SceneConfig::View& root, PipeRig& rig, PipeBed& bed,
                     fem::NewtonSolver& newton, const std::string& load_case, RunContext& context,
                     io::RunRecord& record);
  /// The rounds' phases appended to `phases`: the bed's forces (static_bed_support_error and
  /// static_bed_windows recorded, the static solve) and the re-settling.
  void add_phases(std::vector<Phase>& phases);
  /// The window being averaged and the last round's roll forces: mean_node_forces,
  /// static_window_steps, static_windows, static_supported, static_support_error,
  /// static_last_middle_N, static_change.
  void bind(Checkpointer& checkpoints);
  /// The static load path DEM -> transfer -> belt -> rolls: static_middle_panel_normal_N,
  /// static_roll_reaction_sum_z_N and _error against belt + bulk weight, static_coupling_change
  /// (the last round's largest change of a middle-panel roll force over the panel's sum: the
  /// iteration's convergence), static_iterations. Returns the roll forces of the last static
  /// solve.
  std::vector<fem::RollForces> record(io::RunRecord& record) const;

 private:
  void start_window();
  void add_window_step();
  void solve_belt(const std::string& label);

  PipeRig& rig_;
  PipeBed& bed_;
  fem::NewtonSolver& newton_;
  RunContext& ctx_;
  io::RunRecord& rec_;
  std::string load_case_;
  long long n_avg_;  // DEM steps of a window
  double window_s_;
  int iterations_, load_steps_, max_windows_;
  double support_tolerance_;
  Vec3 down_;
  double gravity_m_s2_;
  std::vector<Vec3> mean_;        // the window's mean node forces on the belt, N
  std::vector<double> last_mid_;  // the last round's middle-panel roll normal forces, N
  double change_ = NAN;
  // The window being averaged: its steps so far, how many windows the round took, and whether
  // the last complete one carried the bed's weight (then the round's mean is frozen).
  long long window_steps_ = 0;
  int windows_ = 0;
  bool supported_ = false;
  double support_error_ = NAN;
};

}  // namespace beltlab::fullmodel
