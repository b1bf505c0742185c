/* Shared pieces of the command-line tool: error exits, what a settled bed says. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

int bm_cli_fail(const bm_error *err) {
  fprintf(stderr, "beadmill: error: %s\n", err->message);
  return 2;
}

void bm_cli_print_bed_event(const bm_run_event *e, int quiet) {
  if (e->stage == BM_RUN_WARNING) { /* waiting for another process's bed, or taking a dead one's lock */
    fprintf(stderr, "beadmill: warning: %s\n", e->message);
    return;
  }
  const bm_bed_report *bed = e->bed;
  if (!bed) return;
  if (e->stage == BM_RUN_SETTLING) {
    if (bed->warning[0]) fprintf(stderr, "beadmill: warning: %s; settling anew\n", bed->warning);
    if (!quiet) fprintf(stderr, "beadmill: settling %d beads with the agitator at rest...\n", bed->beads);
    return;
  }
  if (e->stage == BM_RUN_SETTLE_PROGRESS) {
    /* when it ends is not known ahead: the beads must be still for 5 ms, after
     * 10 ms at least; the rate says what a simulated ms costs */
    const bm_settle_report *r = &bed->settle;
    if (!quiet)
      fprintf(stderr, "beadmill: settling: %.4g ms simulated (%lld steps, %.3g bead-steps/s), mean speed "
              "%.2g m/s (still: below 0.005 for 5 ms), %.0f s wall\n", 1e3 * r->settle_time_s,
              (long long)r->steps, r->steps * (double)bed->beads / (bed->settle_wall_s > 0.0 ? bed->settle_wall_s : 1.0),
              r->mean_speed_m_s, bed->settle_wall_s);
    return;
  }
  if (bed->reused) {
    if (!quiet) fprintf(stderr, "beadmill: starting from the settled bed %s\n", bed->path);
    return;
  }
  const bm_settle_report *rep = &bed->settle;
  if (!quiet)
    fprintf(stderr, "beadmill: settled in %.4g s simulated (%lld steps of %.3g s; mean speed %.2g m/s, "
            "fastest %.2g m/s), %.0f s wall\n", rep->settle_time_s, (long long)rep->steps, rep->dt_s,
            rep->mean_speed_m_s, rep->max_speed_m_s, bed->settle_wall_s);
  if (!bed->saved) {
    const char *slash = strrchr(bed->path, '/');
    fprintf(stderr, "beadmill: warning: could not save the settled bed in %.*s\n",
            slash ? (int)(slash - bed->path) : 1, slash ? bed->path : ".");
  } else if (!quiet) {
    fprintf(stderr, "beadmill: saved the settled bed as %s (reused by runs of the same set-up)\n", bed->path);
  }
}
