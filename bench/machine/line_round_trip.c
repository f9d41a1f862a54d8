// Cache-line ping-pong between two threads: the round trip of one line between the two cores
// (bench/machine/host_probes.sh).
#include <omp.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
static double now() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
static _Alignas(64) atomic_long flag;
int main() {
  const long n = 2000000;
  for (int rep = 0; rep < 3; rep++) {
    atomic_store(&flag, 0);
    double t0 = 0, t1 = 0;
#pragma omp parallel num_threads(2)
    {
      int t = omp_get_thread_num();
#pragma omp barrier
      if (t == 0) t0 = now();
      for (long i = 0; i < n; i++) {
        long want = 2 * i + t;
        while (atomic_load_explicit(&flag, memory_order_acquire) != want)
          ;
        atomic_store_explicit(&flag, want + 1, memory_order_release);
      }
      if (t == 0) t1 = now();
    }
    printf("round trip %.1f ns\n", (t1 - t0) / n * 1e9);
  }
}
