/* A case run into an output folder: the output schedule (progress,
 * trajectory frames, probe samples after the warm-up, ParaView frames,
 * checkpoints), the restart, and the files written at the end. */
/* clock_gettime: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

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
#include "core/wholefile.h"

size_t bm_run_result_size(void) { return sizeof(bm_run_result); }

bm_run_def bm_run_def_default(void) {
  return (bm_run_def){.progress_wall_s = 1.0};
}

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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

/* Everything a run holds open, freed in one place. */
typedef struct run_state {
  const bm_run_def *def;
  bm_run_result *res;
  bm_sim *sim;
  bm_stream traj, cont;
  bm_probes *probes;
  vtk_frames frames;
  double last_progress;
  bm_collision_summary check;  /* the last check of E_w */
  int checked;
  int unsteady; /* reached the longest run without E_w steady at the target */
  double wall_before; /* stepping wall time of the runs restarted from, s */
} run_state;

/* checkpoint.json beside a checkpoint: its step and the run's stepping wall
 * time so far, so that a run that goes on reports its whole time. */
static void write_wall(const char *ckpt_dir, const bm_sim *sim, double wall_total) {
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/checkpoint.json", ckpt_dir);
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", NULL);
  if (!f) return;
  fprintf(f, "{\"step\": %lld, \"simulated_time_s\": %.17g, \"wall_time_total_s\": %.6f}\n",
          (long long)bm_sim_steps(sim), bm_sim_time(sim), wall_total);
  bm_whole_close(&wf, ferror(f), NULL);
}

static double read_wall(const char *ckpt_path, int64_t step) {
  char path[BM_PATH_MAX + 32];
  const char *slash = strrchr(ckpt_path, '/');
  snprintf(path, sizeof path, "%.*s%scheckpoint.json", slash ? (int)(slash - ckpt_path) : 0, ckpt_path,
           slash ? "/" : "");
  FILE *f = fopen(path, "r");
  if (!f) return 0.0;
  long long st = -1;
  double t, w = 0.0;
  const int ok = fscanf(f, "{\"step\": %lld, \"simulated_time_s\": %lf, \"wall_time_total_s\": %lf", &st, &t, &w) == 3;
  fclose(f);
  return ok && st == step && w > 0.0 ? w : 0.0;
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
    r->sim = bm_sim_create_from_checkpoint(sd, res->restart_path, err);
    if (r->sim) r->wall_before = read_wall(res->restart_path, bm_sim_steps(r->sim));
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

/* The files opened or written before the first step. */
static bm_error_code open_outputs(const bm_case *c, run_state *r, bm_error *err) {
  const char *dir = r->def->out_dir;
  const bm_output_def *out = bm_case_output(c);
  char path[BM_PATH_MAX + 32];
  if (bm_dir_make(dir)) return bm_error_set(err, BM_ERR_IO, "cannot create %s: %s", dir, strerror(errno));
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  if (bm_case_write_effective(c, path, err)) return err->code;
  if (out->trajectory) {
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    if (bm_stream_open(&r->traj, path, err)) return err->code;
    bm_output_trajectory_header(r->traj.f);
  }
  if (out->contacts) {
    snprintf(path, sizeof path, "%s/contacts.csv", dir);
    if (bm_stream_open(&r->cont, path, err)) return err->code;
    bm_output_contacts_header(r->cont.f);
  }
  tell(r, BM_RUN_STARTED, NULL);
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
  const int64_t total = step0 + (int64_t)ceil((bm_sim_def_max_duration_s(def) - bm_sim_time(sim)) / dt - 1e-9);
  const int64_t least = step0 + (int64_t)ceil((bm_sim_def_least_duration_s(def) - bm_sim_time(sim)) / dt - 1e-9);
  /* E_w is checked at the end of every block of BM_MSER_BATCH sample intervals */
  const int64_t per_row = (int64_t)fmax(1.0, (double)llround(bm_stats_def_sample_interval_s(def) / dt));
  const int64_t every_check = target > 0.0 || auto_warmup ? BM_MSER_BATCH * per_row : 0;
  const int64_t every_progress = out->interval_s > 0 ? (int64_t)fmax(1.0, round(out->interval_s / dt)) : total;
  const int64_t every_frame = (int64_t)fmax(1.0, round(out->trajectory_interval_s / dt));
  const int64_t every_ckpt = out->checkpoint_interval_s > 0
                                 ? (int64_t)fmax(1.0, round(out->checkpoint_interval_s / dt)) : 0;
  const int64_t every_probe = (int64_t)fmax(1.0, round(out->interval_s / 10.0 / dt));
  const int64_t every_vtk = (int64_t)fmax(1.0, round(out->vtk_interval_s / dt));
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
  if (traj) bm_output_trajectory_frame(traj->f, sim);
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
      warn(r, "", &werr, "");
    if (every_ckpt && s % every_ckpt == 0 && s < total && !stop &&
        (bm_sim_write_checkpoint(sim, ckpt_path, &werr) || (probes && bm_probes_save(probes, probes_path, &werr))))
      warn(r, "", &werr, "");
    else if (every_ckpt && s % every_ckpt == 0 && s < total && !stop)
      write_wall(dir, sim, r->wall_before + wall_s() - t0);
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

/* The files written when the stepping is over. */
static bm_error_code close_outputs(const bm_case *c, run_state *r, bm_error *err) {
  bm_sim *sim = r->sim;
  const bm_output_def *out = bm_case_output(c);
  const char *dir = r->def->out_dir;
  const bm_bed_report *bed = &r->res->bed;
  char path[BM_PATH_MAX + 32];
  if (bm_stream_close(&r->traj, err) || bm_stream_close(&r->cont, err)) return err->code;
  snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
  if (bm_sim_write_checkpoint(sim, path, err)) return err->code;
  write_wall(dir, sim, r->res->wall_time_total_s);
  snprintf(path, sizeof path, "%s/probes.bin", dir);
  if (r->probes && bm_probes_save(r->probes, path, err)) return err->code;
  bm_run_info info = {.case_path = bm_case_source(c), .wall_time_s = r->res->wall_time_s,
                      .wall_time_total_s = r->res->wall_time_total_s,
                      .steps_run = r->res->steps_run, .requested_s = bm_case_sim_def(c)->duration_s,
                      .bed_path = bed->used ? bed->path : NULL, .bed_reused = bed->reused,
                      .settle_s = bed->used && !bed->reused ? bed->settle.settle_time_s : 0.0,
                      .settle_wall_s = bed->settle_wall_s, .status_unsteady = r->unsteady,
                      .stop = r->res->stop};
  snprintf(path, sizeof path, "%s/timeseries.csv", dir);
  if (bm_output_write_timeseries(sim, path, err)) return err->code;
  snprintf(path, sizeof path, "%s/spectra.csv", dir);
  if (bm_output_write_spectra(sim, path, err)) return err->code;
  if (bm_sim_write_wear(sim, dir, err)) return err->code;
  snprintf(path, sizeof path, "%s/summary.json", dir);
  if (bm_output_write_summary(sim, &info, path, err)) return err->code;
  if (out->vtk && vtk_frame(sim, dir, &r->frames, err)) return err->code;
  if (r->probes && bm_probes_write(r->probes, dir, err)) return err->code;
  if (out->pictures && (bm_pictures_views(sim, dir, err) || bm_pictures_plots(dir, err))) return err->code;
  /* last: the page links to whatever the run wrote */
  return bm_report_run(dir, err);
}

bm_error_code bm_run_case(const bm_case *c, const bm_run_def *def, bm_run_result *res, bm_error *err) {
  memset(res, 0, sizeof *res);
  res->status = BM_STATUS_RUNNING;
  if (!def->out_dir || !def->out_dir[0])
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_run_case: no output folder given");
  /* everything that can fail on input fails before anything is written */
  if (bm_dir_has_files(def->out_dir) && !def->force)
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s already holds files; use --force to reuse it or --out "
                        "to choose another folder (nothing was written)", def->out_dir);
  run_state r = {.def = def, .res = res};
  bm_error_code rc = open_sim(c, &r, err);
  if (!rc) rc = open_outputs(c, &r, err);
  if (!rc) rc = step_all(c, &r, err);
  if (!rc) rc = close_outputs(c, &r, err);
  if (r.sim) {
    res->status = bm_sim_status(r.sim);
    if (res->status == BM_STATUS_RUNNING) res->status = r.unsteady ? BM_STATUS_UNSTEADY : BM_STATUS_FINISHED;
    snprintf(res->detail, sizeof res->detail, "%s", bm_sim_status_detail(r.sim));
    res->time_s = bm_sim_time(r.sim);
    bm_sim_collision_summary(r.sim, &res->summary);
  }
  res->probes = r.probes != NULL;
  if (r.traj.f) bm_stream_close(&r.traj, NULL);
  if (r.cont.f) bm_stream_close(&r.cont, NULL);
  bm_probes_free(r.probes);
  free(r.frames.times);
  free(r.frames.parts);
  free(r.frames.files);
  free(r.frames.names);
  bm_sim_free(r.sim);
  return rc;
}
