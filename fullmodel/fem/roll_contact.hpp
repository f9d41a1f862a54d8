#pragma once
// Frictional penalty contact between the belt and rigid idler rolls, evaluated at the shell's
// quadrature points (the belt's surface is its mid-surface offset by half the thickness).
// Normal: pressure p = k_n <-g> (Pa), g the gap. Tangential: the rolls spin freely, so friction
// acts only along the roll axis: an elastic-slip penalty k_t with a Coulomb cap mu p and
// return mapping (Wriggers, Computational Contact Mechanics, 2nd ed., sec. 5.2). Sliding makes
// the tangent unsymmetric (the cap depends on p), which is why UMFPACK is kept for those solves.
//
// On a belt periodic in x the rolls are periodic with it: a roll given at x sits at
// o + (x - o) P/L in the current state (P the current, L the reference period, o the origin,
// set_period_origin, best the belt point held in x), so that the
// stations keep their fraction of the period as the pretension stretches it, and a roll meets
// the belt point's nearest periodic image (a station at the seam carries both sides of it).
// The contact force then also acts on P through both maps (docs/fem.md).
#include <string>
#include <vector>

#include "belt_model.hpp"
#include "force_contribution.hpp"
#include "idler_roll.hpp"

namespace beltlab::fem {

struct ContactParameters {
  double normal_penalty_Pa_m = 1e9;      // k_n
  double tangential_penalty_Pa_m = 1e8;  // k_t
  double friction = 0.0;                 // mu along the roll axis
};

/// Per roll: the force the belt exerts on it and its split to the bearings (lever rule).
struct RollForces {
  Vec3 total = Vec3::Zero();                        // N
  double normal_N = 0;                              // |radial part of total|
  double axial_N = 0;                               // total . axis
  double bearing_inner_N = 0, bearing_outer_N = 0;  // |radial force at each bearing|
  int contact_points = 0;
};

class RollContact : public ForceContribution {
 public:
  RollContact(const BeltModel& model, std::vector<IdlerRoll> rolls, ContactParameters params);
  void add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K, bool& symmetric,
           double tangent_scale = 1.0) const override;
  void commit(const Eigen::VectorXd& x) override;
  double force_scale() const override { return scale_; }

  const std::vector<IdlerRoll>& rolls() const { return rolls_; }
  std::vector<IdlerRoll>& rolls() { return rolls_; }
  ContactParameters& parameters() { return p_; }
  /// Periodic belt: the x about which the rolls scale with the period (default x0). Put it at
  /// the belt point held in x: a uniform stretch then moves neither relative to the other,
  /// otherwise the belt slides past the rolls by (held x - o)(P/L - 1).
  void set_period_origin(double x_m);
  /// Forces on each roll at x (after the last commit's friction state).
  std::vector<RollForces> roll_forces(const Eigen::VectorXd& x) const;
  /// The friction history of the last commit: per (roll, quadrature point) the elastic slip,
  /// and the quadrature points' positions and the period at the commit. With x, all that an
  /// evaluation reads that changes during a run (a restart saves and restores it).
  struct CommittedState {
    std::vector<double> slip;
    std::vector<Vec3> positions;
    double period = 0;
  };
  CommittedState committed_state() const { return {slip_, committed_, committed_period_}; }
  /// std::invalid_argument if the sizes do not fit this contact's rolls and quadrature.
  void restore_committed_state(CommittedState state);
  /// Smallest gap between each roll and the belt at x, m.
  std::vector<double> min_gaps(const Eigen::VectorXd& x) const;

 private:
  struct PointForce {
    bool active = false;
    Vec3 F = Vec3::Zero();                         // force on the belt
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();  // dF/dx (of the belt point)
    bool slip = false;
    double s = 0, u_t = 0;
  };
  /// The sphere around roll r beyond which no belt point touches it (the roll's half length
  /// and radius, plus the belt's half thickness).
  struct BoundingSphere {
    Vec3 centre;
    double radius_m;
  };
  BoundingSphere bounding_sphere(int roll) const;
  /// x: the belt point relative to the roll's current frame; x_committed likewise at the last
  /// commit (friction).
  PointForce point_force(int roll, int qp, const Vec3& x, const Vec3& x_committed) const;
  std::vector<Vec3> point_positions(const Eigen::VectorXd& x) const;
  /// Periodic belt: the x offset subtracted from a belt point at x_point to put it in roll r's
  /// frame at period P (roll displacement plus the nearest image), and its derivative in P.
  struct ImageOffset {
    double offset = 0, d_dP = 0;
  };
  ImageOffset image_offset(int roll, double x_point, double period) const;
  /// Point k relative to roll r: its position and committed position in the roll's frame and
  /// the period coefficient of the x map (dx/dP of the point minus d offset/dP).
  struct Relative {
    Vec3 x, committed;
    double d_dP = 0;
  };
  Relative relative(int roll, int k, const Vec3& x_point, double period) const;

  const BeltModel& model_;
  std::vector<IdlerRoll> rolls_;
  ContactParameters p_;
  double half_thickness_;
  // Friction history per (roll, quadrature point): elastic slip and committed position.
  std::vector<double> slip_;
  std::vector<Vec3> committed_;
  double committed_period_ = 0;
  // Periodic: each roll's reference position as a fraction of the period, (x - o)/L.
  std::vector<double> period_fraction_;
  double period_origin_ = 0;
  mutable double scale_ = 0;
};

}  // namespace beltlab::fem
