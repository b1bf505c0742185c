/* Internal: gzip files (zlib's gz functions), written whole and read with
 * their check. A checkpoint, a settled bed or the probes' sums are kept this
 * way: half the bytes of the raw state, `zcat` shows it, and the gzip
 * trailer's CRC-32 and length over the whole content are checked on reading:
 * a changed byte fails to inflate or fails the check, unless it is one of
 * deflate's bits that do not change what it inflates to; a missing one fails. */
#ifndef BM_GZFILE_H
#define BM_GZFILE_H

#include <zlib.h>

#include "beadmill/errors.h"
#include "core/wholefile.h"

typedef struct bm_gz_writer {
  bm_whole_file wf;
  gzFile gz;
} bm_gz_writer;

/* PATH.tmp opened as a gzip stream (write with gzfwrite, as fwrite); NULL
 * with err (BM_ERR_IO) naming the file. */
gzFile bm_gz_create(bm_gz_writer *w, const char *path, bm_error *err);

/* The stream closed and the file renamed to PATH, unless it or the caller's
 * own writes (failed) went wrong: then PATH.tmp is removed and PATH is as it
 * was. BM_OK, or BM_ERR_IO naming the file. */
bm_error_code bm_gz_commit(bm_gz_writer *w, int failed, bm_error *err);

/* PATH opened for gzread/gzfread; NULL with err (BM_ERR_IO) when it cannot
 * be opened or is not a gzip file (what a beadmill before checkpoint format
 * 07 wrote, or a file unzipped by hand). */
gzFile bm_gz_open(const char *path, bm_error *err);

/* Closes gz; 0 when every read went well and the content ended exactly
 * where the reader stopped, with the trailer's CRC-32 and length right;
 * -1 otherwise (a truncated, damaged or longer file). */
int bm_gz_close_checked(gzFile gz);

#endif
