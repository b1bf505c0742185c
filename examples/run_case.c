/* A case run from C: what `beadmill run CASE --out DIR --set KEY=VALUE...`
 * does, in one library call. Built with the project (build/example_run_case):
 *   build/example_run_case examples/minizeta.yaml runs/n1800 agitator.speed_rpm=1800 */
#include <stdio.h>

#include <beadmill/run.h> /* bm_run_case; with the case and simulation headers */

static void on_event(const bm_run_event *e, void *user) {
  (void)user;
  if (e->stage == BM_RUN_PROGRESS)
    fprintf(stderr, "t = %g s of %g s\n", bm_sim_time(e->sim), e->t_end_s);
  else if (e->stage == BM_RUN_WARNING)
    fprintf(stderr, "warning: %s\n", e->message);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s CASE.yaml OUT_DIR [KEY=VALUE]...\n", argv[0]);
    return 2;
  }
  bm_error err;
  bm_case *c = bm_case_load(argv[1], (const char *const *)argv + 3, argc - 3, &err);
  if (!c) {
    fprintf(stderr, "%s\n", err.message);
    return 2;
  }
  bm_run_def rd = bm_run_def_default();
  rd.out_dir = argv[2];
  rd.force = 1;
  rd.callback = on_event;
  bm_run_result res;
  if (bm_run_case(c, &rd, &res, &err)) {
    fprintf(stderr, "%s\n", err.message);
    bm_case_free(c);
    return 2;
  }
  printf("%s after %lld steps: E_w %g J/(kg s), %lld bead-bead collisions in %g s\n",
         bm_status_name(res.status), (long long)res.steps_run, res.summary.e_w,
         (long long)res.summary.events[BM_EVENT_BEAD], res.summary.measured_s);
  bm_case_free(c);
  return res.status == BM_STATUS_FINISHED ? 0 : 1;
}
