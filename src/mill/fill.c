#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "mill/fill.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "beadmill/geometry.h"

#include "core/error.h"

/* The solid fractions a random fill cannot pass, of the box's volume.
 * Random sequential addition of equal spheres jams at 0.383 (Torquato, Uche
 * and Stillinger, Phys. Rev. E 74, 061308, 2006) in a box many beads wide;
 * this fill, with its 1000 attempts per bead, reached 0.34 of a box 20 x 20
 * x 30 beads (examples/box.yaml: 7,886 beads of 2 mm in 96 cm^3) and 0.33 of
 * one 10 beads wide: the walls lower it. In a box narrower than 10 beads the
 * walls can order the beads (a tube one bead wide holds a row, 0.39), so
 * there the bound is random close packing, 0.64, which no random fill
 * reaches. Known before a bead is placed, so refused at once. */
#define FILL_RSA_JAMMING 0.383
#define FILL_RCP 0.64
#define FILL_WIDE_BEADS 10.0

static bm_error_code check_fraction(const bm_beads *b, const bm_fill_def *fill, bm_error *err) {
  const double d = fill->diameter_m, pi = 3.14159265358979323846;
  double vol = 1.0, narrow = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const double side = fill->box_max_m[k] - fill->box_min_m[k];
    vol *= side;
    if (side < narrow) narrow = side;
  }
  /* beads already in the box (the list, larger size classes) fill it too */
  double solid = fill->count * pi / 6.0 * d * d * d;
  int before = 0;
  for (int i = 0; i < b->n; ++i) {
    int in = 1;
    for (int k = 0; k < 3; ++k)
      in &= b->x[3 * i + k] >= fill->box_min_m[k] && b->x[3 * i + k] <= fill->box_max_m[k];
    if (!in) continue;
    ++before;
    solid += 4.0 / 3.0 * pi * b->radius[i] * b->radius[i] * b->radius[i];
  }
  const double frac = solid / vol;
  const int wide = narrow >= FILL_WIDE_BEADS * d;
  const double limit = wide ? FILL_RSA_JAMMING : FILL_RCP;
  if (frac <= limit) return BM_OK;
  char also[64] = "";
  if (before) snprintf(also, sizeof also, " and the %d already there", before);
  return bm_error_set(err, BM_ERR_SETUP,
                      "beads.count: %d beads of %g mm%s are a solid fraction of %.3f of the box "
                      "(beads.box_min_m/box_max_m, %.4g cm^3), above %.3f, %s: lower beads.count "
                      "or enlarge the box",
                      fill->count, 1e3 * d, also, frac, 1e6 * vol, limit,
                      wide ? "where a random fill jams (random sequential addition; this fill "
                             "reaches about 0.34)"
                           : "random close packing (the box is under 10 beads wide)");
}

static bm_fill_progress_fn progress_fn;
static void *progress_user;
static double progress_every_s = 1.0;

void bm_fill_set_progress(bm_fill_progress_fn fn, void *user, double every_s) {
  progress_fn = fn;
  progress_user = user;
  progress_every_s = every_s > 0.0 ? every_s : 1.0;
}

static double wall_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

bm_error_code bm_fill_box(bm_beads *b, const bm_fill_def *fill, int material, double density,
                          const bm_wall *walls, int n_walls, bm_rng *rng, bm_error *err) {
  const double r = 0.5 * fill->diameter_m;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = fill->box_min_m[k] + r;
    hi[k] = fill->box_max_m[k] - r;
    if (!(hi[k] >= lo[k]))
      return bm_error_set(err, BM_ERR_SETUP,
                          "beads.box_min_m/box_max_m: the box is smaller than one bead of "
                          "%g mm along axis %c", 1e3 * fill->diameter_m, "xyz"[k]);
  }
  if (fill->count > BM_FILL_MAX_BEADS)
    return bm_error_set(err, BM_ERR_SETUP, "beads.count: more than %d beads of %g mm, the most a fill places",
                        BM_FILL_MAX_BEADS, 1e3 * fill->diameter_m);
  if (check_fraction(b, fill, err)) return BM_ERR_SETUP;
  double rmax = r;
  for (int i = 0; i < b->n; ++i)
    if (b->radius[i] > rmax) rmax = b->radius[i];
  const double cell = r + rmax;
  int dim[3];
  int64_t total = 1;
  for (int k = 0; k < 3; ++k) {
    dim[k] = (int)floor((hi[k] - lo[k]) / cell) + 3;
    total *= dim[k];
  }
  if (total > 64 * (int64_t)(fill->count + b->n) + 4096)
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads.box_min_m/box_max_m: the fill box is too large for %d beads",
                        fill->count);
  if (bm_beads_reserve(b, b->n + fill->count))
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory placing %d beads", fill->count);
  int32_t *head = malloc(sizeof(int32_t) * (size_t)total);
  int32_t *next = malloc(sizeof(int32_t) * (size_t)(b->n + fill->count));
  if (!head || !next) {
    free(head);
    free(next);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory placing %d beads", fill->count);
  }
  for (int64_t c = 0; c < total; ++c) head[c] = -1;
  /* grid index of a point; cell 0 along each axis starts one cell below lo */
#define CELL_OF(x, k) ((int)floor(((x) - lo[k]) / cell) + 1)
  for (int i = 0; i < b->n; ++i) {
    int c[3], inside = 1;
    for (int k = 0; k < 3; ++k) {
      c[k] = CELL_OF(b->x[3 * i + k], k);
      if (c[k] < 0 || c[k] >= dim[k]) inside = 0;
    }
    next[i] = -1;
    if (!inside) continue;
    int64_t id = ((int64_t)c[2] * dim[1] + c[1]) * dim[0] + c[0];
    next[i] = head[id];
    head[id] = i;
  }
  const int64_t max_attempts = 1000 * (int64_t)fill->count + 100000;
  int placed = 0, stalled = 0;
  int64_t attempts = 0;
  /* A fill that cannot finish stops early. The chance that an attempt
   * places a bead only falls as beads are placed (the room left shrinks), so
   * at most p * R more fit in the R attempts left, p the chance now; the
   * rate over the last window overestimates p, and with four standard
   * deviations added it is an upper bound but by chance. When even that
   * cannot place the rest, the fill would end as it does at max_attempts,
   * but after all of them (minutes for 100,000 beads); one that can finish
   * draws the same numbers as before. */
  enum { WINDOW = 20000 };
  int placed_at_window = 0;
  double next_progress = progress_fn ? wall_s() + progress_every_s : 0.0;
  while (placed < fill->count && attempts < max_attempts) {
    if (attempts > 0 && attempts % WINDOW == 0) {
      if (progress_fn && wall_s() >= next_progress) {
        progress_fn(placed, fill->count, (long long)attempts, (long long)max_attempts, progress_user);
        next_progress = wall_s() + progress_every_s;
      }
      const double acc = placed - placed_at_window;
      const double p_up = (acc + 4.0 * sqrt(acc) + 4.0) / WINDOW;
      if (placed + p_up * (double)(max_attempts - attempts) < fill->count) {
        stalled = 1;
        break;
      }
      placed_at_window = placed;
    }
    ++attempts;
    double x[3];
    for (int k = 0; k < 3; ++k) x[k] = lo[k] + (hi[k] - lo[k]) * bm_rng_uniform(rng);
    int ok = 1;
    for (int w = 0; w < n_walls && ok; ++w) ok = bm_wall_point_clear(&walls[w], x, r);
    int c[3];
    for (int k = 0; k < 3; ++k) c[k] = CELL_OF(x[k], k);
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          int64_t id = ((int64_t)(c[2] + dz) * dim[1] + (c[1] + dy)) * dim[0] + (c[0] + dx);
          for (int j = head[id]; j >= 0 && ok; j = next[j]) {
            double d2 = 0.0;
            for (int k = 0; k < 3; ++k) {
              double d = b->x[3 * j + k] - x[k];
              d2 += d * d;
            }
            double rs = r + b->radius[j];
            if (d2 < rs * rs) ok = 0;
          }
        }
    if (!ok) continue;
    double v[3] = {0, 0, 0}, w0[3] = {0, 0, 0};
    if (fill->speed_m_s > 0.0) {
      bm_rng_unit_vector(rng, v);
      for (int k = 0; k < 3; ++k) v[k] *= fill->speed_m_s;
    }
    int i = bm_beads_add(b, x, v, w0, r, density, material);
    int64_t id = ((int64_t)c[2] * dim[1] + c[1]) * dim[0] + c[0];
    next[i] = head[id];
    head[id] = i;
    ++placed;
  }
#undef CELL_OF
  free(head);
  free(next);
  if (placed < fill->count) {
    double vol = 1.0;
    for (int k = 0; k < 3; ++k) vol *= fill->box_max_m[k] - fill->box_min_m[k];
    double frac = fill->count * (4.0 / 3.0) * 3.14159265358979 * r * r * r / vol;
    char why[160];
    if (stalled)
      snprintf(why, sizeof why, " (stopped after %lld attempts: at their last rate the other %d "
               "cannot be placed in the %lld allowed)", (long long)attempts, fill->count - placed,
               (long long)max_attempts);
    else
      snprintf(why, sizeof why, " (in %lld attempts)", (long long)attempts);
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads.count: placed only %d of %d beads of %g mm in the box%s (solid "
                        "fraction asked %.3f; a random fill jams near 0.38, this one reaches "
                        "about 0.34, less where walls take room): enlarge "
                        "beads.box_min_m/box_max_m or lower beads.count",
                        placed, fill->count, 1e3 * fill->diameter_m, why, frac);
  }
  return BM_OK;
}

static double sphere_volume(double d) { return 3.14159265358979323846 / 6.0 * d * d * d; }

/* A count from a volume, as an int: at most BM_FILL_MAX_BEADS + 1 (a bulk
 * volume of tiny beads gives more than an int holds; the fills refuse it). */
static int count_of(double n) {
  if (!(n > 0.0)) return 0;
  if (n > BM_FILL_MAX_BEADS) return BM_FILL_MAX_BEADS + 1;
  return (int)floor(n + 0.5);
}

int bm_fill_classes(const bm_fill_def *fill, double diameter[BM_MAX_SIZES], int count[BM_MAX_SIZES]) {
  if (fill->n_sizes <= 0) {
    diameter[0] = fill->diameter_m;
    count[0] = fill->count > 0 ? fill->count
               : fill->bulk_volume_m3 > 0.0 && fill->diameter_m > 0.0
                   ? count_of(fill->bulk_volume_m3 * fill->packing_fraction / sphere_volume(fill->diameter_m))
                   : 0;
    return 1;
  }
  /* volume shares f_k: by number, n_k ~ f_k / V_k */
  double fsum = 0.0, nsum = 0.0;
  for (int k = 0; k < fill->n_sizes; ++k) fsum += fill->sizes[k].fraction;
  for (int k = 0; k < fill->n_sizes; ++k)
    nsum += fill->sizes[k].fraction / fsum / sphere_volume(fill->sizes[k].diameter_m);
  for (int k = 0; k < fill->n_sizes; ++k) {
    const double d = fill->sizes[k].diameter_m, share = fill->sizes[k].fraction / fsum;
    diameter[k] = d;
    count[k] = fill->count > 0 ? count_of(fill->count * (share / sphere_volume(d)) / nsum)
                               : count_of(fill->bulk_volume_m3 * fill->packing_fraction * share / sphere_volume(d));
  }
  return fill->n_sizes;
}

int bm_fill_count(const bm_fill_def *fill) {
  double d[BM_MAX_SIZES];
  int c[BM_MAX_SIZES], total = 0;
  const int n = bm_fill_classes(fill, d, c);
  for (int k = 0; k < n; ++k) total += c[k];
  return total;
}

typedef struct site {
  double x[3];
  double height; /* along -gravity */
  int64_t order; /* generation order: the tie-break */
} site;

static int site_order(const void *pa, const void *pb) {
  const site *a = pa, *b = pb;
  if (a->height != b->height) return a->height < b->height ? -1 : 1;
  return a->order < b->order ? -1 : (a->order > b->order);
}

bm_error_code bm_fill_mill(bm_beads *b, const bm_fill_def *fill, int material, double density,
                           const bm_wall *walls, int n_walls, const bm_frame *frame,
                           const bm_mill_def *mill, const double gravity[3], bm_rng *rng,
                           bm_error *err) {
  double cd[BM_MAX_SIZES];
  int cc[BM_MAX_SIZES], count = 0;
  const int n_classes = bm_fill_classes(fill, cd, cc);
  double d = 0.0; /* the lattice is for the largest bead */
  for (int k = 0; k < n_classes; ++k) {
    count += cc[k];
    if (cd[k] > d) d = cd[k];
  }
  if (count <= 0) return BM_OK;
  if (count > BM_FILL_MAX_BEADS)
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads.bulk_volume_cm3/beads.count: more than %d beads of %g mm, the most a "
                        "fill places", BM_FILL_MAX_BEADS, 1e3 * d);
  const double r = 0.5 * d;
  /* nearly touching: a dense start leaves little to fall, so settling is short */
  const double nn = 1.02 * d, cube = nn * sqrt(2.0), jitter = 0.25 * (nn - d), clear = r + 0.02 * d;
  const double rc = 0.5 * mill->chamber_diameter_m, len = mill->chamber_length_m;
  const double basis[4][3] = {{0, 0, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}, {0.5, 0.5, 0}};
  /* the lattice's size, before it is an int: beads far smaller than the
   * chamber would give more sites than memory holds */
  if (!(len / cube < 1e5 && 2.0 * rc / cube < 1e5 && (len / cube) * (2.0 * rc / cube) * (2.0 * rc / cube) < 1e9))
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads.diameter_mm: beads of %g mm are too small for the filling lattice of "
                        "a chamber %g mm long and %g mm across", 1e3 * d, 1e3 * len, 2e3 * rc);
  const int nt = (int)(len / cube) + 2, np = (int)(2.0 * rc / cube) + 2;
  const int64_t max_sites = 4LL * nt * np * np;
  site *sites = malloc(sizeof *sites * (size_t)max_sites);
  if (!sites) return bm_error_set(err, BM_ERR_MEMORY, "out of memory filling the mill");
  double down[3], gl = sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]);
  for (int k = 0; k < 3; ++k) down[k] = gl > 0.0 ? gravity[k] / gl : (k == 2 ? -1.0 : 0.0);
  int64_t n_sites = 0, generated = 0;
  for (int it = 0; it < nt; ++it)
    for (int ip = 0; ip < np; ++ip)
      for (int iq = 0; iq < np; ++iq)
        for (int bsi = 0; bsi < 4; ++bsi) {
          const double t = (it + basis[bsi][0]) * cube + 0.5 * d;
          const double p = -rc + (ip + basis[bsi][1]) * cube + 0.5 * d;
          const double q = -rc + (iq + basis[bsi][2]) * cube + 0.5 * d;
          site *s = &sites[n_sites];
          for (int k = 0; k < 3; ++k)
            s->x[k] = frame->origin[k] + t * frame->axis[k] + p * frame->e1[k] + q * frame->e2[k] +
                      jitter * (2.0 * bm_rng_uniform(rng) - 1.0);
          s->order = generated++;
          int ok = 1;
          for (int w = 0; w < n_walls && ok; ++w) ok = bm_wall_point_clear(&walls[w], s->x, clear);
          if (!ok) continue;
          s->height = -(down[0] * s->x[0] + down[1] * s->x[1] + down[2] * s->x[2]);
          ++n_sites;
        }
  if (n_sites < count) {
    free(sites);
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads.bulk_volume_cm3/beads.count: %d beads of up to %g mm do not fit "
                        "the mill's free volume (room for %lld on the filling lattice)",
                        count, 1e3 * d, (long long)n_sites);
  }
  qsort(sites, (size_t)n_sites, sizeof *sites, site_order);
  if (bm_beads_reserve(b, b->n + count)) {
    free(sites);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory placing %d beads", count);
  }
  /* the sizes mixed at random over the sites (Fisher-Yates on the labels) */
  int *label = malloc(sizeof(int) * (size_t)count);
  if (!label) {
    free(sites);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory placing %d beads", count);
  }
  for (int k = 0, i = 0; k < n_classes; ++k)
    for (int j = 0; j < cc[k]; ++j) label[i++] = k;
  for (int i = count - 1; i > 0; --i) {
    int j = (int)(bm_rng_uniform(rng) * (i + 1));
    int t = label[i]; label[i] = label[j]; label[j] = t;
  }
  for (int i = 0; i < count; ++i) {
    double v[3] = {0, 0, 0}, w0[3] = {0, 0, 0};
    if (fill->speed_m_s > 0.0) {
      bm_rng_unit_vector(rng, v);
      for (int k = 0; k < 3; ++k) v[k] *= fill->speed_m_s;
    }
    bm_beads_add(b, sites[i].x, v, w0, 0.5 * cd[label[i]], density, material);
  }
  free(label);
  free(sites);
  return BM_OK;
}
