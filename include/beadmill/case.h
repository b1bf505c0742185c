/* beadmill case files: YAML in, a bm_sim_def out, and the effective
 * configuration back out as YAML.
 *
 * One table of keys (name, type, unit, default, range, doc) drives parsing,
 * validation, `beadmill help case` and the effective configuration, so that a
 * result always says how it was made. Errors name the file, line and key:
 * "case.yaml:12: run.dt_s: must be > 0 (got -1)". Overrides from the command
 * line ("run.dt_s=2e-6") are applied before validation; their errors name
 * "--set" and the argument instead of a line. */
#ifndef BEADMILL_CASE_H
#define BEADMILL_CASE_H

#include "beadmill/export.h"

#include <stdio.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* What a run writes, besides config.yaml and summary.json (always). */
typedef struct bm_output_def {
  double interval_s;            /* progress and sampling interval; default duration / 100 */
  int trajectory;               /* write trajectory.csv; default 0 */
  double trajectory_interval_s; /* frame interval; 0 = interval_s */
  int contacts;                 /* write contacts.csv; default 0 */
  double checkpoint_interval_s; /* checkpoint.bin this often; 0 = only when the run stops */
  int pictures;                 /* write the pictures at the end; default 1 */
  int picture_formats;          /* their formats: BM_PLOT_PNG | BM_PLOT_SVG | BM_PLOT_PDF
                                   (plot.h; bits 1, 2, 4); default BM_PLOT_PNG */
  int vtk;                      /* write ParaView frames (vtk/, beads.pvd); default 1 */
  double vtk_interval_s;        /* frame interval; 0 = run.duration_s / 10 */
  int probes;                   /* sample the probes in the window; default 1 */
} bm_output_def;

typedef struct bm_case bm_case;

/* Load a case file and apply overrides ("section.key=value", value in YAML
 * syntax: 2e-6, true, [0, 0, -9.81]). NULL path: start from the defaults alone.
 * On error returns NULL with err filled. */
bm_case *bm_case_load(const char *path, const char *const *overrides, int n_overrides,
                      bm_error *err);
/* The same from text in memory; name stands for the file in messages. */
bm_case *bm_case_load_string(const char *text, const char *name,
                             const char *const *overrides, int n_overrides, bm_error *err);
void bm_case_free(bm_case *c);

/* The simulation definition (valid while the case lives; its beads pointer
 * points into the case). */
const bm_sim_def *bm_case_sim_def(const bm_case *c);
const bm_output_def *bm_case_output(const bm_case *c);
/* The path given to bm_case_load ("-" for a string case). */
const char *bm_case_source(const bm_case *c);

/* Write the effective configuration (every key, defaults filled in, with its
 * unit as a comment, and the beadmill version and git hash) to path, through
 * a temporary file renamed into place. The written file loads back to the same
 * definition. BM_OK, or BM_ERR_IO / BM_ERR_ARGUMENT with err. */
bm_error_code bm_case_write_effective(const bm_case *c, const char *path, bm_error *err);

/* The case file's name of each value of the definition's enums
 * ("hertz-mindlin", "mill", "couette", "schiller-naumann"), from the one table
 * the reader, the effective configuration and summary.json use; "?" for a
 * value out of range. */
const char *bm_contact_model_name(bm_contact_model m);
const char *bm_fill_region_name(bm_fill_region r);
const char *bm_flow_field_name(bm_flow_field f);
const char *bm_drag_law_name(bm_drag_law l);

/* `beadmill help case`: every key with type, unit, default, range and doc. */
void bm_case_print_help(FILE *out);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
