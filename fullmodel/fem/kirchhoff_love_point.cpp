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
void curvature_derivatives(const V3& a1, const V3& a2, const V3& c, int slot, const V3& n, double j,
                           const M3& P, bool need_hessian, Vec15& g, Mat15& H) {
  const V3 w = P * c / j;
  g.setZero();
  g.segment<3>(0) = a2.cross(w);
  g.segment<3>(3) = w.cross(a1);
  g.segment<3>(6 + 3 * slot) = n;
  if (!need_hessian) return;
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
  const V3 a1 = q.segment<3>(0), a2 = q.segment<3>(3);
  const V3 m = a1.cross(a2);
  const double j = m.norm();
  const V3 n = m / j;
  const M3 P = M3::Identity() - n * n.transpose();

  // Membrane strain, covariant Voigt (E11, E22, 2 E12).
  const V3 e(0.5 * (a1.dot(a1) - ref.A11), 0.5 * (a2.dot(a2) - ref.A22), a1.dot(a2) - ref.A12);
  Eigen::Matrix<double, 3, 15> Je = Eigen::Matrix<double, 3, 15>::Zero();
  Je.block<1, 3>(0, 0) = a1.transpose();
  Je.block<1, 3>(1, 3) = a2.transpose();
  Je.block<1, 3>(2, 0) = a2.transpose();
  Je.block<1, 3>(2, 3) = a1.transpose();

  // Curvature change (B11 - b11, B22 - b22, 2 (B12 - b12)).
  const double Bref[3] = {ref.B11, ref.B22, ref.B12};
  const double factor[3] = {1.0, 1.0, 2.0};
  V3 k;
  Eigen::Matrix<double, 3, 15> Jk;
  Mat15 Hb[3];
  for (int i = 0; i < 3; ++i) {
    const V3 c = q.segment<3>(6 + 3 * i);
    Vec15 g;
    curvature_derivatives(a1, a2, c, i, n, j, P, need_hessian, g, Hb[i]);
    k(i) = factor[i] * (Bref[i] - c.dot(n));
    Jk.row(i) = -factor[i] * g.transpose();
  }

  const V3 N = ref.Am * e, M = ref.Db * k;
  s.membrane_strain = e;
  s.curvature = k;
  s.energy = 0.5 * e.dot(N) + 0.5 * k.dot(M) - 0.5 * ref.transport * a1.dot(a1);
  s.gradient = Je.transpose() * N + Jk.transpose() * M;
  s.gradient.segment<3>(0) -= ref.transport * a1;
  if (q_rate) {
    const V3 e_rate = Je * (*q_rate), k_rate = Jk * (*q_rate);
    s.material_rate = Je.transpose() * (ref.Am * e_rate) + Jk.transpose() * (ref.Db * k_rate);
  }
  if (!need_hessian) return s;

  s.material = Je.transpose() * ref.Am * Je + Jk.transpose() * ref.Db * Jk;
  s.hessian = s.material;
  const M3 I = M3::Identity();
  s.hessian.block<3, 3>(0, 0) += (N(0) - ref.transport) * I;
  s.hessian.block<3, 3>(3, 3) += N(1) * I;
  s.hessian.block<3, 3>(0, 3) += N(2) * I;
  s.hessian.block<3, 3>(3, 0) += N(2) * I;
  for (int i = 0; i < 3; ++i) s.hessian -= (factor[i] * M(i)) * Hb[i];
  return s;
}

}  // namespace beltlab::fem
