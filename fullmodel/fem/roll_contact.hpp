#pragma once
// Frictional penalty contact between the belt and rigid idler rolls, evaluated at the shell's
// quadrature points (the belt's surface is its mid-surface offset by half the thickness).
// Normal: pressure p = k_n <-g> (Pa), g the gap. Tangential: the rolls spin freely, so friction
// acts only along the roll axis: an elastic-slip penalty k_t with a Coulomb cap mu p and
// return mapping (Wriggers, Computational Contact Mechanics, 2nd ed., sec. 5.2). Sliding makes
// the tangent unsymmetric (the cap depends on p), which is why UMFPACK is kept for those solves.
//
// The elastic slip belongs to the belt's material, which moves through the Eulerian mesh at the
// belt speed v (docs/fem.md "Eulerian moving belt"): over a dynamic step the history that a
// quadrature point at X sees is the one committed at X - v dt / |A1| (linear interpolation
// between the quadrature points of its row along X), and its slip increment is the material's
// axial motion, x(X, t + dt) - x(X - v dt / |A1|, t) (the committed position carried upstream
// by its tangent x,X). This is the brush model of rolling contact (Johnson, Contact Mechanics,
// sec. 8.4): material enters the contact with no slip. Kept at a fixed X, the history would
// hold any axial force a transient left there, and the idler loads would depend on the FEM step
// (docs/coupling.md "Accuracy of the step"). Static solves have no transport (v dt = 0).
//
// On a belt periodic in x the rolls are periodic with it: a roll given at x sits at
// o + (x - o) P/L in the current state (P the current, L the reference period, o the origin,
// set_period_origin, best the belt point held in x), so that the
// stations keep their fraction of the period as the pretension stretches it, and a roll meets
// the belt point's nearest periodic image (a station at the seam carries both sides of it).
// The contact force then also acts on P through both maps (docs/fem.md).
#include <array>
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
  void begin_step(double dt_s, double evaluation_fraction) override;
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
  /// and the quadrature points' positions, tangents x,X and the period at the commit. With x,
  /// all that an evaluation reads that changes during a run (a restart saves and restores it).
  struct CommittedState {
    std::vector<double> slip;
    std::vector<Vec3> positions, tangents;
    double period = 0;
  };
  CommittedState committed_state() const {
    return {slip_, committed_, committed_tangent_, committed_period_};
  }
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
  const BoundingSphere& bounding_sphere(int roll) const { return spheres_[roll]; }
  /// The sphere around element e's control points (cp, filled here: the element's n points).
  /// A B-spline element lies in their convex hull (non-negative shape functions summing to 1),
  /// so the sphere holds every point of it.
  struct ElementBound {
    Vec3 centre;
    double radius_m;
  };
  ElementBound element_bound(const Eigen::VectorXd& x, int e, Vec3* cp) const;
  /// False only where no point of the element bounded by `b` can reach roll r's bounding sphere
  /// at period P: the contact loops skip such (element, roll) pairs, a station's rolls touching
  /// a few of the belt's elements.
  bool within_reach(int r, const ElementBound& b, double P) const;
  /// x: the belt point relative to the roll's current frame; x_committed likewise at the last
  /// commit (friction).
  PointForce point_force(int roll, int qp, const Vec3& x, const Vec3& x_committed) const;
  std::vector<Vec3> point_positions(const Eigen::VectorXd& x) const;
  /// The quadrature points' tangents x,X (m/m) at x.
  std::vector<Vec3> point_tangents(const Eigen::VectorXd& x) const;
  /// sum_a N_a x_a at each quadrature point, N its shape function (derivative 0) or one of its
  /// derivatives (ShellQuadraturePoint::shape).
  std::vector<Vec3> interpolate_points(const Eigen::VectorXd& x, int derivative) const;
  /// Sets the history the evaluations read (slip_now_, committed_now_) to the committed one
  /// carried distance_m downstream with the material (class comment).
  void transport_history(double distance_m);
  /// The quadrature points' rows along X (equal eta), each sorted by X.
  void build_rows();
  /// The upwind interpolation of transport_history over one distance: point k reads
  /// (1 - w[k]) of the slip at point lo[k] and w[k] of that at hi[k]. It depends on the distance
  /// only (the rows and |A1| are the reference's), and the two distances of a step (to the
  /// alpha_f point and to the step's end) repeat every step: two are kept.
  struct UpwindStencil {
    double distance_m = 0;  // 0: not computed
    std::vector<int> lo, hi;
    std::vector<double> w;
  };
  const UpwindStencil& upwind_stencil(double distance_m);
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
  std::vector<BoundingSphere> spheres_;  // per roll (bounding_sphere): the rolls do not change
  // Friction history per (roll, quadrature point): elastic slip and committed position, and
  // the same carried with the material to the point of evaluation (transport_history).
  std::vector<double> slip_, slip_now_;
  std::vector<Vec3> committed_, committed_tangent_, committed_now_;
  double committed_period_ = 0;
  // The belt speed's reach per step: the commit's (v dt) once begin_step has set it.
  double commit_transport_m_ = 0;
  // Rows along X: row_[k] the row of point k, rows_[row] its points by increasing X;
  // position_in_row_[k] the index of k there; a1_norm_[k] = |A1| of the reference at k.
  std::vector<std::vector<int>> rows_;
  std::vector<int> row_, position_in_row_;
  std::vector<double> a1_norm_;
  std::array<UpwindStencil, 2> stencils_;
  int next_stencil_ = 0;  // the slot that the next new distance replaces
  // Periodic: each roll's reference position as a fraction of the period, (x - o)/L.
  std::vector<double> period_fraction_;
  double period_origin_ = 0;
  mutable double scale_ = 0;
};

}  // namespace beltlab::fem
