#include "integrate.h"

#include <limits.h>
#include <math.h>

double bm_integrate_first_half(bm_beads *b, double dt, int threads) {
  const int n = b->n;
  const double h = 0.5 * dt;
  double disp2 = 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : disp2)
  for (int i = 0; i < n; ++i) {
    const double im = b->inv_mass[i], ii = b->inv_inertia[i];
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * i + k;
      b->v[c] += h * im * b->f[c];
      b->x[c] += dt * b->v[c];
      b->w[c] += h * ii * b->t[c];
      const double d = b->x[c] - b->x_build[c];
      d2 += d * d;
    }
    if (d2 > disp2) disp2 = d2;
  }
  return disp2;
}

int bm_integrate_second_half(bm_beads *b, double dt, int threads) {
  const int n = b->n;
  const double h = 0.5 * dt;
  int bad = INT_MAX;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : bad)
  for (int i = 0; i < n; ++i) {
    const double im = b->inv_mass[i], ii = b->inv_inertia[i];
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * i + k;
      b->v[c] += h * im * b->f[c];
      b->w[c] += h * ii * b->t[c];
    }
    const double *x = &b->x[3 * i], *v = &b->v[3 * i];
    if (!isfinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2]) && i < bad) bad = i;
  }
  return bad == INT_MAX ? -1 : bad;
}
