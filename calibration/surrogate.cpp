#include "surrogate.hpp"

#include <cmath>
#include <map>
#include <set>

#include "core/enum_names.hpp"

namespace beltlab::calibration {

// In the order of Basis (Linear, Squares, Quadratic).
constexpr const char* kBases[] = {"linear", "linear+squares", "quadratic"};

const char* basis_name(Basis b) {
  return name_of(b, kBases, "quadratic");
}

int basis_terms(Basis b, int dim) {
  switch (b) {
    case Basis::Linear:
      return 1 + dim;
    case Basis::Squares:
      return 1 + 2 * dim;
    default:
      return 1 + 2 * dim + dim * (dim - 1) / 2;
  }
}

Surrogate::Surrogate(int dim, Basis basis, std::vector<double> coefficients)
    : dim_(dim), basis_(basis), c_(std::move(coefficients)) {
  cov_ = Eigen::MatrixXd::Zero(c_.size(), c_.size());
  report_.ok = true;
}

int Surrogate::active_dim() const {
  int n = 0;
  for (int i = 0; i < dim_; ++i) n += on(i) ? 1 : 0;
  return n;
}

Eigen::VectorXd Surrogate::features(const std::vector<double>& x) const {
  Eigen::VectorXd f(basis_terms(basis_, active_dim()));
  int k = 0;
  f[k++] = 1;
  for (int i = 0; i < dim_; ++i)
    if (on(i)) f[k++] = x[i];
  if (basis_ != Basis::Linear)
    for (int i = 0; i < dim_; ++i)
      if (on(i)) f[k++] = x[i] * x[i];
  if (basis_ == Basis::Quadratic)
    for (int i = 0; i < dim_; ++i)
      for (int j = i + 1; j < dim_; ++j)
        if (on(i) && on(j)) f[k++] = x[i] * x[j];
  return f;
}

double Surrogate::predict_sd(const std::vector<double>& x) const {
  const Eigen::VectorXd f = features(x);
  return std::sqrt(std::max(0.0, f.dot(cov_ * f)));
}

Surrogate::FitReport Surrogate::fit(int dim, const std::vector<std::vector<double>>& x,
                                    const std::vector<double>& y, const std::vector<double>& w,
                                    const std::vector<int>& group) {
  dim_ = dim;
  if (!active_.empty() && static_cast<int>(active_.size()) != dim) active_.clear();
  const int adim = active_dim();
  report_ = FitReport{};
  const int n = static_cast<int>(x.size());
  report_.runs = n;
  // Pooled replicate variance (unweighted: it measures the DEM's run-to-run scatter).
  std::map<int, std::vector<double>> groups;
  for (int k = 0; k < n; ++k) groups[group[k]].push_back(y[k]);
  double ss = 0;
  int rdof = 0;
  for (const auto& [g, v] : groups) {
    if (v.size() < 2) continue;
    double m = 0;
    for (double a : v) m += a;
    m /= v.size();
    for (double a : v) ss += (a - m) * (a - m);
    rdof += static_cast<int>(v.size()) - 1;
  }
  if (rdof > 0) report_.replicate_sd = std::sqrt(ss / rdof);
  // The richest basis with >= 2 residual degrees of freedom among distinct points (distinct in
  // the active parameters).
  std::set<std::vector<double>> seen;
  for (int k = 0; k < n; ++k) {
    std::vector<double> a;
    for (int i = 0; i < dim; ++i)
      if (on(i)) a.push_back(x[k][i]);
    seen.insert(a);
  }
  const int distinct = static_cast<int>(seen.size());
  Basis chosen = Basis::Linear;
  bool found = false;
  for (Basis b : {Basis::Quadratic, Basis::Squares, Basis::Linear})
    if (distinct >= basis_terms(b, adim) + 2) {
      chosen = b;
      found = true;
      break;
    }
  if (!found) {
    report_.message = "too few distinct design points (" + std::to_string(distinct) +
                      ") for even a linear surrogate in " + std::to_string(adim) +
                      " parameters (needs " + std::to_string(basis_terms(Basis::Linear, adim) + 2) +
                      ")";
    return report_;
  }
  basis_ = chosen;
  const int m = basis_terms(basis_, adim);
  Eigen::MatrixXd F(n, m);
  Eigen::VectorXd Y(n), W(n);
  c_.assign(m, 0.0);
  for (int k = 0; k < n; ++k) {
    F.row(k) = features(x[k]).transpose();
    Y[k] = y[k];
    W[k] = w[k];
  }
  const Eigen::MatrixXd A = F.transpose() * W.asDiagonal() * F;
  const Eigen::VectorXd b = F.transpose() * W.asDiagonal() * Y;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const double cond = svd.singularValues()(m - 1) / svd.singularValues()(0);
  if (!(cond > 1e-12)) {
    report_.message = "the design matrix of the surrogate is singular (points too clustered)";
    return report_;
  }
  const Eigen::VectorXd c = ldlt.solve(b);
  for (int i = 0; i < m; ++i) c_[i] = c[i];
  const Eigen::VectorXd r = Y - F * c;
  double wsum = W.sum();
  // Effective residual dof with weights: n_eff - m, n_eff = (sum w)^2 / sum w^2.
  const double neff = wsum * wsum / W.squaredNorm();
  report_.dof = static_cast<int>(std::floor(neff)) - m;
  const double wss = (W.array() * r.array().square()).sum();
  const double dof = std::max(1.0, neff - m);
  report_.residual_sd = std::sqrt(wss / wsum * neff / dof);
  report_.noise_sd = std::max(report_.residual_sd, report_.replicate_sd);
  cov_ = report_.noise_sd * report_.noise_sd * A.inverse();
  report_.ok = true;
  report_.message = std::string(basis_name(basis_)) + " surrogate from " + std::to_string(n) +
                    " runs at " + std::to_string(distinct) + " points";
  return report_;
}

}  // namespace beltlab::calibration
