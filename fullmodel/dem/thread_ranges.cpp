#include "thread_ranges.hpp"

#include <cstddef>

namespace beltlab::dem {

std::vector<int> balanced_ranges(const std::vector<int>& offset, int entry_weight, int n,
                                 int nthreads) {
  std::vector<int> begin(nthreads + 1, n);
  begin[0] = 0;
  if (offset.size() != static_cast<std::size_t>(n) + 1) {
    for (int t = 1; t < nthreads; ++t)
      begin[t] = static_cast<int>(static_cast<long long>(n) * t / nthreads);
    return begin;
  }
  // Part t starts at the first particle whose preceding work reaches t / nthreads of the total.
  const long long total = n + static_cast<long long>(entry_weight) * offset[n];
  int t = 1;
  for (int i = 0; i < n && t < nthreads; ++i) {
    const long long before = i + static_cast<long long>(entry_weight) * offset[i];
    while (t < nthreads && before * nthreads >= total * t) begin[t++] = i;
  }
  return begin;
}

}  // namespace beltlab::dem
