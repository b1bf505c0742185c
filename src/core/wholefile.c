/* Whole files: PATH.PID.tmp renamed into place; their output folders. */
/* getpid: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include "core/wholefile.h"

#include <errno.h>
#include <string.h>
#include <unistd.h>

#include "core/dirs.h"
#include "core/error.h"

void bm_whole_tmp_path(const char *path, char *tmp, size_t size) {
  snprintf(tmp, size, "%s.%ld.tmp", path, (long)getpid());
}

FILE *bm_whole_open(bm_whole_file *w, const char *path, const char *mode, bm_error *err) {
  snprintf(w->path, sizeof w->path, "%s", path);
  bm_whole_tmp_path(path, w->tmp, sizeof w->tmp);
  w->f = fopen(w->tmp, mode);
  if (!w->f) bm_error_set(err, BM_ERR_IO, "%s: cannot write: %s", w->tmp, strerror(errno));
  return w->f;
}

bm_error_code bm_whole_close(bm_whole_file *w, int failed, bm_error *err) {
  const int bad_stream = ferror(w->f);
  errno = 0;
  const int bad_close = fclose(w->f); /* flushes what is buffered: a full disk shows here */
  const int e = bad_close ? errno : 0;
  w->f = NULL;
  if (failed | bad_stream | bad_close) {
    remove(w->tmp);
    return bm_error_set(err, BM_ERR_IO, "%s: write failed%s%s (%s removed; nothing replaced)", w->path,
                        e ? ": " : "", e ? strerror(e) : "", w->tmp);
  }
  if (rename(w->tmp, w->path)) {
    const int er = errno;
    remove(w->tmp);
    return bm_error_set(err, BM_ERR_IO, "%s: cannot rename into place: %s", w->path, strerror(er));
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
