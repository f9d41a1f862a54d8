#pragma once
// The belt: discretised Kirchhoff-Love shell (BeltMesh) with its material, the consistent mass
// matrix, internal forces (elastic + Kelvin-Voigt + mass-proportional damping) and the tangent.
// Independent of the DEM: loads come in as vectors over the control-point dofs.
#include <memory>
#include <vector>

#include "belt_mesh.hpp"
#include "block_pattern.hpp"
#include "element_colouring.hpp"

namespace beltlab::fem {

class BeltModel {
 public:
  /// Control points (and quadrature points) of an element at most: (p+1)^2 at the highest
  /// mesh.degree, 4 (the element loops' stack buffers are this large).
  static constexpr int kMaxElementPoints = 25;
  /// belt_speed: axial speed v of the Eulerian (stationary-shape) view; adds the transport
  /// term -rho h v^2 to the x membrane force (effective tension T - m' v^2, docs/fem.md).
  /// coupled_cps: pairs of control points of different elements whose blocks the tangent's
  /// pattern must hold besides the elements' own (belt self-contact: BeltSelfContact::
  /// coupled_control_points).
  BeltModel(BeltMesh mesh, BeltMaterial material, double belt_speed_m_s = 0.0,
            const std::vector<std::pair<int, int>>& coupled_cps = {});

  const BeltMesh& mesh() const { return mesh_; }
  const BeltMaterial& material() const { return material_; }
  const BlockPattern& pattern() const { return *pattern_; }
  /// Colours of the elements for assembly (element_colouring.hpp): every element-wise sum over
  /// the belt goes through it, so that results do not depend on the number of threads.
  const ElementColouring& colouring() const { return *colouring_; }
  int dofs() const { return mesh_.dofs(); }
  double belt_speed() const { return speed_; }
  /// Multiplies every quadrature point's bending law by factor (> 0) against the material's
  /// own; 1 puts the material's back exactly (a copy, not a product). A continuation parameter
  /// of static forming (bending_continuation.hpp), not a change of the belt: material() keeps
  /// its stiffnesses, and every result must be taken at 1.
  void set_bending_scale(double factor);
  double bending_scale() const { return bending_scale_; }
  const std::vector<ShellQuadraturePoint>& quadrature() const { return qp_; }
  int points_per_element() const { return ppe_; }
  /// Consistent mass matrix (rho h N_A N_B over the reference area), kg.
  const SparseMatrix& mass() const { return mass_; }
  double total_mass() const;

  /// Internal force f(x, v) = f_elastic(x) + tau_KV K_material(x) v + alpha M v, and, if K is
  /// given, adds cK dfe/dx + cC (tau_KV K_material + alpha M) to it (K must have the pattern).
  /// v may be null (static). If f_rate is given, it is set to the part of f that depends on v
  /// (Kelvin-Voigt, mass-proportional damping and, on a moving belt, the Coriolis force): the
  /// same f(x, v) - f(x, 0) in one pass instead of two. Returns the elastic energy.
  double internal_forces(const Eigen::VectorXd& x, const Eigen::VectorXd* v, Eigen::VectorXd& f,
                         SparseMatrix* K, double cK = 1.0, double cC = 0.0,
                         Eigen::VectorXd* f_rate = nullptr) const;

  /// Dead load of gravity g on the belt mass, N per dof.
  Eigen::VectorXd gravity_load(const Vec3& g) const;
  /// Dead surface pressure p (Pa) along the reference normal A3 (A1 x A2 direction).
  Eigen::VectorXd pressure_load(double p) const;
  /// Dead surface traction t (Pa, a fixed vector) over the reference area.
  Eigen::VectorXd traction_load(const Vec3& t) const;
  /// Line force (N/m, fixed vector) along the edge xi = lower (end 0) or upper (end 1).
  /// Throws std::logic_error on a strip periodic in x (it has no ends).
  Eigen::VectorXd end_line_load(int end, const Vec3& force_per_length) const;
  /// Periodic strip: the axial force T (N) through the periodic coupling, the generalised force
  /// conjugate to the period P (potential -T P). Throws std::logic_error if not periodic.
  Eigen::VectorXd period_load(double axial_force_N) const;
  /// Forces applied at surface points (xi, eta), distributed with the shape functions
  /// (virtual work: f_A = sum_k N_A(xi_k, eta_k) F_k). This is the DEM load path.
  Eigen::VectorXd point_loads(const std::vector<BeltMesh::Sample>& at,
                              const std::vector<Vec3>& forces) const;

  /// Mid-surface strain and curvature measures at the quadrature points (for output/tests).
  std::vector<ShellPointState> point_states(const Eigen::VectorXd& x) const;
  /// Local control-point coordinates of element e from the global vector.
  Eigen::VectorXd gather(const Eigen::VectorXd& x, int element) const;
  /// The shape functions of quadrature point k as an n x 6 column-major block (n control
  /// points of its element; columns N, N_1, N_2, N_11, N_22, N_12), contiguous per point so
  /// that the element loops read them without pointer chasing.
  const double* point_shapes(int k) const { return shape_table_.data() + k * 6 * ppe_; }

 private:
  /// internal_forces' element loop for elements of NCP control points (Eigen::Dynamic: any);
  /// fixed sizes let the 3 x n by n x 5 products unroll (the quadratic element, n = 9).
  template <int NCP>
  double internal_forces_impl(const Eigen::VectorXd& x, const Eigen::VectorXd* v,
                              Eigen::VectorXd& f, SparseMatrix* K, double cK, double cC,
                              Eigen::VectorXd* f_rate) const;

  BeltMesh mesh_;
  BeltMaterial material_;
  double speed_;
  int ppe_;
  std::vector<ShellQuadraturePoint> qp_;
  std::vector<double> shape_table_;  // point_shapes(k), 6 ppe_ per point
  std::unique_ptr<BlockPattern> pattern_;
  std::unique_ptr<ElementColouring> colouring_;
  SparseMatrix mass_;
  double bending_scale_ = 1.0;
  std::vector<Eigen::Matrix3d> own_bending_;  // the points' bending laws, once scaled
};

/// Kinematic map of one quadrature point: q = G x_local (15 x 3n).
Eigen::MatrixXd kinematic_map(const ShellQuadraturePoint& q);

}  // namespace beltlab::fem
