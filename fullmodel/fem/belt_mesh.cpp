#include "belt_mesh.hpp"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace beltlab::fem {

CrossSection flat_cross_section(double width) {
  return [width](double eta) { return Eigen::Vector2d(eta - 0.5 * width, 0.0); };
}

CrossSection polyline_cross_section(std::vector<Eigen::Vector2d> pts) {
  std::vector<double> s(pts.size(), 0.0);
  for (size_t k = 1; k < pts.size(); ++k) s[k] = s[k - 1] + (pts[k] - pts[k - 1]).norm();
  return [pts, s](double eta) {
    size_t k = 1;
    while (k + 1 < pts.size() && eta > s[k]) ++k;
    const double t = (eta - s[k - 1]) / (s[k] - s[k - 1]);
    return Eigen::Vector2d(pts[k - 1] + t * (pts[k] - pts[k - 1]));
  };
}

namespace {
/// Control values interpolating f at the Greville abscissae (Schoenberg-Whitney: the
/// collocation matrix is invertible there).
std::vector<Eigen::Vector2d> interpolate(const BSplineBasis& b, const CrossSection& f) {
  const auto g = b.greville();
  const int n = b.functions(), p = b.degree();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd rhs(n, 2);
  for (int i = 0; i < n; ++i) {
    const int e = b.element_of(g[i]);
    const auto v = b.evaluate(e, g[i]);
    for (int a = 0; a <= p; ++a) C(i, b.first_function(e) + a) = v.d[0][a];
    rhs.row(i) = f(g[i]).transpose();
  }
  const Eigen::MatrixXd sol = C.partialPivLu().solve(rhs);
  std::vector<Eigen::Vector2d> out(n);
  for (int i = 0; i < n; ++i) out[i] = sol.row(i).transpose();
  return out;
}
}  // namespace

BeltMesh::BeltMesh(const StripSpec& spec)
    : bx_([&] {
        std::vector<double> b = spec.breaks_x;
        if (b.empty()) {
          b.resize(spec.elements_x + 1);
          for (int i = 0; i <= spec.elements_x; ++i)
            b[i] = spec.x0_m + spec.length_m * i / spec.elements_x;
        }
        return spec.periodic_x ? BSplineBasis::periodic(spec.degree, std::move(b))
                               : BSplineBasis(spec.degree, std::move(b));
      }()),
      by_(spec.breaks_y.empty() ? BSplineBasis::uniform(spec.degree, spec.width_m, spec.elements_y)
                                : BSplineBasis(spec.degree, spec.breaks_y)) {
  X_ = shaped(spec.cross_section ? spec.cross_section : flat_cross_section(width()));
  const int p = degree();
  element_cps_.resize(elements());
  element_shifts_.resize(elements());
  for (int ey = 0; ey < by_.elements(); ++ey)
    for (int ex = 0; ex < bx_.elements(); ++ex) {
      auto& c = element_cps_[ex + bx_.elements() * ey];
      auto& s = element_shifts_[ex + bx_.elements() * ey];
      for (int b = 0; b <= p; ++b)
        for (int a = 0; a <= p; ++a) {
          // Periodic: column i >= nx is column i - nx one period further (its image).
          const int i = bx_.first_function(ex) + a, wraps = i / nx();
          c.push_back(cp(i - wraps * nx(), by_.first_function(ey) + b));
          s.push_back(wraps);
        }
    }
}

Eigen::VectorXd BeltMesh::shaped(const CrossSection& section) const {
  const auto gx = bx_.greville();
  const auto yz = interpolate(by_, section);
  Eigen::VectorXd X(dofs());
  for (int j = 0; j < ny(); ++j)
    for (int i = 0; i < nx(); ++i) X.segment<3>(3 * cp(i, j)) = Vec3(gx[i], yz[j].x(), yz[j].y());
  // Periodic Greville abscissae satisfy g[i + E] = g[i] + L, so with P = L the wrapped columns
  // are at their own Greville points: sum N_i g_i = xi (linear precision) across the seam.
  if (periodic_x()) X[period_dof()] = length();
  return X;
}

BeltMesh::Sample BeltMesh::sample(double xi, double eta) const {
  const int ex = bx_.element_of(xi), ey = by_.element_of(eta), p = degree();
  const auto u = bx_.evaluate(ex, xi), w = by_.evaluate(ey, eta);
  Sample s;
  s.element = ex + bx_.elements() * ey;
  for (auto& v : s.shape) v.resize((p + 1) * (p + 1));
  for (int b = 0; b <= p; ++b)
    for (int a = 0; a <= p; ++a) {
      const int k = a + (p + 1) * b;
      s.shape[0][k] = u.d[0][a] * w.d[0][b];
      s.shape[1][k] = u.d[1][a] * w.d[0][b];
      s.shape[2][k] = u.d[0][a] * w.d[1][b];
      s.shape[3][k] = u.d[2][a] * w.d[0][b];
      s.shape[4][k] = u.d[0][a] * w.d[2][b];
      s.shape[5][k] = u.d[1][a] * w.d[1][b];
    }
  return s;
}

Vec3 BeltMesh::point(const Eigen::VectorXd& x, const Sample& s, int derivative) const {
  const auto& c = element_cps_[s.element];
  Vec3 r = Vec3::Zero();
  for (size_t k = 0; k < c.size(); ++k)
    r += s.shape[derivative][k] * element_point(x, s.element, static_cast<int>(k));
  return r;
}

Eigen::Matrix3d covariant_to_local(const Vec3& A1, const Vec3& A2) {
  const Vec3 e1 = A1.normalized(), A3 = A1.cross(A2).normalized(), e2 = A3.cross(e1);
  Eigen::Matrix2d G;
  G << A1.dot(A1), A1.dot(A2), A1.dot(A2), A2.dot(A2);
  const Eigen::Matrix2d Gi = G.inverse();
  const Vec3 C1 = Gi(0, 0) * A1 + Gi(0, 1) * A2, C2 = Gi(1, 0) * A1 + Gi(1, 1) * A2;
  const double c11 = e1.dot(C1), c12 = e1.dot(C2), c21 = e2.dot(C1), c22 = e2.dot(C2);
  Eigen::Matrix3d T;
  T << c11 * c11, c12 * c12, c11 * c12,  //
      c21 * c21, c22 * c22, c21 * c22,   //
      2 * c11 * c21, 2 * c12 * c22, c11 * c22 + c12 * c21;
  return T;
}

std::vector<ShellQuadraturePoint> BeltMesh::quadrature(const BeltMaterial& mat, double speed,
                                                       int npd) const {
  if (npd <= 0) npd = degree() + 1;
  std::vector<double> gp, gw;
  gauss_legendre(npd, gp, gw);
  const Eigen::Matrix3d Aloc = mat.membrane();
  const double rho_h = mat.mass_per_area();
  std::vector<ShellQuadraturePoint> out;
  out.reserve(static_cast<size_t>(elements()) * npd * npd);
  const auto& bxs = bx_.breakpoints();
  const auto& bys = by_.breakpoints();
  for (int ey = 0; ey < by_.elements(); ++ey)
    for (int ex = 0; ex < bx_.elements(); ++ex)
      for (int qy = 0; qy < npd; ++qy)
        for (int qx = 0; qx < npd; ++qx) {
          const double hx = bxs[ex + 1] - bxs[ex], hy = bys[ey + 1] - bys[ey];
          const double xi = bxs[ex] + 0.5 * hx * (gp[qx] + 1.0);
          const double eta = bys[ey] + 0.5 * hy * (gp[qy] + 1.0);
          Sample s = sample(xi, eta);
          ShellQuadraturePoint q;
          q.element = s.element;
          q.xi = xi;
          q.eta = eta;
          Vec15 q0;
          const int slots[5] = {1, 2, 3, 4, 5};
          for (int k = 0; k < 5; ++k) q0.segment<3>(3 * k) = point(X_, s, slots[k]);
          const Vec3 A1 = q0.segment<3>(0), A2 = q0.segment<3>(3);
          q.area = A1.cross(A2).norm() * 0.25 * hx * hy * gw[qx] * gw[qy];
          set_reference_geometry(q0, q.reference);
          const Eigen::Matrix3d T = covariant_to_local(A1, A2);
          q.reference.Am = T.transpose() * Aloc * T;
          q.reference.Db = T.transpose() * mat.bending(eta - by_.lower(), width()) * T;
          q.reference.transport = rho_h * speed * speed / A1.squaredNorm();
          q.reference.coriolis = 2 * rho_h * speed / A1.norm();
          for (int k = 0; k < 6; ++k) q.shape[k] = std::move(s.shape[k]);
          out.push_back(std::move(q));
        }
  return out;
}

}  // namespace beltlab::fem
