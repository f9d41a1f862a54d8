#pragma once
// Linked cells over the simulation domain: particles binned into cubic cells of edge >= the
// largest interaction cutoff, stored in CSR order. Periodic axes wrap; on other axes a particle
// outside the domain is binned into the nearest boundary cell (distances stay exact).
#include <array>
#include <vector>

#include "core/vec3.hpp"

namespace beltlab::dem {

class CellGrid {
 public:
  void setup(const Vec3& lo, const Vec3& hi, const std::array<bool, 3>& periodic, double min_cell);
  int cell_of(const Vec3& x) const;
  /// Bins the positions: afterwards particles(c) lists the particles in cell c.
  void bin(const std::vector<Vec3>& positions);
  int cells() const { return n_[0] * n_[1] * n_[2]; }
  /// The distinct cells of the 3x3x3 block around c (fewer where the grid is thin or ends).
  int neighbour_cells(int c, int out[27]) const;
  /// The cell of particle i as the last bin() placed it.
  int binned_cell(int i) const { return cell_index_[i]; }
  const int* begin(int c) const { return order_.data() + start_[c]; }
  const int* end(int c) const { return order_.data() + start_[c + 1]; }
  /// Particle indices sorted by cell (a locality-preserving order).
  const std::vector<int>& order() const { return order_; }

 private:
  Vec3 lo_, size_;
  std::array<int, 3> n_{1, 1, 1};
  std::array<bool, 3> periodic_{false, false, false};
  // A periodic axis of fewer than 3 cells wraps the block onto itself: a cell can appear in it
  // twice, and neighbour_cells must drop the repeats. On every other grid the 27 are distinct.
  bool block_may_repeat_ = false;
  Vec3 inv_cell_;
  std::vector<int> start_, order_, cell_index_;
};

}  // namespace beltlab::dem
