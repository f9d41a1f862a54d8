// The DEM force loops split the particles into contiguous ranges of about equal work, one per
// thread (fullmodel/dem/thread_ranges.hpp). Checked against the bound the prefix-sum split
// guarantees: each part's work is within one particle's work of the ideal share.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "fullmodel/dem/thread_ranges.hpp"

using beltlab::dem::balanced_ranges;

namespace {

// A CSR offset with `entries[i]` entries for particle i.
std::vector<int> offsets(const std::vector<int>& entries) {
  std::vector<int> off(entries.size() + 1, 0);
  for (size_t i = 0; i < entries.size(); ++i) off[i + 1] = off[i] + entries[i];
  return off;
}

}  // namespace

TEST_CASE("thread ranges: contiguous parts of equal work within one particle's work",
          "[dem][threads]") {
  const int nthreads = GENERATE(1, 2, 3, 7);
  const int weight = GENERATE(1, 4);
  // A bed in cell order, lowest layer first: the first 15 % of the particles touch the belt
  // (30-60 wall candidates each), the rest none; every particle 3-12 pair entries.
  const int n = 2000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pairs(3, 12), walls(30, 60);
  std::vector<int> pair_entries(n), wall_entries(n, 0);
  for (int i = 0; i < n; ++i) {
    pair_entries[i] = pairs(rng);
    if (i < 3 * n / 20) wall_entries[i] = walls(rng);
  }
  for (const auto* entries : {&pair_entries, &wall_entries}) {
    const std::vector<int> off = offsets(*entries);
    const std::vector<int> begin = balanced_ranges(off, weight, n, nthreads);
    REQUIRE(begin.size() == static_cast<size_t>(nthreads) + 1);
    CHECK(begin.front() == 0);
    CHECK(begin.back() == n);
    CHECK(std::is_sorted(begin.begin(), begin.end()));
    auto work = [&](int i) { return 1 + weight * (*entries)[i]; };
    long long total = 0, largest = 0;
    for (int i = 0; i < n; ++i) {
      total += work(i);
      largest = std::max<long long>(largest, work(i));
    }
    const double ideal = static_cast<double>(total) / nthreads;
    for (int t = 0; t < nthreads; ++t) {
      long long part = 0;
      for (int i = begin[t]; i < begin[t + 1]; ++i) part += work(i);
      INFO("thread " << t << " of " << nthreads << ": work " << part << ", ideal " << ideal
                     << ", one particle at most " << largest);
      // The prefix-sum split: part t starts at the first particle whose preceding work reaches
      // t/T of the total, so a part misses the ideal share by less than one particle's work.
      CHECK(std::abs(part - ideal) <= largest);
    }
  }
}

TEST_CASE("thread ranges: the wall loop of a bed in cell order is not split by particle count",
          "[dem][threads]") {
  // 300 of 2000 particles carry all 12 000 wall candidates: the equal split by particles gave
  // thread 0 all of them. At weight 4 the work is 2000 + 48 000, so thread 0 takes about 25 000
  // of it: the first ~150 particles.
  std::vector<int> entries(2000, 0);
  std::fill(entries.begin(), entries.begin() + 300, 40);
  const std::vector<int> begin = balanced_ranges(offsets(entries), 4, 2000, 2);
  CHECK(begin[1] > 140);
  CHECK(begin[1] < 160);
}

TEST_CASE("thread ranges: without a list, the equal split by particles", "[dem][threads]") {
  const std::vector<int> begin = balanced_ranges({}, 4, 10, 3);
  CHECK(begin == std::vector<int>{0, 3, 6, 10});
}
