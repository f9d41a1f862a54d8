#include "kirchhoff_love_point.hpp"

#include <Eigen/Geometry>

namespace beltlab::fem {

namespace {
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

M3 skew(const V3& v) {
  M3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// Gradient and Hessian of b = c . n(a1, a2) with respect to q, for the curvature slot `slot`
/// (0: a1,1, 1: a2,2, 2: a1,2). n = m/|m|, m = a1 x a2; w = (I - n n^T) c / |m| = db/dm.
void curvature_derivatives(const V3& a1, const V3& a2, const V3& c, const V3& w, int slot,
                           const V3& n, double j, const M3& P, Vec15& g, Mat15& H) {
  g.setZero();
  g.segment<3>(0) = a2.cross(w);
  g.segment<3>(3) = w.cross(a1);
  g.segment<3>(6 + 3 * slot) = n;
  H.setZero();
  // d2b/dm2 = -(c n^T + n c^T + (c.n)(I - 3 n n^T)) / |m|^2 (second derivative of c.m/|m|).
  const double cn = c.dot(n);
  const M3 Hmm =
      -(c * n.transpose() + n * c.transpose() + cn * (M3::Identity() - 3.0 * n * n.transpose())) /
      (j * j);
  Eigen::Matrix<double, 3, 6> Jm;
  Jm.leftCols<3>() = -skew(a2);
  Jm.rightCols<3>() = skew(a1);
  H.topLeftCorner<6, 6>() = Jm.transpose() * Hmm * Jm;
  // m is bilinear in (a1, a2): w . (da1 x da2) = -da1^T [w]x da2.
  H.block<3, 3>(0, 3) -= skew(w);
  H.block<3, 3>(3, 0) += skew(w);
  // Mixed terms dn/da1 = -(P/|m|)[a2]x, dn/da2 = (P/|m|)[a1]x.
  const M3 dn1 = -P * skew(a2) / j, dn2 = P * skew(a1) / j;
  const int o = 6 + 3 * slot;
  H.block<3, 3>(o, 0) = dn1;
  H.block<3, 3>(0, o) = dn1.transpose();
  H.block<3, 3>(o, 3) = dn2;
  H.block<3, 3>(3, o) = dn2.transpose();
}

/// Products with the strain Jacobians, without forming them (a residual needs only these: the
/// 3 x 15 matrices are half zeros). Je = de/dq: rows (a1^T, 0, ...), (0, a2^T, 0, ...),
/// (a2^T, a1^T, 0, ...). Jk = dk/dq: row i = -factor_i (a2 x w_i, w_i x a1, n in slot i), the
/// gradient of factor_i (B_i - c_i . n) (curvature_derivatives), w_i = (I - n n^T) c_i / |m|.
struct StrainJacobians {
  static constexpr double factor[3] = {1.0, 1.0, 2.0};
  V3 a1, a2, n;
  V3 w[3];
  /// Je x.
  V3 membrane(const Vec15& x) const {
    return V3(a1.dot(x.segment<3>(0)), a2.dot(x.segment<3>(3)),
              a2.dot(x.segment<3>(0)) + a1.dot(x.segment<3>(3)));
  }
  /// Jk x: (a2 x w) . x0 + (w x a1) . x1 = w . (x0 x a2 + a1 x x1).
  V3 bending(const Vec15& x) const {
    const V3 t = x.segment<3>(0).cross(a2) + a1.cross(x.segment<3>(3));
    V3 k;
    for (int i = 0; i < 3; ++i) k(i) = -factor[i] * (w[i].dot(t) + n.dot(x.segment<3>(6 + 3 * i)));
    return k;
  }
  /// g = Je^T N + Jk^T M: with W = -sum_i factor_i M_i w_i, the a1 slot takes a2 x W and the a2
  /// slot W x a1. Written into the caller's vector: a Vec15 returned through the stack, written
  /// three components at a time and copied at once, waits for its stores to retire.
  void transposed(const V3& N, const V3& M, Vec15& g) const {
    V3 W = V3::Zero();
    for (int i = 0; i < 3; ++i) W -= (factor[i] * M(i)) * w[i];
    g.segment<3>(0) = N(0) * a1 + N(2) * a2 + a2.cross(W);
    g.segment<3>(3) = N(1) * a2 + N(2) * a1 + W.cross(a1);
    for (int i = 0; i < 3; ++i) g.segment<3>(6 + 3 * i) = (-factor[i] * M(i)) * n;
  }
};
}  // namespace

void set_reference_geometry(const Vec15& q0, ShellPointReference& ref) {
  const V3 a1 = q0.segment<3>(0), a2 = q0.segment<3>(3);
  const V3 n = a1.cross(a2).normalized();
  ref.A11 = a1.dot(a1);
  ref.A22 = a2.dot(a2);
  ref.A12 = a1.dot(a2);
  ref.B11 = q0.segment<3>(6).dot(n);
  ref.B22 = q0.segment<3>(9).dot(n);
  ref.B12 = q0.segment<3>(12).dot(n);
}

ShellPointState evaluate_shell_point(const Vec15& q, const ShellPointReference& ref,
                                     bool need_hessian, const Vec15* q_rate) {
  ShellPointState s;
  StrainJacobians J;
  J.a1 = q.segment<3>(0);
  J.a2 = q.segment<3>(3);
  const V3& a1 = J.a1;
  const V3& a2 = J.a2;
  const V3 m = a1.cross(a2);
  const double j = m.norm();
  J.n = m / j;
  const V3& n = J.n;

  // Membrane strain, covariant Voigt (E11, E22, 2 E12).
  const V3 e(0.5 * (a1.dot(a1) - ref.A11), 0.5 * (a2.dot(a2) - ref.A22), a1.dot(a2) - ref.A12);
  // Curvature change (B11 - b11, B22 - b22, 2 (B12 - b12)).
  const double Bref[3] = {ref.B11, ref.B22, ref.B12};
  V3 k;
  for (int i = 0; i < 3; ++i) {
    const V3 c = q.segment<3>(6 + 3 * i);
    J.w[i] = (c - n.dot(c) * n) / j;
    k(i) = StrainJacobians::factor[i] * (Bref[i] - c.dot(n));
  }

  const V3 N = ref.Am * e, M = ref.Db * k;
  s.membrane_strain = e;
  s.curvature = k;
  s.energy = 0.5 * e.dot(N) + 0.5 * k.dot(M) - 0.5 * ref.transport * a1.dot(a1);
  J.transposed(N, M, s.gradient);
  s.gradient.segment<3>(0) -= ref.transport * a1;
  if (q_rate)
    J.transposed(ref.Am * J.membrane(*q_rate), ref.Db * J.bending(*q_rate), s.material_rate);
  if (!need_hessian) return s;

  // The tangent: the Jacobians as matrices, and the curvatures' second derivatives.
  const M3 P = M3::Identity() - n * n.transpose();
  Eigen::Matrix<double, 3, 15> Je = Eigen::Matrix<double, 3, 15>::Zero();
  Je.block<1, 3>(0, 0) = a1.transpose();
  Je.block<1, 3>(1, 3) = a2.transpose();
  Je.block<1, 3>(2, 0) = a2.transpose();
  Je.block<1, 3>(2, 3) = a1.transpose();
  Eigen::Matrix<double, 3, 15> Jk;
  Mat15 Hb[3];
  for (int i = 0; i < 3; ++i) {
    Vec15 g;
    curvature_derivatives(a1, a2, q.segment<3>(6 + 3 * i), J.w[i], i, n, j, P, g, Hb[i]);
    Jk.row(i) = -StrainJacobians::factor[i] * g.transpose();
  }
  s.material = Je.transpose() * ref.Am * Je + Jk.transpose() * ref.Db * Jk;
  s.hessian = s.material;
  const M3 I = M3::Identity();
  s.hessian.block<3, 3>(0, 0) += (N(0) - ref.transport) * I;
  s.hessian.block<3, 3>(3, 3) += N(1) * I;
  s.hessian.block<3, 3>(0, 3) += N(2) * I;
  s.hessian.block<3, 3>(3, 0) += N(2) * I;
  for (int i = 0; i < 3; ++i) s.hessian -= (StrainJacobians::factor[i] * M(i)) * Hb[i];
  return s;
}

}  // namespace beltlab::fem
