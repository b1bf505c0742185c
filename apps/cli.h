/* The command-line tool's shared pieces and its commands beyond run. */
#ifndef BM_CLI_H
#define BM_CLI_H

#include "beadmill/run.h"

/* Print "beadmill: error: MESSAGE" and return 2 (the bad-input exit status). */
int bm_cli_fail(const bm_error *err);

/* Print what a run says of its settled bed (BM_RUN_SETTLING, BM_RUN_SETTLED,
 * and BM_RUN_WARNING while it waits for another process settling it);
 * warnings even when quiet. */
void bm_cli_print_bed_event(const bm_run_event *e, int quiet);

/* beadmill bench (apps/bench.c). */
int bm_cmd_bench(int argc, char **argv);
extern const char bm_bench_usage[];

/* beadmill fit / correlate / predict (apps/kinetics.c); argv after the command. */
int bm_cmd_fit(int argc, char **argv);
int bm_cmd_correlate(int argc, char **argv);
int bm_cmd_predict(int argc, char **argv);
extern const char bm_kinetics_usage[];

/* beadmill study (apps/study.c). */
int bm_cmd_study(int argc, char **argv);
extern const char bm_study_usage[];

#endif
