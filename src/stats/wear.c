/* Where the agitator wears: bins on its parts, exact int64 sums per thread,
 * kept per block of rows like the spectra. */
#include "stats/wear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/vec.h"
#include "core/wholefile.h"

#define SPAN (2.0 * BM_PI / BM_WEAR_AROUND) /* rad per bin around */

int bm_wear_init(bm_wear *w, int n_threads, const double origin[3], const double axis[3],
                 const double e1[3], const double e2[3], double speed_sign) {
  memset(w, 0, sizeof *w);
  for (int k = 0; k < 1024; ++k) w->part_of_wall[k] = -1;
  for (int k = 0; k < 3; ++k) {
    w->origin[k] = origin[k];
    w->axis[k] = axis[k];
    w->e1[k] = e1[k];
    w->e2[k] = e2[k];
  }
  w->lead_sign = speed_sign < 0.0 ? -1.0 : 1.0;
  w->cos_a = 1.0;
  w->n_threads = n_threads;
  w->pending = calloc((size_t)n_threads, sizeof *w->pending);
  return w->pending ? 0 : -1;
}

void bm_wear_free(bm_wear *w) {
  for (int t = 0; t < w->n_threads && w->pending; ++t) free(w->pending[t]);
  free(w->pending);
  free(w->parts);
  free(w->bins);
  free(w->window);
  free(w->blocks);
  free(w->scratch);
  memset(w, 0, sizeof *w);
}

static int push_bin(bm_wear *w, int part, bm_wear_surface s, double along, double angle_deg, double area) {
  bm_wear_bin *q = realloc(w->bins, sizeof *q * (size_t)(w->n_bins + 1));
  if (!q) return -1;
  w->bins = q;
  w->bins[w->n_bins++] = (bm_wear_bin){part, s, along, angle_deg, area};
  w->parts[part].area_m2 += area;
  return 0;
}

/* A grid of n_along x BM_WEAR_AROUND bins, along from a to b, each of area
 * (per unit along) x (its along span). */
static int push_grid(bm_wear *w, int part, bm_wear_surface s, int n_along, double a, double b, int radial) {
  const double r = w->parts[part].radius, h = (b - a) / n_along;
  int bad = 0;
  for (int i = 0; i < n_along; ++i)
    for (int j = 0; j < BM_WEAR_AROUND; ++j) {
      const double lo = a + i * h, hi = lo + h;
      const double area = radial ? 0.5 * SPAN * (hi * hi - lo * lo) : r * SPAN * h;
      bad |= push_bin(w, part, s, lo + 0.5 * h, j * 360.0 / BM_WEAR_AROUND, area);
    }
  return bad;
}

int bm_wear_add_part(bm_wear *w, const bm_wear_part *p) {
  if (w->n_parts >= BM_WEAR_MAX_PARTS || p->wall < 0 || p->wall >= 1024) return -1;
  bm_wear_part *q = realloc(w->parts, sizeof *q * (size_t)(w->n_parts + 1));
  if (!q) return -1;
  w->parts = q;
  const int k = w->n_parts++;
  w->parts[k] = *p;
  w->parts[k].first_bin = w->n_bins;
  w->parts[k].area_m2 = 0.0;
  w->part_of_wall[p->wall] = (int16_t)k;
  const double r = p->radius, ta = bm_dot((const double[3]){p->point[0] - w->origin[0], p->point[1] - w->origin[1],
                                                            p->point[2] - w->origin[2]},
                                          w->axis);
  int bad = 0;
  switch (p->kind) {
    case BM_WEAR_PIN:
      bad |= push_grid(w, k, BM_WEAR_SIDE, BM_WEAR_PIN_ALONG, p->t0, p->t1, 0);
      bad |= push_bin(w, k, BM_WEAR_TIP, p->t1, 0.0, BM_PI * r * r);
      break;
    case BM_WEAR_SHAFT:
      bad |= push_grid(w, k, BM_WEAR_SIDE, BM_WEAR_SHAFT_ALONG, ta + p->t0, ta + p->t1, 0);
      bad |= push_bin(w, k, BM_WEAR_FRONT, ta + p->t0, 0.0, BM_PI * r * r);
      bad |= push_bin(w, k, BM_WEAR_BACK, ta + p->t1, 0.0, BM_PI * r * r);
      break;
    case BM_WEAR_DISC:
      bad |= push_grid(w, k, BM_WEAR_FRONT, BM_WEAR_DISC_RADIAL, p->r_in, r, 1);
      bad |= push_grid(w, k, BM_WEAR_BACK, BM_WEAR_DISC_RADIAL, p->r_in, r, 1);
      for (int j = 0; j < BM_WEAR_AROUND; ++j)
        bad |= push_bin(w, k, BM_WEAR_RIM, ta + 0.5 * (p->t0 + p->t1), j * 360.0 / BM_WEAR_AROUND,
                        r * SPAN * (p->t1 - p->t0));
      break;
  }
  w->parts[k].n_bins = w->n_bins - w->parts[k].first_bin;
  w->n_cells = BM_WEAR_CELLS * w->n_bins + BM_SPECTRUM_BINS * w->n_parts;
  return bad ? -1 : 0;
}

static int alloc_cells(bm_wear *w) {
  const size_t bytes = sizeof(int64_t) * (size_t)(w->n_cells > 0 ? w->n_cells : 1);
  int bad = 0;
  for (int t = 0; t < w->n_threads; ++t) {
    free(w->pending[t]);
    bad |= !(w->pending[t] = calloc(1, bytes));
  }
  free(w->window), free(w->scratch);
  w->window = calloc(1, bytes);
  w->scratch = calloc(1, bytes);
  return bad || !w->window || !w->scratch ? -1 : 0;
}

void bm_wear_reset(bm_wear *w, int auto_window, double min_energy) {
  if (!w->window && alloc_cells(w)) return; /* no memory: bm_wear_flush says so */
  const size_t bytes = sizeof(int64_t) * (size_t)w->n_cells;
  for (int t = 0; t < w->n_threads; ++t) memset(w->pending[t], 0, bytes);
  memset(w->window, 0, bytes);
  w->n_blocks = 0;
  w->auto_window = auto_window != 0;
  w->min_energy = min_energy > 0.0 ? min_energy : 0.0;
}

/* The bin around (0 .. BM_WEAR_AROUND - 1) of angle a (rad), bins centred on
 * multiples of SPAN. */
static int around_bin(double a) {
  int j = (int)floor(a / SPAN + 0.5);
  j %= BM_WEAR_AROUND;
  return j < 0 ? j + BM_WEAR_AROUND : j;
}

static int along_bin(double s, double a, double b, int n) {
  const int i = (int)floor((s - a) / (b - a) * n);
  return i < 0 ? 0 : i >= n ? n - 1 : i;
}

int bm_wear_bin_of(const bm_wear *w, int part, const double u[3], const double c[3], const double n[3]) {
  const bm_wear_part *p = &w->parts[part];
  const double d[3] = {c[0] - p->point[0], c[1] - p->point[1], c[2] - p->point[2]};
  const double t = bm_dot(d, u), nu = bm_dot(n, u);
  const double face = 0.70710678118654752; /* beyond 45 deg from the side: an end face */
  if (p->kind == BM_WEAR_PIN) {
    if (nu > face) return p->first_bin + BM_WEAR_PIN_ALONG * BM_WEAR_AROUND;
    /* around from the leading face (the way the pin moves) towards the back lid */
    double lead[3];
    bm_cross(w->axis, u, lead);
    const double a = atan2(bm_dot(n, w->axis), w->lead_sign * bm_dot(n, lead));
    return p->first_bin + along_bin(t, p->t0, p->t1, BM_WEAR_PIN_ALONG) * BM_WEAR_AROUND + around_bin(a);
  }
  /* the agitator's frame: e1, e2 turned by its angle */
  const double pw = bm_dot(d, w->e1), qw = bm_dot(d, w->e2);
  const double pr = w->cos_a * pw + w->sin_a * qw, qr = -w->sin_a * pw + w->cos_a * qw;
  const int j = around_bin(atan2(qr, pr));
  if (p->kind == BM_WEAR_SHAFT) {
    if (nu > face) return p->first_bin + BM_WEAR_SHAFT_ALONG * BM_WEAR_AROUND + 1;
    if (nu < -face) return p->first_bin + BM_WEAR_SHAFT_ALONG * BM_WEAR_AROUND;
    return p->first_bin + along_bin(t, p->t0, p->t1, BM_WEAR_SHAFT_ALONG) * BM_WEAR_AROUND + j;
  }
  const int grid = BM_WEAR_DISC_RADIAL * BM_WEAR_AROUND;
  if (fabs(nu) <= face) return p->first_bin + 2 * grid + j;
  const double rho = sqrt(fmax(0.0, bm_dot(d, d) - t * t));
  return p->first_bin + (nu > face ? grid : 0) + along_bin(rho, p->r_in, p->radius, BM_WEAR_DISC_RADIAL) * BM_WEAR_AROUND + j;
}

void bm_wear_onset(bm_wear *w, int thread, int part, int b, double e) {
  if (e < w->min_energy) return;
  int64_t *c = w->pending[thread];
  c[BM_WEAR_CELLS * b + BM_WEAR_ONSETS] += 1;
  c[BM_WEAR_CELLS * b + BM_WEAR_IMPACT] += bm_wear_quanta(e);
  c[BM_WEAR_CELLS * w->n_bins + BM_SPECTRUM_BINS * part + bm_spectrum_bin(e)] += 1;
}

int bm_wear_flush(bm_wear *w, int block) {
  if (!w->window) return -1;
  const size_t n = (size_t)w->n_cells;
  int64_t *to = w->window;
  if (w->auto_window) {
    if (block >= w->cap_blocks) {
      int cap = w->cap_blocks ? w->cap_blocks : 16;
      while (cap <= block) cap *= 2;
      /* at least one cell: realloc to 0 bytes (no parts) would free the blocks */
      int64_t *q = realloc(w->blocks, sizeof(int64_t) * (n ? n : 1) * (size_t)cap);
      if (!q) return -1;
      w->blocks = q;
      w->cap_blocks = cap;
    }
    for (; w->n_blocks <= block; ++w->n_blocks) memset(w->blocks + n * (size_t)w->n_blocks, 0, sizeof(int64_t) * n);
    to = w->blocks + n * (size_t)block;
  }
  for (int t = 0; t < w->n_threads; ++t) {
    int64_t *p = w->pending[t];
    for (size_t k = 0; k < n; ++k) to[k] += p[k];
    memset(p, 0, sizeof(int64_t) * n);
  }
  return 0;
}

const int64_t *bm_wear_window(bm_wear *w, int b0) {
  if (!w->auto_window) return w->window;
  const size_t n = (size_t)w->n_cells;
  memset(w->scratch, 0, sizeof(int64_t) * n);
  for (int b = b0 < 0 ? 0 : b0; b < w->n_blocks; ++b)
    for (size_t k = 0; k < n; ++k) w->scratch[k] += w->blocks[n * (size_t)b + k];
  return w->scratch;
}

static const char *kind_name(bm_wear_part_kind k) {
  return k == BM_WEAR_PIN ? "pin" : k == BM_WEAR_DISC ? "disc" : "shaft";
}

static const char *surface_name(bm_wear_surface s) {
  static const char *names[] = {"side", "tip", "front", "back", "rim"};
  return names[s];
}

void bm_wear_parts_summary(const bm_wear *w, const int64_t *sums, double duration_s, bm_wear_part_summary *out) {
  const double per_s = duration_s > 0.0 ? 1.0 / duration_s : NAN;
  for (int k = 0; k < w->n_parts; ++k) {
    const bm_wear_part *p = &w->parts[k];
    bm_wear_part_summary *o = &out[k];
    memset(o, 0, sizeof *o);
    snprintf(o->name, sizeof o->name, "%s", p->name);
    o->kind = kind_name(p->kind);
    o->area_m2 = p->area_m2;
    int64_t onsets = 0, imp = 0, tan = 0;
    double imax = 0.0, tmax = -INFINITY;
    for (int b = p->first_bin; b < p->first_bin + p->n_bins; ++b) {
      const int64_t *c = &sums[BM_WEAR_CELLS * b];
      onsets += c[BM_WEAR_ONSETS], imp += c[BM_WEAR_IMPACT], tan += c[BM_WEAR_TANGENTIAL];
      const double a = w->bins[b].area_m2;
      imax = fmax(imax, (double)c[BM_WEAR_IMPACT] * BM_WEAR_QUANTUM_J * per_s / a);
      tmax = fmax(tmax, (double)c[BM_WEAR_TANGENTIAL] * BM_WEAR_QUANTUM_J * per_s / a);
    }
    o->onsets_per_s = (double)onsets * per_s;
    o->impact_power_w = (double)imp * BM_WEAR_QUANTUM_J * per_s;
    o->tangential_power_w = (double)tan * BM_WEAR_QUANTUM_J * per_s;
    o->impact_w_m2_mean = o->impact_power_w / p->area_m2;
    o->tangential_w_m2_mean = o->tangential_power_w / p->area_m2;
    o->impact_w_m2_max = duration_s > 0.0 ? imax : NAN;
    o->tangential_w_m2_max = duration_s > 0.0 ? tmax : NAN;
  }
}

static int write_bins(const bm_wear *w, const int64_t *sums, double duration_s, FILE *f) {
  const double per_s = duration_s > 0.0 ? 1.0 / duration_s : NAN;
  fputs("part,part_kind,surface,along_mm,angle_deg,area_m2,onsets,impact_J,tangential_J,impact_W_m2,"
        "tangential_W_m2\n", f);
  for (int b = 0; b < w->n_bins; ++b) {
    const bm_wear_bin *q = &w->bins[b];
    const int64_t *c = &sums[BM_WEAR_CELLS * b];
    const double imp = (double)c[BM_WEAR_IMPACT] * BM_WEAR_QUANTUM_J;
    const double tan = (double)c[BM_WEAR_TANGENTIAL] * BM_WEAR_QUANTUM_J;
    fprintf(f, "%s,%s,%s,%.6g,%.6g,%.9g,%lld,%.9g,%.9g,%.9g,%.9g\n", w->parts[q->part].name,
            kind_name(w->parts[q->part].kind), surface_name(q->surface), 1e3 * q->along_m, q->angle_deg,
            q->area_m2, (long long)c[BM_WEAR_ONSETS], imp, tan, imp * per_s / q->area_m2,
            tan * per_s / q->area_m2);
  }
  return ferror(f);
}

static int write_parts(const bm_wear *w, const int64_t *sums, double duration_s, FILE *f) {
  bm_wear_part_summary *ps = calloc((size_t)(w->n_parts > 0 ? w->n_parts : 1), sizeof *ps);
  if (!ps) return -1;
  bm_wear_parts_summary(w, sums, duration_s, ps);
  fputs("part,part_kind,area_m2,onsets_per_s,impact_power_W,tangential_power_W,impact_W_m2_mean,"
        "impact_W_m2_max,tangential_W_m2_mean,tangential_W_m2_max\n", f);
  for (int k = 0; k < w->n_parts; ++k)
    fprintf(f, "%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", ps[k].name, ps[k].kind, ps[k].area_m2,
            ps[k].onsets_per_s, ps[k].impact_power_w, ps[k].tangential_power_w, ps[k].impact_w_m2_mean,
            ps[k].impact_w_m2_max, ps[k].tangential_w_m2_mean, ps[k].tangential_w_m2_max);
  free(ps);
  return ferror(f);
}

/* spectra.csv's bins, one column of impact onsets per pin and disc */
static int write_spectra(const bm_wear *w, const int64_t *sums, FILE *f) {
  fputs("bin,E_low_J,E_high_J", f);
  for (int k = 0; k < w->n_parts; ++k)
    if (w->parts[k].kind != BM_WEAR_SHAFT) fprintf(f, ",impact_%s", w->parts[k].name);
  fputc('\n', f);
  const int64_t *sp = &sums[BM_WEAR_CELLS * w->n_bins];
  for (int b = 0; b < BM_SPECTRUM_BINS; ++b) {
    fprintf(f, "%d,", b);
    if (b > 0) fprintf(f, "%.6g", bm_spectrum_edge(b));
    fputc(',', f);
    if (b + 1 < BM_SPECTRUM_BINS) fprintf(f, "%.6g", bm_spectrum_edge(b + 1));
    for (int k = 0; k < w->n_parts; ++k)
      if (w->parts[k].kind != BM_WEAR_SHAFT) fprintf(f, ",%lld", (long long)sp[BM_SPECTRUM_BINS * k + b]);
    fputc('\n', f);
  }
  return ferror(f);
}

int bm_wear_write(const bm_wear *w, const int64_t *sums, double duration_s, const char *bins_path,
                  const char *parts_path, const char *spectra_path, bm_error *err) {
  const char *paths[3] = {bins_path, parts_path, spectra_path};
  for (int k = 0; k < 3; ++k) {
    bm_whole_file wf;
    FILE *f = bm_whole_open(&wf, paths[k], "w", err);
    if (!f) return -1;
    const int bad = k == 0 ? write_bins(w, sums, duration_s, f)
                  : k == 1 ? write_parts(w, sums, duration_s, f)
                           : write_spectra(w, sums, f);
    if (bm_whole_close(&wf, bad, err)) return -1;
  }
  return 0;
}
