/* Internal: what the three kinetics jobs (fit, correlate, predict) share:
 * the notes they hand back, the run checks, paths in the output folder. */
#ifndef BM_KINETICS_JOBS_H
#define BM_KINETICS_JOBS_H

#include <stddef.h>

#include "beadmill/kinetics.h"

/* Points of a fitted curve in a picture. */
#define BM_KIN_CURVE_POINTS 121

/* Append a note (printf-style text). BM_OK, or BM_ERR_MEMORY with err. */
bm_error_code bm_kin_notes_add(bm_kin_notes *notes, bm_kin_note_kind kind, bm_error *err,
                               const char *fmt, ...) __attribute__((format(printf, 4, 5)));
void bm_kin_notes_free(bm_kin_notes *notes);

/* The warnings a user must see about a run's E_w: a run that did not
 * finish, halves of the window that differ by more than 4 standard errors. */
bm_error_code bm_kin_run_check(bm_kin_notes *notes, const bm_kp_run *r, bm_error *err);

/* DIR/NAME into buf. */
void bm_kin_path(char *buf, size_t size, const char *dir, const char *name);

#endif
