/* A case run into an output folder: the output schedule (progress,
 * trajectory frames, probe samples after the warm-up, ParaView frames,
 * checkpoints), the restart, and the files written at the end. */
/* clock_gettime, fcntl locks, pread, realpath: POSIX (XSI), beyond C11 */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "beadmill/checkpoint.h"
#include "beadmill/geometry.h"
#include "beadmill/output.h"
#include "beadmill/pictures.h"
#include "beadmill/report.h"
#include "beadmill/plot.h"
#include "beadmill/probes.h"
#include "beadmill/run.h"
#include "beadmill/vtk.h"
#include "core/dirs.h"
#include "core/error.h"
#include "core/json.h"
#include "core/steps.h"
#include "core/wholefile.h"

#define PATH_MAX_REAL 4096 /* realpath's buffer (PATH_MAX on Linux) */

size_t bm_run_result_size(void) { return sizeof(bm_run_result); }

bm_run_def bm_run_def_default(void) {
  return (bm_run_def){.progress_wall_s = 1.0};
}

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* An output interval of seconds s in steps of dt: at least 1 (an interval
 * of 1e300 s: never again, not a cast beyond int64's range). */
static int64_t every_steps(double s, double dt) { return bm_steps_bounded(fmax(1.0, round(s / dt))); }

/* The first multiple of every after s, or limit if that comes first. */
static int64_t next_multiple(int64_t s, int64_t every, int64_t limit) {
  int64_t n = (s / every + 1) * every;
  return n < limit ? n : limit;
}

/* ParaView frames: vtk/beads_NNNN.vtp and vtk/agitator_NNNN.vtp (NNNN the
 * frame's number, whatever parts a frame has), listed in beads.pvd
 * (rewritten whole at every frame, so it is always complete). */
typedef struct vtk_frames {
  int n, cap;    /* pvd entries */
  int n_frames;  /* frames written */
  double *times;
  int *parts;
  char (*files)[64];
  const char **names; /* cap pointers into files, for bm_vtk_write_pvd */
} vtk_frames;

static int vtk_add(vtk_frames *v, double t, int part, const char *file) {
  if (v->n == v->cap) {
    int cap = v->cap ? 2 * v->cap : 32;
    double *tt = realloc(v->times, sizeof(double) * cap);
    if (tt) v->times = tt;
    int *pp = realloc(v->parts, sizeof(int) * cap);
    if (pp) v->parts = pp;
    char(*ff)[64] = realloc(v->files, sizeof *ff * cap);
    if (ff) v->files = ff;
    const char **nn = realloc(v->names, sizeof *nn * cap);
    if (nn) v->names = nn;
    if (!tt || !pp || !ff || !nn) return -1;
    v->cap = cap;
  }
  v->times[v->n] = t;
  v->parts[v->n] = part;
  snprintf(v->files[v->n], 64, "%s", file);
  v->n++;
  return 0;
}

/* The frame's bead arrays gathered in id order: row k is the bead with id k
 * (bm_sim_bead_index; ids are 0 .. n-1, one each: beads are never removed
 * and a checkpoint's ids are checked), so a bead keeps its row in every
 * frame whatever the engine's storage order. */
typedef struct vtk_rows {
  double *x, *v, *w, *f, *radius, *energy;
  int32_t *id, *coord, *coord_stored;
  uint8_t *material;
} vtk_rows;

static void vtk_rows_free(vtk_rows *r) {
  free(r->x);
  free(r->v);
  free(r->w);
  free(r->f);
  free(r->radius);
  free(r->energy);
  free(r->id);
  free(r->coord);
  free(r->coord_stored);
  free(r->material);
}

/* 0, -1 when out of memory, -2 when an id has no bead (nothing to write). */
static int vtk_rows_gather(const bm_sim *sim, vtk_rows *r) {
  const int n = bm_sim_bead_count(sim);
  const size_t m = n ? (size_t)n : 1;
  memset(r, 0, sizeof *r);
  r->x = malloc(sizeof(double) * 3 * m);
  r->v = malloc(sizeof(double) * 3 * m);
  r->w = malloc(sizeof(double) * 3 * m);
  r->f = malloc(sizeof(double) * 3 * m);
  r->radius = malloc(sizeof(double) * m);
  r->energy = malloc(sizeof(double) * m);
  r->id = malloc(sizeof(int32_t) * m);
  r->coord = malloc(sizeof(int32_t) * m);
  r->coord_stored = malloc(sizeof(int32_t) * m);
  r->material = malloc(m);
  if (!r->x || !r->v || !r->w || !r->f || !r->radius || !r->energy || !r->id || !r->coord ||
      !r->coord_stored || !r->material)
    return -1;
  const double *ev, *en;
  bm_sim_bead_impacts(sim, &ev, &en);
  bm_sim_coordination(sim, r->coord_stored);
  const double *x = bm_sim_positions(sim), *v = bm_sim_velocities(sim),
               *w = bm_sim_angular_velocities(sim), *f = bm_sim_forces(sim),
               *radius = bm_sim_radii(sim);
  const uint8_t *mat = bm_sim_materials(sim);
  for (int k = 0; k < n; ++k) {
    const int i = bm_sim_bead_index(sim, k);
    if (i < 0 || i >= n || bm_sim_ids(sim)[i] != k) return -2;
    for (int c = 0; c < 3; ++c) {
      r->x[3 * k + c] = x[3 * i + c];
      r->v[3 * k + c] = v[3 * i + c];
      r->w[3 * k + c] = w[3 * i + c];
      r->f[3 * k + c] = f[3 * i + c];
    }
    r->radius[k] = radius[i];
    r->energy[k] = en ? en[i] : 0.0;
    r->id[k] = k;
    r->coord[k] = r->coord_stored[i];
    r->material[k] = mat[i];
  }
  return 0;
}

static bm_error_code vtk_frame(const bm_sim *sim, const char *out_dir, vtk_frames *v, bm_error *err) {
  char path[BM_PATH_MAX + 80], file[64];
  const int k = v->n_frames;
  const bm_sim_def *def = bm_sim_definition(sim);
  vtk_rows rows;
  const int gathered = vtk_rows_gather(sim, &rows);
  if (gathered) {
    vtk_rows_free(&rows);
    return gathered == -1 ? bm_error_set(err, BM_ERR_MEMORY, "out of memory writing a ParaView frame")
                          : bm_error_set(err, BM_ERR_DATA, "bead ids are not 0 .. n-1: no ParaView frame");
  }
  const char *materials[BM_MAX_MATERIALS];
  for (int m = 0; m < def->n_materials; ++m) materials[m] = def->materials[m].name;
  bm_vtk_beads b = {.n = bm_sim_bead_count(sim), .x = rows.x, .v = rows.v, .w = rows.w,
                    .radius = rows.radius, .id = rows.id, .impact_energy = rows.energy,
                    .force = rows.f, .material = rows.material, .coordination = rows.coord,
                    .n_materials = def->n_materials, .material_names = materials};
  snprintf(file, sizeof file, "vtk/beads_%04d.vtp", k);
  snprintf(path, sizeof path, "%s/%s", out_dir, file);
  int rc = bm_vtk_write_beads(path, &b, err);
  vtk_rows_free(&rows);
  if (rc) return err->code;
  if (vtk_add(v, bm_sim_time(sim), 0, file)) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (ParaView frames)");
  const bm_mill_def *m = &def->mill;
  if (m->enabled) {
    bm_surface surf = {0};
    snprintf(file, sizeof file, "vtk/agitator_%04d.vtp", k);
    snprintf(path, sizeof path, "%s/%s", out_dir, file);
    if (bm_mill_surface(m, bm_sim_agitator_angle(sim), 48, BM_SURFACE_AGITATOR, &surf, err) ||
        bm_vtk_write_surface(path, &surf, err)) {
      bm_surface_free(&surf);
      return err->code;
    }
    bm_surface_free(&surf);
    if (vtk_add(v, bm_sim_time(sim), 1, file)) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (ParaView frames)");
  }
  v->n_frames++;
  for (int i = 0; i < v->n; ++i) v->names[i] = v->files[i];
  snprintf(path, sizeof path, "%s/beads.pvd", out_dir);
  return bm_vtk_write_pvd(path, v->n, v->times, v->parts, v->names, err) ? err->code : BM_OK;
}

/* The chamber as one surface (it does not move). */
static bm_error_code vtk_chamber(const bm_sim *sim, const char *out_dir, bm_error *err) {
  const bm_mill_def *m = &bm_sim_definition(sim)->mill;
  if (!m->enabled) return BM_OK;
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/vtk/chamber.vtp", out_dir);
  bm_surface surf = {0};
  int rc = bm_mill_surface(m, 0.0, 48, BM_SURFACE_CHAMBER, &surf, err) || bm_vtk_write_surface(path, &surf, err);
  bm_surface_free(&surf);
  return rc ? err->code : BM_OK;
}

/* A stream's place at the last checkpoint: the file it was being written
 * to (its name in the folder) and how many bytes it held, so that a restart
 * goes on from exactly there (checkpoint.json). */
typedef struct stream_mark {
  char file[256];
  long long bytes; /* -1: none */
} stream_mark;

/* One checkpoint's entry in checkpoint.json. */
typedef struct note_entry {
  int64_t step; /* -1: none */
  double time_s, wall_total_s;
  stream_mark traj, cont;
} note_entry;

/* What checkpoint.json beside a checkpoint tells about the run that wrote
 * it, read when a run goes on from it. */
typedef struct ckpt_note {
  double wall_total_s;       /* stepping wall time so far; 0 when unknown */
  bm_bed_report bed;         /* the settled bed it started from (bed.used) */
  stream_mark traj, cont;    /* trajectory.csv, contacts.csv */
} ckpt_note;

/* Everything a run holds open, freed in one place. */
typedef struct run_state {
  const bm_run_def *def;
  bm_run_result *res;
  bm_sim *sim;
  bm_stream traj, cont;
  int traj_continued;          /* trajectory.csv goes on from the run restarted from */
  bm_probes *probes;
  vtk_frames frames;
  double last_progress;
  bm_collision_summary check;  /* the last check of E_w */
  int checked;
  int unsteady; /* reached the longest run without E_w steady at the target */
  double wall_before; /* stepping wall time of the runs restarted from, s */
  ckpt_note before;   /* checkpoint.json of the checkpoint restarted from */
  stream_mark traj_end, cont_end; /* the streams' whole files at the end */
  note_entry last;    /* the last checkpoint's entry, "previous" in the next checkpoint.json */
  char restart_dir[BM_PATH_MAX]; /* the folder of that checkpoint */
  int restart_here;   /* 1: it is the output folder itself (a study's resume) */
  char note[BM_MESSAGE_MAX]; /* a warning found before the run started, told after */
  int lock_fd;        /* the output folder's lock, held for the run's life; -1: none */
  int made_dir;       /* 1: this run created the output folder */
  int wrote;          /* 1: this run has written into the folder */
  int n_failed;       /* outputs that could not be written */
  char failed[BM_MESSAGE_MAX]; /* the first of them: why */
} run_state;

/* A stream's mark now: flushed, so the bytes counted are in the file. */
static void stream_mark_now(const bm_stream *st, stream_mark *m) {
  m->bytes = -1;
  m->file[0] = '\0';
  if (!st->f) return;
  fflush(st->f);
  const long at = ftell(st->f);
  const char *slash = strrchr(st->file->tmp, '/');
  snprintf(m->file, sizeof m->file, "%.200s", slash ? slash + 1 : st->file->tmp);
  m->bytes = at;
}

static void json_mark(FILE *f, const char *name, const stream_mark *m) {
  if (m->bytes < 0) return;
  fprintf(f, ", \"%s_file\": ", name);
  bm_json_string(f, m->file);
  fprintf(f, ", \"%s_bytes\": %lld", name, m->bytes);
}

static void json_entry(FILE *f, const note_entry *n) {
  fprintf(f, "\"step\": %lld, \"simulated_time_s\": %.17g, \"wall_time_total_s\": %.6f", (long long)n->step,
          n->time_s, n->wall_total_s);
  json_mark(f, "trajectory", &n->traj);
  json_mark(f, "contacts", &n->cont);
}

/* The run's state now for checkpoint.json (final: the streams closed under
 * their own names). */
static note_entry note_now(run_state *r, double wall_total, int final) {
  note_entry n = {.step = bm_sim_steps(r->sim), .time_s = bm_sim_time(r->sim), .wall_total_s = wall_total};
  if (final) {
    n.traj = r->traj_end;
    n.cont = r->cont_end;
  } else {
    stream_mark_now(&r->traj, &n.traj);
    stream_mark_now(&r->cont, &n.cont);
  }
  return n;
}

/* checkpoint.json, written just BEFORE the checkpoint it describes: its
 * step, the run's stepping wall time so far (a run that goes on reports its
 * whole time), the settled bed the run started from, where the streams
 * stand, and under "previous" the same for the checkpoint before, which is
 * the one on disk if the run is killed (or the disk is full) before the new
 * checkpoint is in place. */
static void write_note(run_state *r, const char *ckpt_dir, double wall_total, int final) {
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/checkpoint.json", ckpt_dir);
  const note_entry now = note_now(r, wall_total, final);
  if (final) { /* the whole files hold what the earlier marks counted */
    if (r->last.traj.bytes >= 0) snprintf(r->last.traj.file, sizeof r->last.traj.file, "%s", now.traj.file);
    if (r->last.cont.bytes >= 0) snprintf(r->last.cont.file, sizeof r->last.cont.file, "%s", now.cont.file);
    if (now.traj.bytes < 0) r->last.traj.bytes = -1;
    if (now.cont.bytes < 0) r->last.cont.bytes = -1;
  }
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", NULL);
  if (f) {
    fputc('{', f);
    json_entry(f, &now);
    const bm_bed_report *bed = &r->res->bed;
    if (bed->used) {
      fputs(", \"settled_bed\": ", f);
      bm_json_string(f, bed->path);
      fprintf(f, ", \"settled_bed_reused\": %s, \"settle_time_s\": %.17g, \"settle_wall_time_s\": %.6f",
              bed->reused ? "true" : "false", bed->settle.settle_time_s, bed->settle_wall_s);
    }
    if (r->last.step >= 0 && r->last.step != now.step) {
      fputs(", \"previous\": {", f);
      json_entry(f, &r->last);
      fputc('}', f);
    }
    fputs("}\n", f);
    bm_whole_close(&wf, ferror(f), NULL);
  }
  r->last = now;
}

/* One entry of checkpoint.json (the top, or "previous"), when it is the
 * checkpoint's (the same step): 1, with its wall time and marks. */
static int read_entry(bm_json *j, yaml_node_t *m, int64_t step, ckpt_note *n) {
  bm_error e;
  double x;
  if (!m || bm_json_num(j, m, "step", &x, &e) || x != (double)step) return 0;
  if (!bm_json_num(j, m, "wall_time_total_s", &x, &e) && x > 0.0) n->wall_total_s = x;
  stream_mark *marks[2] = {&n->traj, &n->cont};
  const char *names[2] = {"trajectory", "contacts"};
  for (int k = 0; k < 2; ++k) {
    char key[64];
    snprintf(key, sizeof key, "%s_file", names[k]);
    if (!bm_json_get(j, m, key) || bm_json_str(j, m, key, marks[k]->file, sizeof marks[k]->file, &e) ||
        strchr(marks[k]->file, '/'))
      continue;
    snprintf(key, sizeof key, "%s_bytes", names[k]);
    if (!bm_json_num(j, m, key, &x, &e) && x >= 0.0 && x < 9e18) marks[k]->bytes = (long long)x;
  }
  return 1;
}

/* checkpoint.json beside ckpt_path, its entry of that checkpoint's step;
 * else a note that knows nothing. */
static void read_note(const char *ckpt_path, int64_t step, ckpt_note *n) {
  memset(n, 0, sizeof *n);
  n->traj.bytes = n->cont.bytes = -1;
  char path[BM_PATH_MAX + 32];
  const char *slash = strrchr(ckpt_path, '/');
  snprintf(path, sizeof path, "%.*s%scheckpoint.json", slash ? (int)(slash - ckpt_path) : 0, ckpt_path,
           slash ? "/" : "");
  struct stat st;
  if (stat(path, &st)) return;
  bm_json j;
  bm_error e;
  if (bm_json_load(&j, path, &e)) return;
  yaml_node_t *m = bm_json_root(&j);
  if (read_entry(&j, m, step, n) || read_entry(&j, bm_json_get(&j, m, "previous"), step, n)) {
    double x;
    if (bm_json_get(&j, m, "settled_bed") &&
        !bm_json_str(&j, m, "settled_bed", n->bed.path, sizeof n->bed.path, &e)) {
      n->bed.used = 1;
      bm_json_bool(&j, m, "settled_bed_reused", &n->bed.reused, &e);
      if (!bm_json_num(&j, m, "settle_time_s", &x, &e)) n->bed.settle.settle_time_s = x;
      if (!bm_json_num(&j, m, "settle_wall_time_s", &x, &e)) n->bed.settle_wall_s = x;
    }
  }
  bm_json_free(&j);
}

static void tell(run_state *r, bm_run_stage stage, const char *message) {
  if (!r->def->callback) return;
  const bm_sim_def *d = bm_sim_definition(r->sim);
  const bm_run_event e = {.stage = stage, .sim = r->sim, .t_end_s = bm_sim_def_max_duration_s(d),
                          .summary = stage == BM_RUN_PROGRESS && r->checked ? &r->check : NULL,
                          .step0 = bm_sim_steps(r->sim) - (stage == BM_RUN_ENDED ? r->res->steps_run : 0),
                          .restarted = r->res->restarted, .restart_path = r->res->restart_path,
                          .message = message};
  r->def->callback(&e, r->def->user);
}

/* A failed output that does not stop the run: "before: message after". */
static void warn(run_state *r, const char *before, const bm_error *err, const char *after) {
  char msg[BM_MESSAGE_MAX + 64];
  snprintf(msg, sizeof msg, "%s%s%s", before, err->message, after);
  tell(r, BM_RUN_WARNING, msg);
}

/* ------------------------------------------------------- the output folder */

#define LOCK_FILE "beadmill.lock"

/* Whether dir holds files besides a lock file (a killed run's stays, unheld). */
static int holds_files(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return 0;
  struct dirent *e;
  int any = 0;
  while (!any && (e = readdir(d)))
    any = strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, LOCK_FILE);
  closedir(d);
  return any;
}

/* Whether a folder that holds files holds a beadmill run's (what --force
 * may clear), or is empty. */
static int run_folder(const char *dir) {
  if (!holds_files(dir)) return 1;
  const char *marks[] = {"config.yaml", "summary.json", "checkpoint.bin", "checkpoint.json", LOCK_FILE};
  char path[BM_PATH_MAX + 32];
  struct stat st;
  for (int k = 0; k < 5; ++k) {
    snprintf(path, sizeof path, "%s/%s", dir, marks[k]);
    if (!stat(path, &st)) return 1;
  }
  return 0;
}

/* The output folder locked for the run's life: DIR/beadmill.lock under an
 * fcntl write lock, holding the pid. The system drops the lock when the
 * process ends, however it ends, so a killed run's file does not block the
 * next run; a second run while one is running is refused at once. */
static bm_error_code lock_folder(run_state *r, bm_error *err) {
  const char *dir = r->def->out_dir;
  struct stat st;
  r->made_dir = stat(dir, &st) != 0;
  if (bm_dir_make(dir)) return bm_error_set(err, BM_ERR_IO, "cannot create %s: %s", dir, strerror(errno));
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/" LOCK_FILE, dir);
  for (int tries = 0; tries < 100; ++tries) {
    const int fd = open(path, O_RDWR | O_CREAT, 0644);
    if (fd < 0) return bm_error_set(err, BM_ERR_IO, "%s: cannot create the folder's lock: %s", path, strerror(errno));
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl)) {
      const int e = errno;
      char text[32] = "";
      const ssize_t got = pread(fd, text, sizeof text - 1, 0);
      close(fd);
      if (e != EACCES && e != EAGAIN) return bm_error_set(err, BM_ERR_IO, "%s: cannot lock: %s", path, strerror(e));
      const long pid = got > 0 ? strtol(text, NULL, 10) : 0;
      char who[48] = "pid not yet written";
      if (pid > 0) snprintf(who, sizeof who, "pid %ld", pid);
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s is in use by another beadmill run (%s, holding %s): "
                          "wait for it to end or choose another --out (nothing was written)", dir, who, path);
    }
    /* the run that held it may have removed the file just before: the lock
     * must be on the file that is in the folder now */
    struct stat a, b;
    if (fstat(fd, &a) || stat(path, &b) || a.st_ino != b.st_ino || a.st_dev != b.st_dev) {
      close(fd);
      continue;
    }
    char text[32];
    const int len = snprintf(text, sizeof text, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) || pwrite(fd, text, (size_t)len, 0) != len) { /* the lock works without its note */ }
    r->lock_fd = fd;
    return BM_OK;
  }
  return bm_error_set(err, BM_ERR_IO, "%s: cannot lock (its lock file keeps being replaced)", dir);
}

/* The lock let go; a folder this run made and left empty (it stopped on its
 * input) is removed, so that nothing was written. */
static void unlock_folder(run_state *r) {
  if (r->lock_fd < 0) return;
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/" LOCK_FILE, r->def->out_dir);
  remove(path);
  close(r->lock_fd);
  r->lock_fd = -1;
  if (r->made_dir) rmdir(r->def->out_dir); /* fails, as it should, unless empty */
}

/* The file name (no folder) of an open stream's temporary file. */
static const char *stream_tmp_name(const bm_stream *st) {
  if (!st->f) return NULL;
  const char *slash = strrchr(st->file->tmp, '/');
  return slash ? slash + 1 : st->file->tmp;
}

static int same_name(const char *a, const char *b) { return a && b && !strcmp(a, b); }

/* A forced run's folder cleared of the run that was there, before this run
 * writes its first file, so that the folder never holds two runs' files:
 * summary.json and config.yaml first (what says which run is there and
 * that it finished), then every other file and vtk/. Kept: the lock, this
 * run's open streams, and, when the run goes on from this folder's own
 * checkpoint (a study's resume), that checkpoint with its checkpoint.json and
 * probes.bin: the same run's, replaced by its next checkpoint. Subfolders
 * other than vtk/ are no run's and stay. */
static bm_error_code clear_folder(run_state *r, bm_error *err) {
  const char *dir = r->def->out_dir;
  char path[BM_PATH_MAX + 300];
  const char *first[] = {"summary.json", "config.yaml", "report.html"};
  for (int k = 0; k < 3; ++k) {
    snprintf(path, sizeof path, "%s/%s", dir, first[k]);
    if (remove(path) && errno != ENOENT) return bm_error_set(err, BM_ERR_IO, "%s: cannot remove the old run's file: %s", path, strerror(errno));
  }
  for (int pass = 0; pass < 2; ++pass) { /* vtk/'s files, then the folder's */
    char here[BM_PATH_MAX + 8];
    snprintf(here, sizeof here, pass ? "%s" : "%s/vtk", dir);
    DIR *d = opendir(here);
    if (!d) continue;
    struct dirent *e;
    bm_error_code rc = BM_OK;
    while (!rc && (e = readdir(d))) {
      const char *n = e->d_name;
      if (!strcmp(n, ".") || !strcmp(n, "..")) continue;
      if (pass && (!strcmp(n, LOCK_FILE) || same_name(n, stream_tmp_name(&r->traj)) ||
                   same_name(n, stream_tmp_name(&r->cont))))
        continue;
      if (pass && r->restart_here &&
          (!strcmp(n, "checkpoint.bin") || !strcmp(n, "checkpoint.json") || !strcmp(n, "probes.bin")))
        continue;
      snprintf(path, sizeof path, "%s/%s", here, n);
      struct stat st;
      if (lstat(path, &st)) continue;
      if (S_ISDIR(st.st_mode)) {
        if (pass && !strcmp(n, "vtk") && rmdir(path) && errno != ENOENT)
          rc = bm_error_set(err, BM_ERR_IO, "%s: cannot remove the old run's folder: %s", path, strerror(errno));
        continue;
      }
      if (remove(path) && errno != ENOENT)
        rc = bm_error_set(err, BM_ERR_IO, "%s: cannot remove the old run's file: %s", path, strerror(errno));
    }
    closedir(d);
    if (rc) return rc;
  }
  return BM_OK;
}

/* ------------------------------------------------------------ the restart */

/* A key that made the beads a checkpoint holds: a restart goes on with them
 * and cannot change it. */
static bm_error_code fixed_key(const char *key, const char *was, const char *now, const char *cfg,
                               bm_error *err) {
  return bm_error_set(err, BM_ERR_ARGUMENT,
                      "--restart: %s is %s in the run restarted from (%s), %s here: a restart goes "
                      "on with the checkpoint's beads and cannot change it; leave it as it was, or "
                      "start a new run (nothing was written)", key, was, cfg, now);
}

static bm_error_code fixed_num(const char *key, double was, double now, double scale, const char *cfg,
                               bm_error *err) {
  if (was == now || (isnan(was) && isnan(now))) return BM_OK;
  char a[40], b[40];
  snprintf(a, sizeof a, "%.9g", was * scale);
  snprintf(b, sizeof b, "%.9g", now * scale);
  return fixed_key(key, a, b, cfg, err);
}

static bm_error_code fixed_vec(const char *key, const double *was, const double *now, const char *cfg,
                               bm_error *err) {
  if (was[0] == now[0] && was[1] == now[1] && was[2] == now[2]) return BM_OK;
  char a[80], b[80];
  snprintf(a, sizeof a, "[%.9g, %.9g, %.9g]", was[0], was[1], was[2]);
  snprintf(b, sizeof b, "[%.9g, %.9g, %.9g]", now[0], now[1], now[2]);
  return fixed_key(key, a, b, cfg, err);
}

static bm_error_code fixed_str(const char *key, const char *was, const char *now, const char *cfg,
                               bm_error *err) {
  if (!strcmp(was, now)) return BM_OK;
  char a[BM_NAME_MAX + 4], b[BM_NAME_MAX + 4];
  snprintf(a, sizeof a, "'%s'", was);
  snprintf(b, sizeof b, "'%s'", now);
  return fixed_key(key, a, b, cfg, err);
}

/* The keys that made the beads (beads.*, run.seed, the materials' names and
 * densities) compared with config.yaml beside the checkpoint: a changed one
 * is refused, naming it, rather than recorded in config.yaml and not run.
 * Without that config.yaml nothing can be compared: note says so. */
static bm_error_code check_restart_keys(const bm_sim_def *now, run_state *r, bm_error *err) {
  char cfg[BM_PATH_MAX + 32];
  snprintf(cfg, sizeof cfg, "%s/config.yaml", r->restart_dir);
  struct stat st;
  if (stat(cfg, &st)) {
    snprintf(r->note, sizeof r->note, "%.800s: not found: the keys a restart cannot change (beads.*, run.seed, "
             "materials) are not checked against the run restarted from", cfg);
    return BM_OK;
  }
  bm_error lerr;
  bm_case *c = bm_case_load(cfg, NULL, 0, &lerr);
  if (!c) {
    snprintf(r->note, sizeof r->note, "the keys a restart cannot change are not checked: %.*s", 400, lerr.message);
    return BM_OK;
  }
  const bm_sim_def *was = bm_case_sim_def(c);
  const bm_fill_def *fw = &was->fill, *fn = &now->fill;
  bm_error_code rc = BM_OK;
  char key[128];
  if (was->seed != now->seed) {
    char a[32], b[32];
    snprintf(a, sizeof a, "%llu", (unsigned long long)was->seed);
    snprintf(b, sizeof b, "%llu", (unsigned long long)now->seed);
    rc = fixed_key("run.seed", a, b, cfg, err);
  }
  if (!rc) rc = fixed_num("beads.count", fw->count, fn->count, 1.0, cfg, err);
  if (!rc) rc = fixed_num("beads.diameter_mm", fw->diameter_m, fn->diameter_m, 1e3, cfg, err);
  if (!rc) rc = fixed_num("beads.bulk_volume_cm3", fw->bulk_volume_m3, fn->bulk_volume_m3, 1e6, cfg, err);
  if (!rc) rc = fixed_num("beads.packing_fraction", fw->packing_fraction, fn->packing_fraction, 1.0, cfg, err);
  if (!rc) rc = fixed_str("beads.material", fw->material, fn->material, cfg, err);
  if (!rc) rc = fixed_str("beads.region", bm_fill_region_name(fw->region), bm_fill_region_name(fn->region), cfg, err);
  if (!rc) rc = fixed_vec("beads.box_min_m", fw->box_min_m, fn->box_min_m, cfg, err);
  if (!rc) rc = fixed_vec("beads.box_max_m", fw->box_max_m, fn->box_max_m, cfg, err);
  if (!rc) rc = fixed_num("beads.speed_m_s", fw->speed_m_s, fn->speed_m_s, 1.0, cfg, err);
  if (!rc && fw->n_sizes != fn->n_sizes) rc = fixed_num("beads.sizes (entries)", fw->n_sizes, fn->n_sizes, 1.0, cfg, err);
  for (int k = 0; !rc && k < fn->n_sizes; ++k) {
    snprintf(key, sizeof key, "beads.sizes.%d.diameter_mm", k);
    rc = fixed_num(key, fw->sizes[k].diameter_m, fn->sizes[k].diameter_m, 1e3, cfg, err);
    snprintf(key, sizeof key, "beads.sizes.%d.fraction", k);
    if (!rc) rc = fixed_num(key, fw->sizes[k].fraction, fn->sizes[k].fraction, 1.0, cfg, err);
  }
  if (!rc && was->n_beads != now->n_beads) rc = fixed_num("beads.list (beads)", was->n_beads, now->n_beads, 1.0, cfg, err);
  for (int k = 0; !rc && k < now->n_beads; ++k) {
    const bm_bead_def *bw = &was->beads[k], *bn = &now->beads[k];
    snprintf(key, sizeof key, "beads.list.%d.position_m", k);
    rc = fixed_vec(key, bw->position_m, bn->position_m, cfg, err);
    snprintf(key, sizeof key, "beads.list.%d.velocity_m_s", k);
    if (!rc) rc = fixed_vec(key, bw->velocity_m_s, bn->velocity_m_s, cfg, err);
    snprintf(key, sizeof key, "beads.list.%d.angular_velocity_rad_s", k);
    if (!rc) rc = fixed_vec(key, bw->angular_velocity_rad_s, bn->angular_velocity_rad_s, cfg, err);
    snprintf(key, sizeof key, "beads.list.%d.diameter_mm", k);
    if (!rc) rc = fixed_num(key, bw->diameter_m, bn->diameter_m, 1e3, cfg, err);
    snprintf(key, sizeof key, "beads.list.%d.material", k);
    if (!rc) rc = fixed_str(key, bw->material, bn->material, cfg, err);
  }
  if (!rc && was->n_materials != now->n_materials)
    rc = fixed_num("materials (entries)", was->n_materials, now->n_materials, 1.0, cfg, err);
  for (int k = 0; !rc && k < now->n_materials; ++k) {
    snprintf(key, sizeof key, "materials (the %d. name)", k + 1);
    rc = fixed_str(key, was->materials[k].name, now->materials[k].name, cfg, err);
    snprintf(key, sizeof key, "materials.%.*s.density_kg_m3", BM_NAME_MAX, now->materials[k].name);
    if (!rc) rc = fixed_num(key, was->materials[k].density_kg_m3, now->materials[k].density_kg_m3, 1.0, cfg, err);
  }
  bm_case_free(c);
  return rc;
}

/* An output that could not be written: told at once, and the first kept
 * for the run's status ("output_failed", with the file named), so that the
 * status and the files agree; the other outputs are still written. */
static void output_failed(run_state *r, const bm_error *err) {
  if (!r->n_failed++) snprintf(r->failed, sizeof r->failed, "%s", err->message);
  tell(r, BM_RUN_WARNING, err->message);
}

/* The simulation to run: from the restart's checkpoint, or from the start
 * (the settled bed of a filled mill). Errors name the case file. */
static bm_error_code open_sim(const bm_case *c, run_state *r, bm_error *err) {
  const bm_run_def *def = r->def;
  bm_run_result *res = r->res;
  const bm_sim_def *sd = bm_case_sim_def(c);
  if (def->restart) {
    struct stat st;
    if (!stat(def->restart, &st) && S_ISDIR(st.st_mode))
      snprintf(res->restart_path, sizeof res->restart_path, "%s/checkpoint.bin", def->restart);
    else
      snprintf(res->restart_path, sizeof res->restart_path, "%s", def->restart);
    res->restarted = 1;
    const char *slash = strrchr(res->restart_path, '/');
    snprintf(r->restart_dir, sizeof r->restart_dir, "%.*s", slash ? (int)(slash - res->restart_path) : 1,
             slash ? res->restart_path : ".");
    char here[PATH_MAX_REAL], there[PATH_MAX_REAL];
    r->restart_here = realpath(r->restart_dir, there) && realpath(def->out_dir, here) && !strcmp(here, there);
    if (check_restart_keys(sd, r, err)) return err->code;
    r->sim = bm_sim_create_from_checkpoint(sd, res->restart_path, err);
    if (r->sim) {
      /* the run goes on as the one restarted from: its wall time, its bed */
      read_note(res->restart_path, bm_sim_steps(r->sim), &r->before);
      r->wall_before = r->before.wall_total_s;
      if (r->before.bed.used) res->bed = r->before.bed;
    }
  } else if (def->bed) {
    r->sim = bm_sim_create_from_bed(sd, def->bed, err);
    if (r->sim) {
      snprintf(res->bed.path, sizeof res->bed.path, "%s", def->bed);
      res->bed.used = res->bed.reused = 1;
      res->bed.beads = bm_sim_bead_count(r->sim);
    }
  } else {
    char beds[BM_PATH_MAX];
    bm_bed_dir(def->beds_dir, def->out_dir, beds, sizeof beds);
    r->sim = bm_bed_create_settled(sd, beds, def->callback, def->user, &res->bed, err);
  }
  if (!r->sim) {
    /* set-up errors found by the simulation name a key, not a file: add the file */
    char msg[BM_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    return bm_error_set(err, err->code, "%s: %s", bm_case_source(c), msg);
  }
  const double t_max = bm_sim_def_max_duration_s(sd);
  if (bm_sim_time(r->sim) >= t_max - 0.5 * bm_sim_dt(r->sim) && !(def->restart && def->resume))
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "the checkpoint is at t = %.9g s, at or past %s = %g s: raise it to "
                        "go on, e.g. --set %s=%g (nothing was written)",
                        bm_sim_time(r->sim), t_max > sd->duration_s ? "run.max_duration_s" : "run.duration_s",
                        t_max, t_max > sd->duration_s ? "run.max_duration_s" : "run.duration_s",
                        2.0 * bm_sim_time(r->sim));
  return BM_OK;
}

/* A restarted run's stream begins with the one of the run restarted from,
 * up to the bytes its checkpoint.json counted at the checkpoint: the file
 * then equals a run's that never stopped, whatever the killed run wrote
 * after its checkpoint. 1 when it does; 0 with why (the stream is left
 * empty, to start afresh). */
static int continue_stream(run_state *r, bm_stream *st, const stream_mark *m, char *why, size_t size) {
  if (!r->res->restarted) return 0;
  if (m->bytes < 0) {
    snprintf(why, size, "%.900s/checkpoint.json does not say where it stood at the checkpoint", r->restart_dir);
    return 0;
  }
  char path[BM_PATH_MAX + 300];
  snprintf(path, sizeof path, "%s/%s", r->restart_dir, m->file);
  FILE *in = fopen(path, "rb");
  if (!in) {
    snprintf(why, size, "%.900s: cannot read: %s", path, strerror(errno));
    return 0;
  }
  char buf[65536];
  long long left = m->bytes;
  while (left > 0) {
    const size_t want = left < (long long)sizeof buf ? (size_t)left : sizeof buf;
    const size_t got = fread(buf, 1, want, in);
    if (got && fwrite(buf, 1, got, st->f) != got) break;
    left -= (long long)got;
    if (got < want) break;
  }
  fclose(in);
  if (left == 0 && !ferror(st->f)) return 1;
  snprintf(why, size, "%.600s holds fewer than the %lld bytes of the checkpoint (or %.300s cannot be written)",
           path, m->bytes, st->file->tmp);
  /* start afresh: nothing of the copy stays */
  fflush(st->f);
  if (ftruncate(fileno(st->f), 0)) { /* an error shows at the close */ }
  rewind(st->f);
  return 0;
}

/* A killed run's stream in this folder under the very temporary name this
 * run's stream will take (the same pid again: a container's first
 * processes) is moved aside first, or opening the new one would empty it. */
static void keep_source(run_state *r, const char *path, stream_mark *m) {
  if (!r->restart_here || m->bytes < 0) return;
  char tmp[BM_PATH_MAX + 64], from[BM_PATH_MAX + 300], to[BM_PATH_MAX + 310];
  bm_whole_tmp_path(path, tmp, sizeof tmp);
  const char *slash = strrchr(tmp, '/');
  if (strcmp(slash ? slash + 1 : tmp, m->file)) return;
  snprintf(from, sizeof from, "%s/%s", r->restart_dir, m->file);
  snprintf(to, sizeof to, "%s.prev", from);
  if (!rename(from, to)) snprintf(m->file + strlen(m->file), sizeof m->file - strlen(m->file), ".prev");
}

/* The files opened or written before the first step. */
static bm_error_code open_outputs(const bm_case *c, run_state *r, bm_error *err) {
  const char *dir = r->def->out_dir;
  const bm_output_def *out = bm_case_output(c);
  char path[BM_PATH_MAX + 32];
  char why[2][BM_MESSAGE_MAX];
  why[0][0] = why[1][0] = '\0';
  /* the streams first: a restart's begin with the run restarted from's, which
   * may be in this folder (a study's resume), before it is cleared */
  if (out->trajectory) {
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    keep_source(r, path, &r->before.traj);
    if (bm_stream_open(&r->traj, path, err)) return err->code;
    r->traj_continued = continue_stream(r, &r->traj, &r->before.traj, why[0], sizeof why[0]);
    if (!r->traj_continued) bm_output_trajectory_header(r->traj.f);
  }
  if (out->contacts) {
    snprintf(path, sizeof path, "%s/contacts.csv", dir);
    keep_source(r, path, &r->before.cont);
    if (bm_stream_open(&r->cont, path, err)) return err->code;
    if (!continue_stream(r, &r->cont, &r->before.cont, why[1], sizeof why[1])) bm_output_contacts_header(r->cont.f);
  }
  if (r->def->force && clear_folder(r, err)) return err->code;
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  if (bm_case_write_effective(c, path, err)) return err->code;
  tell(r, BM_RUN_STARTED, NULL);
  if (r->note[0]) tell(r, BM_RUN_WARNING, r->note);
  const char *names[2] = {"trajectory.csv", "contacts.csv"};
  for (int k = 0; k < 2; ++k)
    if (why[k][0]) {
      char msg[2 * BM_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s begins at the restart (t = %.9g s), not with the run restarted from: %.900s",
               names[k], bm_sim_time(r->sim), why[k]);
      tell(r, BM_RUN_WARNING, msg);
    }
  if (out->pictures && !bm_plot_available()) tell(r, BM_RUN_WARNING, BM_PLOT_UNAVAILABLE);
  if (out->probes) {
    bm_error perr;
    r->probes = bm_probes_create(&bm_case_sim_def(c)->probes, r->sim, &perr);
    if (!r->probes) warn(r, "no probes: ", &perr, "");
    if (r->probes && r->res->restarted) { /* go on with the probes of the run restarted from */
      char pp[BM_PATH_MAX + 32];
      const char *rp = r->res->restart_path, *slash = strrchr(rp, '/');
      snprintf(pp, sizeof pp, "%.*s%sprobes.bin", slash ? (int)(slash - rp) : 0, rp, slash ? "/" : "");
      struct stat pst;
      if (!stat(pp, &pst) && bm_probes_load(r->probes, pp, &perr)) warn(r, "", &perr, "; the probes start afresh");
    }
  }
  if (out->vtk) {
    snprintf(path, sizeof path, "%s/vtk", dir);
    if (bm_dir_make(path)) return bm_error_set(err, BM_ERR_IO, "cannot create %s: %s", path, strerror(errno));
    if (vtk_chamber(r->sim, dir, err)) return err->code;
  }
  return BM_OK;
}

/* The stepping, in chunks that end where an output is due. */
static bm_error_code step_all(const bm_case *c, run_state *r, bm_error *err) {
  bm_sim *sim = r->sim;
  const bm_output_def *out = bm_case_output(c);
  const bm_sim_def *def = bm_case_sim_def(c);
  const char *dir = r->def->out_dir;
  const double dt = bm_sim_dt(sim);
  const int64_t step0 = bm_sim_steps(sim);
  const double target = def->stats.target_rel_error;
  const int auto_warmup = isnan(bm_stats_def_warmup_s(def));
  const int64_t total = step0 + bm_steps_bounded(ceil((bm_sim_def_max_duration_s(def) - bm_sim_time(sim)) / dt - 1e-9));
  const int64_t least = step0 + bm_steps_bounded(ceil((bm_sim_def_least_duration_s(def) - bm_sim_time(sim)) / dt - 1e-9));
  /* E_w is checked at the end of every block of BM_MSER_BATCH sample intervals */
  const int64_t per_row = every_steps(bm_stats_def_sample_interval_s(def), dt);
  const int64_t every_check = target > 0.0 || auto_warmup ? BM_MSER_BATCH * per_row : 0;
  const int64_t every_progress = out->interval_s > 0 ? every_steps(out->interval_s, dt) : total;
  const int64_t every_frame = every_steps(out->trajectory_interval_s, dt);
  const int64_t every_ckpt = out->checkpoint_interval_s > 0 ? every_steps(out->checkpoint_interval_s, dt) : 0;
  const int64_t every_probe = every_steps(out->interval_s / 10.0, dt);
  const int64_t every_vtk = every_steps(out->vtk_interval_s, dt);
  bm_collision_summary cs0;
  bm_sim_collision_summary(sim, &cs0);
  /* probes sample after the warm-up: a given one, or from the check that first
   * found an auto warm-up's run steady (as the per-bead sums) */
  double warmup = !auto_warmup ? cs0.warmup_s : cs0.steady_seen ? -INFINITY : INFINITY;
  r->res->stop = target > 0.0 ? "max_duration" : "duration";
  char ckpt_path[BM_PATH_MAX + 32], probes_path[BM_PATH_MAX + 32];
  snprintf(ckpt_path, sizeof ckpt_path, "%s/checkpoint.bin", dir);
  snprintf(probes_path, sizeof probes_path, "%s/probes.bin", dir);
  bm_stream *traj = r->traj.f ? &r->traj : NULL, *cont = r->cont.f ? &r->cont : NULL;
  bm_probes *probes = r->probes;
  const double t0 = wall_s();
  r->last_progress = t0;
  /* a restart's trajectory.csv holds this frame already when it was due */
  if (traj && !r->traj_continued) bm_output_trajectory_frame(traj->f, sim);
  /* where the streams stand at the first step: the checkpoint restarted from,
   * in this run's files ("previous" of the first checkpoint.json) */
  r->last = note_now(r, r->wall_before, 0);
  if (out->vtk && vtk_frame(sim, dir, &r->frames, err)) return err->code;
  bm_error werr;
  /* a run that goes on from a checkpoint at a check where it stopped (its
   * target met) stops there again, as the run that wrote it did */
  int done = 0;
  if (r->res->restarted && every_check && step0 % every_check == 0 && step0 >= least && step0 < total) {
    bm_sim_collision_summary(sim, &r->check);
    r->checked = 1;
    done = target > 0.0 && r->check.steady && r->check.e_w_rel_error <= target;
    if (done) r->res->stop = "target_rel_error";
  }
  while (!done && bm_sim_steps(sim) < total && bm_sim_status(sim) == BM_STATUS_RUNNING) {
    int64_t s = bm_sim_steps(sim);
    int64_t next = total;
    if (traj) next = next_multiple(s, every_frame, next);
    if (probes && bm_sim_time(sim) + every_probe * dt > warmup) next = next_multiple(s, every_probe, next);
    if (out->vtk) next = next_multiple(s, every_vtk, next);
    next = next_multiple(s, every_progress, next);
    if (every_ckpt) next = next_multiple(s, every_ckpt, next);
    if (every_check) next = next_multiple(s, every_check, next);
    const int64_t before = s;
    bm_sim_step(sim, next - s);
    s = bm_sim_steps(sim);
    /* stopped before its first step (an interrupt that came at the end of
     * the last chunk): this step's outputs were made then, not again */
    if (s == before) break;
    int stop = 0;
    if (every_check && s % every_check == 0 && bm_sim_status(sim) == BM_STATUS_RUNNING) {
      bm_sim_collision_summary(sim, &r->check);
      r->checked = 1;
      if (auto_warmup && r->check.steady_seen && warmup == INFINITY) warmup = bm_sim_time(sim) - 0.5 * dt;
      stop = target > 0.0 && s >= least && s < total && r->check.steady && r->check.e_w_rel_error <= target;
    }
    if (cont) {
      size_t n;
      const bm_contact_record *rec = bm_sim_take_contact_records(sim, &n);
      bm_output_contacts(cont->f, sim, rec, n);
    }
    if (traj && s % every_frame == 0) bm_output_trajectory_frame(traj->f, sim);
    if (probes && s % every_probe == 0 && bm_sim_time(sim) > warmup + 0.5 * dt)
      bm_probes_sample(probes, sim, every_probe * dt);
    if (out->vtk && s % every_vtk == 0 && s < total && !stop && vtk_frame(sim, dir, &r->frames, &werr))
      output_failed(r, &werr);
    if (every_ckpt && s % every_ckpt == 0 && s < total && !stop) {
      write_note(r, dir, r->wall_before + wall_s() - t0, 0);
      if (bm_sim_write_checkpoint(sim, ckpt_path, &werr) || (probes && bm_probes_save(probes, probes_path, &werr)))
        warn(r, "", &werr, "");
    }
    if (stop) {
      r->res->stop = "target_rel_error";
      break;
    }
    if (s % every_progress == 0 && s < total && wall_s() - r->last_progress > r->def->progress_wall_s) {
      tell(r, BM_RUN_PROGRESS, NULL);
      r->last_progress = wall_s();
    }
  }
  if (bm_sim_status(sim) != BM_STATUS_RUNNING) r->res->stop = NULL;
  if (r->res->stop && strcmp(r->res->stop, "max_duration") == 0) {
    bm_collision_summary cs;
    bm_sim_collision_summary(sim, &cs);
    r->unsteady = !(cs.steady && cs.e_w_rel_error <= target);
  }
  r->res->wall_time_s = wall_s() - t0;
  r->res->wall_time_total_s = r->wall_before + r->res->wall_time_s;
  r->res->steps_run = bm_sim_steps(sim) - step0;
  tell(r, BM_RUN_ENDED, NULL);
  return BM_OK;
}

/* summary.json, saying "output_failed" when an output could not be written. */
static bm_error_code write_summary(const bm_case *c, run_state *r, bm_error *err) {
  const bm_bed_report *bed = &r->res->bed;
  char path[BM_PATH_MAX + 32];
  bm_run_info info = {.case_path = bm_case_source(c), .wall_time_s = r->res->wall_time_s,
                      .wall_time_total_s = r->res->wall_time_total_s,
                      .steps_run = r->res->steps_run, .requested_s = bm_case_sim_def(c)->duration_s,
                      .bed_path = bed->used ? bed->path : NULL, .bed_reused = bed->reused,
                      .settle_s = bed->used && !bed->reused ? bed->settle.settle_time_s : 0.0,
                      .settle_wall_s = bed->settle_wall_s, .status_unsteady = r->unsteady,
                      .stop = r->res->stop, .output_failed = r->n_failed ? r->failed : NULL};
  snprintf(path, sizeof path, "%s/summary.json", r->def->out_dir);
  return bm_output_write_summary(r->sim, &info, path, err);
}

/* The files written when the stepping is over. One that cannot be written
 * does not stop the others: the run's status says "output_failed" and
 * names the first (summary.json is written again when it failed after
 * summary.json was written). */
static void close_outputs(const bm_case *c, run_state *r) {
  bm_sim *sim = r->sim;
  const bm_output_def *out = bm_case_output(c);
  const char *dir = r->def->out_dir;
  char path[BM_PATH_MAX + 32];
  bm_error e;
  /* the streams' whole files, as checkpoint.json names them for a restart */
  stream_mark_now(&r->traj, &r->traj_end);
  stream_mark_now(&r->cont, &r->cont_end);
  if (r->traj.f) snprintf(r->traj_end.file, sizeof r->traj_end.file, "trajectory.csv");
  if (r->cont.f) snprintf(r->cont_end.file, sizeof r->cont_end.file, "contacts.csv");
  if (bm_stream_close(&r->traj, &e)) {
    output_failed(r, &e);
    r->traj_end.bytes = -1;
  }
  if (bm_stream_close(&r->cont, &e)) {
    output_failed(r, &e);
    r->cont_end.bytes = -1;
  }
  snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
  write_note(r, dir, r->res->wall_time_total_s, 1);
  if (bm_sim_write_checkpoint(sim, path, &e)) output_failed(r, &e);
  snprintf(path, sizeof path, "%s/probes.bin", dir);
  if (r->probes && bm_probes_save(r->probes, path, &e)) output_failed(r, &e);
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  if (bm_output_write_timeseries(sim, path, &e)) output_failed(r, &e);
  snprintf(path, sizeof path, "%s/spectra.csv", dir);
  if (bm_output_write_spectra(sim, path, &e)) output_failed(r, &e);
  if (bm_sim_write_wear(sim, dir, &e)) output_failed(r, &e);
  if (write_summary(c, r, &e)) output_failed(r, &e);
  const int failed_before = r->n_failed;
  if (out->vtk && vtk_frame(sim, dir, &r->frames, &e)) output_failed(r, &e);
  if (r->probes && bm_probes_write(r->probes, dir, &e)) output_failed(r, &e);
  if (out->pictures && bm_pictures_views(sim, dir, &e)) output_failed(r, &e);
  if (out->pictures && bm_pictures_plots(dir, &e)) output_failed(r, &e);
  if (r->n_failed > failed_before && write_summary(c, r, &e)) output_failed(r, &e);
  /* last: the page links to whatever the run wrote */
  if (bm_report_run(dir, &e)) {
    output_failed(r, &e);
    if (write_summary(c, r, &e)) output_failed(r, &e);
  }
}

/* A stream given up (the run stopped on an error before its end): its
 * temporary file removed, not renamed into place as if whole. */
static void stream_discard(bm_stream *st) {
  if (!st->f) return;
  bm_whole_close(st->file, 1, NULL);
  free(st->file);
  st->file = NULL;
  st->f = NULL;
}

bm_error_code bm_run_case(const bm_case *c, const bm_run_def *def, bm_run_result *res, bm_error *err) {
  memset(res, 0, sizeof *res);
  res->status = BM_STATUS_RUNNING;
  if (!def->out_dir || !def->out_dir[0])
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_run_case: no output folder given");
  /* everything that can fail on input fails before anything is written */
  if (holds_files(def->out_dir) && !def->force)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s already holds files; use --force to reuse it or --out "
                        "to choose another folder (nothing was written)", def->out_dir);
  if (def->force && !run_folder(def->out_dir))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s holds files but no beadmill run (no config.yaml, summary.json "
                        "or checkpoint.bin): --force clears a run's folder only; choose another --out "
                        "(nothing was written)", def->out_dir);
  run_state r = {.def = def, .res = res, .lock_fd = -1, .last = {.step = -1}};
  bm_error_code rc = lock_folder(&r, err);
  /* a run into the folder may have come and gone since the first look */
  if (!rc && holds_files(def->out_dir) && !def->force)
    rc = bm_error_set(err, BM_ERR_ARGUMENT, "%s already holds files; use --force to reuse it or --out "
                      "to choose another folder (nothing was written)", def->out_dir);
  if (!rc) rc = open_sim(c, &r, err);
  if (!rc) rc = open_outputs(c, &r, err);
  if (!rc) rc = step_all(c, &r, err);
  if (!rc) close_outputs(c, &r);
  if (r.sim) {
    res->status = bm_sim_status(r.sim);
    if (res->status == BM_STATUS_RUNNING) res->status = r.unsteady ? BM_STATUS_UNSTEADY : BM_STATUS_FINISHED;
    snprintf(res->detail, sizeof res->detail, "%s", bm_sim_status_detail(r.sim));
    if (!rc && r.n_failed) {
      res->status = BM_STATUS_OUTPUT_FAILED;
      snprintf(res->detail, sizeof res->detail, "%d output%s not written, the first: %.200s", r.n_failed,
               r.n_failed > 1 ? "s" : "", r.failed);
    }
    res->time_s = bm_sim_time(r.sim);
    bm_sim_collision_summary(r.sim, &res->summary);
  }
  res->probes = r.probes != NULL;
  stream_discard(&r.traj);
  stream_discard(&r.cont);
  unlock_folder(&r);
  bm_probes_free(r.probes);
  free(r.frames.times);
  free(r.frames.parts);
  free(r.frames.files);
  free(r.frames.names);
  bm_sim_free(r.sim);
  return rc;
}
