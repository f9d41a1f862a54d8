#pragma once
// Two-way coupling of the belt shell (FEM, implicit generalised-alpha) with the bulk (DEM,
// explicit velocity Verlet): a staggered scheme with sub-cycling (DESIGN.md section 5).
//
// One coupled step of the FEM step dt_F:
//   1. the belt advances t_n -> t_n+1 under its own loads plus the bulk load of the last
//      window (the DEM node forces averaged over the previous dt_F) with its linearised change
//      as the belt moves (BulkContactLoad: the lumped contact stiffness, which keeps the
//      staggered scheme stable); what remains of the lag of one FEM step is measured by the
//      energy transfer error below;
//   2. the DEM sub-cycles n = ceil(dt_F / dt_D) steps of dt_F / n while the mesh nodes move
//      linearly from their t_n to their t_n+1 positions at the constant velocity
//      (x_n+1 - x_n) / dt_F (so that the mesh's motion and the velocity the contacts see agree
//      exactly), and the forces the particles exert on the nodes are averaged over them;
//   3. the averaged node forces become control-point loads (SurfaceTransfer::belt_loads) for
//      the next FEM step.
// Balances, accumulated since start():
//   - force: the averaged force the DEM sent equals the sum of the loads the FEM received
//     (partition of unity of both shape-function sets; checked every window);
//   - energy transfer: the work of the bulk on the belt's motion as the DEM sees it,
//     sum F_k . v_k dt_D, against the work of the transferred loads in the FEM, f . (x_n+1 - x_n);
//     their difference is the energy the staggered transfer removes (the linearised load holds
//     the bulk fixed in space during a step, a dashpot of about K dt on the belt's motion
//     relative to its last window), reported as transfer_loss_J;
//   - energy: work in (gravity on belt and bulk, belt end loads, the drive through the belt's
//     surface motion) = change of stored energy (belt kinetic + elastic, bulk kinetic +
//     rotational + contact elastic) + dissipated (belt Kelvin-Voigt and mass damping, measured;
//     bulk dissipation, from the bulk's own budget: work of all walls on it minus its change of
//     energy; the transfer loss); the rolls' and the self-contact's work on the belt is work
//     in (their penalty energy and friction are not the belt's). What this checks: the belt's
//     integration (the residual holds the generalised-alpha numerical dissipation) and the
//     bookkeeping of the transfer; the bulk's
//     dissipation is derived, not measured at the contacts, so it does not check the DEM's
//     contact law (tests/dem/test_energy.cpp does).
#include <chrono>
#include <string>
#include <vector>

#include "bulk_contact_load.hpp"
#include "fullmodel/dem/dem_system.hpp"
#include "fullmodel/dem/mesh_wall.hpp"
#include "fullmodel/fem/generalized_alpha.hpp"
#include "surface_transfer.hpp"

namespace beltlab::coupling {

struct CouplingOptions {
  double fem_dt_s = 1e-3;     // FEM step dt_F
  double max_dem_dt_s = 0;    // largest stable DEM step dt_D (from the DEM time-step report)
  double rho_infinity = 0.8;  // generalised-alpha high-frequency spectral radius (reported)
  /// False (with the reason) if a value is out of range.
  bool IsValid(std::string* why) const;
  /// Sub-cycles per FEM step: ceil(dt_F / dt_D).
  int subcycles() const;
};

/// Accumulated since start(); energies in J, impulses in N s.
struct CouplingBalance {
  // Force transfer, per window: |sum sent - sum received| / |sum sent| (largest so far).
  double max_force_transfer_error = 0;
  Vec3 impulse_sent_N_s = Vec3::Zero();      // bulk on belt, DEM side
  Vec3 impulse_received_N_s = Vec3::Zero();  // loads applied in the FEM (lagged one step)
  // Energy transfer.
  double work_bulk_on_belt_dem_J = 0;  // sum F . v_mesh dt_D
  double work_bulk_on_belt_fem_J = 0;  // sum f . dx
  // Work in.
  double work_belt_loads_J = 0;    // belt gravity and end loads (FEM dead/base loads)
  double work_gravity_bulk_J = 0;  // -change of the bulk's potential energy
  double work_drive_J = 0;         // the belt's surface motion on the bulk
  double work_other_walls_J = 0;   // other DEM walls (slice walls, skirts) on the bulk
  // The rolls, the belt's self-contact and end moments on the belt: their penalty energy and
  // friction are not belt energies, so their work enters here (with fixed rolls it is minus
  // the change of the penalty energy minus what friction dissipated).
  double work_belt_contacts_J = 0;
  // Stored (change since start).
  double belt_kinetic_J = 0, belt_elastic_J = 0;
  double bulk_kinetic_J = 0, bulk_elastic_J = 0;  // bulk kinetic includes rotation
  // Dissipated.
  double belt_damping_J = 0;     // Kelvin-Voigt + mass-proportional, measured
  double bulk_dissipated_J = 0;  // from the bulk's budget
  /// Work the DEM saw the bulk do on the belt minus what the FEM received, J.
  double transfer_loss_J() const { return work_bulk_on_belt_dem_J - work_bulk_on_belt_fem_J; }

  double work_in_J() const;
  double stored_change_J() const;
  double dissipated_J() const;
  /// (work in - stored - dissipated) / scale, scale = the largest of |work in|, the sum of the
  /// magnitudes of the terms over 10 (so that a balance of near-cancelling terms is not
  /// divided by zero).
  double energy_error() const;
  /// transfer loss / max(|W_dem|, |W_fem|, 1e-12).
  double energy_transfer_error() const;
};

struct CouplingStepReport {
  int newton_iterations = 0;
  int factorisations = 0;        // of the belt's iteration matrix (fewer with modified Newton)
  int residual_evaluations = 0;  // belt residual assemblies, with or without the tangent
  int dem_steps = 0;
  double fem_s = 0, dem_s = 0, transfer_s = 0;  // wall time of each part
};

/// The coupled belt and bulk. References must outlive it. The belt problem's base_load is
/// taken as the belt's own loads at start(); the coupling adds the bulk load to it each step.
class BeltBulkCoupling {
 public:
  BeltBulkCoupling(fem::BeltProblem& problem, fem::GeneralizedAlpha& belt,
                   fem::NewtonSolver& newton, const SurfaceTransfer& transfer, dem::DemSystem& bulk,
                   int mesh_wall_index, CouplingOptions options);
  /// Takes the bulk load out of the problem's contributions again.
  ~BeltBulkCoupling();
  BeltBulkCoupling(const BeltBulkCoupling&) = delete;
  BeltBulkCoupling& operator=(const BeltBulkCoupling&) = delete;

  /// Places the DEM mesh at the belt's state (after GeneralizedAlpha::start) and resets the
  /// balances. The belt's own loads are problem.base_load + problem.dead_load at this moment.
  void start();
  /// One coupled step (see the header comment). Throws NewtonFailure or InstabilityError.
  CouplingStepReport step();
  /// Resets the balances (e.g. at the start of a measuring window) without touching the state.
  void reset_balance();
  /// What the next step() reads beyond the belt's and the bulk's own state: the last window's
  /// bulk load (forces, stiffness, reference positions) and mesh nodes, the balances with their
  /// energy references, and the accumulated figures (wall times, solver counts, omega dt). A
  /// restart (docs/restart.md) saves it after a step and loads it into a coupling rebuilt and
  /// started from the same scene, after the belt and the bulk are restored; what start()
  /// derives from the scene (the belt's own loads, node masses, sub-cycles) is not saved.
  void save_state(io::BinaryWriter& out) const;
  void load_state(io::BinaryReader& in);

  int subcycles() const { return subcycles_; }
  double dem_dt() const { return dem_dt_; }
  /// From the next step on, k DEM steps per FEM step (dt_D = dt_F / k), the FEM step kept: a
  /// phase whose fastest impact is slower than the loading's needs fewer (the trough's
  /// transport, run.transport_impact_speed). The windows stay whole FEM steps, so the force
  /// and energy balances are unchanged in form. Not saved: a resumed run sets it again.
  void set_subcycles(int k);
  double time() const { return belt_.time(); }
  /// The balances since start() or the last reset_balance(). The stored energies (belt kinetic
  /// and elastic, bulk kinetic, elastic and potential) are state functions: their changes are
  /// taken here, between the reset and now, rather than summed step by step (which cost an
  /// internal-force pass of the belt and a contact pass of the bulk every coupled step).
  CouplingBalance balance() const;
  /// balance().bulk_dissipated_J alone: what the bulk's contacts dissipated since the reset, J.
  /// A per-step series of it costs the bulk's contact pass only, not the belt's.
  double bulk_dissipated_J() const { return bulk_dissipated_J(bulk_energy()); }
  /// balance().belt_damping_J: the belt's damping work since the reset, J (no pass at all).
  double belt_damping_J() const { return bal_.belt_damping_J; }
  /// The bulk load on the belt's control points, from the last window, N per dof.
  const Eigen::VectorXd& bulk_load() const { return bulk_load_; }
  /// The bulk's forces on the belt's surface nodes (images folded), last window, N.
  const std::vector<Vec3>& bulk_node_forces() const { return window_node_forces_; }
  /// The bulk's force on the belt averaged over the last window, N.
  const Vec3& bulk_force() const { return window_force_; }
  /// Power the belt's surface motion gave the bulk, averaged over the last window, W.
  double drive_power() const { return window_drive_power_; }
  /// Largest omega dt_F over the nodes and windows so far, omega = sqrt(k / m_node) the
  /// frequency of a belt node on the bulk's lumped elastic contact stiffness k (the window's
  /// mean of the contacts' Sn, MeshWall::nodal_elastic_stiffness) and m_node the belt mass the
  /// node carries. The staggered step needs that mode resolved (docs/coupling.md).
  double max_contact_omega_dt() const { return max_omega_dt_; }
  /// Accumulated wall times, s.
  double fem_seconds() const { return fem_s_; }
  double dem_seconds() const { return dem_s_; }
  double transfer_seconds() const { return transfer_s_; }
  /// Accumulated belt solver figures: factorisations and residual assemblies, and the wall
  /// times of Newton's assembly and linear algebra (part of fem_seconds()), s.
  long long fem_factorisations() const { return factorisations_; }
  long long fem_residual_evaluations() const { return residual_evaluations_; }
  double newton_assemble_seconds() const { return newton_assemble_s_; }
  double newton_solve_seconds() const { return newton_solve_s_; }

 private:
  struct BeltEnergy {
    double kinetic = 0, elastic = 0;
  };
  BeltEnergy belt_energy() const;
  struct BulkEnergy {
    double kinetic = 0, elastic = 0, potential = 0;
  };
  BulkEnergy bulk_energy() const;
  /// The bulk's dissipation since the reset with its energies `now`: the path integral of the
  /// works on it minus its change of stored energy, gravity's work added.
  double bulk_dissipated_J(const BulkEnergy& now) const;
  /// Calls visit(member) for every member save_state/load_state hold (one list for both).
  template <class Self, class Visit>
  static void visit_state(Self& self, Visit&& visit);

  fem::BeltProblem& prob_;
  fem::GeneralizedAlpha& belt_;
  fem::NewtonSolver& newton_;
  const SurfaceTransfer& transfer_;
  dem::DemSystem& bulk_;
  dem::MeshWall& wall_;
  int wall_index_;
  CouplingOptions opt_;
  int subcycles_ = 1;
  double dem_dt_ = 0;
  Eigen::VectorXd own_load_, bulk_load_;
  BulkContactLoad load_;
  bool load_registered_ = false;
  std::vector<Vec3> nodes_, node_velocity_, window_node_forces_;
  Vec3 window_force_ = Vec3::Zero();
  double window_drive_power_ = 0;
  CouplingBalance bal_;
  BeltEnergy belt_e_;
  BulkEnergy bulk_e_;
  double fem_s_ = 0, dem_s_ = 0, transfer_s_ = 0;
  long long factorisations_ = 0, residual_evaluations_ = 0;
  double newton_assemble_s_ = 0, newton_solve_s_ = 0;
  std::vector<double> node_mass_;  // belt mass per surface node, kg
  double max_omega_dt_ = 0;
};

}  // namespace beltlab::coupling
