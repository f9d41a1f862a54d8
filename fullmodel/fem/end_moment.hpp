#pragma once
// A moment applied at the end xi = upper of the strip, without rotational dofs: its potential is
// -m(eta) theta(eta) along the edge, theta the rotation of the end tangent a1 about a fixed axis
// (atan2 of a1 on the plane normal to the axis, unwrapped past +-180 deg so that a strip may roll
// into a full circle). Conservative, so the tangent is symmetric.
#include <vector>

#include "belt_model.hpp"
#include "force_contribution.hpp"

namespace beltlab::fem {

/// Which edge of the strip carries the moment.
enum class StripEdge { EndUpper, SideLower, SideUpper };

class EndMoment : public ForceContribution {
 public:
  /// total_moment: N m about `axis` (right-hand rule), spread uniformly along the edge
  /// (EndUpper: xi = upper, rotation of a1; SideLower/SideUpper: eta = lower/upper, rotation
  /// of a2, the long edges of a belt being rolled into a pipe).
  EndMoment(const BeltModel& model, const Vec3& axis, double total_moment,
            StripEdge edge = StripEdge::EndUpper);
  void set_moment(double total_moment) { moment_ = total_moment; }
  void add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K, bool& symmetric,
           double tangent_scale = 1.0) const override;
  /// Unwraps the end rotation at the converged state (theta may pass +-pi).
  void commit(const Eigen::VectorXd& x) override;
  double force_scale() const override;
  /// The rotations of the last commit, per edge point: the history the unwrapping reads (a
  /// restart saves and restores it).
  std::vector<double> committed_rotations() const;
  /// std::invalid_argument if the count does not fit the edge's points.
  void restore_committed_rotations(const std::vector<double>& theta);
  /// Rotation of the end tangent at the edge's middle, rad.
  double rotation(const Eigen::VectorXd& x) const;

 private:
  double angle(const Vec3& a1, double reference) const;
  const BeltModel& model_;
  Vec3 axis_, t0_, t1_;
  double moment_;
  int slot_;  // derivative slot of the rotated tangent (1: a1, 2: a2)
  struct EdgePoint {
    BeltMesh::Sample sample;
    double weight;  // fraction of the moment
    double theta;   // last converged rotation (for unwrapping)
  };
  std::vector<EdgePoint> points_;
};

}  // namespace beltlab::fem
