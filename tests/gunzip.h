/* Tests: a gzip file's content read whole (checkpoints, beds and probes.bin
 * are gzip, src/core/gzfile.h), for tests that look inside or change it. */
#ifndef BM_TEST_GUNZIP_H
#define BM_TEST_GUNZIP_H

#include <stdlib.h>
#include <zlib.h>

/* The content of the gzip file at path (malloc'd in *out, the caller frees
 * it); its size in bytes, or -1 when it cannot be read whole. */
static long test_gunzip(const char *path, unsigned char **out) {
  gzFile gz = gzopen(path, "rb");
  size_t cap = 1 << 20, n = 0;
  unsigned char *b = malloc(cap);
  int got = 0;
  while (gz && b && (got = gzread(gz, b + n, (unsigned)(cap - n))) > 0) {
    n += (size_t)got;
    if (n == cap) {
      unsigned char *nb = realloc(b, cap *= 2);
      if (!nb) break;
      b = nb;
    }
  }
  if (gz) gzclose(gz);
  *out = b;
  return gz && b && got == 0 ? (long)n : -1;
}

#endif
