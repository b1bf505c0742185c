/* The cell-list Verlet search finds exactly the pairs of the O(N^2)
 * reference on a random polydisperse bed, keeps finding every contact while
 * beads move less than half the skin, and the bead-bead contacts the step
 * computes are exactly the reference's overlapping pairs. */
#include "check.h"
#include "engine/neighbor.h"
#include "core/rng.h"
#include "scene.h"
#include "sim/sim.h"

static int pair_in_list(const bm_pairlist *l, int i, int j) {
  for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p)
    if (l->other[p] == j) return 1;
  return 0;
}

/* The estimated work of owners i0..i1-1 without contacts (bm_pairlist_set_parts). */
static double work_of(const bm_pairlist *l, int i0, int i1) {
  return (double)BM_PART_COST_BEAD * (i1 - i0) + (double)(l->start[i1] - l->start[i0]);
}

/* The split into parts: equal estimated work at first; then the shares
 * follow measured times (the slower part gets less, by sqrt(mean / time),
 * at most BM_PART_SHARE_STEP); and times that grow with the work, at
 * another cost per unit in each half of the owners, end equal. */
static void check_split(bm_pairlist *l) {
  const int n = l->n_owner;
  const double total = work_of(l, 0, n);
  CHECK(bm_pairlist_set_parts(l, 2, 1, 0, NULL) == 0);
  int m = l->part[1];
  const int m_equal = m;
  double w0 = work_of(l, 0, m), w_last = work_of(l, m - 1, m);
  printf("  split in 2: owners 0..%d of %d, %.4f of the estimated work\n", m, n, w0 / total);
  CHECK(w0 >= 0.5 * total && w0 - w_last < 0.5 * total); /* the first owner that reaches half */
  /* part 0 took 3 s, part 1 1 s: shares 0.5 sqrt(2 / 3) and 0.5 x 1.25 (clamped), normalised */
  l->part_time[0] = 3.0;
  l->part_time[1] = 1.0;
  CHECK(bm_pairlist_set_parts(l, 2, 1, 0, NULL) == 0);
  const double g0 = 0.5 * sqrt(2.0 / 3.0), g1 = 0.5 * BM_PART_SHARE_STEP;
  CHECK_REL(l->part_share[0], g0 / (g0 + g1), 1e-12);
  CHECK(l->part_time[0] == 0.0 && l->part_time[1] == 0.0);
  m = l->part[1];
  w0 = work_of(l, 0, m);
  w_last = work_of(l, m - 1, m);
  printf("  part 0 three times slower: share %.4f, owners 0..%d, %.4f of the work\n",
         l->part_share[0], m, w0 / total);
  CHECK(w0 >= l->part_share[0] * total && w0 - w_last < l->part_share[0] * total);
  /* untimed: the shares stay */
  const double kept = l->part_share[0];
  CHECK(bm_pairlist_set_parts(l, 2, 1, 0, NULL) == 0);
  CHECK(l->part_share[0] == kept);
  /* times = work x 1 in the lower half of the owners, x 2.5 in the upper:
   * the split moves until both parts take the same time */
  double t0 = 0.0, t1 = 0.0;
  for (int it = 0; it < 40; ++it) {
    t0 = t1 = 0.0;
    for (int p = 0; p < 2; ++p) {
      const int a = l->part[p], b = l->part[p + 1], h = n / 2;
      double t = 0.0;
      if (a < h) t += work_of(l, a, b < h ? b : h);
      if (b > h) t += 2.5 * work_of(l, a > h ? a : h, b);
      l->part_time[p] = t;
      if (p == 0) t0 = t; else t1 = t;
    }
    CHECK(bm_pairlist_set_parts(l, 2, 1, 0, NULL) == 0);
  }
  printf("  costs 1 and 2.5 per unit in the two halves: after 40 splits, times %.4g and %.4g, "
         "part 0 = owners 0..%d\n", t0, t1, l->part[1]);
  CHECK_REL(t0, t1, 1e-3); /* measured 4.3e-4 */
  CHECK(l->part[1] > m_equal); /* the upper part, dearer, got fewer owners */
}

/* The list's pairs as contacts (src: the pair's index), renumbered for a
 * random order of the beads on 1 and on 3 threads: the same set, every
 * contact where it belongs (owner the lower new index, partners ascending,
 * the state turned where the two swapped). */
static void check_remap(const bm_pairlist *l, bm_rng *rng) {
  const int n = l->n_owner;
  bm_contact_set old;
  memset(&old, 0, sizeof old);
  CHECK(bm_contact_set_reserve(&old, n, l->n, 0, 0) == 0);
  old.n = l->n;
  memcpy(old.start, l->start, sizeof(int32_t) * ((size_t)n + 1));
  memcpy(old.other, l->other, sizeof(int32_t) * (size_t)l->n);
  for (int32_t p = 0; p < l->n; ++p) old.src[p] = p;
  int32_t *new_index = malloc(sizeof(int32_t) * (size_t)n), *owner = malloc(sizeof(int32_t) * (size_t)l->n);
  for (int i = 0; i < n; ++i) new_index[i] = i;
  for (int i = n - 1; i > 0; --i) {
    const int k = (int)(bm_rng_uniform(rng) * (i + 1)), t = new_index[i];
    new_index[i] = new_index[k], new_index[k] = t;
  }
  for (int i = 0; i < n; ++i)
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) owner[p] = i;
  bm_contact_set one, three;
  memset(&one, 0, sizeof one);
  memset(&three, 0, sizeof three);
  CHECK(bm_contact_set_remap(&old, new_index, 1, &one, 1) == 0);
  CHECK(bm_contact_set_remap(&old, new_index, 1, &three, 3) == 0);
  const int same = one.n == three.n && !memcmp(one.start, three.start, sizeof(int32_t) * ((size_t)n + 1)) &&
                   !memcmp(one.other, three.other, sizeof(int32_t) * (size_t)one.n) &&
                   !memcmp(one.src, three.src, sizeof(int32_t) * (size_t)one.n);
  int64_t wrong = 0, turned = 0;
  for (int a = 0; a < n; ++a)
    for (int32_t q = one.start[a]; q < one.start[a + 1]; ++q) {
      const int b = one.other[q], s = one.src[q] >= 0 ? one.src[q] : ~one.src[q];
      const int i = owner[s], j = l->other[s], swapped = one.src[q] < 0;
      turned += swapped;
      wrong += !(a < b) || (q > one.start[a] && one.other[q - 1] >= b) ||
               new_index[swapped ? j : i] != a || new_index[swapped ? i : j] != b;
    }
  printf("  remap of %d contacts (%lld turned): %s on 1 and 3 threads, %lld misplaced\n", one.n,
         (long long)turned, same ? "the same" : "DIFFERENT", (long long)wrong);
  CHECK(one.n == l->n);
  CHECK(same);
  CHECK(wrong == 0);
  CHECK(turned > 0);
  bm_contact_set_free(&old);
  bm_contact_set_free(&one);
  bm_contact_set_free(&three);
  free(new_index);
  free(owner);
}

int main(void) {
  bm_beads b;
  memset(&b, 0, sizeof b);
  bm_rng rng;
  bm_rng_seed(&rng, 42);
  const int n = 3000;
  const double L = 0.02; /* about 1.7 times denser than a packed bed: many overlaps */
  for (int i = 0; i < n; ++i) {
    double x[3], z[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) x[k] = L * bm_rng_uniform(&rng);
    double r = 0.5e-3 * (1.5 + 1.5 * bm_rng_uniform(&rng)); /* 1.5 to 3 mm beads */
    bm_beads_add(&b, x, z, z, r, 6000.0, 0);
  }
  const double skin = 0.3e-3;
  bm_cells cells;
  memset(&cells, 0, sizeof cells);
  bm_pairlist list;
  memset(&list, 0, sizeof list);
  CHECK(bm_neighbor_build_beads(&b, skin, &cells, NULL, &list, 0, 2) == 0);
  int32_t *ref = NULL;
  int64_t nref = bm_neighbor_brute_force(&b, skin, &ref);
  printf("  %d beads: %lld reference pairs, %lld listed\n", n, (long long)nref, (long long)list.n);
  CHECK(nref == list.n);
  int64_t missing = 0;
  for (int64_t q = 0; q < nref; ++q) missing += !pair_in_list(&list, ref[2 * q], ref[2 * q + 1]);
  CHECK(missing == 0);
  /* ascending partners, each owner below its partner */
  int bad_order = 0;
  for (int i = 0; i < n; ++i)
    for (int32_t p = list.start[i]; p < list.start[i + 1]; ++p) {
      if (list.other[p] <= i) bad_order++;
      if (p > list.start[i] && list.other[p] <= list.other[p - 1]) bad_order++;
    }
  CHECK(bad_order == 0);
  free(ref);
  /* the scalar scan lists the same pairs in the same order as the vector
   * one the machine runs (where it has one) */
  const int vector = bm_neighbor_scan_vector();
  CHECK(bm_neighbor_scan_scalar(1) == 0);
  bm_cells cells_s;
  memset(&cells_s, 0, sizeof cells_s);
  bm_pairlist scalar;
  memset(&scalar, 0, sizeof scalar);
  CHECK(bm_neighbor_build_beads(&b, skin, &cells_s, NULL, &scalar, 0, 2) == 0);
  CHECK(bm_neighbor_scan_scalar(0) == vector);
  int differ = scalar.n != list.n;
  for (int i = 0; i <= n && !differ; ++i) differ = scalar.start[i] != list.start[i];
  for (int64_t q = 0; q < list.n && !differ; ++q) differ = scalar.other[q] != list.other[q];
  printf("  scan: %s; the scalar scan's list the same: %s\n", vector ? "AVX-512" : "scalar",
         differ ? "no" : "yes");
  CHECK(!differ);
  bm_pairlist_free(&scalar);
  bm_cells_free(&cells_s);
  check_split(&list);

  /* move every bead by just under half the skin: the old list still holds
   * every overlapping pair */
  for (int i = 0; i < n; ++i) {
    double u[3];
    bm_rng_unit_vector(&rng, u);
    for (int k = 0; k < 3; ++k) b.x[3 * i + k] += 0.499 * skin * u[k];
  }
  int64_t ntouch = bm_neighbor_brute_force(&b, 0.0, &ref);
  missing = 0;
  for (int64_t q = 0; q < ntouch; ++q) missing += !pair_in_list(&list, ref[2 * q], ref[2 * q + 1]);
  printf("  after moving by 0.499 skin: %lld overlapping pairs, %lld not listed\n",
         (long long)ntouch, (long long)missing);
  CHECK(ntouch > 1000);
  CHECK(missing == 0);
  free(ref);
  check_remap(&list, &rng);
  bm_pairlist_free(&list);
  bm_cells_free(&cells);

  /* through the whole pipeline: touching pairs after one force pass */
  {
    bm_sim_def def = scene_def(0.8, 0.2);
    def.max_overlap_fraction = 10.0; /* a test bed, not a physical one */
    bm_bead_def *beads = calloc((size_t)n, sizeof *beads);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) beads[i].position_m[k] = b.x[3 * i + k];
      beads[i].diameter_m = 2.0 * b.radius[i];
    }
    def.beads = beads;
    def.n_beads = n;
    bm_error err;
    bm_sim *s = bm_sim_create(&def, &err);
    CHECK(s != NULL);
    if (!s) fprintf(stderr, "%s\n", err.message);
    if (s) {
      int64_t bb, bw;
      bm_sim_contact_counts(s, &bb, &bw);
      printf("  pipeline: %lld touching pairs, reference %lld\n", (long long)bb, (long long)ntouch);
      CHECK(bb == ntouch);
      bm_sim_free(s);
    }
    free(beads);
  }
  bm_beads_free(&b);
  return check_summary("test_neighbor");
}
