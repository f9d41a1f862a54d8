#pragma once
// A scope with a fixed OpenMP thread count, the previous count restored on leaving it.
#include <omp.h>

namespace beltlab::testing {

struct ThreadScope {
  int saved;
  explicit ThreadScope(int n) : saved(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadScope() { omp_set_num_threads(saved); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;
};

}  // namespace beltlab::testing
