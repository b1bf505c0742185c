/* Settled beds: a filled mill settles once per set-up, and every later run
 * of that set-up, at any agitator speed, starts from the saved bed. */
/* clock_gettime, nanosleep, kill, gethostname: POSIX (XSI), beyond C11 */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "beadmill/checkpoint.h"
#include "beadmill/run.h"
#include "core/dirs.h"
#include "core/error.h"
#include "mill/fill.h"

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void bm_bed_dir(const char *beds_dir, const char *out_dir, char *dir, size_t size) {
  if (beds_dir) {
    snprintf(dir, size, "%s", beds_dir);
    return;
  }
  const char *slash = strrchr(out_dir, '/');
  if (slash) snprintf(dir, size, "%.*s/beds", (int)(slash - out_dir), out_dir);
  else snprintf(dir, size, "beds");
}

/* A settled bed is kept for every run of the same mill, fill, materials,
 * contact law, gravity, step, seed and mesh walls (their files' bytes too):
 * the 64-bit FNV-1a hash of those parts of the definition names its file.
 * The agitator's speed is not part of it. */
static uint64_t bed_key(const bm_sim_def *d) {
  bm_sim_def k = bm_sim_def_default();
  k.dt_s = d->dt_s;
  k.seed = d->seed;
  k.contact_model = d->contact_model;
  k.linear_stiffness_n_m = d->linear_stiffness_n_m;
  k.linear_tangential_ratio = d->linear_tangential_ratio;
  k.skin_m = d->skin_m;
  k.max_overlap_fraction = d->max_overlap_fraction;
  memcpy(k.gravity_m_s2, d->gravity_m_s2, sizeof k.gravity_m_s2);
  k.n_materials = d->n_materials;
  memcpy(k.materials, d->materials, sizeof k.materials);
  k.default_interaction = d->default_interaction;
  k.n_interactions = d->n_interactions;
  memcpy(k.interactions, d->interactions, sizeof k.interactions);
  k.n_planes = d->n_planes;
  memcpy(k.planes, d->planes, sizeof k.planes);
  k.n_meshes = d->n_meshes;
  memcpy(k.meshes, d->meshes, sizeof k.meshes);
  k.fill = d->fill;
  k.mill = d->mill;
  k.mill.speed_rpm = 0.0;
  k.mill.ramp_s = 0.0;
  const unsigned char *p = (const unsigned char *)&k;
  uint64_t h = 1469598103934665603ULL;
  /* the settling procedure's version: a changed procedure makes new beds
   * (settle-4: beads finer than 1.5 mm settle softer, src/sim/sim.c) */
  double cd[BM_MAX_SIZES];
  int cc[BM_MAX_SIZES];
  const int n_classes = bm_fill_classes(&d->fill, cd, cc);
  int fine = 0;
  for (int c = 0; c < n_classes; ++c) fine |= cc[c] > 0 && cd[c] < BM_SETTLE_FINE_DIAMETER_M;
  for (const char *v = fine ? "settle-4" : "settle-3"; *v; ++v) h = (h ^ (unsigned char)*v) * 1099511628211ULL;
  for (size_t i = 0; i < sizeof k; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  /* the default skin in force (the lists' rebuilds, and so the bed's last
   * bits, follow it): a changed default makes new beds */
  if (!(d->skin_m > 0.0)) {
    const double f = BM_SKIN_DIAMETERS;
    const unsigned char *q = (const unsigned char *)&f;
    for (size_t i = 0; i < sizeof f; ++i) h = (h ^ q[i]) * 1099511628211ULL;
  }
  /* and what the mesh files hold (a file changed under its name is another set-up) */
  for (int m = 0; m < d->n_meshes; ++m) {
    FILE *f = fopen(d->meshes[m].file, "rb");
    if (!f) continue; /* the set-up will say why */
    unsigned char buf[65536];
    size_t got;
    while ((got = fread(buf, 1, sizeof buf, f)) > 0)
      for (size_t i = 0; i < got; ++i) h = (h ^ buf[i]) * 1099511628211ULL;
    fclose(f);
  }
  return h;
}

static void tell(bm_run_callback cb, void *user, bm_run_stage stage, const bm_bed_report *bed) {
  if (!cb) return;
  const bm_run_event e = {.stage = stage, .bed = bed};
  cb(&e, user);
}

/* The settling's progress, passed on as BM_RUN_SETTLE_PROGRESS at most every
 * 2 s of wall time (the bed report then holds where it stands). */
typedef struct settle_watch {
  bm_run_callback cb;
  void *user;
  bm_bed_report *bed;
  double t0, last;
} settle_watch;

static void settle_progress(const bm_settle_report *now, void *user) {
  settle_watch *w = user;
  const double t = wall_s();
  if (!w->cb || t - w->last < 2.0) return;
  w->last = t;
  w->bed->settle = *now;
  w->bed->settle_wall_s = t - w->t0;
  tell(w->cb, w->user, BM_RUN_SETTLE_PROGRESS, w->bed);
}

static void tell_warning(bm_run_callback cb, void *user, const char *message) {
  if (!cb) return;
  const bm_run_event e = {.stage = BM_RUN_WARNING, .message = message};
  cb(&e, user);
}

/* The bed's set-up key as its file holds it: the low 32 bits, never 0 (0
 * marks a file without one). */
static uint32_t file_key(uint64_t key) {
  const uint32_t k = (uint32_t)key;
  return k ? k : 1u;
}

/* The settling process's note in a lock file: "PID HOST". */
static void lock_note(char *buf, size_t size) {
  char host[256] = "";
  if (gethostname(host, sizeof host - 1)) host[0] = '\0';
  host[sizeof host - 1] = '\0';
  snprintf(buf, size, "%ld %s\n", (long)getpid(), host[0] ? host : "-");
}

/* Who holds the lock: 1 a process of this host that is running (pid), 0
 * one that is not (its lock may be taken), -1 unknown (another host, or no
 * note yet). */
static int lock_holder(const char *lock, long *pid) {
  char text[300] = "", host[256] = "", mine[300];
  *pid = 0;
  FILE *f = fopen(lock, "r");
  if (!f) return -1;
  const int got = fscanf(f, "%ld %255s", pid, host);
  fclose(f);
  if (got != 2 || *pid <= 0) return -1;
  lock_note(mine, sizeof mine);
  snprintf(text, sizeof text, "%ld %s\n", *pid, host);
  const char *sp = strchr(mine, ' ');
  if (!sp || strcmp(strchr(text, ' '), sp)) return -1; /* another host: its pids mean nothing here */
  if (kill((pid_t)*pid, 0) == 0 || errno == EPERM) return 1;
  return 0;
}

bm_sim *bm_bed_create_settled(const bm_sim_def *def, const char *dir, bm_run_callback cb, void *user,
                              bm_bed_report *bed, bm_error *err) {
  memset(bed, 0, sizeof *bed);
  bm_sim_def resolved;
  if (def->dt_s == BM_AUTO) { /* the bed belongs to the step the run will take */
    resolved = *def;
    resolved.dt_s = bm_sim_def_auto_dt(def, NULL, err);
    if (!(resolved.dt_s > 0.0)) return NULL;
    def = &resolved;
  }
  if (!def->mill.enabled || def->n_beads > 0 || (def->fill.count <= 0 && def->fill.bulk_volume_m3 <= 0))
    return bm_sim_create(def, err);
  snprintf(bed->path, sizeof bed->path, "%s/bed-%016llx.bin", dir, (unsigned long long)bed_key(def));
  bed->used = 1;
  struct stat st;
  /* one process settles a bed at a time: others of the same set-up (a
   * study's ranks) wait for its file rather than settle it too */
  char lock[BM_PATH_MAX + 16];
  snprintf(lock, sizeof lock, "%s.lock", bed->path);
  int locked = 0;
  if (stat(bed->path, &st) && !bm_dir_make(dir)) {
    const double waited0 = wall_s();
    int told = 0;
    for (;;) {
      const int fd = open(lock, O_CREAT | O_EXCL | O_WRONLY, 0644);
      if (fd >= 0) {
        char note[300];
        lock_note(note, sizeof note);
        const int len = (int)strlen(note);
        if (write(fd, note, (size_t)len) != len) { /* the lock works without its note */ }
        close(fd);
        locked = 1;
        break;
      }
      if (!stat(bed->path, &st)) break; /* settled by the other process meanwhile */
      long pid;
      const int holder = lock_holder(lock, &pid);
      char msg[BM_PATH_MAX + 160];
      if (holder == 0) { /* a process that died settling: its lock is taken at once */
        snprintf(msg, sizeof msg, "%.4000s: left by pid %ld, which is not running: taken", lock, pid);
        tell_warning(cb, user, msg);
        remove(lock);
        continue;
      }
      if (!told) {
        if (holder == 1)
          snprintf(msg, sizeof msg, "waiting for pid %ld, which is settling this bed (%.4000s)", pid, lock);
        else
          snprintf(msg, sizeof msg, "waiting for the process that holds %.4000s (another host's, or just "
                   "started), which is settling this bed; remove the file if none is", lock);
        tell_warning(cb, user, msg);
        told = 1;
      }
      /* a lock older than a day, or after a day of waiting, is a crashed
       * process's (of another host): settle anyway */
      struct stat ls;
      if (stat(lock, &ls) || time(NULL) - ls.st_mtime > 86400 || wall_s() - waited0 > 86400) {
        remove(lock);
        continue;
      }
      struct timespec nap = {1, 0};
      nanosleep(&nap, NULL);
    }
  }
  if (!stat(bed->path, &st)) {
    if (locked) remove(lock);
    locked = 0;
    /* the bed must be this set-up's: a file copied or renamed under its name
     * is another's (another bead count, seed, mill) */
    uint32_t key = 0;
    bm_sim *sim = NULL;
    const int read = bm_checkpoint_setup_key(bed->path, &key, err) == BM_OK;
    if (read && key != file_key(bed_key(def))) {
      bm_error_set(err, BM_ERR_SETUP, "%s: %s", bed->path,
                   key ? "a bed of another set-up (its set-up key differs)"
                       : "a bed without its set-up's key (written by an older beadmill)");
    } else if (read) {
      sim = bm_sim_create_from_checkpoint(def, bed->path, err);
    }
    if (sim) {
      bed->reused = 1;
      bed->beads = bm_sim_bead_count(sim);
      tell(cb, user, BM_RUN_SETTLED, bed);
      return sim;
    }
    snprintf(bed->warning, sizeof bed->warning, "%s", err->message);
  }
  bm_sim *sim = bm_sim_create(def, err);
  if (!sim) {
    if (locked) remove(lock);
    return NULL;
  }
  bed->beads = bm_sim_bead_count(sim);
  tell(cb, user, BM_RUN_SETTLING, bed);
  const double t0 = wall_s();
  settle_watch watch = {.cb = cb, .user = user, .bed = bed, .t0 = t0, .last = t0};
  if (bm_sim_settle_reporting(sim, 0.5, 0.005, settle_progress, &watch, &bed->settle, err)) {
    bm_sim_free(sim);
    if (locked) remove(lock);
    return NULL;
  }
  bed->settle_wall_s = wall_s() - t0;
  bm_error werr;
  /* written under a name of this process's own and renamed: runs side by
   * side (a study's ranks) may settle the same bed at once; they settle it
   * alike, and each goes on from the file, whichever rename came last */
  char mine[BM_PATH_MAX + 32];
  snprintf(mine, sizeof mine, "%s.%ld", bed->path, (long)getpid());
  bed->saved = !bm_dir_make(dir) && !bm_sim_write_bed(sim, mine, file_key(bed_key(def)), &werr) && !rename(mine, bed->path);
  if (!bed->saved) remove(mine);
  if (locked) remove(lock);
  tell(cb, user, BM_RUN_SETTLED, bed);
  if (!bed->saved) return sim;
  /* go on from the saved bed, as every later run will: the first run is then
   * the same, bit for bit, as a rerun (the bed's lists are rebuilt on reading) */
  bm_sim *again = bm_sim_create_from_checkpoint(def, bed->path, &werr);
  if (!again) return sim;
  bm_sim_free(sim);
  return again;
}
