/* The kinetics jobs' shared pieces: notes, run checks, paths. */
#include "kinetics/kinetics_jobs.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

bm_error_code bm_kin_notes_add(bm_kin_notes *notes, bm_kin_note_kind kind, bm_error *err,
                               const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int len = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  char *text = len >= 0 ? malloc((size_t)len + 1) : NULL;
  bm_kin_note *list = text ? realloc(notes->list, sizeof *list * (size_t)(notes->n + 1)) : NULL;
  if (!list) {
    free(text);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  }
  va_start(ap, fmt);
  vsnprintf(text, (size_t)len + 1, fmt, ap);
  va_end(ap);
  notes->list = list;
  notes->list[notes->n++] = (bm_kin_note){.kind = kind, .text = text};
  return BM_OK;
}

void bm_kin_notes_free(bm_kin_notes *notes) {
  if (!notes) return;
  for (int i = 0; i < notes->n; ++i) free(notes->list[i].text);
  free(notes->list);
  notes->list = NULL;
  notes->n = 0;
}

bm_error_code bm_kin_run_check(bm_kin_notes *notes, const bm_kp_run *r, bm_error *err) {
  if (strcmp(r->status, "finished") &&
      bm_kin_notes_add(notes, BM_KIN_WARNING, err,
                       "%s: status '%s': E_w over a run that did not finish", r->dir, r->status))
    return BM_ERR_MEMORY;
  double h1 = r->e_w_first_half, h2 = r->e_w_second_half;
  if (isfinite(h1) && isfinite(h2) && r->e_w_stderr > 0 && fabs(h1 - h2) > 4 * r->e_w_stderr)
    return bm_kin_notes_add(notes, BM_KIN_WARNING, err,
                            "%s: E_w is not steady (halves %.4g and %.4g, standard error %.2g); "
                            "a longer run or a later statistics.warmup_s gives a firmer value",
                            r->dir, h1, h2, r->e_w_stderr);
  return BM_OK;
}

void bm_kin_path(char *buf, size_t size, const char *dir, const char *name) {
  snprintf(buf, size, "%s/%s", dir, name);
}
