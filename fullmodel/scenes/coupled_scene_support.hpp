#pragma once
// What the coupled FEM/DEM scenes (trough, pipe) share: the bulk.* and coupling.* keys, the
// one-gravity check, the coupled belt (CoupledBelt: its set-up, steps, phases and checkpoint),
// window statistics and the coupling's balances and cost in the results.
#include <chrono>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "fem_scene_support.hpp"
#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "fullmodel/coupling/fem_step_choice.hpp"
#include "fullmodel/fem/idler_roll.hpp"
#include "fullmodel/fem/newton_solver.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"
#include "phase.hpp"

namespace beltlab::fullmodel {

class DemDriver;
class RunContext;

/// Declares bulk.material, bulk.belt_material, bulk.diameters, bulk.mass_fractions,
/// bulk.bulk_density and bulk.solid_fraction (the bulk as particles whose density is the bulk
/// density over the bed's solid fraction, so that a bed of the real volume has the real weight).
void declare_bulk_keys(io::SceneSchema& schema, const std::vector<double>& diameters_m,
                       const std::vector<double>& mass_fractions, const std::string& help);
/// Declares coupling.fem_dt (0: automatic), fem_dt_max, contact_omega_dt, coupling.rho_infinity and
/// the modified-Newton keys of the coupled belt steps (coupling.reuse_factorisation,
/// reuse_contraction, reuse_max_steps, symmetric_iteration_matrix).
void declare_coupling_keys(io::SceneSchema& schema);
/// The coupled steps' solver options (modified Newton, docs/fem.md) from coupling.* into newton;
/// InputError (naming coupling.*) for an invalid combination. The forming steps before use
/// solver.* only: call this after them.
void apply_coupled_solver_options(const io::SceneConfig::View& root, fem::NewtonSolver& newton);
/// A coupled scene has one gravity: InputError unless dem.gravity equals loads.gravity.
void check_one_gravity(const io::SceneConfig::View& root);
/// The FEM step of the coupled steps (coupling.fem_dt, fem_dt_max, contact_omega_dt and
/// dem.impact_speed; coupling::choose_fem_step) for the bulk as it is and the belt at x, with the
/// DEM step already chosen; InputError naming the key for a value out of range.
coupling::FemStepChoice choose_coupled_fem_step(const io::SceneConfig::View& root,
                                                const fem::BeltProblem& problem,
                                                const coupling::SurfaceTransfer& transfer,
                                                const Eigen::VectorXd& x,
                                                const dem::DemSystem& bulk, int mesh_wall_index);
/// fem_dt_criterion and the estimate behind the step (fem_dt_contact_omega_estimate_rad_s, ...);
/// a warning where a given step leaves the estimated contact mode unresolved.
void record_fem_step_choice(const coupling::FemStepChoice& choice, io::RunRecord& record);

/// The coupled belt of a scene, one owner of what the trough and the pipe set up alike: the
/// belt's generalised-alpha integrator (coupling.rho_infinity) started at rest at x, the coupled
/// steps' solver options (apply_coupled_solver_options, after the forming steps), the coupling
/// with the bulk, started, and its set-up in the record (record_coupling_setup). It steps, runs
/// phases of coupled steps with restart files, and saves and loads everything the next coupled
/// step reads (docs/restart.md). References must outlive it.
class CoupledBelt {
 public:
  /// newton: the scene's solver (of the forming steps); transfer, bulk and the mesh wall as for
  /// coupling::BeltBulkCoupling; contact: the rolls (their friction history is checkpointed).
  CoupledBelt(const io::SceneConfig::View& root, fem::BeltProblem& problem,
              fem::RollContact& contact, const Eigen::VectorXd& x, fem::NewtonSolver& newton,
              const coupling::SurfaceTransfer& transfer, dem::DemSystem& bulk, int mesh_wall_index,
              RunContext& context, io::RunRecord& record);
  ~CoupledBelt();
  CoupledBelt(const CoupledBelt&) = delete;
  CoupledBelt& operator=(const CoupledBelt&) = delete;

  fem::GeneralizedAlpha& belt() { return *belt_; }
  coupling::BeltBulkCoupling& coupling() { return *coupling_; }
  const coupling::CouplingOptions& options() const { return options_; }
  /// Coupled steps since the start, over every part of a resumed run.
  long long steps() const { return steps_; }
  /// The report of the last step().
  const coupling::CouplingStepReport& last_step() const { return last_; }

  /// One coupled step. A stop inside it (DEM guard, Newton failure: its FEM state is saved by
  /// the solver) goes through guard.rethrow_with_state, which saves the DEM state too and names
  /// both files.
  const coupling::CouplingStepReport& step(const DemDriver& guard);
  /// The phases as coupled steps (llround(duration_s / coupling.fem_dt) each; each_step after
  /// every step, stop every 100), with a restart file whenever the run context asks for one
  /// (run_phase_sequence; a resumed run loads this object's checkpoint first).
  void run_phases(const std::vector<Phase>& phases, const DemDriver& guard);

  /// The checkpoint: step count; the belt's x, v, a, t; the rolls' committed friction history;
  /// the coupling's state (BeltBulkCoupling::save_state); the source of the modified Newton's
  /// held factorisation (fem::HeldFactorisation), which a resumed run factorises again so that
  /// its iterates are the unbroken run's; the solver counters; the bulk (dem::DemCheckpoint).
  void save(std::ostream& out) const;
  /// Loads a checkpoint into a CoupledBelt built from the same scene; InputError if it does not
  /// fit, or if an older beltlab wrote it (its layout lacked the held factorisation).
  void load(std::istream& in);

  /// record_coupled_run_end, with the Newton iteration and factorisation counts and the wall time
  /// of the earlier parts of a resumed run added; then closes the progress line (the last thing
  /// a coupled run does).
  void record_run_end(io::RunRecord& record, const fem::BeltModel& model, const Eigen::VectorXd& x,
                      std::chrono::steady_clock::time_point start) const;

 private:
  void advance(const Phase& phase, int index, long long first, double phase_start_s,
               const DemDriver& guard);

  fem::RollContact& contact_;
  fem::NewtonSolver& newton_;
  dem::DemSystem& bulk_;
  RunContext& ctx_;
  io::RunRecord& rec_;
  coupling::CouplingOptions options_;
  // Declared before the coupling, which refers to it (and is destroyed first).
  std::unique_ptr<fem::GeneralizedAlpha> belt_;
  std::unique_ptr<coupling::BeltBulkCoupling> coupling_;
  coupling::CouplingStepReport last_;
  long long steps_ = 0;
  // Resumed: the solver counts of the earlier parts (what the restart file says minus what this
  // process counted before its first step: the forming steps it repeated and the factorisation
  // of the restored held matrix).
  BeltSolverCounts earlier_;
};

/// Mean and sample standard deviation, one pass (Welford, Technometrics 4, 1962).
struct RunningStats {
  long long n = 0;
  double mean = 0, m2 = 0;
  void add(double x);
  double std() const;
};

/// One roll's normal and bearing forces over a measuring window.
struct RollForceWindow {
  RunningStats normal, inner, outer;
  void add(const fem::RollForces& forces);
};
/// roll_forces: [{station, roll, name, normal_N, normal_std_N, bearing_inner_N,
/// bearing_inner_std_N, bearing_outer_N, bearing_outer_std_N}], mean and std over the window.
void record_roll_force_windows(const std::vector<fem::IdlerRoll>& rolls,
                               const std::vector<RollForceWindow>& windows, io::RunRecord& record);

/// subcycles, dem_dt_s, fem_dt_s (and stats.dt_s) once the coupling has started.
void record_coupling_setup(const coupling::BeltBulkCoupling& coupled, double fem_dt_s,
                           io::RunRecord& record);
/// The balances since the last reset (force, impulse, energy, transfer, with the energy terms),
/// newton_iterations_coupled, contact_mode_omega_dt (warning where the FEM step does not resolve
/// the contact mode) and the FEM / DEM / transfer shares of the wall time.
void record_coupling_balances(const coupling::BeltBulkCoupling& coupled, double fem_dt_s,
                              long long newton_iterations, io::RunRecord& record);

/// The closing results of a coupled run: the belt's (record_belt_run_end: final shape, solver
/// statistics, dofs, wall_time_s since start) and the run statistics of the bulk (wall time,
/// particle-steps per second); a resumed run passes the solver counts and wall time of its
/// earlier parts (record_belt_run_end).
void record_coupled_run_end(io::RunRecord& record, const fem::BeltModel& model,
                            const Eigen::VectorXd& x, fem::NewtonSolver& newton,
                            std::chrono::steady_clock::time_point start, const dem::DemSystem& bulk,
                            const BeltSolverCounts& earlier = {}, double earlier_wall_time_s = 0);

}  // namespace beltlab::fullmodel
