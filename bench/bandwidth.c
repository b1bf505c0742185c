/* What this machine's memory can move, for bench/RESULTS.md's distance to
 * the limit: the best of 5 passes of a read-only sum and of a triad
 * (a = b + s c) over arrays of a given total size, on the given threads.
 *   cc -O2 -fopenmp bench/bandwidth.c -o /tmp/bandwidth && /tmp/bandwidth MB THREADS
 * Prints one line: size_mb=... threads=... read_gb_s=... triad_gb_s=...
 * (bytes the loop reads and writes, divided by its time; the triad's write
 * allocation is not counted, as STREAM does not). */
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv) {
  const double mb = argc > 1 ? atof(argv[1]) : 1024.0;
  const int threads = argc > 2 ? atoi(argv[2]) : 1;
  if (!(mb > 0.0) || threads < 1) {
    fprintf(stderr, "usage: bandwidth MB THREADS\n");
    return 2;
  }
  const size_t n = (size_t)(mb * 1e6 / 3.0 / sizeof(double));
  double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
  if (!a || !b || !c) {
    fprintf(stderr, "bandwidth: out of memory for %g MB\n", mb);
    return 1;
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (size_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0 + (double)(i % 7), c[i] = 2.0;
  /* small arrays are passed many times, so each timing lasts some ms */
  const int reps = n < 4000000 ? (int)(4000000 / n) + 1 : 1;
  double best_read = 1e300, best_triad = 1e300, sink = 0.0;
  for (int pass = 0; pass < 5; ++pass) {
    double t0 = omp_get_wtime(), sum = 0.0;
    for (int r = 0; r < reps; ++r) {
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : sum)
      for (size_t i = 0; i < n; ++i) sum += b[i];
    }
    double t1 = omp_get_wtime();
    for (int r = 0; r < reps; ++r) {
      const double s = 0.5 + r;
#pragma omp parallel for num_threads(threads) schedule(static)
      for (size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    }
    double t2 = omp_get_wtime();
    sink += sum + a[n / 2];
    if (t1 - t0 < best_read) best_read = t1 - t0;
    if (t2 - t1 < best_triad) best_triad = t2 - t1;
  }
  const double bytes = (double)n * sizeof(double) * reps;
  printf("size_mb=%g threads=%d read_gb_s=%.2f triad_gb_s=%.2f check=%g\n", mb, threads,
         bytes / best_read / 1e9, 3.0 * bytes / best_triad / 1e9, sink > 0.0 ? 1.0 : 0.0);
  free(a), free(b), free(c);
  return 0;
}
