#pragma once
// The ROM benchmarks' clock: this thread's CPU time (what a loaded machine does not inflate) and
// the wall time, from one start.
#include <time.h>

#include <chrono>

namespace beltlab::bench {

inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Timer {
  double cpu0 = thread_cpu_seconds(), wall0 = wall_seconds();
  double cpu() const { return thread_cpu_seconds() - cpu0; }
  double wall() const { return wall_seconds() - wall0; }
};

}  // namespace beltlab::bench
