#pragma once
// What the coupled FEM/DEM scenes (trough, pipe) share: the bulk.* and coupling.* keys, the
// one-gravity check, window statistics and the coupling's balances and cost in the results.
#include <chrono>
#include <string>
#include <vector>

#include "fullmodel/coupling/belt_bulk_coupling.hpp"
#include "fullmodel/fem/idler_roll.hpp"
#include "fullmodel/fem/newton_solver.hpp"
#include "fullmodel/fem/roll_contact.hpp"
#include "fullmodel/io/run_record.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "fullmodel/io/scene_schema.hpp"

namespace beltlab::fullmodel {

/// Declares bulk.material, bulk.belt_material, bulk.diameters, bulk.mass_fractions,
/// bulk.bulk_density and bulk.solid_fraction (the bulk as particles whose density is the bulk
/// density over the bed's solid fraction, so that a bed of the real volume has the real weight).
void declare_bulk_keys(io::SceneSchema& schema, const std::vector<double>& diameters_m,
                       const std::vector<double>& mass_fractions, const std::string& help);
/// Declares coupling.fem_dt, coupling.rho_infinity and the modified-Newton keys of the coupled
/// belt steps (coupling.reuse_factorisation, reuse_contraction, reuse_max_steps,
/// symmetric_iteration_matrix).
void declare_coupling_keys(io::SceneSchema& schema);
/// The coupled steps' solver options (modified Newton, docs/fem.md) from coupling.* into newton;
/// InputError (naming coupling.*) for an invalid combination. The forming steps before use
/// solver.* only: call this after them.
void apply_coupled_solver_options(const io::SceneConfig::View& root, fem::NewtonSolver& newton);
/// A coupled scene has one gravity: InputError unless dem.gravity equals loads.gravity.
void check_one_gravity(const io::SceneConfig::View& root);
/// coupling.* as options; max_dem_dt_s is the DEM's step (after choose_time_step).
coupling::CouplingOptions read_coupling_options(const io::SceneConfig::View& root, double dem_dt_s);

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
/// particle-steps per second).
void record_coupled_run_end(io::RunRecord& record, const fem::BeltModel& model,
                            const Eigen::VectorXd& x, fem::NewtonSolver& newton,
                            std::chrono::steady_clock::time_point start,
                            const dem::DemSystem& bulk);

}  // namespace beltlab::fullmodel
