/* Results do not depend on the thread count: a bed of beads falling into a
 * box with friction and rolling resistance, run with 1, 2 and 3 threads,
 * ends in bit-identical positions, velocities and spins; and two runs with
 * the same thread count are identical too, and so are the collision
 * statistics (event counts, impact energies, spectra). A run that changes
 * its thread count between blocks of steps (bm_sim_set_threads, as the
 * scaling benchmark does) gives the same bits too. */
#include <omp.h>

#include "check.h"
#include "engine/contact.h"
#include "engine/integrate.h"
#include "engine/neighbor.h"
#include "scene.h"
#include "sim/sim.h"

static bm_sim *run_n(int threads, int count, int switching, size_t *collisions);
static bm_sim *run(int threads, size_t *collisions) { return run_n(threads, 2000, 0, collisions); }

/* switching: the blocks of steps run on 3, 1, 2, 2, 1, 3, ... threads of the threads made */
static bm_sim *run_n(int threads, int count, int switching, size_t *collisions) {
  bm_sim_def def = bm_sim_def_default();
  def.threads = threads;
  def.default_interaction.rolling_friction = 0.01;
  def.dt_s = 1e-6;
  const double L = 0.03;
  def.fill = (bm_fill_def){.count = count, .diameter_m = 2e-3, .box_min_m = {0, 0, 0},
                           .box_max_m = {L, L, L}, .speed_m_s = 1.0};
  def.record_contacts = 1;
  def.stats.warmup_s = 0.0;
  scene_box(&def, L, 0);
  bm_sim *s = scene_create(&def);
  for (int k = 0; k < 10; ++k) {
    if (switching) {
      static const int order[6] = {3, 1, 2, 2, 1, 3};
      bm_error err;
      CHECK(bm_sim_set_threads(s, order[k % 6], &err) == BM_OK);
      CHECK(bm_sim_threads(s) == order[k % 6]);
    }
    bm_sim_step(s, 300);
    size_t got;
    bm_sim_take_contact_records(s, &got);
    *collisions += got;
  }
  return s;
}

int main(void) {
  size_t ca = 0, cb = 0, cc = 0;
  bm_sim *a = run(1, &ca), *b = run(2, &cb), *c = run(1, &cc);
  const int n = bm_sim_bead_count(a);
  const size_t bytes = sizeof(double) * 3 * (size_t)n;
  printf("  %d beads, %zu collisions, threads used %d and %d\n", n, ca, bm_sim_threads(a),
         bm_sim_threads(b));
  CHECK(ca > 1000); /* the test means something only with many contacts */
  CHECK(ca == cb && ca == cc);
  CHECK(bm_sim_threads(b) == 2);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(b), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(b), bytes) == 0);
  CHECK(memcmp(bm_sim_angular_velocities(a), bm_sim_angular_velocities(b), bytes) == 0);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(c), bytes) == 0);
  bm_collision_summary sa, sb;
  bm_sim_collision_summary(a, &sa);
  bm_sim_collision_summary(b, &sb);
  printf("  window: %lld bead and %lld wall events\n", (long long)sa.events[BM_EVENT_BEAD],
         (long long)sa.events[BM_EVENT_PLANE]);
  CHECK(sa.events[BM_EVENT_BEAD] > 1000);
  CHECK(memcmp(&sa, &sb, sizeof sa) == 0);
  CHECK(memcmp(bm_sim_spectra(a), bm_sim_spectra(b),
               sizeof(int64_t) * BM_N_EVENT_KINDS * BM_N_SPECTRA * BM_SPECTRUM_BINS) == 0);
  /* three parts of the force loops (more threads than this machine may have cores) */
  size_t cd = 0;
  bm_sim *d = run(3, &cd);
  CHECK(cd == ca && bm_sim_threads(d) == 3);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(d), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(d), bytes) == 0);
  bm_collision_summary sd;
  bm_sim_collision_summary(d, &sd);
  CHECK(memcmp(&sa, &sd, sizeof sa) == 0);
  /* these beads have one radius: the pair loop's path for several radii,
   * the scalar pair search, the half kicks in passes of their own and the
   * pair loop without its prefetch give the same bits as the default paths */
  CHECK(a->pairs.radius_all == 1e-3);
  bm_contact_any_radius(1);
  bm_neighbor_scan_scalar(1);
  bm_integrate_split_kicks(1);
  bm_contact_no_prefetch(1);
  size_t cg = 0;
  bm_sim *h = run(2, &cg);
  bm_contact_any_radius(0);
  bm_neighbor_scan_scalar(0);
  bm_integrate_split_kicks(0);
  bm_contact_no_prefetch(0);
  printf("  general pair loop, scalar search, split kicks, no prefetch: %zu collisions\n", cg);
  CHECK(cg == ca);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(h), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(h), bytes) == 0);
  CHECK(memcmp(bm_sim_angular_velocities(a), bm_sim_angular_velocities(h), bytes) == 0);
  bm_sim_free(h);
  /* made for 3 threads, run on 3, 1 and 2 in turn */
  size_t cs = 0;
  bm_sim *sw = run_n(3, 2000, 1, &cs);
  printf("  thread count changed every 300 steps: %zu collisions\n", cs);
  CHECK(cs == ca);
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(sw), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(sw), bytes) == 0);
  CHECK(memcmp(bm_sim_angular_velocities(a), bm_sim_angular_velocities(sw), bytes) == 0);
  bm_collision_summary ss;
  bm_sim_collision_summary(sw, &ss);
  CHECK(memcmp(&sa, &ss, sizeof sa) == 0);
  bm_error err;
  CHECK(bm_sim_set_threads(sw, 4, &err) == BM_ERR_CASE && bm_sim_threads(sw) == 2);
  CHECK(bm_sim_set_threads(sw, 0, &err) == BM_ERR_CASE);
  printf("  0 threads: %s\n", err.message);
  bm_sim_free(sw);
  /* fewer beads than a wall block (256): parts that are empty at the end */
  size_t c1 = 0, c2 = 0;
  bm_sim *e = run_n(1, 100, 0, &c1), *g = run_n(2, 100, 0, &c2);
  const size_t bytes_small = sizeof(double) * 3 * (size_t)bm_sim_bead_count(e);
  printf("  100 beads: %zu collisions\n", c1);
  CHECK(c1 > 10 && c1 == c2);
  CHECK(memcmp(bm_sim_positions(e), bm_sim_positions(g), bytes_small) == 0);
  CHECK(memcmp(bm_sim_velocities(e), bm_sim_velocities(g), bytes_small) == 0);
  bm_sim_free(e);
  bm_sim_free(g);
  bm_sim_free(a);
  bm_sim_free(b);
  bm_sim_free(c);
  bm_sim_free(d);
  return check_summary("test_threads");
}
