/* Collision events and statistics: per-thread buffers merged in pair order,
 * sample intervals, spectra, the window's summary, batch means. */
#include "stats/events.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/threads.h"
#include "core/vec.h"

static const char *kind_names[BM_N_EVENT_KINDS] = {"bead", "chamber", "lid", "shaft",
                                                   "pin", "disc", "plane"};

const char *bm_event_kind_name(bm_event_kind kind) {
  return (int)kind >= 0 && kind < BM_N_EVENT_KINDS ? kind_names[kind] : "unknown";
}

double bm_spectrum_edge(int k) {
  return BM_SPECTRUM_MIN_J * pow(10.0, (double)k / BM_SPECTRUM_PER_DECADE);
}

/* The bins' lower edges, bm_spectrum_edge(k), made once, then NaN (never <=
 * an energy, +inf included) for the two past the last; and for each binary
 * exponent E (biased, as a double stores it) the last bin whose edge is <=
 * 2^E (0 if none). The edges are a factor 10^0.2 = 1.58 apart, so an octave
 * [2^E, 2^(E+1)) holds at most two of them: an energy's bin is its octave's
 * or one of the next two, found by two comparisons without a branch (a bin
 * is not predictable), not by log10 per event nor by a bisection (seven
 * dependent loads: about a third of the counting's time). */
static double spectrum_edges[BM_SPECTRUM_BINS + 2];
static uint8_t octave_bin[2048];
static pthread_once_t spectrum_edges_once = PTHREAD_ONCE_INIT;

static void make_spectrum_edges(void) {
  for (int k = 0; k < BM_SPECTRUM_BINS + 2; ++k)
    spectrum_edges[k] = k < BM_SPECTRUM_BINS ? bm_spectrum_edge(k) : NAN;
  for (int be = 0; be < 2048; ++be) {
    const double low = be == 0 ? 0.0 : be == 2047 ? INFINITY : ldexp(1.0, be - 1023);
    int k = 0;
    while (k + 1 < BM_SPECTRUM_BINS && spectrum_edges[k + 1] <= low) ++k;
    octave_bin[be] = (uint8_t)k;
  }
}

int bm_spectrum_bin(double e) {
  pthread_once(&spectrum_edges_once, make_spectrum_edges);
  if (!(e > BM_SPECTRUM_MIN_J)) return 0;
  /* the largest k with edge(k) <= e (the first bin also takes what is below) */
  uint64_t bits;
  memcpy(&bits, &e, sizeof bits);
  const int k = octave_bin[(bits >> 52) & 2047u];
  return k + (e >= spectrum_edges[k + 1]) + (e >= spectrum_edges[k + 2]);
}

int bm_events_init(bm_events *e, int n_threads) {
  memset(e, 0, sizeof *e);
  e->items = aligned_alloc(64, (size_t)n_threads * sizeof *e->items);
  e->records = aligned_alloc(64, (size_t)n_threads * sizeof *e->records);
  if (!e->items || !e->records) return -1;
  memset(e->items, 0, (size_t)n_threads * sizeof *e->items);
  memset(e->records, 0, (size_t)n_threads * sizeof *e->records);
  e->n_threads = n_threads;
  e->stats.steps_per_row = 1;
  return 0;
}

void bm_events_free(bm_events *e) {
  for (int t = 0; t < e->n_threads; ++t) {
    if (e->items) free(e->items[t].e);
    if (e->records) free(e->records[t].r);
  }
  free(e->items);
  free(e->records);
  free(e->merged.e);
  free(e->keys);
  free(e->done.r);
  free(e->rows);
  free(e->bead_events);
  free(e->bead_energy);
  free(e->blocks);
  memset(e, 0, sizeof *e);
}

int bm_events_reserve_blocks(bm_events *e, int n) {
  if (n <= e->cap_blocks) return 0;
  int cap = e->cap_blocks ? e->cap_blocks : 16;
  while (cap < n) cap *= 2;
  bm_spectra_block *q = realloc(e->blocks, (size_t)cap * sizeof *q);
  if (!q) return -1;
  e->blocks = q;
  e->cap_blocks = cap;
  return 0;
}

double bm_above_edge(int k) { return 1e-8 * pow(10.0, (double)k); }

int bm_events_alloc_beads(bm_events *e, int n) {
  free(e->bead_events);
  free(e->bead_energy);
  e->n_beads = n;
  e->bead_events = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
  e->bead_energy = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
  return e->bead_events && e->bead_energy ? 0 : -1;
}

int bm_events_permute_beads(bm_events *e, const int32_t *order, int threads) {
  const int64_t n = e->n_beads;
  if (!e->bead_events || n == 0) return 0;
  double *tmp = malloc(sizeof(double) * (size_t)n);
  if (!tmp) return -1;
  double *arr[2] = {e->bead_events, e->bead_energy};
  for (int a = 0; a < 2; ++a) {
    const double *restrict from = arr[a];
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int64_t k = 0; k < n; ++k) tmp[k] = from[order[k]];
    memcpy(arr[a], tmp, sizeof(double) * (size_t)n);
  }
  free(tmp);
  return 0;
}

static int grow(void **p, size_t *cap, size_t need, size_t size) {
  if (need <= *cap) return 0;
  size_t c = *cap ? *cap : 64;
  while (c < need) c *= 2;
  void *q = realloc(*p, c * size);
  if (!q) return -1;
  *p = q;
  *cap = c;
  return 0;
}

void bm_events_push(bm_events *e, int thread, const bm_event_item *item) {
  bm_item_buffer *b = &e->items[thread];
  if (grow((void **)&b->e, &b->cap, b->n + 1, sizeof *b->e)) {
#pragma omp atomic
    e->stats.lost_items++;
    return;
  }
  b->e[b->n++] = *item;
}

void bm_events_push_record(bm_events *e, int thread, const bm_contact_record *r) {
  bm_record_buffer *b = &e->records[thread];
  if (grow((void **)&b->r, &b->cap, b->n + 1, sizeof *b->r)) {
#pragma omp atomic
    e->stats.lost_items++;
    return;
  }
  b->r[b->n++] = *r;
}

void bm_events_reset(bm_events *e, int64_t steps_per_row, int64_t window_step, double dt,
                     double sample_mass, int auto_window, double min_energy) {
  memset(&e->stats, 0, sizeof e->stats);
  e->stats.steps_per_row = steps_per_row > 0 ? steps_per_row : 1;
  e->stats.window_step = auto_window ? INT64_MAX : window_step;
  e->stats.window_time = (double)window_step * dt;
  e->stats.sample_mass = sample_mass;
  e->stats.auto_window = auto_window != 0;
  e->stats.min_energy = min_energy > 0.0 ? min_energy : 0.0;
  e->n_rows = 0;
  e->n_blocks = 0;
  e->done.n = 0;
  if (e->bead_events) memset(e->bead_events, 0, sizeof(double) * (size_t)e->n_beads);
  if (e->bead_energy) memset(e->bead_energy, 0, sizeof(double) * (size_t)e->n_beads);
  for (int t = 0; t < e->n_threads; ++t) e->items[t].n = e->records[t].n = 0;
}

/* The items are counted in the order of (a, b, end), whatever thread found
 * them: one 64-bit key (a in the top 31 bits, b with its sign bit flipped,
 * so that unsigned order is signed order, then end), sorted by radix, 8 bits
 * a pass, skipping the passes in which every key has the same byte. With
 * some hundred items a step this is several times faster than qsort. */
typedef struct bm_item_key {
  uint64_t key;
  uint32_t at; /* the item's index in merged */
} bm_item_key;

static uint64_t item_key(const bm_event_item *it) {
  return ((uint64_t)(uint32_t)it->a << 33) | ((uint64_t)((uint32_t)it->b ^ 0x80000000u) << 1) |
         (uint64_t)(it->end != 0);
}

static void sort_keys(bm_item_key *k, bm_item_key *tmp, size_t n) {
  uint32_t count[8][256];
  memset(count, 0, sizeof count);
  for (size_t i = 0; i < n; ++i)
    for (int d = 0; d < 8; ++d) count[d][(k[i].key >> (8 * d)) & 255u]++;
  bm_item_key *src = k, *dst = tmp;
  for (int d = 0; d < 8; ++d) {
    if (count[d][(src[0].key >> (8 * d)) & 255u] == n) continue; /* one byte for all */
    uint32_t at[256], sum = 0;
    for (int c = 0; c < 256; ++c) {
      at[c] = sum;
      sum += count[d][c];
    }
    for (size_t i = 0; i < n; ++i) dst[at[(src[i].key >> (8 * d)) & 255u]++] = src[i];
    bm_item_key *t = src; src = dst; dst = t;
  }
  if (src != k) memcpy(k, src, n * sizeof *k);
}

static int record_order(const void *pa, const void *pb) {
  const bm_contact_record *a = pa, *b = pb;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  if (a->b != b->b) return a->b < b->b ? -1 : 1;
  return 0;
}

/* Into the fixed window's spectra, or the auto window's block under way. */
static void spectrum_add(bm_events *ev, int k, int q, double e) {
  if (ev->stats.auto_window) {
    if (ev->n_blocks > 0) ev->blocks[ev->n_blocks - 1][k][q][bm_spectrum_bin(e)]++;
  } else {
    ev->stats.spectra[k][q][bm_spectrum_bin(e)]++;
  }
}

/* An onset's energies: E = 1/2 m v^2 and its normal part. */
static inline double item_energy(const bm_event_item *it) { return 0.5 * it->mass * it->v * it->v; }
static inline double item_energy_normal(const bm_event_item *it) { return 0.5 * it->mass * it->vn * it->vn; }

/* The step's sorted items, counted in three independent parts, so that
 * threads can share them and every sum still adds up in the items' order:
 * the interval's sums (one pass, in order), each spectrum (integer counts),
 * and the per-bead sums of a range of beads (each bead's in order). */
static void count_row(bm_events *ev, const bm_event_item *it, size_t n) {
  bm_stats *st = &ev->stats;
  double above[BM_N_ABOVE];
  for (int a = 0; a < BM_N_ABOVE; ++a) above[a] = bm_above_edge(a);
  for (size_t m = 0; m < n; ++m) {
    const int k = it[m].kind;
    if (it[m].end) {
      st->row.dissipated_j[k] += it[m].dissipated;
      continue;
    }
    const double e = item_energy(&it[m]), en = item_energy_normal(&it[m]);
    if (e < st->min_energy) continue;
    st->row.events[k]++;
    st->row.impact_j[k] += e;
    st->row.impact_normal_j[k] += en;
    for (int a = 0; a < BM_N_ABOVE && e >= above[a]; ++a) st->row.impact_above_j[a] += e;
  }
}

/* Spectrum q of every onset (those below the counting threshold too), or of
 * every end (dissipated). */
static void count_spectrum(bm_events *ev, const bm_event_item *it, size_t n, int q) {
  for (size_t m = 0; m < n; ++m) {
    if ((q == BM_SPECTRUM_DISSIPATED) != (it[m].end != 0)) continue;
    const double e = q == BM_SPECTRUM_DISSIPATED ? it[m].dissipated
                     : q == BM_SPECTRUM_IMPACT_NORMAL ? item_energy_normal(&it[m])
                     : q == BM_SPECTRUM_STRESS ? 12.0 / BM_PI * item_energy(&it[m])
                     : item_energy(&it[m]);
    spectrum_add(ev, it[m].kind, q, e);
  }
}

/* The counted onsets' shares of the beads lo..hi-1 (a bead-bead event counts
 * half to each bead). */
static void count_beads(bm_events *ev, const bm_event_item *it, size_t n, int lo, int hi) {
  const double min_energy = ev->stats.min_energy;
  double *restrict events = ev->bead_events, *restrict energy = ev->bead_energy;
  for (size_t m = 0; m < n; ++m) {
    const int a = it[m].a, b = it[m].b;
    const int mine_a = a >= lo && a < hi, mine_b = b >= lo && b < hi;
    if (it[m].end || !(mine_a || mine_b)) continue;
    const double e = item_energy(&it[m]);
    if (e < min_energy) continue;
    const double share = b >= 0 ? 0.5 : 1.0;
    if (mine_a) {
      events[a] += share;
      energy[a] += share * e;
    }
    if (mine_b) {
      events[b] += share;
      energy[b] += share * e;
    }
  }
}

/* Below this many items a step's counting is left to one thread. */
#define PARALLEL_ITEMS 512
#define MAX_SORT_THREADS 256

/* The n merged items sorted by key into sorted (keys: scratch of 2 n) and
 * counted: spectra (in the window), the interval's sums and (beads) the
 * per-bead sums, on threads. Each thread sorts the items of its range of
 * owners (a), so the ranges' sorted runs, one after the other, are the
 * items in key order; the counting then shares them out (count_row and the
 * others). The same figures for any number of threads. */
static void sort_and_count(bm_events *ev, const bm_event_item *merged, bm_event_item *sorted, size_t n,
                           bm_item_key *keys, int spectra, int beads, int threads) {
  beads = beads && ev->bead_events;
  const int nb = ev->n_beads;
  if (threads < 1 || n < PARALLEL_ITEMS || nb <= 0) threads = 1;
  if (threads > MAX_SORT_THREADS) threads = MAX_SORT_THREADS;
  size_t count[MAX_SORT_THREADS + 1];
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    /* owners lo..hi-1 (the first and last ranges open-ended) */
    const int lo = t == 0 ? INT32_MIN : (int)((int64_t)nb * t / nt);
    const int hi = t == nt - 1 ? INT32_MAX : (int)((int64_t)nb * (t + 1) / nt);
    size_t mine = 0;
    for (size_t k = 0; k < n; ++k) mine += merged[k].a >= lo && merged[k].a < hi;
    count[t + 1] = mine;
#pragma omp barrier
#pragma omp single
    {
      count[0] = 0;
      for (int u = 0; u < nt; ++u) count[u + 1] += count[u];
    }
    const size_t at = count[t];
    size_t m = at;
    for (size_t k = 0; k < n; ++k)
      if (merged[k].a >= lo && merged[k].a < hi) keys[m++] = (bm_item_key){item_key(&merged[k]), (uint32_t)k};
    if (mine > 0) sort_keys(keys + at, keys + n + at, mine);
    for (size_t k = at; k < at + mine; ++k) sorted[k] = merged[keys[k].at];
#pragma omp barrier
    if (t == 0) count_row(ev, sorted, n);
    /* thread 0, which sums the interval, starts at the spectrum after the first */
    if (spectra)
      for (int q = t; q < BM_N_SPECTRA; q += nt) count_spectrum(ev, sorted, n, (q + 1) % BM_N_SPECTRA);
    if (beads)
      count_beads(ev, sorted, n, (int)((int64_t)nb * t / nt), (int)((int64_t)nb * (t + 1) / nt));
  }
}

int bm_events_step(bm_events *e, int64_t step, double dt, double torque, double power,
                   const double chamber_force[3], int threads) {
  bm_stats *st = &e->stats;
  int rc = 0;
  size_t n = 0;
  for (int t = 0; t < e->n_threads; ++t) n += e->items[t].n;
  st->last_step = step;
  if (st->auto_window) { /* the block of the row under way */
    const int b = e->n_rows / BM_MSER_BATCH;
    while (e->n_blocks <= b) {
      if (bm_events_reserve_blocks(e, e->n_blocks + 1)) {
        st->lost_items += (int64_t)n;
        return -1;
      }
      memset(e->blocks[e->n_blocks], 0, sizeof *e->blocks);
      e->n_blocks++;
    }
  }
  if (n > 0) {
    if (grow((void **)&e->merged.e, &e->merged.cap, 2 * n, sizeof *e->merged.e)) {
      st->lost_items += (int64_t)n;
      rc = -1;
    } else {
      size_t m = 0;
      for (int t = 0; t < e->n_threads; ++t) {
        if (e->items[t].n) memcpy(e->merged.e + m, e->items[t].e, e->items[t].n * sizeof *e->merged.e);
        m += e->items[t].n;
      }
      const int in_window = step > st->window_step;
      const int spectra = st->auto_window || in_window;
      if (grow((void **)&e->keys, &e->keys_cap, 2 * n, sizeof *e->keys)) {
        st->lost_items += (int64_t)n;
        rc = -1;
      } else {
        /* in sorted order into the second half of the merged buffer */
        sort_and_count(e, e->merged.e, e->merged.e + n, n, e->keys, spectra, in_window, threads);
      }
    }
    for (int t = 0; t < e->n_threads; ++t) e->items[t].n = 0;
  }
  /* records, when kept: appended in pair order */
  const size_t first = e->done.n;
  for (int t = 0; t < e->n_threads; ++t) {
    bm_record_buffer *b = &e->records[t];
    if (b->n && grow((void **)&e->done.r, &e->done.cap, e->done.n + b->n, sizeof *e->done.r)) {
      st->lost_items += (int64_t)b->n;
      rc = -1;
    } else if (b->n) {
      memcpy(e->done.r + e->done.n, b->r, b->n * sizeof *b->r);
      e->done.n += b->n;
    }
    b->n = 0;
  }
  if (e->done.n - first > 1)
    qsort(e->done.r + first, e->done.n - first, sizeof *e->done.r, record_order);
  if (dt > 0.0) {
    st->row.torque_nm += 0.5 * dt * (st->last_torque + torque);
    st->row.power_w += 0.5 * dt * (st->last_power + power);
    for (int k = 0; k < 3; ++k) st->row_force[k] += 0.5 * dt * (st->last_force[k] + chamber_force[k]);
    st->row.duration_s += dt;
    st->row_steps++;
  }
  st->last_torque = torque;
  st->last_power = power;
  for (int k = 0; k < 3; ++k) st->last_force[k] = chamber_force[k];
  return rc;
}

int bm_events_row_due(const bm_events *e, int64_t step) {
  return e->stats.row_steps > 0 && step % e->stats.steps_per_row == 0;
}

/* The interval under way as a finished row (means instead of integrals). */
static bm_stats_row row_as_finished(const bm_stats *st, double t_end, double kinetic, double drag_work) {
  bm_stats_row r = st->row;
  const double d = r.duration_s > 0.0 ? r.duration_s : 1.0;
  r.t_end_s = t_end;
  r.kinetic_j = kinetic;
  r.torque_nm /= d;
  r.power_w /= d;
  r.drag_power_w = (drag_work - st->drag_work_start) / d;
  for (int k = 0; k < 3; ++k) r.chamber_force_n[k] = st->row_force[k] / d;
  return r;
}

/* E_w of each of rows[0..n) into x (impact power when W = 0). */
static void row_ew(const bm_stats_row *rows, int n, double w, int normal, double *x) {
  for (int r = 0; r < n; ++r) {
    double s = 0.0;
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k) s += normal ? rows[r].impact_normal_j[k] : rows[r].impact_j[k];
    x[r] = s / ((w > 0.0 ? w : 1.0) * rows[r].duration_s);
  }
}

/* The auto window's first row (MSER-5 over the finished rows). */
static int auto_first_row(const bm_events *e, int *steady) {
  *steady = 0;
  if (e->n_rows < 2) return 0;
  double *x = malloc(sizeof(double) * (size_t)e->n_rows);
  if (!x) return 0;
  row_ew(e->rows, e->n_rows, e->stats.sample_mass, 0, x);
  const int d = bm_mser_truncation(x, e->n_rows, BM_MSER_BATCH, steady);
  free(x);
  return d;
}

int bm_events_partial_row(const bm_events *e, double t_end, double kinetic, double drag_work,
                          bm_stats_row *row) {
  if (e->stats.row_steps == 0) return 0;
  *row = row_as_finished(&e->stats, t_end, kinetic, drag_work);
  return 1;
}

int bm_events_close_row(bm_events *e, double t_end, double kinetic, double drag_work) {
  bm_stats *st = &e->stats;
  if (e->n_rows == e->cap_rows) {
    int cap = e->cap_rows ? 2 * e->cap_rows : 128;
    bm_stats_row *q = realloc(e->rows, (size_t)cap * sizeof *q);
    if (!q) return -1;
    e->rows = q;
    e->cap_rows = cap;
  }
  e->rows[e->n_rows] = row_as_finished(st, t_end, kinetic, drag_work);
  /* the window: every row whose steps all come after window_step */
  const int64_t first_step = (int64_t)e->n_rows * st->steps_per_row;
  if (first_step >= st->window_step)
    for (int k = 0; k < 3; ++k) st->window_force[k] += st->row_force[k];
  e->n_rows++;
  if (st->auto_window && !st->steady_seen && e->n_rows % BM_MSER_BATCH == 0) {
    int steady;
    auto_first_row(e, &steady);
    if (steady) { /* the per-bead sums count from here */
      st->steady_seen = 1;
      st->window_step = st->last_step;
    }
  }
  memset(&st->row, 0, sizeof st->row);
  memset(st->row_force, 0, sizeof st->row_force);
  st->row_steps = 0;
  st->drag_work_start = drag_work;
  return 0;
}

/* The means of `batches` equal consecutive batches of x[0..n) into bm (the
 * first n % batches values left out); returns their mean. */
static double means_of_batches(const double *x, int n, int batches, double *bm) {
  const int len = n / batches, skip = n - len * batches;
  double grand = 0.0;
  for (int b = 0; b < batches; ++b) {
    double s = 0.0;
    for (int i = 0; i < len; ++i) s += x[skip + b * len + i];
    bm[b] = s / len;
    grand += bm[b];
  }
  return grand / batches;
}

int bm_batch_means(const double *x, int n, int batches, double *mean, double *stderr_out) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += x[i];
  *mean = n > 0 ? sum / n : NAN;
  *stderr_out = NAN;
  if (batches < 2 || n < batches) return 0;
  double bm[1024];
  if (batches > 1024) batches = 1024;
  const double grand = means_of_batches(x, n, batches, bm);
  double var = 0.0;
  for (int b = 0; b < batches; ++b) var += (bm[b] - grand) * (bm[b] - grand);
  var /= batches - 1;
  *stderr_out = sqrt(var / batches);
  return batches;
}

int bm_batch_means_uncorrelated(const double *x, int n, double *mean, double *stderr_out,
                                double *lag1, int *uncorrelated) {
  static const int tries[] = {30, 20, 15, 10};
  *lag1 = NAN;
  *uncorrelated = 0;
  int used = 0;
  for (int t = 0; t < 4; ++t) {
    int nb = tries[t];
    if (n < 2 * nb) {
      if (t < 3) continue;
      nb = n / 2; /* a short series: as many batches of two as it has */
    }
    if (nb < 2) break;
    double m, se;
    used = bm_batch_means(x, n, nb, &m, &se);
    *mean = m;
    *stderr_out = se;
    /* lag-1 autocorrelation of the batch means */
    double bm[30];
    const double grand = means_of_batches(x, n, nb, bm);
    double c0 = 0.0, c1 = 0.0;
    for (int b = 0; b < nb; ++b) c0 += (bm[b] - grand) * (bm[b] - grand);
    for (int b = 0; b + 1 < nb; ++b) c1 += (bm[b] - grand) * (bm[b + 1] - grand);
    *lag1 = nb >= 3 && c0 > 0.0 ? c1 / c0 : NAN;
    *uncorrelated = nb >= 3 && !(*lag1 > 1.0 / sqrt((double)nb));
    if (*uncorrelated) return used;
  }
  if (!used) {
    *mean = NAN;
    *stderr_out = NAN;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += x[i];
    if (n > 0) *mean = sum / n;
  }
  return used;
}

double bm_student_t975(int dof) {
  /* t_{0.975}(dof), dof = 1..30 (tests/test_steady.c integrates the density to check them) */
  static const double q[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                               2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                               2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return NAN;
  return dof <= 30 ? q[dof - 1] : 1.96 + 2.4 / dof;
}

int bm_trend_test(const double *x, int n, int batches, double tolerance, double *drift, double *t) {
  *drift = *t = NAN;
  if (batches < 3 || batches > 1024 || n < batches) return 0;
  double bm[1024];
  const double grand = means_of_batches(x, n, batches, bm);
  const double c = 0.5 * (batches - 1);
  double sxx = 0.0, sxy = 0.0;
  for (int b = 0; b < batches; ++b) {
    sxx += (b - c) * (b - c);
    sxy += (b - c) * (bm[b] - grand);
  }
  const double slope = sxy / sxx; /* per batch */
  double rss = 0.0;
  for (int b = 0; b < batches; ++b) {
    const double r = bm[b] - grand - slope * (b - c);
    rss += r * r;
  }
  const double se = sqrt(rss / (batches - 2) / sxx);
  *drift = grand != 0.0 ? slope * batches / grand : NAN;
  *t = se > 0.0 ? slope / se : slope != 0.0 ? copysign(INFINITY, slope) : 0.0;
  return fabs(*t) > bm_student_t975(batches - 2) && fabs(*drift) > tolerance;
}

int bm_mser_truncation(const double *x, int n, int batch, int *steady) {
  if (steady) *steady = 0;
  if (batch < 1) batch = 1;
  const int k = n / batch;
  if (k < 10) return 0;
  double *y = malloc(sizeof(double) * (size_t)k);
  if (!y) return 0;
  for (int j = 0; j < k; ++j) {
    double s = 0.0;
    for (int i = 0; i < batch; ++i) s += x[j * batch + i];
    y[j] = s / batch;
  }
  /* suffix sums from the end; the deviations about each suffix's mean are
   * summed directly (not as S2 - S1^2 / m, which cancels for a flat series) */
  int best = 0;
  double best_v = INFINITY;
  for (int d = 0; d <= k - 5; ++d) {
    double s = 0.0;
    for (int j = d; j < k; ++j) s += y[j];
    const double mean = s / (k - d);
    double ss = 0.0;
    for (int j = d; j < k; ++j) ss += (y[j] - mean) * (y[j] - mean);
    const double v = ss / ((double)(k - d) * (k - d));
    if (v < best_v) {
      best_v = v;
      best = d;
    }
  }
  free(y);
  if (steady) *steady = best <= k / 2;
  return best * batch;
}

void bm_events_summary(const bm_events *e, bm_collision_summary *out) {
  const bm_stats *st = &e->stats;
  memset(out, 0, sizeof *out);
  out->sample_mass_kg = st->sample_mass;
  out->min_impact_energy_j = st->min_energy;
  out->warmup_auto = st->auto_window;
  out->steady_seen = st->steady_seen;
  int first, mser_steady = 0;
  if (st->auto_window) {
    first = auto_first_row(e, &mser_steady);
    /* the window's start: the end of the last row left out, or where the
     * statistics began (exact; a row's end less its length is not) */
    out->warmup_s = first > 0 ? e->rows[first - 1].t_end_s : st->window_time;
  } else {
    first = (int)((st->window_step + st->steps_per_row - 1) / st->steps_per_row);
    out->warmup_s = st->window_time;
  }
  /* the window's rows: the finished ones, and the one under way if it is in it */
  const int n_full = e->n_rows > first ? e->n_rows - first : 0;
  const int has_partial = st->row_steps > 0 && e->n_rows >= first;
  bm_stats_row partial;
  if (has_partial) partial = row_as_finished(st, 0.0, 0.0, st->drag_work_start);
  double torque_int = 0.0, power_int = 0.0, drag_int = 0.0, force_int[3] = {0.0, 0.0, 0.0};
  double above[BM_N_ABOVE] = {0.0};
  for (int r = 0; r < n_full + has_partial; ++r) {
    const bm_stats_row *row = r < n_full ? &e->rows[first + r] : &partial;
    out->measured_s += row->duration_s;
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
      out->events[k] += row->events[k];
      out->impact_j[k] += row->impact_j[k];
      out->impact_normal_j[k] += row->impact_normal_j[k];
      out->dissipated_j[k] += row->dissipated_j[k];
    }
    for (int a = 0; a < BM_N_ABOVE; ++a) above[a] += row->impact_above_j[a];
    torque_int += row->torque_nm * row->duration_s;
    power_int += row->power_w * row->duration_s;
    drag_int += row->drag_power_w * row->duration_s;
    for (int k = 0; k < 3; ++k) force_int[k] += row->chamber_force_n[k] * row->duration_s;
  }
  out->rows = n_full + has_partial;
  const double ts = out->measured_s, w = st->sample_mass;
  double imp = 0.0, imp_n = 0.0;
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    imp += out->impact_j[k];
    imp_n += out->impact_normal_j[k];
  }
  const int ok = ts > 0.0;
  out->impact_power_w = ok ? imp / ts : NAN;
  out->e_w = ok && w > 0.0 ? imp / (w * ts) : NAN;
  out->e_w_normal = ok && w > 0.0 ? imp_n / (w * ts) : NAN;
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
    out->e_w_kind[k] = ok && w > 0.0 ? out->impact_j[k] / (w * ts) : NAN;
  for (int a = 0; a < BM_N_ABOVE; ++a) out->e_w_share_above[a] = imp > 0.0 ? above[a] / imp : NAN;
  out->torque_nm = ok ? torque_int / ts : NAN;
  out->power_w = ok ? power_int / ts : NAN;
  out->drag_power_w = ok ? drag_int / ts : NAN;
  for (int k = 0; k < 3; ++k) {
    if (st->auto_window)
      out->chamber_force_n[k] = ok ? force_int[k] / ts : NAN;
    else
      out->chamber_force_n[k] = ok ? (st->window_force[k] + (has_partial ? st->row_force[k] : 0.0)) / ts : NAN;
  }
  /* errors from the finished rows (equal lengths) */
  out->e_w_stderr = out->e_w_normal_stderr = out->torque_stderr_nm = out->power_stderr_w = NAN;
  out->e_w_first_half = out->e_w_second_half = out->batch_lag1 = out->e_w_rel_error = NAN;
  out->e_w_drift = out->e_w_drift_t = NAN;
  out->drift_tolerance = e->drift_tolerance;
  if (n_full >= 2 && w > 0.0) {
    double en[2] = {0.0, 0.0}, t[2] = {0.0, 0.0};
    for (int r = 0; r < n_full / 2 * 2; ++r) {
      const bm_stats_row *row = &e->rows[first + r];
      const int half = r >= n_full / 2;
      for (int k = 0; k < BM_N_EVENT_KINDS; ++k) en[half] += row->impact_j[k];
      t[half] += row->duration_s;
    }
    out->e_w_first_half = en[0] / (w * t[0]);
    out->e_w_second_half = en[1] / (w * t[1]);
  }
  double *x = n_full > 0 ? malloc(sizeof(double) * (size_t)n_full) : NULL;
  if (x && n_full >= 4) {
    double mean, ignore;
    int unc;
    row_ew(e->rows + first, n_full, w, 0, x);
    const int nb = bm_batch_means_uncorrelated(x, n_full, &mean, &ignore, &out->batch_lag1, &unc);
    if (!st->auto_window) bm_mser_truncation(x, n_full, BM_MSER_BATCH, &mser_steady);
    out->batches_uncorrelated = unc;
    out->e_w_trend = bm_trend_test(x, n_full, nb, e->drift_tolerance, &out->e_w_drift, &out->e_w_drift_t);
    out->steady = mser_steady && unc && !out->e_w_trend;
    if (w > 0.0) {
      out->e_w_stderr = ignore;
      out->e_w_rel_error = out->e_w > 0.0 ? out->e_w_stderr / out->e_w : NAN;
      row_ew(e->rows + first, n_full, w, 1, x);
      bm_batch_means(x, n_full, nb, &mean, &out->e_w_normal_stderr);
    }
    for (int r = 0; r < n_full; ++r) x[r] = e->rows[first + r].torque_nm;
    bm_batch_means(x, n_full, nb, &mean, &out->torque_stderr_nm);
    for (int r = 0; r < n_full; ++r) x[r] = e->rows[first + r].power_w;
    bm_batch_means(x, n_full, nb, &mean, &out->power_stderr_w);
    out->batches = nb;
  }
  free(x);
}

int bm_events_window_block(const bm_events *e) {
  int steady;
  return e->stats.auto_window ? auto_first_row(e, &steady) / BM_MSER_BATCH : 0;
}

const int64_t *bm_events_spectra(bm_events *e) {
  if (!e->stats.auto_window) return &e->stats.spectra[0][0][0];
  int steady;
  const int b0 = auto_first_row(e, &steady) / BM_MSER_BATCH;
  int64_t *w = &e->window_spectra[0][0][0];
  const size_t cells = sizeof e->window_spectra / sizeof(int64_t);
  memset(w, 0, sizeof e->window_spectra);
  for (int b = b0; b < e->n_blocks; ++b) {
    const int32_t *c = &e->blocks[b][0][0][0];
    for (size_t i = 0; i < cells; ++i) w[i] += c[i];
  }
  return w;
}
