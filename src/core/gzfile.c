/* gzip files written whole and read with their check (see core/gzfile.h). */
/* fileno, dup: POSIX, beyond C11 */
#define _POSIX_C_SOURCE 200809L
#include "core/gzfile.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h> /* dup: POSIX */

#include "core/error.h"

/* zlib's fastest level: a MiniZeta checkpoint (8.9 MB) becomes 5.03 MB in
 * 0.17 s; level 6 saves 1 % more in twice the time. */
#define GZ_MODE "wb1"

/* zlib's buffers: 128 KiB instead of 8 KiB, fewer system calls. */
#define GZ_BUFFER (1u << 17)

gzFile bm_gz_create(bm_gz_writer *w, const char *path, bm_error *err) {
  w->gz = NULL;
  FILE *f = bm_whole_open(&w->wf, path, "wb", err);
  if (!f) return NULL;
  /* the stream writes through its own descriptor; the FILE only renames */
  const int fd = dup(fileno(f));
  if (fd >= 0) w->gz = gzdopen(fd, GZ_MODE);
  if (!w->gz) {
    if (fd >= 0) close(fd);
    bm_whole_close(&w->wf, 1, NULL);
    bm_error_set(err, BM_ERR_IO, "%s: cannot write a gzip stream", w->wf.tmp);
    return NULL;
  }
  gzbuffer(w->gz, GZ_BUFFER);
  return w->gz;
}

bm_error_code bm_gz_commit(bm_gz_writer *w, int failed, bm_error *err) {
  int errnum = Z_OK;
  if (!failed) gzerror(w->gz, &errnum);
  const int closed = gzclose(w->gz); /* writes what is buffered and the trailer */
  w->gz = NULL;
  return bm_whole_close(&w->wf, failed || errnum != Z_OK || closed != Z_OK, err);
}

gzFile bm_gz_open(const char *path, bm_error *err) {
  gzFile gz = gzopen(path, "rb");
  if (!gz) {
    bm_error_set(err, BM_ERR_IO, "%s: cannot read: %s", path, errno ? strerror(errno) : "out of memory");
    return NULL;
  }
  gzbuffer(gz, GZ_BUFFER);
  if (gzdirect(gz)) { /* zlib would pass a plain file through unchecked */
    gzclose(gz);
    bm_error_set(err, BM_ERR_IO, "%s: not a gzip file (written by an older beadmill, or not by "
                 "beadmill)", path);
    return NULL;
  }
  return gz;
}

int bm_gz_close_checked(gzFile gz) {
  /* one more byte asked for: zlib then reads the trailer and checks it */
  int errnum = Z_OK;
  const int more = gzgetc(gz);
  gzerror(gz, &errnum);
  const int ok = more == -1 && errnum == Z_OK && gzeof(gz);
  return gzclose(gz) == Z_OK && ok ? 0 : -1;
}
