/* A run as a library call (bm_run_case): it writes the folder a run
 * promises, tells its stages in order, refuses a folder that holds files and
 * a checkpoint at its end without writing anything, and a run stopped
 * half-way and restarted ends with the same checkpoint, byte for byte, as
 * the run that went straight through. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "beadmill/beadmill.h"
#include "beadmill/case.h"
#include "beadmill/run.h"
#include "check.h"

#ifndef BM_SOURCE_DIR
#define BM_SOURCE_DIR "."
#endif

typedef struct events_seen {
  int count[BM_RUN_ENDED + 1];
  int order_ok;     /* 0 once a stage came before one it follows */
  int last;
  int sim_given;    /* every STARTED/PROGRESS/ENDED had the simulation */
} events_seen;

static void on_event(const bm_run_event *e, void *user) {
  events_seen *s = user;
  s->count[e->stage]++;
  if (e->stage != BM_RUN_WARNING) {
    if ((int)e->stage < s->last) s->order_ok = 0;
    s->last = (int)e->stage;
  }
  if (e->stage >= BM_RUN_STARTED && e->stage != BM_RUN_WARNING && !e->sim) s->sim_given = 0;
}

static int exists(const char *dir, const char *name) {
  char p[4400];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  struct stat st;
  return !stat(p, &st) && st.st_size > 0;
}

static long read_file(const char *dir, const char *name, char **out) {
  char p[4400];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "rb");
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  rewind(f);
  *out = malloc((size_t)n + 1);
  if (fread(*out, 1, (size_t)n, f) != (size_t)n) n = -1;
  fclose(f);
  return n;
}

static bm_case *box(const char *duration) {
  static char dur[64];
  snprintf(dur, sizeof dur, "run.duration_s=%s", duration);
  const char *over[] = {dur, "beads.count=300", "output.pictures=false", "output.vtk=false",
                        "output.interval_s=1e-3", "run.threads=1", "statistics.warmup_s=0.002"};
  bm_error err;
  bm_case *c = bm_case_load(BM_SOURCE_DIR "/examples/box.yaml", over, 7, &err);
  if (!c) fprintf(stderr, "%s\n", err.message);
  return c;
}

int main(void) {
  char tmpl[] = "/tmp/bm_test_run_XXXXXX";
  const char *root = mkdtemp(tmpl);
  CHECK(root != NULL);
  if (!root) return check_summary("test_run");
  char a[256], b[256], c2[256];
  snprintf(a, sizeof a, "%s/straight", root);
  snprintf(b, sizeof b, "%s/half", root);
  snprintf(c2, sizeof c2, "%s/restarted", root);

  /* straight through to 0.01 s */
  bm_case *full = box("0.01");
  CHECK(full != NULL);
  if (!full) return check_summary("test_run");
  events_seen seen = {.order_ok = 1, .sim_given = 1};
  bm_run_def rd = bm_run_def_default();
  rd.out_dir = a;
  rd.callback = on_event;
  rd.user = &seen;
  rd.progress_wall_s = 0.0; /* every interval: the test sees progress events */
  bm_run_result res;
  bm_error err;
  bm_error_code rc = bm_run_case(full, &rd, &res, &err);
  if (rc) fprintf(stderr, "bm_run_case: %s\n", err.message);
  CHECK(rc == BM_OK);
  CHECK(res.status == BM_STATUS_FINISHED);
  printf("  straight run: %lld steps, t = %.6g s, %d progress events\n", (long long)res.steps_run,
         res.time_s, seen.count[BM_RUN_PROGRESS]);
  CHECK(res.steps_run == (int64_t)(0.01 / 1.1e-6 + 1.0 - 1e-9));
  CHECK(seen.count[BM_RUN_STARTED] == 1 && seen.count[BM_RUN_ENDED] == 1);
  CHECK(seen.count[BM_RUN_PROGRESS] >= 5);
  CHECK(seen.order_ok && seen.sim_given);
  const char *files[] = {"config.yaml", "summary.json", "timeseries.csv", "spectra.csv", "checkpoint.bin"};
  for (int k = 0; k < 5; ++k) {
    CHECK(exists(a, files[k]));
    if (!exists(a, files[k])) fprintf(stderr, "  missing %s\n", files[k]);
  }
  CHECK(!exists(a, "beads.pvd") && !exists(a, "front_view.png")); /* asked off */

  /* a folder that holds files is refused without force, and left as it was */
  char *before = NULL, *after = NULL;
  long n_before = read_file(a, "summary.json", &before);
  rc = bm_run_case(full, &rd, &res, &err);
  printf("  again into %s: %s\n", a, rc ? err.message : "(accepted)");
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "already holds files"));
  long n_after = read_file(a, "summary.json", &after);
  CHECK(n_before > 0 && n_before == n_after && !memcmp(before, after, (size_t)n_before));
  free(before);
  free(after);

  /* half-way, then restarted from that folder to the end (the warm-up is
   * given: its default is a share of run.duration_s) */
  bm_case *half = box("0.005");
  CHECK(half != NULL);
  rd.out_dir = b;
  rd.callback = NULL;
  rc = half ? bm_run_case(half, &rd, &res, &err) : BM_ERR_CASE;
  CHECK(rc == BM_OK && res.status == BM_STATUS_FINISHED);
  rd.out_dir = c2;
  rd.restart = b;
  rc = bm_run_case(full, &rd, &res, &err);
  if (rc) fprintf(stderr, "restart: %s\n", err.message);
  CHECK(rc == BM_OK && res.restarted && res.status == BM_STATUS_FINISHED);
  char *ca = NULL, *cc = NULL;
  long na = read_file(a, "checkpoint.bin", &ca), nc = read_file(c2, "checkpoint.bin", &cc);
  printf("  checkpoint straight %ld bytes, restarted %ld bytes\n", na, nc);
  CHECK(na > 0 && na == nc && !memcmp(ca, cc, (size_t)na));
  free(ca);
  free(cc);

  /* a restart from a checkpoint at the run's end: refused, nothing written */
  char d[300];
  snprintf(d, sizeof d, "%s/nothing", root);
  rd.out_dir = d;
  rd.restart = b;
  rc = half ? bm_run_case(half, &rd, &res, &err) : BM_ERR_CASE;
  printf("  restart at the end: %s\n", rc ? err.message : "(accepted)");
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "nothing was written"));
  struct stat st;
  CHECK(stat(d, &st) != 0); /* the folder was not even made */

  bm_case_free(full);
  bm_case_free(half);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
  if (system(cmd)) fprintf(stderr, "could not remove %s\n", root);
  return check_summary("test_run");
}
