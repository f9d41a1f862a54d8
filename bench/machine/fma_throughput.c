// Two threads on two cores take the time of one; two threads sharing one core's multiply-add
// units take twice as long (bench/machine/host_probes.sh).
#include <omp.h>
#include <stdio.h>
#include <time.h>
static double now() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
int main() {
  const long iters = 200000000;
  for (int rep = 0; rep < 3; rep++) {
    for (int nt = 1; nt <= 2; nt++) {
      double t0 = now();
      double sink = 0;
#pragma omp parallel num_threads(nt) reduction(+ : sink)
      {
        double a0 = 1, a1 = 1.1, a2 = 1.2, a3 = 1.3, a4 = 1.4, a5 = 1.5, a6 = 1.6, a7 = 1.7;
        const double m = 0.999999, c = 1e-7;
        for (long i = 0; i < iters; i++) {
          a0 = a0 * m + c;
          a1 = a1 * m + c;
          a2 = a2 * m + c;
          a3 = a3 * m + c;
          a4 = a4 * m + c;
          a5 = a5 * m + c;
          a6 = a6 * m + c;
          a7 = a7 * m + c;
        }
        sink = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;
      }
      printf("%d threads: %.3f s (sink %g)\n", nt, now() - t0, sink);
    }
  }
}
