#include "block_pattern.hpp"

#include <algorithm>

namespace beltlab::fem {

BlockPattern::BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps)
    : BlockPattern(dofs, element_cps, {}, -1) {}

BlockPattern::BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps,
                           std::vector<std::vector<double>> element_shifts, int period_dof,
                           const std::vector<std::pair<int, int>>& coupled_cps)
    : dofs_(dofs), period_dof_(period_dof), shifts_(std::move(element_shifts)) {
  std::vector<Eigen::Triplet<double, int>> t;
  for (const auto& c : element_cps)
    for (int a : c)
      for (int b : c)
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s) t.emplace_back(3 * a + r, 3 * b + s, 0.0);
  for (const auto& [a, b] : coupled_cps)
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) {
        t.emplace_back(3 * a + r, 3 * b + s, 0.0);
        t.emplace_back(3 * b + r, 3 * a + s, 0.0);
      }
  if (period_dof_ >= 0)
    for (int d = 0; d <= period_dof_; ++d) {
      t.emplace_back(d, period_dof_, 0.0);
      t.emplace_back(period_dof_, d, 0.0);
    }
  pattern_.resize(dofs, dofs);
  pattern_.setFromTriplets(t.begin(), t.end());
  pattern_.makeCompressed();
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  scatter_.resize(element_cps.size());
  element_size_.resize(element_cps.size());
  for (size_t e = 0; e < element_cps.size(); ++e) {
    const auto& c = element_cps[e];
    const int n = static_cast<int>(c.size());
    element_size_[e] = n;
    auto& sc = scatter_[e];
    sc.resize(static_cast<size_t>(n) * n * 3);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int s = 0; s < 3; ++s) {
          const int col = 3 * c[b] + s, row = 3 * c[a];
          const int* lo = inner + outer[col];
          const int* hi = inner + outer[col + 1];
          const int* it = std::lower_bound(lo, hi, row);
          sc[(static_cast<size_t>(a) * n + b) * 3 + s] = static_cast<int>(it - inner);
        }
  }
  if (period_dof_ < 0) return;
  auto index = [&](int row, int col) {
    const int* it = std::lower_bound(inner + outer[col], inner + outer[col + 1], row);
    return static_cast<int>(it - inner);
  };
  period_period_ = index(period_dof_, period_dof_);
  to_period_.resize(element_cps.size());
  from_period_.resize(element_cps.size());
  for (size_t e = 0; e < element_cps.size(); ++e)
    for (int cp : element_cps[e])
      for (int r = 0; r < 3; ++r) {
        to_period_[e].push_back(index(3 * cp + r, period_dof_));
        from_period_[e].push_back(index(period_dof_, 3 * cp + r));
      }
}

void BlockPattern::add(SparseMatrix& K, int e, const Eigen::MatrixXd& Ke, double scale,
                       double* period_period) const {
  add_blocks(K, e, Ke, scale);
  if (period_dof_ >= 0) add_period_terms(K, e, Ke, scale, shifts_[e], period_period);
}

void BlockPattern::add_period_period(SparseMatrix& K, double value) const {
  if (period_dof_ >= 0) K.valuePtr()[period_period_] += value;
}

namespace {
/// Adds scale Ke into K's value array, block (a, b) column s at value index
/// base[(a n + b) 3 + s] (its 3 rows consecutive).
void scatter_blocks(SparseMatrix& K, int n, const std::vector<int>& base, const Eigen::MatrixXd& Ke,
                    double scale) {
  double* v = K.valuePtr();
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int s = 0; s < 3; ++s) {
        const int i0 = base[(static_cast<size_t>(a) * n + b) * 3 + s];
        for (int r = 0; r < 3; ++r) {
          v[i0 + r] += scale * Ke(3 * a + r, 3 * b + s);
        }
      }
}
}  // namespace

void BlockPattern::add_blocks(SparseMatrix& K, int e, const Eigen::MatrixXd& Ke,
                              double scale) const {
  scatter_blocks(K, element_size_[e], scatter_[e], Ke, scale);
}

void BlockPattern::add(SparseMatrix& K, int e, const Eigen::MatrixXd& Ke, double scale,
                       const std::vector<double>& shifts, double* period_period) const {
  add_blocks(K, e, Ke, scale);
  if (period_dof_ >= 0) add_period_terms(K, e, Ke, scale, shifts, period_period);
}

void BlockPattern::add_period_terms(SparseMatrix& K, int e, const Eigen::MatrixXd& Ke, double scale,
                                    const std::vector<double>& s, double* period_period) const {
  // G^T Ke G with x_local(3a) = x(3 cp_a) + s_a P: the P column gets Ke(:, 3b) s_b, the P row
  // s_a Ke(3a, :), the (P, P) entry s_a Ke(3a, 3b) s_b.
  const int n = element_size_[e];
  bool any = false;
  for (int a = 0; a < n; ++a) any = any || s[a] != 0;
  if (!any) return;
  Eigen::VectorXd col = Eigen::VectorXd::Zero(3 * n), row = Eigen::VectorXd::Zero(3 * n);
  for (int b = 0; b < n; ++b)
    if (s[b] != 0) {
      col += s[b] * Ke.col(3 * b);
      row += s[b] * Ke.row(3 * b).transpose();
    }
  double pp = 0;
  for (int a = 0; a < n; ++a) pp += s[a] * col[3 * a];
  double* v = K.valuePtr();
  // The (k, P) and (P, k) entries belong to the element's own control points.
  for (int k = 0; k < 3 * n; ++k) {
    v[to_period_[e][k]] += scale * col[k];
    v[from_period_[e][k]] += scale * row[k];
  }
  (period_period ? *period_period : v[period_period_]) += scale * pp;
}

void BlockPattern::fix_dofs(SparseMatrix& K, const std::vector<char>& fixed) {
  for (int col = 0; col < K.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(K, col); it; ++it)
      if (fixed[it.row()] || fixed[col]) it.valueRef() = (it.row() == col) ? 1.0 : 0.0;
}

bool BlockPattern::add_dense(SparseMatrix& K, const std::vector<int>& cps,
                             const Eigen::MatrixXd& Ke, double scale) const {
  const int n = static_cast<int>(cps.size());
  const int* outer = K.outerIndexPtr();
  const int* inner = K.innerIndexPtr();
  // Look every block up first, so that a missing one leaves K untouched.
  std::vector<int> base(static_cast<size_t>(n) * n * 3);
  for (int b = 0; b < n; ++b)
    for (int s = 0; s < 3; ++s) {
      const int col = 3 * cps[b] + s;
      const int *lo = inner + outer[col], *hi = inner + outer[col + 1];
      for (int a = 0; a < n; ++a) {
        const int row = 3 * cps[a];
        const int* it = std::lower_bound(lo, hi, row);
        // A block is stored whole (3 consecutive rows), so its first row decides.
        if (it == hi || *it != row) return false;
        base[(static_cast<size_t>(a) * n + b) * 3 + s] = static_cast<int>(it - inner);
      }
    }
  scatter_blocks(K, n, base, Ke, scale);
  return true;
}

}  // namespace beltlab::fem
