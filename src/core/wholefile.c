/* Whole files: PATH.tmp renamed into place. */
#include "core/wholefile.h"

#include <errno.h>
#include <string.h>

#include "core/error.h"

FILE *bm_whole_open(bm_whole_file *w, const char *path, const char *mode, bm_error *err) {
  snprintf(w->path, sizeof w->path, "%s", path);
  snprintf(w->tmp, sizeof w->tmp, "%s.tmp", path);
  w->f = fopen(w->tmp, mode);
  if (!w->f) bm_error_set(err, BM_ERR_IO, "%s: cannot write: %s", w->tmp, strerror(errno));
  return w->f;
}

int bm_whole_close(bm_whole_file *w, int failed, bm_error *err) {
  const int bad = failed | ferror(w->f) | fclose(w->f);
  w->f = NULL;
  if (bad) {
    remove(w->tmp);
    return bm_error_set(err, BM_ERR_IO, "%s: write failed", w->tmp), -1;
  }
  if (rename(w->tmp, w->path))
    return bm_error_set(err, BM_ERR_IO, "%s: cannot rename into place: %s", w->path, strerror(errno)), -1;
  return 0;
}
