#pragma once
// Contact of a rolled belt with itself in the overlap of a pipe conveyor: the layer along one
// long edge lies inside the layer along the other and must stay one belt thickness t from it
// (mid-surface to mid-surface). Frictionless penalty contact, point to surface (Wriggers,
// Computational Contact Mechanics, 2nd ed., sec. 4.1): every quadrature point of the inner
// ("slave") layer is projected onto the mid-surface of the outer ("master") layer (closest
// point, Gauss-Newton in the master's (xi, eta)); with n the master's unit normal a1 x a2 and
// g = n . (x_slave - x_master) the layers' distance, the pressure is k_n (t - g) for g < t,
// pushing the slave point along +n (the inner side) and the master point back along -n.
// Energy 1/2 k_n (t - g)^2 per area; the tangent is its consistent linearisation, with the
// terms of the turning normal and of the sliding projection point (contact_tangent): small
// against k_n, they are what resists the layers' sliding, and without them Newton crawled
// (linear convergence, line-search steps of 1/16 over tens of iterations when forming the pipe).
//
// At the outer layer's free edge the pressure is ramped from 0 to full over the edge's first
// element (a C1 smoothstep in eta): a point of the inner layer passing over the edge would
// otherwise switch its full force on or off between Newton iterations, and the active set
// would not settle (measured: 292 iterations instead of about 70 to form the pipe).
//
// The contact couples control points of the two edge zones, which share no element: the
// tangent's pattern must hold those blocks (coupled_control_points, given to BeltModel).
// Not for a strip periodic in x (the pipe's belt is not).
#include <utility>
#include <vector>

#include "belt_model.hpp"
#include "force_contribution.hpp"

namespace beltlab::fem {

/// Where the two layers of a rolled strip overlap, in reference coordinates eta (m) across the
/// width [eta0, eta0 + W].
struct OverlapZone {
  /// The inner layer: eta in [eta0 + W - inner_width, eta0 + W] (the upper edge's zone).
  double inner_width_m = 0;
  /// The outer layer: eta in [eta0, eta0 + outer_width] (the lower edge's zone).
  double outer_width_m = 0;
  /// A point of the inner layer at eta lies over the outer layer's eta - turn_length in the
  /// rolled shape (one turn: 2 pi r). The start of each projection.
  double turn_length_m = 0;
  /// Along x a point's projection may drift this many elements from its own column (the
  /// pattern holds these couplings; beyond, the force is kept and its tangent left out).
  int column_reach = 2;
};

class BeltSelfContact : public ForceContribution {
 public:
  BeltSelfContact(const BeltModel& model, OverlapZone zone, double normal_penalty_Pa_m);
  /// The control-point pairs (inner-layer point, outer-layer point) the contact can couple.
  static std::vector<std::pair<int, int>> coupled_control_points(const BeltMesh& mesh,
                                                                 const OverlapZone& zone);

  void add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K, bool& symmetric,
           double tangent_scale = 1.0) const override;
  double force_scale() const override { return scale_; }

  struct Summary {
    double normal_force_N = 0;     // sum of the contact pressure over the inner layer's area
    double max_penetration_m = 0;  // max of t - g over the points in contact
    double min_distance_m = 0;     // min of g over the projected points (t when just touching)
    int points_in_contact = 0;
    int points_projected = 0;     // inner-layer points that lie over the outer layer
    int points_out_of_reach = 0;  // of those, projected beyond column_reach (no tangent)
  };
  Summary summary(const Eigen::VectorXd& x) const;

 private:
  struct Projection {
    bool found = false;
    BeltMesh::Sample at;  // on the outer layer
    Vec3 normal = Vec3::Zero();
    double distance = 0;           // g
    double edge_weight = 1;        // 0 -> 1 over the outer layer's first element from its edge
    double edge_weight_slope = 0;  // its derivative in eta, 1/m
  };
  Projection project(const Eigen::VectorXd& x, int slave) const;
  /// The contact force of slave point k (N): k_n (t - g) times its area and edge weight.
  double point_force_N(int k, const Projection& pr) const;
  /// The projection lies within column_reach elements along x of the point (in the pattern).
  bool within_reach(int k, const Projection& pr) const;
  /// The element tangent of slave point k in contact, over the slave element's then the
  /// master element's control points.
  Eigen::MatrixXd contact_tangent(const Eigen::VectorXd& x, int k, const Projection& pr) const;

  const BeltModel& model_;
  OverlapZone zone_;
  double kn_, thickness_;
  std::vector<int> slaves_;  // indices into model.quadrature()
  mutable double scale_ = 0;
};

}  // namespace beltlab::fem
