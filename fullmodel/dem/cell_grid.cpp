#include "cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace beltlab::dem {

void CellGrid::setup(const Vec3& lo, const Vec3& hi, const std::array<bool, 3>& periodic,
                     double min_cell) {
  lo_ = lo;
  size_ = hi - lo;
  periodic_ = periodic;
  // Keep the cell count bounded (at most ~8M cells) for very large, sparsely filled domains.
  double cell = min_cell;
  for (;;) {
    long long total = 1;
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max(1, static_cast<int>(std::floor(size_[a] / cell)));
      total *= n_[a];
    }
    if (total <= 8'000'000) break;
    cell *= 1.25;
  }
  for (int a = 0; a < 3; ++a) inv_cell_[a] = n_[a] / size_[a];
  block_may_repeat_ = false;
  for (int a = 0; a < 3; ++a) block_may_repeat_ = block_may_repeat_ || (periodic_[a] && n_[a] < 3);
}

int CellGrid::cell_of(const Vec3& x) const {
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    int i = static_cast<int>(std::floor((x[a] - lo_[a]) * inv_cell_[a]));
    if (periodic_[a]) {
      i %= n_[a];
      if (i < 0) i += n_[a];
    } else {
      i = std::clamp(i, 0, n_[a] - 1);
    }
    idx[a] = i;
  }
  return (idx[2] * n_[1] + idx[1]) * n_[0] + idx[0];
}

void CellGrid::bin(const std::vector<Vec3>& positions) {
  const int nc = cells();
  const int np = static_cast<int>(positions.size());
  cell_index_.resize(np);
  start_.assign(nc + 1, 0);
  for (int i = 0; i < np; ++i) {
    cell_index_[i] = cell_of(positions[i]);
    ++start_[cell_index_[i] + 1];
  }
  for (int c = 0; c < nc; ++c) start_[c + 1] += start_[c];
  order_.resize(np);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < np; ++i) order_[fill[cell_index_[i]]++] = i;
}

int CellGrid::neighbour_cells(int c, int out[27]) const {
  const int ix = c % n_[0], iy = (c / n_[0]) % n_[1], iz = c / (n_[0] * n_[1]);
  int count = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int j[3] = {ix + dx, iy + dy, iz + dz};
        bool ok = true;
        for (int a = 0; a < 3; ++a) {
          if (j[a] < 0 || j[a] >= n_[a]) {
            if (!periodic_[a])
              ok = false;
            else
              j[a] = (j[a] + n_[a]) % n_[a];
          }
        }
        if (!ok) continue;
        const int cc = (j[2] * n_[1] + j[1]) * n_[0] + j[0];
        bool seen = false;
        if (block_may_repeat_)
          for (int q = 0; q < count; ++q) seen = seen || out[q] == cc;
        if (!seen) out[count++] = cc;
      }
  return count;
}

}  // namespace beltlab::dem
