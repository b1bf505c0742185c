/* Whole files: PATH.tmp renamed into place; their output folders. */
#include "core/wholefile.h"

#include <errno.h>
#include <string.h>

#include "core/dirs.h"
#include "core/error.h"

FILE *bm_whole_open(bm_whole_file *w, const char *path, const char *mode, bm_error *err) {
  snprintf(w->path, sizeof w->path, "%s", path);
  snprintf(w->tmp, sizeof w->tmp, "%s.tmp", path);
  w->f = fopen(w->tmp, mode);
  if (!w->f) bm_error_set(err, BM_ERR_IO, "%s: cannot write: %s", w->tmp, strerror(errno));
  return w->f;
}

bm_error_code bm_whole_close(bm_whole_file *w, int failed, bm_error *err) {
  const int bad = failed | ferror(w->f) | fclose(w->f);
  w->f = NULL;
  if (bad) {
    remove(w->tmp);
    return bm_error_set(err, BM_ERR_IO, "%s: write failed", w->tmp);
  }
  if (rename(w->tmp, w->path)) {
    const int e = errno;
    remove(w->tmp);
    return bm_error_set(err, BM_ERR_IO, "%s: cannot rename into place: %s", w->path, strerror(e));
  }
  return BM_OK;
}

bm_error_code bm_whole_dir_prepare(const char *dir, int force, bm_error *err) {
  if (!force && bm_dir_has_files(dir))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s already holds files; use --force to replace them "
                        "or --out to choose another folder (nothing was written)", dir);
  if (bm_dir_make(dir))
    return bm_error_set(err, BM_ERR_IO, "%s: cannot create: %s", dir, strerror(errno));
  return BM_OK;
}
