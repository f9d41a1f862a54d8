#pragma once
// The Kirchhoff-Love shell at one quadrature point, total Lagrangian (Kiendl et al., CMAME 198,
// 2009, "Isogeometric shell analysis with Kirchhoff-Love elements"). The state is described by
// q = (a1, a2, a1,1, a2,2, a1,2): the current tangent vectors and their derivatives, all linear
// in the control-point positions. Membrane strain E_ab = (a_ab - A_ab)/2 and curvature change
// K_ab = B_ab - b_ab (b_ab = a_a,b . a3) are exact for any rotation, which is why this
// formulation carries a flat belt into a closed pipe without rotation updates.
// Energy per reference area: psi = 1/2 e.Am.e + 1/2 k.Db.k with e = (E11, E22, 2 E12),
// k = (K11, K22, 2 K12) (covariant; Am and Db are the local orthotropic laws transformed).
// Gradient and Hessian with respect to q are analytic (derivation in docs/fem.md).
#include <Eigen/Core>

namespace beltlab::fem {

using Vec15 = Eigen::Matrix<double, 15, 1>;
using Mat15 = Eigen::Matrix<double, 15, 15>;

/// What a quadrature point knows of the reference configuration.
struct ShellPointReference {
  double A11 = 0, A22 = 0, A12 = 0;              // reference metric
  double B11 = 0, B22 = 0, B12 = 0;              // reference curvature
  Eigen::Matrix3d Am = Eigen::Matrix3d::Zero();  // membrane law in covariant Voigt, N/m
  Eigen::Matrix3d Db = Eigen::Matrix3d::Zero();  // bending law in covariant Voigt, N m
  double transport = 0;  // rho h v^2 / |A1|^2 (Eulerian axial-transport term), N/m
  double coriolis = 0;   // 2 rho h v / |A1| (Eulerian Coriolis term, per d/dxi), kg/(m^2 s)
};

struct ShellPointState {
  double energy = 0;
  Vec15 gradient = Vec15::Zero();
  // Set only when the tangent is asked for (need_hessian): zeroing two 15 x 15 matrices at
  // every point of every residual cost as much as the residual's own products.
  Mat15 hessian;   // full tangent (material + geometric)
  Mat15 material;  // material part Je^T Am Je + Jk^T Db Jk (Kelvin-Voigt)
  // material * q_rate (the Kelvin-Voigt stress's gradient per tau) where a rate was given:
  // Je^T Am (Je q') + Jk^T Db (Jk q'), the same product without forming the 15 x 15 matrix.
  Vec15 material_rate = Vec15::Zero();
  Eigen::Vector3d membrane_strain = Eigen::Vector3d::Zero();  // e, covariant
  Eigen::Vector3d curvature = Eigen::Vector3d::Zero();        // k, covariant
};

/// Evaluates psi, its gradient and Hessian at q. need_hessian = false skips the tangent (and
/// `material`). With q_rate (dq/dt), also material_rate: what a viscous residual needs, at the
/// cost of matrix-vector products only (a residual without the tangent, as modified Newton
/// evaluates most, then forms no 15 x 15 product).
ShellPointState evaluate_shell_point(const Vec15& q, const ShellPointReference& ref,
                                     bool need_hessian, const Vec15* q_rate = nullptr);

/// Reference metric and curvature from the reference q.
void set_reference_geometry(const Vec15& q0, ShellPointReference& ref);

}  // namespace beltlab::fem
