// The linked cells' 3x3x3 blocks: every cell within one cell on each axis (across the periodic
// seams), each once, on thick and thin grids, periodic and not.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <set>
#include <vector>

#include "fullmodel/dem/cell_grid.hpp"

using namespace beltlab;
using beltlab::dem::CellGrid;

TEST_CASE("a cell's block holds every cell within one cell on each axis and each once",
          "[dem][neighbour]") {
  // Cells of edge 1 m over [0, n) on each axis: n cells per axis. Periodic axes of 1 and 2
  // cells wrap the block onto itself (a cell is its own neighbour on both sides).
  const std::array<int, 3> n = GENERATE(std::array<int, 3>{4, 5, 3}, std::array<int, 3>{1, 3, 2},
                                        std::array<int, 3>{2, 2, 6}, std::array<int, 3>{1, 1, 1});
  const bool px = GENERATE(false, true), py = GENERATE(false, true), pz = GENERATE(false, true);
  const std::array<bool, 3> periodic{px, py, pz};
  CellGrid grid;
  // One particle per cell, at its centre: the cells' numbering is the grid's own.
  std::vector<Vec3> centres;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) centres.emplace_back(i + 0.5, j + 0.5, k + 0.5);
  grid.setup(Vec3::Zero(), Vec3(n[0], n[1], n[2]), periodic, 1.0);
  grid.bin(centres);
  REQUIRE(grid.cells() == n[0] * n[1] * n[2]);
  INFO("grid " << n[0] << " x " << n[1] << " x " << n[2] << ", periodic " << px << py << pz);
  auto near = [&](int a, int ia, int ib) {
    const int d = std::abs(ia - ib);
    return d <= 1 || (periodic[a] && d == n[a] - 1);
  };
  for (size_t c = 0; c < centres.size(); ++c) {
    const Vec3& xc = centres[c];
    std::set<int> expected;
    for (size_t d = 0; d < centres.size(); ++d) {
      bool in = true;
      for (int a = 0; a < 3; ++a)
        in = in && near(a, static_cast<int>(xc[a]), static_cast<int>(centres[d][a]));
      if (in) expected.insert(grid.cell_of(centres[d]));
    }
    int out[27];
    const int cell = grid.cell_of(xc);
    const int count = grid.neighbour_cells(cell, out);
    const std::vector<int> got(out, out + count);
    const std::set<int> distinct(got.begin(), got.end());
    CHECK(distinct.size() == got.size());  // no cell twice: its pairs would be found twice
    CHECK(distinct == expected);
    CHECK(grid.binned_cell(static_cast<int>(c)) == cell);
  }
}
