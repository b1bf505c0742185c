/* beadmill output files: summary.json, timeseries.csv, spectra.csv,
 * trajectory.csv, contacts.csv.
 *
 * Files that are complete at once (summary, timeseries, spectra) are written
 * to NAME.tmp and renamed into place (the one atomic writer, core/wholefile), so a reader never sees half a file and an old result is
 * replaced only by a whole new one. Streams (trajectory, contacts) grow as
 * NAME.part and are renamed when the run stops. */
#ifndef BEADMILL_OUTPUT_H
#define BEADMILL_OUTPUT_H

#include "beadmill/export.h"

#include <stdio.h>

#include "beadmill/errors.h"
#include "beadmill/sim.h"
#include "beadmill/statistics.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* What the caller knows about a run that the simulation does not. */
typedef struct bm_run_info {
  const char *case_path;   /* the case file */
  double wall_time_s;      /* wall-clock time of the stepping loop */
  double wall_time_total_s; /* the same with the runs it went on from (restarts) */
  int64_t steps_run;       /* steps taken in that time (fewer than the total after a restart) */
  double requested_s;      /* run.duration_s */
  const char *bed_path;    /* the settled bed the run started from, or NULL */
  int bed_reused;          /* 1: read from bed_path; 0: settled now and saved there */
  double settle_s;         /* simulated settling time (when settled now) */
  double settle_wall_s;    /* its wall-clock time */
  int status_unsteady;     /* 1: the run reached run.max_duration_s unsteady (status "unsteady") */
  const char *stop;        /* why the stepping ended: "duration", "target_rel_error",
                              "max_duration", or NULL (a stop of the simulation) */
  const char *output_failed; /* NULL; else why an output could not be written: the status is
                              then "output_failed" and this its status_detail */
} bm_run_info;

/* summary.json, one key per line (timing keys: wall_time_s, bead_steps_per_s
 * and the "profile_s" block). Every writer here returns BM_OK or an error code
 * with err naming the file. */
bm_error_code bm_output_write_summary(const bm_sim *sim, const bm_run_info *info, const char *path,
                            bm_error *err);

/* A stream file, written through a run (trajectory.csv, contacts.csv) by
 * the library's one atomic writer: open as path.tmp, renamed to path by
 * bm_stream_close, so that a reader never sees half a file. A zeroed
 * bm_stream is closed. */
typedef struct bm_stream {
  FILE *f;                     /* write here while open; NULL when closed */
  struct bm_whole_file *file;  /* the writer's own state */
} bm_stream;
bm_error_code bm_stream_open(bm_stream *s, const char *path, bm_error *err);
/* Flush, close and rename into place; BM_OK or BM_ERR_IO with err. Safe on a
 * closed stream. */
bm_error_code bm_stream_close(bm_stream *s, bm_error *err);

/* trajectory.csv: one row per bead per frame. */
void bm_output_trajectory_header(FILE *f);
void bm_output_trajectory_frame(FILE *f, const bm_sim *sim);

/* timeseries.csv: one row per sample interval (the one under way last),
 * in_window 1 for the rows of the measured window. Whole file. */
bm_error_code bm_output_write_timeseries(const bm_sim *sim, const char *path, bm_error *err);

/* spectra.csv: counts of the window's events per log energy bin, one column
 * per quantity and kind (kinds without events left out, beads always in).
 * Whole file. */
bm_error_code bm_output_write_spectra(const bm_sim *sim, const char *path, bm_error *err);

/* contacts.csv: one row per finished contact (a collision event). */
void bm_output_contacts_header(FILE *f);
void bm_output_contacts(FILE *f, const bm_sim *sim, const bm_contact_record *r, size_t n);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
