#pragma once
// The bulk's load on the belt during one FEM step of the staggered coupling, as the belt's
// equations see it: the node forces F_k of the last DEM window, linearised in the belt's motion,
//   F_k(p) = F_k - K_k (p_k - p_ref,k),
// with K_k the DEM's normal contact stiffness lumped to node k (dem::MeshWall::nodal_stiffness)
// and p_ref the window's mean node positions. Without K the FEM would meet a force that does
// not respond to its motion within a step, and the staggered scheme goes unstable once the
// contact stiffness per node is comparable with the belt's implicit dynamic stiffness
// m_node / (beta dt^2) (about 3e4 N/m for an 11.5 kg/m2 belt, 25 mm nodes and dt = 1 ms): the
// linearised contact is the standard cure of partitioned schemes (an interface Jacobian, cf.
// Matthies & Steindorf, Comput. Struct. 81, 2003). Its price: K anchors the bulk in space
// during a step, a dashpot of about K dt on the belt's motion relative to the bulk, whose work
// the coupling measures (CouplingBalance::transfer_loss_J). Extrapolating the bulk's own motion
// as well was tried and drove the single-particle test unstable (docs/coupling.md). The forces
// stay the DEM's; K only predicts their change within a step. A node whose prediction would
// reverse the window's force (the belt moved away faster than the bulk followed) is unloaded.
// Distributed to the control points with the shape functions at each node (f_A = N_A F), with
// the tangent N_A N_B K (symmetric positive semi-definite: CHOLMOD stays usable).
#include <vector>

#include "fullmodel/fem/belt_model.hpp"
#include "fullmodel/fem/force_contribution.hpp"
#include "fullmodel/io/binary_io.hpp"

namespace beltlab::coupling {

class BulkContactLoad : public fem::ForceContribution {
 public:
  BulkContactLoad(const fem::BeltModel& model, const std::vector<fem::BeltMesh::Sample>& nodes);
  /// Sets the window's node forces (N, on the belt), stiffness (N/m) and the node positions
  /// they belong to (mid-surface, m).
  void set(std::vector<Vec3> forces, std::vector<Eigen::Matrix3d> stiffness,
           std::vector<Vec3> reference_positions);
  void add(const Eigen::VectorXd& x, Eigen::VectorXd& f, fem::SparseMatrix* K, bool& symmetric,
           double tangent_scale = 1.0) const override;
  double force_scale() const override { return scale_; }

  /// Node forces at configuration x (the linearised law), N.
  std::vector<Vec3> node_forces(const Eigen::VectorXd& x) const;

  /// The window's forces, stiffness and reference positions (a restart); load_state calls set().
  void save_state(io::BinaryWriter& out) const;
  void load_state(io::BinaryReader& in);

 private:
  /// The linearised force of node k at x into F; false (F = 0) where it would reverse.
  bool predicted(int k, const Eigen::VectorXd& x, Vec3& F) const;
  const fem::BeltModel& model_;
  const std::vector<fem::BeltMesh::Sample>& samples_;
  std::vector<Vec3> force_, reference_;
  std::vector<Eigen::Matrix3d> stiffness_;
  std::vector<int> active_;  // nodes with a force or stiffness
  double scale_ = 0;
};

}  // namespace beltlab::coupling
