// The force kernel's buffer pattern at two threads, without the physics: thread 0 clears all of
// F (n x 48 B), thread 1 all of its buffer B; each thread writes its half (a stand-in for its
// contacts); after a barrier, the sum F[i] += B[i] split in halves; then a kick pass reading F
// split in halves. Against the same passes where each thread clears, writes and sums only its
// own half (no line crosses the cores). bench/machine/host_probes.sh runs it.
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
static double now() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
int main(int argc, char** argv) {
  const int n = argc > 1 ? atoi(argv[1]) : 20000, steps = 2000;
  double *F = aligned_alloc(64, sizeof(double) * 6 * n),
         *B = aligned_alloc(64, sizeof(double) * 6 * n),
         *V = aligned_alloc(64, sizeof(double) * 6 * n);
  memset(F, 0, sizeof(double) * 6 * n);
  memset(B, 0, sizeof(double) * 6 * n);
  memset(V, 0, sizeof(double) * 6 * n);
  for (int rep = 0; rep < 3; rep++) {
    for (int mode = 0; mode < 2; mode++) {
      double t0 = now();
#pragma omp parallel num_threads(2)
      {
        int t = omp_get_thread_num();
        int h = n / 2;
        int lo = t ? h : 0, hi = t ? n : h;
        for (int s = 0; s < steps; s++) {
          double* mine = t ? B : F;
          if (mode == 0)
            memset(mine, 0, sizeof(double) * 6 * n);
          else
            memset(mine + 6 * lo, 0, sizeof(double) * 6 * (hi - lo));
          for (int i = lo; i < hi; i++)
            for (int c = 0; c < 6; c++) mine[6 * i + c] += 1e-3 * i;
#pragma omp barrier
          if (mode == 0) {
            for (int i = lo; i < hi; i++)
              for (int c = 0; c < 6; c++) F[6 * i + c] += B[6 * i + c];
          } else {
            if (t)
              for (int i = lo; i < hi; i++)
                for (int c = 0; c < 6; c++) F[6 * i + c] = B[6 * i + c];
          }
          for (int i = lo; i < hi; i++)
            for (int c = 0; c < 6; c++) V[6 * i + c] += 1e-5 * F[6 * i + c];
#pragma omp barrier
        }
      }
      printf("n %d mode %s: %.1f us a step\n", n, mode ? "own halves" : "kernel's  ",
             (now() - t0) / steps * 1e6);
    }
  }
  return V[7] > 1e300;
}
