/* The command-line tool's shared pieces and its commands beyond run. */
#ifndef BM_CLI_H
#define BM_CLI_H

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/sim.h"

/* mkdir -p; 0 or -1 with errno. */
int bm_cli_make_dirs(const char *path);
/* 1 when the folder exists and holds anything. */
int bm_cli_dir_has_files(const char *path);
/* Print "beadmill: error: MESSAGE" and return 2 (the bad-input exit status). */
int bm_cli_fail(const bm_error *err);
/* An output folder for a command: refused (message, 0) when it holds files
 * and force is 0; else created. 1 when it is ready. */
int bm_cli_out_dir(const char *dir, int force);

/* What became of the settled bed of a run. */
typedef struct bm_cli_bed {
  int used, reused;             /* a bed was used; it was read from a file */
  double settle_s, settle_wall_s; /* simulated and wall time of the settling */
} bm_cli_bed;

/* The folder for settled beds: beds_dir, or "beds" beside out_dir. */
void bm_cli_beds_dir(const char *beds_dir, const char *out_dir, char *dir, size_t size);

/* The simulation to run: with a filled mill, from the settled bed of this
 * set-up in dir (bed_path receives its name), reused when one was saved
 * before, else settled now and saved; otherwise simply created. NULL with err. */
bm_sim *bm_cli_create_settled(const char *dir, int quiet, const bm_sim_def *def, char *bed_path,
                              size_t size, bm_cli_bed *bed, bm_error *err);

/* beadmill bench (apps/bench.c). */
int bm_cmd_bench(int argc, char **argv);
extern const char bm_bench_usage[];

/* beadmill fit / correlate / predict (apps/kinetics.c); argv after the command. */
int bm_cmd_fit(int argc, char **argv);
int bm_cmd_correlate(int argc, char **argv);
int bm_cmd_predict(int argc, char **argv);
extern const char bm_kinetics_usage[];

#endif
