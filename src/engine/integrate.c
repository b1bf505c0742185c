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

static int split_kicks = 0; /* bm_integrate_split_kicks */

void bm_integrate_split_kicks(int split) { split_kicks = split; }
int bm_integrate_kicks_split(void) { return split_kicks; }

/* Kick and drift of beads i0..i1-1; whether one has moved since the list
 * was built by more than sqrt(limit2). The arrays are arguments, not read
 * from the beads, and the flag an integer, not a floating-point maximum:
 * so the loop vectorises (GCC 12). */
BM_VECTOR_CLONES static int kick_drift(double *restrict x, double *restrict v, double *restrict w,
                                       const double *restrict f, const double *restrict t,
                                       const double *restrict xb, const double *restrict inv_mass,
                                       const double *restrict inv_inertia, int i0, int i1, double dt,
                                       double limit2) {
  const double h = 0.5 * dt;
  int over = 0;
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
    over |= d2 > limit2;
  }
  return over;
}

static int first_half(bm_beads *b, int i0, int i1, double dt, double limit2) {
  return kick_drift(b->x, b->v, b->w, b->f, b->t, b->x_build, b->inv_mass, b->inv_inertia, i0, i1, dt,
                    limit2);
}

/* The second kick of beads i0..i1-1; whether one is not finite. */
BM_VECTOR_CLONES static int second_half(bm_beads *b, int i0, int i1, double dt) {
  const double h = 0.5 * dt;
  double *restrict v = b->v, *restrict w = b->w;
  const double *restrict x = b->x, *restrict f = b->f, *restrict t = b->t;
  const double *restrict inv_mass = b->inv_mass, *restrict inv_inertia = b->inv_inertia;
  int bad = 0;
#pragma GCC ivdep
  for (int i = i0; i < i1; ++i) {
    const double im = inv_mass[i], ii = inv_inertia[i];
    for (int k = 0; k < 3; ++k) {
      const int c = 3 * i + k;
      v[c] += h * im * f[c];
      w[c] += h * ii * t[c];
    }
    /* 0 for finite values, NaN otherwise (and for a sum beyond the largest double) */
    const double *xi = &x[3 * i], *vi = &v[3 * i];
    bad |= !((xi[0] + xi[1] + xi[2] + vi[0] + vi[1] + vi[2]) * 0.0 == 0.0);
  }
  return bad;
}

/* The first of beads i0..i1-1 with a non-finite position or velocity, or
 * i1 (second_half says whether there is one; this finds it). */
static int first_not_finite(const bm_beads *b, int i0, int i1) {
  for (int i = i0; i < i1; ++i) {
    const double *x = &b->x[3 * i], *v = &b->v[3 * i];
    if (!isfinite(x[0] + x[1] + x[2] + v[0] + v[1] + v[2])) return i;
  }
  return i1;
}

/* Beads per piece of a range in both_halves: the piece's arrays stay in the
 * first-level cache between the two kicks. */
#define PIECE 128

/* The second kick of beads i0..i1-1 and the next step's kick and drift, a
 * piece at a time: second_half's arithmetic, then first_half's, bead by
 * bead (both kicks use the same forces). A piece with a bead that is not
 * finite after the second kick gets no more, nor do the pieces after it:
 * returns the first such bead, or -1; *over: first_half's. */
static int both_halves(bm_beads *b, int i0, int i1, double dt, double limit2, int *over) {
  for (int p0 = i0; p0 < i1; p0 += PIECE) {
    const int p1 = p0 + PIECE < i1 ? p0 + PIECE : i1;
    if (second_half(b, p0, p1, dt)) {
      const int i = first_not_finite(b, p0, p1);
      if (i < p1) return i;
    }
    *over |= first_half(b, p0, p1, dt, limit2);
  }
  return -1;
}

int bm_integrate_first_half(bm_beads *b, double dt, double limit2, int threads, bm_bead_split split) {
  const int n_ranges = bm_bead_split_count(b, split, CHUNK);
  int over = 0;
#pragma omp parallel num_threads(threads) reduction(| : over)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int k = t; k < n_ranges; k += nt) {
      int i0, i1;
      bm_bead_split_range(b, split, CHUNK, k, &i0, &i1);
      over |= first_half(b, i0, i1, dt, limit2);
    }
  }
  return over;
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
      if (second_half(b, i0, i1, dt)) { /* the range has one: find the first */
        const int i = first_not_finite(b, i0, i1);
        if (i < i1 && i < bad) bad = i;
      }
    }
  }
  return bad == INT_MAX ? -1 : bad;
}

int bm_integrate_between(bm_beads *b, double dt, double limit2, int threads, bm_bead_split split,
                         int *over_out) {
  const int n_ranges = bm_bead_split_count(b, split, CHUNK);
  int bad = INT_MAX, over = 0;
#pragma omp parallel num_threads(threads) reduction(min : bad) reduction(| : over)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int k = t; k < n_ranges; k += nt) {
      int i0, i1;
      bm_bead_split_range(b, split, CHUNK, k, &i0, &i1);
      const int first = both_halves(b, i0, i1, dt, limit2, &over);
      if (first >= 0) {
        if (first < bad) bad = first;
        break; /* this thread's later ranges: no more */
      }
    }
  }
  *over_out = over;
  return bad == INT_MAX ? -1 : bad;
}
