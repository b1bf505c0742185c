/* Shared pieces of the command-line tool: folders and error exits. */
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int bm_cli_make_dirs(const char *path) {
  if (!path[0]) {
    errno = ENOENT;
    return -1;
  }
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; ++p)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  return 0;
}

int bm_cli_dir_has_files(const char *path) {
  DIR *d = opendir(path);
  if (!d) return 0;
  struct dirent *e;
  int any = 0;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) { any = 1; break; }
  closedir(d);
  return any;
}

int bm_cli_fail(const bm_error *err) {
  fprintf(stderr, "beadmill: error: %s\n", err->message);
  return 2;
}

int bm_cli_out_dir(const char *dir, int force) {
  if (bm_cli_dir_has_files(dir) && !force) {
    fprintf(stderr, "beadmill: error: %s already holds files; use --force to replace them or --out "
            "to choose another folder (nothing was written)\n", dir);
    return 0;
  }
  if (bm_cli_make_dirs(dir)) {
    fprintf(stderr, "beadmill: error: %s: cannot create: %s\n", dir, strerror(errno));
    return 0;
  }
  return 1;
}

void bm_cli_print_bed_event(const bm_run_event *e, int quiet) {
  const bm_bed_report *bed = e->bed;
  if (e->stage == BM_RUN_SETTLING) {
    if (bed->warning[0]) fprintf(stderr, "beadmill: warning: %s; settling anew\n", bed->warning);
    if (!quiet) fprintf(stderr, "beadmill: settling %d beads with the agitator at rest...\n", bed->beads);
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
