#pragma once
// Contiguous particle ranges of about equal work, one per thread, for the DEM force loops.
#include <vector>

namespace beltlab::dem {

/// Thread t's particles are [begin[t], begin[t+1]) of the returned begin (nthreads + 1 entries,
/// begin[0] = 0, begin[nthreads] = n). The work of particle i is 1 (its own loop) plus
/// entry_weight per entry of its CSR list (offset[i + 1] - offset[i]); the boundaries split the
/// prefix sum of the work into nthreads equal parts, so that no part exceeds the ideal share by
/// more than one particle's work. Only the lists' structure enters: a run resumed from a
/// checkpoint (the lists are in it) splits the same way and keeps its bits. An offset that does
/// not fit n (no list yet) gives the equal split by particles.
std::vector<int> balanced_ranges(const std::vector<int>& offset, int entry_weight, int n,
                                 int nthreads);

}  // namespace beltlab::dem
