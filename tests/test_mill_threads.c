/* The mill run does not depend on the thread count, nor on a stop at a
 * checkpoint: a wet MiniZeta (default geometry: shaft, 3 x 3 pins, lids,
 * chamber; Couette slurry with drag and buoyancy) with 1500 beads of 2 mm
 * spread over the annulus and the agitator at 1200 rpm, run on 1, 2 and 3 threads, ends with
 * the same bits in the positions, velocities, spins and forces, the agitator
 * torque, the drag work, the time series (power, torque, chamber force, drag
 * power) and the collision statistics; and the same run stopped at a
 * checkpoint half-way (a gzip file), read back and run on ends with the same
 * bits as the run that never stopped. The wall forces are the ones a
 * threading fault once doubled at 2 threads: the pins, the shaft and the
 * chamber must all be touched for the comparison to mean something. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "scene.h"

static const int64_t steps = 3000; /* 3.3 ms at the default 1.1 us */

static bm_sim_def wet_mill(int threads) {
  bm_sim_def d = bm_sim_def_default();
  d.threads = threads;
  d.mill.enabled = 1;
  d.slurry.enabled = 1;
  d.default_interaction.rolling_friction = 0.01;
  /* the beads spread over the annulus around the shaft, among the pins, so
   * that every kind of wall is hit within the few steps of the test */
  d.fill = (bm_fill_def){.count = 1500, .diameter_m = 2e-3, .region = BM_FILL_BOX,
                         .box_min_m = {0.02, -0.0425, -0.0425}, .box_max_m = {0.078, 0.0425, 0.0425},
                         .speed_m_s = 1.0};
  d.stats.warmup_s = 0.0;
  d.stats.sample_interval_s = 5e-4;
  d.record_contacts = 1;
  return d;
}

/* A state's bits, to compare two runs. */
typedef struct snapshot {
  int n;
  double *x, *v, *w, *f;
  int32_t *id;
  double torque, drag_work, angle, time;
  int rows;
  bm_stats_row *row;
  bm_collision_summary summary;
  size_t records;
} snapshot;

static void take(bm_sim *s, snapshot *o) {
  o->n = bm_sim_bead_count(s);
  const size_t b = sizeof(double) * 3 * (size_t)o->n;
  o->x = malloc(b);
  o->v = malloc(b);
  o->w = malloc(b);
  o->f = malloc(b);
  o->id = malloc(sizeof(int32_t) * (size_t)o->n);
  memcpy(o->x, bm_sim_positions(s), b);
  memcpy(o->v, bm_sim_velocities(s), b);
  memcpy(o->w, bm_sim_angular_velocities(s), b);
  memcpy(o->f, bm_sim_forces(s), b);
  memcpy(o->id, bm_sim_ids(s), sizeof(int32_t) * (size_t)o->n);
  o->torque = bm_sim_agitator_torque(s);
  o->drag_work = bm_sim_drag_work(s);
  o->angle = bm_sim_agitator_angle(s);
  o->time = bm_sim_time(s);
  const bm_stats_row *r = bm_sim_stats_rows(s, &o->rows);
  o->row = malloc(sizeof *r * (size_t)(o->rows ? o->rows : 1));
  memcpy(o->row, r, sizeof *r * (size_t)o->rows);
  bm_sim_collision_summary(s, &o->summary);
}

static void release(snapshot *o) {
  free(o->x);
  free(o->v);
  free(o->w);
  free(o->f);
  free(o->id);
  free(o->row);
}

/* 1 when every bit agrees; says which part differs. */
static int same(const snapshot *a, const snapshot *b, const char *what) {
  const size_t v = sizeof(double) * 3 * (size_t)a->n;
  int ok = a->n == b->n;
  const char *diff = ok ? NULL : "bead count";
  if (ok && memcmp(a->id, b->id, sizeof(int32_t) * (size_t)a->n)) diff = "bead order";
  else if (ok && memcmp(a->x, b->x, v)) diff = "positions";
  else if (ok && memcmp(a->v, b->v, v)) diff = "velocities";
  else if (ok && memcmp(a->w, b->w, v)) diff = "spins";
  else if (ok && memcmp(a->f, b->f, v)) diff = "forces";
  else if (memcmp(&a->torque, &b->torque, sizeof a->torque)) diff = "agitator torque";
  else if (memcmp(&a->drag_work, &b->drag_work, sizeof a->drag_work)) diff = "drag work";
  else if (memcmp(&a->angle, &b->angle, sizeof a->angle) || memcmp(&a->time, &b->time, sizeof a->time))
    diff = "agitator angle or time";
  else if (a->rows != b->rows || memcmp(a->row, b->row, sizeof *a->row * (size_t)a->rows))
    diff = "time series (power, torque, chamber force, drag power)";
  else if (memcmp(&a->summary, &b->summary, sizeof a->summary)) diff = "collision statistics";
  else if (a->records != b->records) diff = "contact records";
  printf("  %s: %s\n", what, diff ? diff : "bit-identical");
  if (diff) fprintf(stderr, "  %s differ: %s\n", what, diff);
  return diff == NULL;
}

static bm_sim *run(int threads, snapshot *o) {
  bm_sim_def d = wet_mill(threads);
  bm_sim *s = scene_create(&d);
  o->records = 0;
  for (int k = 0; k < 6; ++k) {
    bm_sim_step(s, steps / 6);
    size_t got;
    bm_sim_take_contact_records(s, &got);
    o->records += got;
  }
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  take(s, o);
  return s;
}

int main(void) {
  printf("a wet mill of 1500 beads at 1200 rpm, %lld steps on 1, 2 and 3 threads\n", (long long)steps);
  snapshot one, two, three;
  bm_sim *s1 = run(1, &one);
  bm_sim *s2 = run(2, &two);
  bm_sim *s3 = run(3, &three);
  CHECK(bm_sim_threads(s2) == 2 || !bm_threads_available());
  const bm_collision_summary *cs = &one.summary;
  printf("  events: %lld bead, %lld chamber, %lld lid, %lld shaft, %lld pin; torque %.6g N m, "
         "drag work %.6g J, %zu contact records\n",
         (long long)cs->events[BM_EVENT_BEAD], (long long)cs->events[BM_EVENT_CHAMBER],
         (long long)cs->events[BM_EVENT_LID], (long long)cs->events[BM_EVENT_SHAFT],
         (long long)cs->events[BM_EVENT_PIN], one.torque, one.drag_work, one.records);
  /* the comparison means something only when every kind of wall is hit, the
   * agitator is loaded and the slurry works on the beads */
  CHECK(cs->events[BM_EVENT_BEAD] > 200 && cs->events[BM_EVENT_PIN] > 20 &&
        cs->events[BM_EVENT_SHAFT] > 20 && cs->events[BM_EVENT_CHAMBER] > 20);
  CHECK(one.torque != 0.0 && one.drag_work != 0.0 && one.rows == 6);
  CHECK(same(&one, &two, "1 and 2 threads"));
  CHECK(same(&one, &three, "1 and 3 threads"));

  printf("the same run on 2 threads, stopped at step %lld, checkpointed, read back, run on\n",
         (long long)(steps / 2));
  char path[] = "/tmp/bm_test_mill_threads_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  bm_sim_def d = wet_mill(2);
  bm_sim *a = scene_create(&d);
  size_t records = 0, got;
  for (int k = 0; k < 3; ++k) {
    bm_sim_step(a, steps / 6);
    bm_sim_take_contact_records(a, &got);
    records += got;
  }
  bm_error err;
  CHECK(bm_sim_write_checkpoint(a, path, &err) == BM_OK);
  bm_sim_free(a);
  /* the checkpoint is a gzip file */
  FILE *f = fopen(path, "rb");
  unsigned char head[2] = {0, 0};
  CHECK(f && fread(head, 1, 2, f) == 2 && head[0] == 0x1f && head[1] == 0x8b);
  if (f) fclose(f);
  bm_sim *b = bm_sim_create_from_checkpoint(&d, path, &err);
  CHECK(b != NULL);
  if (!b) {
    fprintf(stderr, "%s\n", err.message);
  } else {
    for (int k = 0; k < 3; ++k) {
      bm_sim_step(b, steps / 6);
      bm_sim_take_contact_records(b, &got);
      records += got;
    }
    snapshot restarted;
    take(b, &restarted);
    restarted.records = records;
    CHECK(same(&two, &restarted, "straight and restarted"));
    release(&restarted);
    bm_sim_free(b);
  }
  unlink(path);
  release(&one);
  release(&two);
  release(&three);
  bm_sim_free(s1);
  bm_sim_free(s2);
  bm_sim_free(s3);
  return check_summary("test_mill_threads");
}
