/* Velocity Verlet in two halves. The loops run over ranges of beads in
 * functions of their own, built with -O3 and, on x86-64, an AVX-512 clone
 * (CMakeLists.txt), so that they vectorise; same arithmetic as one bead at
 * a time. */
#include "engine/integrate.h"

#include <limits.h>
#include <math.h>

#include "core/threads.h"
#include "core/vec.h"

#define CHUNK 2048 /* beads per range */

/* Kick and drift of beads i0..i1-1; the largest squared displacement since
 * the list was built. */
BM_VECTOR_CLONES static double first_half(bm_beads *b, int i0, int i1, double dt) {
  const double h = 0.5 * dt;
  double *restrict x = b->x, *restrict v = b->v, *restrict w = b->w;
  const double *restrict f = b->f, *restrict t = b->t, *restrict xb = b->x_build;
  const double *restrict inv_mass = b->inv_mass, *restrict inv_inertia = b->inv_inertia;
  double disp2 = 0.0;
#pragma GCC ivdep
  for (int i = i0; i < i1; ++i) {
    const double im = inv_mass[i], ii = inv_inertia[i];
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * i + k;
      v[c] += h * im * f[c];
      x[c] += dt * v[c];
      w[c] += h * ii * t[c];
      const double d = x[c] - xb[c];
      d2 += d * d;
    }
    if (d2 > disp2) disp2 = d2;
  }
  return disp2;
}

/* The second kick of beads i0..i1-1; whether one is not finite. */
BM_VECTOR_CLONES static int second_half(bm_beads *b, int i0, int i1, double dt) {
  const double h = 0.5 * dt;
  double *restrict v = b->v, *restrict w = b->w;
  const double *restrict x = b->x, *restrict f = b->f, *restrict t = b->t;
  const double *restrict inv_mass = b->inv_mass, *restrict inv_inertia = b->inv_inertia;
  double check = 0.0;
#pragma GCC ivdep
  for (int i = i0; i < i1; ++i) {
    const double im = inv_mass[i], ii = inv_inertia[i];
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * i + k;
      v[c] += h * im * f[c];
      w[c] += h * ii * t[c];
    }
    /* 0 for finite values, NaN otherwise: NaN spreads through the sum */
    const double *xi = &x[3 * i], *vi = &v[3 * i];
    check += (xi[0] + xi[1] + xi[2] + vi[0] + vi[1] + vi[2]) * 0.0;
  }
  return !isfinite(check);
}

double bm_integrate_first_half(bm_beads *b, double dt, int threads, bm_bead_split split) {
  const int n_ranges = bm_bead_split_count(b, split, CHUNK);
  double disp2 = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : disp2)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int k = t; k < n_ranges; k += nt) {
      int i0, i1;
      bm_bead_split_range(b, split, CHUNK, k, &i0, &i1);
      const double d2 = first_half(b, i0, i1, dt);
      if (d2 > disp2) disp2 = d2;
    }
  }
  return disp2;
}

int bm_integrate_second_half(bm_beads *b, double dt, int threads, bm_bead_split split) {
  const int n_ranges = bm_bead_split_count(b, split, CHUNK);
  int bad = INT_MAX;
#pragma omp parallel num_threads(threads) reduction(min : bad)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int k = t; k < n_ranges; k += nt) {
      int i0, i1;
      bm_bead_split_range(b, split, CHUNK, k, &i0, &i1);
      if (second_half(b, i0, i1, dt)) /* the range has one: find the first */
        for (int i = i0; i < i1 && i < bad; ++i) {
          const double *x = &b->x[3 * i], *v = &b->v[3 * i];
          if (!isfinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2])) bad = i;
        }
    }
  }
  return bad == INT_MAX ? -1 : bad;
}
