#include "end_moment.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace beltlab::fem {

EndMoment::EndMoment(const BeltModel& model, const Vec3& axis, double M, StripEdge edge)
    : model_(model),
      axis_(axis.normalized()),
      moment_(M),
      slot_(edge == StripEdge::EndUpper ? 1 : 2) {
  const auto& mesh = model.mesh();
  const bool end = edge == StripEdge::EndUpper;
  if (end && mesh.periodic_x())
    throw std::logic_error("EndMoment: a strip periodic in x has no end edge");
  const auto& along = end ? mesh.basis_y() : mesh.basis_x();
  std::vector<double> gp, gw;
  gauss_legendre(along.degree() + 1, gp, gw);
  const auto& b = along.breakpoints();
  const double fixed =
      end ? mesh.basis_x().upper()
          : (edge == StripEdge::SideLower ? mesh.basis_y().lower() : mesh.basis_y().upper());
  const double span = end ? mesh.width() : mesh.length();
  for (int e = 0; e < along.elements(); ++e)
    for (size_t k = 0; k < gp.size(); ++k) {
      const double h = b[e + 1] - b[e];
      const double s = b[e] + 0.5 * h * (gp[k] + 1);
      points_.push_back(
          {end ? mesh.sample(fixed, s) : mesh.sample(s, fixed), 0.5 * h * gw[k] / span, 0.0});
    }
  const Vec3 A = mesh.point(mesh.reference(), points_.front().sample, slot_);
  t0_ = (A - A.dot(axis_) * axis_).normalized();
  t1_ = axis_.cross(t0_);
}

double EndMoment::angle(const Vec3& a1, double ref) const {
  double th = std::atan2(a1.dot(t1_), a1.dot(t0_));
  while (th - ref > M_PI) th -= 2 * M_PI;
  while (th - ref < -M_PI) th += 2 * M_PI;
  return th;
}

void EndMoment::add(const Eigen::VectorXd& x, Eigen::VectorXd& f, SparseMatrix* K, bool&,
                    double tangent_scale) const {
  const auto& mesh = model_.mesh();
  for (const auto& p : points_) {
    const Vec3 a1 = mesh.point(x, p.sample, slot_);
    const double u = a1.dot(t0_), w = a1.dot(t1_), s = u * u + w * w;
    // theta = atan2(w, u): dtheta/da1 = (-w t0 + u t1)/s.
    const Vec3 g = (-w * t0_ + u * t1_) / s;
    const double m = moment_ * p.weight;
    const int n = static_cast<int>(mesh.element_control_points(p.sample.element).size());
    // Potential -m theta: internal-force contribution -m dtheta/dx.
    const auto& dN = p.sample.shape[slot_];
    for (int a = 0; a < n; ++a) mesh.scatter(f, p.sample.element, a, -m * dN[a] * g);
    if (!K) continue;
    // d2theta/d(u,w)2 = [[2uw, w^2-u^2], [w^2-u^2, -2uw]] / s^2.
    const double huu = 2 * u * w / (s * s), hww = -huu, huw = (w * w - u * u) / (s * s);
    const Eigen::Matrix3d H = huu * t0_ * t0_.transpose() + hww * t1_ * t1_.transpose() +
                              huw * (t0_ * t1_.transpose() + t1_ * t0_.transpose());
    Eigen::MatrixXd Ke(3 * n, 3 * n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) Ke.block<3, 3>(3 * a, 3 * b) = -m * dN[a] * dN[b] * H;
    model_.pattern().add(*K, p.sample.element, Ke, tangent_scale);
  }
}

void EndMoment::commit(const Eigen::VectorXd& x) {
  for (auto& p : points_) p.theta = angle(model_.mesh().point(x, p.sample, slot_), p.theta);
}

std::vector<double> EndMoment::committed_rotations() const {
  std::vector<double> theta;
  for (const auto& p : points_) theta.push_back(p.theta);
  return theta;
}

void EndMoment::restore_committed_rotations(const std::vector<double>& theta) {
  if (theta.size() != points_.size())
    throw std::invalid_argument("EndMoment: " + std::to_string(theta.size()) +
                                " rotations for an edge of " + std::to_string(points_.size()) +
                                " points");
  for (size_t k = 0; k < points_.size(); ++k) points_[k].theta = theta[k];
}

double EndMoment::rotation(const Eigen::VectorXd& x) const {
  const auto& p = points_[points_.size() / 2];
  return angle(model_.mesh().point(x, p.sample, slot_), p.theta);
}

double EndMoment::force_scale() const {
  return std::abs(moment_) / (slot_ == 1 ? model_.mesh().length() : model_.mesh().width());
}

}  // namespace beltlab::fem
