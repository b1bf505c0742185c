/* Internal: files that appear whole or not at all, and the folders they go
 * into. A file is written to PATH.PID.tmp and renamed to PATH when complete, so a
 * reader never sees half a file and an old result is replaced only by a
 * whole new one. */
#ifndef BM_WHOLEFILE_H
#define BM_WHOLEFILE_H

#include <stdio.h>

#include "beadmill/errors.h"

typedef struct bm_whole_file {
  FILE *f;
  char path[4200];
  char tmp[4300];
} bm_whole_file;

/* The temporary name of path for this process: PATH.PID.tmp (unique to the
 * process, so that two runs writing one file never write one temporary file). */
void bm_whole_tmp_path(const char *path, char *tmp, size_t size);

/* Open PATH.PID.tmp (bm_whole_tmp_path) with fopen mode ("w", "wb"); the stream, or NULL with err
 * (BM_ERR_IO) naming the file. */
FILE *bm_whole_open(bm_whole_file *w, const char *path, const char *mode, bm_error *err);

/* Close and rename into place; on any failure (failed: the caller's own
 * write failed) the temporary file is removed. BM_OK, or BM_ERR_IO with err
 * naming the file. */
bm_error_code bm_whole_close(bm_whole_file *w, int failed, bm_error *err);

/* An output folder made ready for whole files: refused (BM_ERR_ARGUMENT,
 * nothing created) when it already holds files and force is 0; else created
 * with its parents (BM_ERR_IO when that fails). */
bm_error_code bm_whole_dir_prepare(const char *dir, int force, bm_error *err);

#endif
