/* Linked cells and the half Verlet list with carried contact state. */
#include "engine/neighbor.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/threads.h"

/* The pair scan's AVX-512 variant (scan_rows_vector), picked at run time. */
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define BM_SCAN_AVX512 1
#else
#define BM_SCAN_AVX512 0
#endif

/* Room past a scan's hits: a vector store writes eight entries. */
#define BM_SCAN_SLACK 8

static int grow_array(void **p, size_t elem, size_t n) {
  void *q = realloc(*p, elem * (n ? n : 1));
  if (!q) return -1;
  *p = q;
  return 0;
}

int bm_pairlist_reserve(bm_pairlist *l, int n_owner, int32_t n) {
  /* start must not move between the count and the fill pass of a build */
  if (n_owner > l->owner_cap || !l->start) {
    int cap = n_owner > l->owner_cap ? n_owner : l->owner_cap;
    if (grow_array((void **)&l->start, sizeof(int32_t), (size_t)cap + 1)) return -1;
    l->owner_cap = cap;
  }
  l->n_owner = n_owner;
  if (n > l->cap || !l->other) {
    int32_t cap = n > l->cap ? n + n / 8 + 64 : l->cap;
    if (grow_array((void **)&l->other, sizeof(int32_t), (size_t)cap) ||
        grow_array((void **)&l->owner, sizeof(int32_t), (size_t)cap) ||
        grow_array((void **)&l->touching, 1, (size_t)cap))
      return -1;
    l->cap = cap;
  }
  return 0;
}

int32_t *bm_chunk_room(int32_t *mine, int32_t *cap, int32_t used, int32_t need) {
  if (!mine || need <= *cap - used) return mine;
  *cap = 2 * *cap + need;
  int32_t *g = realloc(mine, sizeof(int32_t) * (size_t)*cap);
  if (!g) free(mine);
  return g;
}

/* A prefix sum in place, a[k + 1] += a[k] for k = 0..n-1 in turn (a[0]
 * stays), shared by the nt threads of a parallel region (this one t; every
 * one calls it, and all have the sums when it returns): each thread's range
 * is summed, then the ranges before it added. Integers: the same for any
 * count. sums: nt + 1 shared scratch. */
static void prefix_sum_team(int32_t *a, int64_t n, int64_t *sums, int t, int nt) {
  const int64_t k0 = n * t / nt, k1 = n * (t + 1) / nt;
  int32_t s = 0;
  for (int64_t k = k0; k < k1; ++k) a[k + 1] = s += a[k + 1];
  sums[t + 1] = s;
#pragma omp barrier
#pragma omp single
  {
    sums[0] = a[0];
    for (int u = 0; u < nt; ++u) sums[u + 1] += sums[u];
  }
  const int32_t before = (int32_t)sums[t];
  for (int64_t k = k0; k < k1; ++k) a[k + 1] += before;
#pragma omp barrier
}

/* Below this many entries a prefix sum is left to one thread. */
#define PREFIX_PARALLEL 65536

/* prefix_sum_team on threads of its own. */
static void prefix_sum(int32_t *a, int64_t n, int threads) {
  if (threads <= 1 || n < PREFIX_PARALLEL) {
    for (int64_t k = 0; k < n; ++k) a[k + 1] += a[k];
    return;
  }
  int64_t sums[threads + 1];
#pragma omp parallel num_threads(threads)
  prefix_sum_team(a, n, sums, omp_get_thread_num(), omp_get_num_threads());
}

int bm_pairlist_gather(bm_pairlist *l, int n, int32_t **buf, int failed, int threads) {
  const int n_chunks = (n + BM_BUILD_CHUNK - 1) / BM_BUILD_CHUNK;
  int32_t *start = l->start; /* does not move: the owners are reserved */
  if (!failed) prefix_sum(start, n, threads);
  if (failed || bm_pairlist_reserve(l, n, start[n])) {
    for (int c = 0; c < n_chunks; ++c) free(buf[c]);
    free(buf);
    return -1;
  }
  l->n = start[n];
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int c = 0; c < n_chunks; ++c) {
    const int i0 = c * BM_BUILD_CHUNK, i1 = i0 + BM_BUILD_CHUNK < n ? i0 + BM_BUILD_CHUNK : n;
    memcpy(l->other + start[i0], buf[c], sizeof(int32_t) * (size_t)(start[i1] - start[i0]));
    free(buf[c]);
  }
  free(buf);
  return 0;
}

int bm_stream_reserve(bm_state_stream *st, int32_t n, int track) {
  if (n > st->cap || !st->cs || (track && !st->track)) {
    int32_t cap = n > st->cap ? n + n / 16 + 64 : st->cap;
    if (grow_array((void **)&st->cs, sizeof(bm_contact_state), (size_t)cap) ||
        grow_array((void **)&st->other, sizeof(int32_t), (size_t)cap))
      return -1;
    if (track && grow_array((void **)&st->track, sizeof(bm_contact_track), (size_t)cap)) return -1;
    st->cap = cap;
  }
  return 0;
}

static void free_streams(bm_pairlist *l) {
  for (int p = 0; p < l->n_parts; ++p) {
    free(l->cur[p].cs); free(l->cur[p].other); free(l->cur[p].track);
    free(l->next[p].cs); free(l->next[p].other); free(l->next[p].track);
  }
  free(l->cur); free(l->next); free(l->part); free(l->part_share); free(l->part_time);
  l->cur = l->next = NULL;
  l->part = NULL;
  l->part_share = l->part_time = NULL;
  l->n_parts = 0;
}

/* The estimated work of owner i (bm_pairlist_set_parts); old may be NULL. */
static inline double owner_work(const bm_pairlist *l, const bm_contact_set *old, int i) {
  return (double)BM_PART_COST_BEAD + (double)(l->start[i + 1] - l->start[i]) +
         (old ? (double)BM_PART_COST_CONTACT * (old->start[i + 1] - old->start[i]) : 0.0);
}

/* The shares after the measured times: a part's share is scaled by
 * sqrt(mean time / its time) (half the step to equal times, so that noise
 * and an estimate that is off near the boundary do not make it swing),
 * within BM_PART_SHARE_STEP, then all are scaled to sum to 1. */
static void update_shares(bm_pairlist *l) {
  const int np = l->n_parts;
  double mean = 0.0;
  for (int p = 0; p < np; ++p) mean += l->part_time[p] / np;
  int timed = mean > 0.0;
  for (int p = 0; p < np; ++p) timed = timed && l->part_time[p] > 0.0;
  if (timed) {
    double sum = 0.0;
    for (int p = 0; p < np; ++p) {
      double g = sqrt(mean / l->part_time[p]);
      if (g > BM_PART_SHARE_STEP) g = BM_PART_SHARE_STEP;
      if (g < 1.0 / BM_PART_SHARE_STEP) g = 1.0 / BM_PART_SHARE_STEP;
      l->part_share[p] *= g;
      sum += l->part_share[p];
    }
    for (int p = 0; p < np; ++p) l->part_share[p] /= sum;
  }
  for (int p = 0; p < np; ++p) l->part_time[p] = 0.0;
}

int bm_pairlist_set_parts(bm_pairlist *l, int n_parts, int block, int track,
                          const bm_contact_set *old) {
  if (n_parts < 1) n_parts = 1;
  if (block < 1) block = 1;
  if (n_parts != l->n_parts || !l->part) {
    for (int p = 0; p < l->n_parts; ++p)
      if (l->cur[p].n) return -1; /* states would be lost */
    free_streams(l);
    l->part = malloc(sizeof(int32_t) * ((size_t)n_parts + 1));
    l->cur = calloc((size_t)n_parts, sizeof *l->cur);
    l->next = calloc((size_t)n_parts, sizeof *l->next);
    l->part_share = malloc(sizeof(double) * (size_t)n_parts);
    l->part_time = calloc((size_t)n_parts, sizeof(double));
    if (!l->part || !l->cur || !l->next || !l->part_share || !l->part_time) {
      free(l->part); free(l->cur); free(l->next); free(l->part_share); free(l->part_time);
      l->part = NULL;
      l->cur = l->next = NULL;
      l->part_share = l->part_time = NULL;
      return -1;
    }
    l->n_parts = n_parts;
    for (int p = 0; p < n_parts; ++p) l->part_share[p] = 1.0 / n_parts;
  }
  update_shares(l);
  if (!track && l->track)
    for (int p = 0; p < n_parts; ++p) { /* the current tracks may still be carried */
      free(l->next[p].track);
      l->next[p].track = NULL;
    }
  l->track = track;
  /* Equal work, not equal owners: a bead in the dense bed bottom has more
   * contacts than one in the spray above. The estimate: a pair costs a
   * distance test, a contact (one still in old) a force evaluation. */
  const int n = l->n_owner;
  if (!(old && old->n_owner == n && old->start)) old = NULL;
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += owner_work(l, old, i);
  l->part[0] = 0;
  double sum = 0.0, below = l->part_share[0]; /* the shares of the parts before p */
  int p = 1;
  for (int i0 = 0; i0 < n && p < n_parts; i0 += block) {
    const int i1 = i0 + block < n ? i0 + block : n;
    for (int i = i0; i < i1; ++i) sum += owner_work(l, old, i);
    while (p < n_parts && sum >= total * below) {
      l->part[p++] = i1;
      if (p < n_parts) below += l->part_share[p - 1];
    }
  }
  while (p < n_parts) l->part[p++] = n;
  l->part[n_parts] = n;
  return 0;
}

int bm_pairlist_resplit(bm_pairlist *l, int n_parts, int block) {
  if (n_parts < 1) n_parts = 1;
  if (n_parts == l->n_parts || !l->part) return 0;
  const int n = l->n_owner, track = l->track;
  /* the contacts of each owner (the streams' concatenation is in pair order) */
  bm_contact_set counts = {.n_owner = n, .start = malloc(sizeof(int32_t) * ((size_t)n + 1))};
  int32_t total = 0;
  for (int p = 0; p < l->n_parts; ++p) total += l->cur[p].n;
  bm_state_stream all = {0};
  if (!counts.start || bm_stream_reserve(&all, total, track)) goto lost;
  counts.start[0] = 0;
  for (int i = 0; i < n; ++i) {
    int32_t c = 0;
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) c += l->touching[p];
    counts.start[i + 1] = counts.start[i] + c;
  }
  if (counts.start[n] != total) goto lost; /* cannot be: the streams hold the touching pairs */
  for (int p = 0, at = 0; p < l->n_parts; ++p) {
    const bm_state_stream *st = &l->cur[p];
    if (st->n == 0) continue; /* a stream never filled has no arrays */
    memcpy(all.other + at, st->other, sizeof(int32_t) * (size_t)st->n);
    memcpy(all.cs + at, st->cs, sizeof(bm_contact_state) * (size_t)st->n);
    if (track) memcpy(all.track + at, st->track, sizeof(bm_contact_track) * (size_t)st->n);
    at += st->n;
    l->cur[p].n = 0;
  }
  if (bm_pairlist_set_parts(l, n_parts, block, track, &counts)) goto lost;
  for (int p = 0; p < n_parts; ++p) {
    bm_state_stream *st = &l->cur[p];
    const int32_t a = counts.start[l->part[p]], m = counts.start[l->part[p + 1]] - a;
    if (bm_stream_reserve(st, m, track)) goto lost;
    memcpy(st->other, all.other + a, sizeof(int32_t) * (size_t)m);
    memcpy(st->cs, all.cs + a, sizeof(bm_contact_state) * (size_t)m);
    if (track) memcpy(st->track, all.track + a, sizeof(bm_contact_track) * (size_t)m);
    st->n = m;
  }
  free(counts.start);
  free(all.other); free(all.cs); free(all.track);
  return 0;
lost:
  free(counts.start);
  free(all.other); free(all.cs); free(all.track);
  l->state_lost = 1;
  return -1;
}

void bm_pairlist_swap_streams(bm_pairlist *l) {
  for (int p = 0; p < l->n_parts; ++p) {
    bm_state_stream t = l->cur[p];
    l->cur[p] = l->next[p];
    l->next[p] = t;
  }
}

void bm_pairlist_free(bm_pairlist *l) {
  free_streams(l);
  free(l->start); free(l->other); free(l->touching); free(l->owner);
  memset(l, 0, sizeof *l);
}

int bm_contact_set_reserve(bm_contact_set *c, int n_owner, int32_t n, int states, int track) {
  if (n_owner > c->owner_cap || !c->start) {
    int cap = n_owner > c->owner_cap ? n_owner : c->owner_cap;
    if (grow_array((void **)&c->start, sizeof(int32_t), (size_t)cap + 1)) return -1;
    c->owner_cap = cap;
  }
  c->n_owner = n_owner;
  const int need_states = states && !c->cs, need_track = states && track && !c->track,
            need_src = !states && !c->src;
  if (n > c->cap || !c->other || need_states || need_track || need_src) {
    int32_t cap = n > c->cap ? n + n / 8 + 64 : c->cap;
    if (grow_array((void **)&c->other, sizeof(int32_t), (size_t)cap)) return -1;
    if (states) {
      if (grow_array((void **)&c->cs, sizeof(bm_contact_state), (size_t)cap)) return -1;
      if (track && grow_array((void **)&c->track, sizeof(bm_contact_track), (size_t)cap)) return -1;
    } else if (grow_array((void **)&c->src, sizeof(int32_t), (size_t)cap)) {
      return -1;
    }
    c->cap = cap;
  }
  if (!states) {
    free(c->cs); free(c->track);
    c->cs = NULL;
    c->track = NULL;
  } else {
    free(c->src);
    c->src = NULL;
    if (!track) { free(c->track); c->track = NULL; }
  }
  return 0;
}

void bm_contact_set_free(bm_contact_set *c) {
  free(c->start); free(c->other); free(c->src); free(c->cs); free(c->track);
  memset(c, 0, sizeof *c);
}

void bm_cells_free(bm_cells *c) {
  free(c->cell_start); free(c->cell_beads); free(c->cell_x); free(c->cell_y); free(c->cell_z); free(c->cell_r); free(c->bead_cell); free(c->counts);
  memset(c, 0, sizeof *c);
}

/* The cell along one axis of coordinate x: clamped to the grid, and 0 for
 * a coordinate that is not finite. */
static inline int cell_coord(double x, double lo, double inv, int dim) {
  const double q = (x - lo) * inv;
  if (!(q >= 0.0)) return 0;
  return q >= (double)(dim - 1) ? dim - 1 : (int)q;
}

/* Grid over the beads' bounding box with cells no smaller than the cutoff;
 * cells grow when beads spread far, so memory stays O(N). */
int bm_cells_build(const bm_beads *b, double cutoff, bm_cells *c, int threads) {
  const int n = b->n;
  if (threads < 1) threads = 1;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  if (n == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0.0;
  double lo0 = lo[0], lo1 = lo[1], lo2 = lo[2], hi0 = hi[0], hi1 = hi[1], hi2 = hi[2];
  /* a broken bead (not finite) is left out: the step that follows stops the run */
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : lo0, lo1, lo2) \
    reduction(max : hi0, hi1, hi2)
  for (int i = 0; i < n; ++i) {
    const double *x = &b->x[3 * i];
    if (isfinite(x[0])) lo0 = fmin(lo0, x[0]), hi0 = fmax(hi0, x[0]);
    if (isfinite(x[1])) lo1 = fmin(lo1, x[1]), hi1 = fmax(hi1, x[1]);
    if (isfinite(x[2])) lo2 = fmin(lo2, x[2]), hi2 = fmax(hi2, x[2]);
  }
  lo[0] = lo0, lo[1] = lo1, lo[2] = lo2, hi[0] = hi0, hi[1] = hi1, hi[2] = hi2;
  for (int k = 0; k < 3; ++k)
    if (lo[k] > hi[k]) lo[k] = hi[k] = 0.0; /* no finite coordinate */
  /* a cutoff of 0 or NaN (no caller passes one) would keep the loop below
   * going forever: the smallest size instead, which the loop then grows */
  double size = cutoff > 0.0 ? cutoff : DBL_MIN;
  const int64_t limit = 4 * (int64_t)n + 1024;
  /* The counts in double until they fit (the same counts and the same size
   * as integers would give, where those do not overflow): a bead far away (a
   * coordinate of 1e12 m) makes (hi - lo) / size overflow an int, and its
   * cast is undefined. An extent beyond the largest double (beads at
   * -1e308 and 1e308) counts as the largest: the size then grows to
   * infinity and every bead shares one cell. */
  double ext[3];
  for (int k = 0; k < 3; ++k) ext[k] = fmin(hi[k] - lo[k], DBL_MAX);
  for (;;) {
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) cells *= floor(ext[k] / size) + 1.0;
    if (cells <= (double)limit) break;
    size *= 1.05 * cbrt(cells / (double)limit);
  }
  int64_t total = 1;
  for (int k = 0; k < 3; ++k) {
    c->dim[k] = (int)(floor(ext[k] / size) + 1.0);
    total *= c->dim[k];
  }
  c->size = size;
  for (int k = 0; k < 3; ++k) c->lo[k] = lo[k];
  c->n_cells = total;
  if (total + 1 > c->cap_cells) {
    if (grow_array((void **)&c->cell_start, sizeof(int32_t), (size_t)total + 1)) return -1;
    c->cap_cells = total + 1;
  }
  if (n > c->n_beads_cap) {
    if (grow_array((void **)&c->cell_beads, sizeof(int32_t), (size_t)n) ||
        grow_array((void **)&c->cell_x, sizeof(double), (size_t)n) ||
        grow_array((void **)&c->cell_y, sizeof(double), (size_t)n) ||
        grow_array((void **)&c->cell_z, sizeof(double), (size_t)n) ||
        grow_array((void **)&c->cell_r, sizeof(double), (size_t)n) ||
        grow_array((void **)&c->bead_cell, sizeof(int32_t), (size_t)n))
      return -1;
    c->n_beads_cap = n;
  }
  if (threads * total > c->counts_cap) {
    if (grow_array((void **)&c->counts, sizeof(int32_t), (size_t)(threads * total))) return -1;
    c->counts_cap = threads * total;
  }
  const double inv = 1.0 / size;
  /* A counting sort, stable: thread t counts the beads of its range
   * [t n / T, (t + 1) n / T) per cell; a cell's beads of range t then follow
   * those of the ranges before it, each range's in ascending order: the
   * order one thread gives. */
  int32_t *restrict cs = c->cell_start, *restrict cb = c->cell_beads, *restrict bc = c->bead_cell;
  int32_t *restrict counts = c->counts;
  const int dx = c->dim[0], dy = c->dim[1], dz = c->dim[2];
  int64_t sums[threads + 1]; /* prefix_sum_team's */
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    /* ranges by the threads asked for: the counts hold that many */
    for (int r = t; r < threads; r += nt) {
      int32_t *mine = counts + (int64_t)r * total;
      memset(mine, 0, sizeof(int32_t) * (size_t)total);
      const int i0 = (int)((int64_t)n * r / threads), i1 = (int)((int64_t)n * (r + 1) / threads);
      for (int i = i0; i < i1; ++i) {
        const int ix = cell_coord(b->x[3 * i], lo[0], inv, dx), iy = cell_coord(b->x[3 * i + 1], lo[1], inv, dy),
                  iz = cell_coord(b->x[3 * i + 2], lo[2], inv, dz);
        const int32_t cell = (int32_t)((iz * (int64_t)dy + iy) * dx + ix);
        bc[i] = cell;
        mine[cell]++;
      }
    }
#pragma omp barrier
    /* each cell's total, and each range's first place in it (relative) */
#pragma omp for schedule(static)
    for (int64_t k = 0; k < total; ++k) {
      int32_t sum = 0;
      for (int r = 0; r < threads; ++r) {
        const int32_t m = counts[(int64_t)r * total + k];
        counts[(int64_t)r * total + k] = sum;
        sum += m;
      }
      cs[k + 1] = sum;
    }
#pragma omp single
    cs[0] = 0;
    prefix_sum_team(cs, total, sums, t, nt);
    for (int r = t; r < threads; r += nt) {
      int32_t *mine = counts + (int64_t)r * total;
      const int i0 = (int)((int64_t)n * r / threads), i1 = (int)((int64_t)n * (r + 1) / threads);
      for (int i = i0; i < i1; ++i) cb[cs[bc[i]] + mine[bc[i]]++] = i;
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (int q = 0; q < n; ++q) {
      const int i = cb[q];
      c->cell_x[q] = b->x[3 * i];
      c->cell_y[q] = b->x[3 * i + 1];
      c->cell_z[q] = b->x[3 * i + 2];
      c->cell_r[q] = b->radius[i];
    }
  }
  return 0;
}

/* The runs of cell_beads around a bead: the 3 cells along x of each of the
 * up to 9 rows (y, z) around its cell are one run each. */
typedef struct bead_rows {
  int n;
  int32_t q0[9], q1[9];
  int32_t total; /* the beads in them: a bound on the bead's partners */
} bead_rows;

static void rows_around(const bm_cells *c, int i, bead_rows *rw) {
  const int32_t cell = c->bead_cell[i];
  const int ix = (int)(cell % c->dim[0]), iy = (int)((cell / c->dim[0]) % c->dim[1]),
            iz = (int)(cell / ((int64_t)c->dim[0] * c->dim[1]));
  const int x0 = ix > 0 ? ix - 1 : 0, x1 = ix + 1 < c->dim[0] ? ix + 1 : c->dim[0] - 1;
  rw->n = 0;
  rw->total = 0;
  for (int z = iz - 1; z <= iz + 1; ++z) {
    if (z < 0 || z >= c->dim[2]) continue;
    for (int y = iy - 1; y <= iy + 1; ++y) {
      if (y < 0 || y >= c->dim[1]) continue;
      const int64_t row = ((int64_t)z * c->dim[1] + y) * c->dim[0];
      const int32_t q0 = c->cell_start[row + x0], q1 = c->cell_start[row + x1 + 1];
      rw->q0[rw->n] = q0;
      rw->q1[rw->n++] = q1;
      rw->total += q1 - q0;
    }
  }
}

/* A scan of a bead's runs (scan_rows and its vector variant). */
typedef int32_t scan_fn(const bm_cells *c, const bead_rows *rw, const double xi[3], double ri, double skin,
                        int i, int32_t *restrict out);

/* The partners j > i of bead i within cutoff r_i + r_j + skin among the runs
 * rw, into out (room for rw->total + BM_SCAN_SLACK), unsorted; branch-free.
 * The test's arithmetic is the same in every variant: the same pairs. */
static int32_t scan_rows(const bm_cells *c, const bead_rows *rw, const double xi[3], double ri,
                         double skin, int i, int32_t *restrict out) {
  const int32_t *restrict cell_beads = c->cell_beads;
  const double *restrict cx = c->cell_x, *restrict cy = c->cell_y, *restrict cz = c->cell_z,
               *restrict cr = c->cell_r;
  int32_t found = 0;
  for (int k = 0; k < rw->n; ++k)
    for (int32_t q = rw->q0[k]; q < rw->q1[k]; ++q) {
      const int32_t j = cell_beads[q];
      const double d0 = cx[q] - xi[0], d1 = cy[q] - xi[1], d2 = cz[q] - xi[2];
      const double cut = ri + cr[q] + skin;
      out[found] = j;
      found += (j > i) & (d0 * d0 + d1 * d1 + d2 * d2 < cut * cut);
    }
  return found;
}

#if BM_SCAN_AVX512
/* scan_rows eight entries at a time: the same sums in the same order (no
 * fused multiply-add), the hits packed with a compress; each store writes
 * eight entries, hence the slack. */
__attribute__((target("avx512f,avx512vl"))) static int32_t
scan_rows_vector(const bm_cells *c, const bead_rows *rw, const double xi[3], double ri, double skin,
                 int i, int32_t *restrict out) {
  const __m512d x0 = _mm512_set1_pd(xi[0]), x1 = _mm512_set1_pd(xi[1]), x2 = _mm512_set1_pd(xi[2]);
  const __m512d vri = _mm512_set1_pd(ri), vskin = _mm512_set1_pd(skin);
  const __m256i vi = _mm256_set1_epi32(i);
  int32_t found = 0;
  for (int k = 0; k < rw->n; ++k)
    for (int32_t q = rw->q0[k]; q < rw->q1[k]; q += 8) {
      const int32_t left = rw->q1[k] - q;
      const __mmask8 lanes = left >= 8 ? (__mmask8)0xFF : (__mmask8)((1u << left) - 1u);
      const __m512d d0 = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c->cell_x + q), x0);
      const __m512d d1 = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c->cell_y + q), x1);
      const __m512d d2 = _mm512_sub_pd(_mm512_maskz_loadu_pd(lanes, c->cell_z + q), x2);
      const __m512d cut = _mm512_add_pd(_mm512_add_pd(vri, _mm512_maskz_loadu_pd(lanes, c->cell_r + q)), vskin);
      const __m512d dd = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)),
                                       _mm512_mul_pd(d2, d2));
      const __m256i j = _mm256_maskz_loadu_epi32(lanes, c->cell_beads + q);
      const __mmask8 hit = _mm512_mask_cmp_pd_mask(lanes, dd, _mm512_mul_pd(cut, cut), _CMP_LT_OQ) &
                           _mm256_cmpgt_epi32_mask(j, vi);
      _mm256_storeu_si256((__m256i *)(out + found), _mm256_maskz_compress_epi32(hit, j));
      found += __builtin_popcount(hit);
    }
  return found;
}

#else
#define scan_rows_vector scan_rows /* never chosen: bm_neighbor_scan_vector is 0 */
#endif

static int scan_scalar_only = 0; /* bm_neighbor_scan_scalar */

int bm_neighbor_scan_scalar(int scalar_only) {
  scan_scalar_only = scalar_only;
  return bm_neighbor_scan_vector();
}

int bm_neighbor_scan_vector(void) {
#if BM_SCAN_AVX512
  if (scan_scalar_only) return 0;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
  return 0;
#endif
}

static void sort_segment(int32_t *a, int32_t n) {
  for (int32_t k = 1; k < n; ++k) {
    int32_t v = a[k], m = k - 1;
    while (m >= 0 && a[m] > v) { a[m + 1] = a[m]; --m; }
    a[m + 1] = v;
  }
}

/* The state of contact k of set (turned when its owner and partner were
 * swapped), and its track when track. base: where each of from's current
 * streams starts in their concatenation. */
static void set_state(const bm_contact_set *set, const int32_t *base, int32_t k, int track,
                      bm_contact_state *dst, bm_contact_track *dtr) {
  if (set->cs) {
    *dst = set->cs[k];
    if (track) {
      if (set->track) *dtr = set->track[k];
      else memset(dtr, 0, sizeof *dtr);
    }
    return;
  }
  int32_t g = set->src[k];
  const int turned = g < 0;
  if (turned) g = ~g;
  int p = 0;
  while (g >= base[p + 1]) ++p;
  const bm_state_stream *st = &set->from->cur[p];
  const bm_contact_state *c = &st->cs[g - base[p]];
  *dst = *c;
  if (turned)
    for (int m = 0; m < 3; ++m) {
      dst->shear[m] = -c->shear[m];
      dst->fj[m] = -c->fj[m];
      dst->ti[m] = c->tj[m];
      dst->tj[m] = c->ti[m];
    }
  if (track) {
    if (st->track) *dtr = st->track[g - base[p]];
    else memset(dtr, 0, sizeof *dtr);
  }
}

int64_t bm_pairlist_carry(const bm_contact_set *old, bm_pairlist *out, int threads) {
  const int use = old && old->n_owner == out->n_owner && old->n > 0;
  const bm_pairlist *from = use && !old->cs ? old->from : NULL;
  int32_t *base = NULL;
  if (from) { /* where each of the source streams starts */
    base = malloc(sizeof(int32_t) * ((size_t)from->n_parts + 1));
    if (!base) return -1;
    base[0] = 0;
    for (int p = 0; p < from->n_parts; ++p) base[p + 1] = base[p] + from->cur[p].n;
  }
  if (out->n) memset(out->touching, 0, (size_t)out->n);
  const int track = out->track;
  int64_t carried = 0;
  int failed = 0;
  /* each part fills its own next stream, in pair order; then they become current */
#pragma omp parallel for schedule(static, 1) num_threads(threads) reduction(+ : carried) reduction(| : failed)
  for (int part = 0; part < out->n_parts; ++part) {
    bm_state_stream *st = &out->next[part];
    st->n = 0;
    if (!use) continue;
    const int i0 = out->part[part], i1 = out->part[part + 1];
    if (bm_stream_reserve(st, old->start[i1] - old->start[i0], track)) {
      failed = 1;
      continue;
    }
    int32_t w = 0;
    /* restrict: the stores below touch none of the lists read */
    const int32_t *restrict o_start = old->start, *restrict o_other = old->other;
    const int32_t *restrict n_start = out->start, *restrict n_other = out->other;
    uint8_t *restrict touching = out->touching;
    int32_t *restrict partner = st->other;
    for (int i = i0; i < i1; ++i) {
      int32_t p = o_start[i];
      const int32_t pe = o_start[i + 1], qe = n_start[i + 1];
      for (int32_t q = n_start[i]; q < qe && p < pe; ++q) {
        while (p < pe && o_other[p] < n_other[q]) ++p;
        if (p < pe && o_other[p] == n_other[q]) {
          touching[q] = 1;
          partner[w] = o_other[p];
          set_state(old, base, p, track, &st->cs[w], track ? &st->track[w] : NULL);
          ++w;
        }
      }
    }
    st->n = w;
    carried += w;
  }
  free(base);
  bm_pairlist_swap_streams(out);
  if (!track)
    for (int p = 0; p < out->n_parts; ++p) { free(out->cur[p].track); out->cur[p].track = NULL; }
  return failed ? -1 : carried;
}

int bm_neighbor_build_beads(const bm_beads *b, double skin, bm_cells *cells,
                            const bm_contact_set *old, bm_pairlist *out, int track, int threads) {
  int n = b->n;
  const double rmax = bm_beads_largest_radius(b, threads);
  if (bm_cells_build(b, 2.0 * rmax + skin, cells, threads)) return -1;
  if (bm_pairlist_reserve(out, n, 0)) return -1;
  int32_t *start = out->start;
  start[0] = 0;
  /* one scan, in chunks (bm_pairlist_gather) */
  const int n_chunks = (n + BM_BUILD_CHUNK - 1) / BM_BUILD_CHUNK;
  int32_t **buf = calloc((size_t)(n_chunks > 0 ? n_chunks : 1), sizeof *buf);
  if (!buf) return -1;
  int failed = 0;
  scan_fn *const scan = bm_neighbor_scan_vector() ? scan_rows_vector : scan_rows;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) reduction(| : failed)
  for (int c = 0; c < n_chunks; ++c) {
    const int i0 = c * BM_BUILD_CHUNK, i1 = i0 + BM_BUILD_CHUNK < n ? i0 + BM_BUILD_CHUNK : n;
    int32_t cap = 8 * (i1 - i0), used = 0; /* grown on demand */
    int32_t *mine = malloc(sizeof(int32_t) * (size_t)cap);
    for (int i = i0; i < i1 && mine; ++i) {
      /* a bead's partners are among the beads of the 27 cells around it */
      bead_rows rw;
      rows_around(cells, i, &rw);
      mine = bm_chunk_room(mine, &cap, used, rw.total + BM_SCAN_SLACK);
      if (!mine) break;
      const int32_t got = scan(cells, &rw, &b->x[3 * i], b->radius[i], skin, i, mine + used);
      sort_segment(mine + used, got);
      start[i + 1] = got;
      used += got;
    }
    buf[c] = mine;
    if (!mine) failed = 1;
  }
  if (bm_pairlist_gather(out, n, buf, failed, threads)) return -1;
  int32_t *restrict owner = out->owner;
  const int32_t *restrict st = out->start;
  /* each pair's owner, and in the same pass (not a serial one) whether all
   * beads have one radius and one mass: their least equals their largest */
  double r_lo = HUGE_VAL, r_hi = -HUGE_VAL, m_lo = HUGE_VAL, m_hi = -HUGE_VAL;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min : r_lo, m_lo) reduction(max : r_hi, m_hi)
  for (int i = 0; i < n; ++i) {
    for (int32_t p = st[i]; p < st[i + 1]; ++p) owner[p] = i;
    const double r = b->radius[i], m = b->inv_mass[i];
    r_lo = r < r_lo ? r : r_lo;
    r_hi = r > r_hi ? r : r_hi;
    m_lo = m < m_lo ? m : m_lo;
    m_hi = m > m_hi ? m : m_hi;
  }
  out->radius_all = n > 0 && r_lo == r_hi ? r_lo : 0.0;
  out->inv_mass_all = n > 0 && m_lo == m_hi ? m_lo : 0.0;
  if (bm_pairlist_set_parts(out, threads, 1, track, old)) return -1;
  return bm_pairlist_carry(old, out, threads) < 0 ? -1 : 0;
}

int bm_contact_set_remap(const bm_contact_set *old, const int32_t *new_index, int bead_partners,
                         bm_contact_set *out, int threads) {
  const int n = old->n_owner;
  if (old->cs || bm_contact_set_reserve(out, n, old->n, 0, 0)) return -1;
  out->from = old->from;
  int32_t *start = out->start;
  memset(start, 0, sizeof(int32_t) * ((size_t)n + 1));
  const int32_t *restrict o_start = old->start, *restrict o_other = old->other, *restrict o_src = old->src;
  /* new owner of each contact: the lower of the two new indices */
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i)
    for (int32_t p = o_start[i]; p < o_start[i + 1]; ++p) {
      int32_t a = new_index[i];
      if (bead_partners && new_index[o_other[p]] < a) a = new_index[o_other[p]];
#pragma omp atomic
      start[a + 1]++;
    }
  prefix_sum(start, n, threads);
  out->n = old->n;
  int32_t *fill = malloc(sizeof(int32_t) * ((size_t)n + 1));
  if (!fill) return -1;
  memcpy(fill, start, sizeof(int32_t) * ((size_t)n + 1));
  /* Each contact to a place of its new owner's, taken in any order: the
   * partners are sorted below, and an owner's are distinct, so the set comes
   * out the same for any number of threads. */
  int32_t *restrict o_out = out->other, *restrict s_out = out->src;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i)
    for (int32_t p = o_start[i]; p < o_start[i + 1]; ++p) {
      int32_t a = new_index[i], b = bead_partners ? new_index[o_other[p]] : o_other[p];
      int32_t src = o_src[p];
      if (bead_partners && b < a) {
        /* the state is the owner's relative to its partner: swapping them turns it */
        int32_t t = a; a = b; b = t;
        src = ~src;
      }
      int32_t q;
#pragma omp atomic capture
      q = fill[a]++;
      o_out[q] = b;
      s_out[q] = src;
    }
  free(fill);
  /* partners ascending within each owner, as bm_pairlist_carry needs */
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i)
    for (int32_t q = start[i] + 1; q < start[i + 1]; ++q)
      for (int32_t m = q; m > start[i] && o_out[m - 1] > o_out[m]; --m) {
        int32_t to = o_out[m]; o_out[m] = o_out[m - 1]; o_out[m - 1] = to;
        int32_t ts = s_out[m]; s_out[m] = s_out[m - 1]; s_out[m - 1] = ts;
      }
  return 0;
}

int bm_pairlist_compact(const bm_pairlist *l, bm_contact_set *out, int threads) {
  const int n = l->n_owner;
  int32_t total = 0;
  for (int part = 0; part < l->n_parts; ++part) total += l->cur[part].n;
  if (bm_contact_set_reserve(out, n, total, 0, 0)) return -1;
  out->n = total;
  out->from = l;
  int32_t *start = out->start;
  start[0] = 0;
  if (n == 0) return 0;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    int32_t c = 0;
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) c += l->touching[p];
    start[i + 1] = c;
  }
  prefix_sum(start, n, threads);
  /* the streams are in pair order: their concatenation is the set */
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int part = 0; part < l->n_parts; ++part) {
    const bm_state_stream *st = &l->cur[part];
    const int32_t at = start[l->part[part]];
    for (int32_t k = 0; k < st->n; ++k) {
      out->other[at + k] = st->other[k];
      out->src[at + k] = at + k;
    }
  }
  return 0;
}

int64_t bm_neighbor_brute_force(const bm_beads *b, double extra, int32_t **pairs) {
  int64_t count = 0, cap = 1024;
  int32_t *p = malloc(sizeof(int32_t) * 2 * (size_t)cap);
  if (!p) return -1;
  for (int i = 0; i < b->n; ++i)
    for (int j = i + 1; j < b->n; ++j) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        double d = b->x[3 * j + k] - b->x[3 * i + k];
        d2 += d * d;
      }
      double cut = b->radius[i] + b->radius[j] + extra;
      if (d2 < cut * cut) {
        if (count == cap) {
          cap *= 2;
          int32_t *q = realloc(p, sizeof(int32_t) * 2 * (size_t)cap);
          if (!q) { free(p); return -1; }
          p = q;
        }
        p[2 * count] = i;
        p[2 * count + 1] = j;
        ++count;
      }
    }
  *pairs = p;
  return count;
}
