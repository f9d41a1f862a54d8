#include "block_pattern.hpp"

#include <algorithm>

namespace beltlab::fem {

BlockPattern::BlockPattern(int dofs, const std::vector<std::vector<int>>& element_cps)
    : dofs_(dofs) {
  std::vector<Eigen::Triplet<double, int>> t;
  for (const auto& c : element_cps)
    for (int a : c)
      for (int b : c)
        for (int r = 0; r < 3; ++r)
          for (int s = 0; s < 3; ++s) t.emplace_back(3 * a + r, 3 * b + s, 0.0);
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
}

void BlockPattern::add(SparseMatrix& K, int e, const Eigen::MatrixXd& Ke, double scale) const {
  const int n = element_size_[e];
  const auto& sc = scatter_[e];
  double* v = K.valuePtr();
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      for (int s = 0; s < 3; ++s) {
        const int base = sc[(static_cast<size_t>(a) * n + b) * 3 + s];
        for (int r = 0; r < 3; ++r) {
          const double val = scale * Ke(3 * a + r, 3 * b + s);
#pragma omp atomic
          v[base + r] += val;
        }
      }
}

void BlockPattern::fix_dofs(SparseMatrix& K, const std::vector<char>& fixed) {
  for (int col = 0; col < K.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(K, col); it; ++it)
      if (fixed[it.row()] || fixed[col]) it.valueRef() = (it.row() == col) ? 1.0 : 0.0;
}

}  // namespace beltlab::fem
