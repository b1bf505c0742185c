/* What the fuzz harnesses share: the libFuzzer entry point, a scratch folder
 * of this process, and a file written there from the input (the loaders
 * read files). Each harness is one file, fuzz_NAME.c; built with clang and
 * -fsanitize=fuzzer it is a fuzzer (BM_FUZZ=ON, fuzz/run.sh), built with the
 * normal compiler and regress_main.c it replays fuzz/regressions/NAME and
 * fuzz/corpus/NAME in the default suite. */
#ifndef BM_FUZZ_H
#define BM_FUZZ_H

#define _POSIX_C_SOURCE 200809L
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The scratch folder, made on first use and removed (with what the
 * harness left in it, named in fuzz_cleanup_names) at exit. */
static char fuzz_dir_path[64];
static const char *fuzz_cleanup_names[8];

static inline void fuzz_dir_remove(void) {
  char p[128];
  for (int i = 0; i < 8 && fuzz_cleanup_names[i]; ++i) {
    snprintf(p, sizeof p, "%s/%s", fuzz_dir_path, fuzz_cleanup_names[i]);
    remove(p);
  }
  rmdir(fuzz_dir_path);
}

static inline const char *fuzz_dir(void) {
  if (!fuzz_dir_path[0]) {
    snprintf(fuzz_dir_path, sizeof fuzz_dir_path, "/tmp/bm_fuzz_XXXXXX");
    if (!mkdtemp(fuzz_dir_path)) {
      perror("mkdtemp");
      abort();
    }
    atexit(fuzz_dir_remove);
  }
  return fuzz_dir_path;
}

/* name in the scratch folder holding exactly data; its path (static). slot
 * (0..7) names it for the clean-up. */
static inline const char *fuzz_file(int slot, const char *name, const uint8_t *data, size_t size) {
  static char path[8][128];
  snprintf(path[slot], sizeof path[slot], "%s/%s", fuzz_dir(), name);
  fuzz_cleanup_names[slot] = name;
  FILE *f = fopen(path[slot], "wb");
  if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f)) {
    perror(path[slot]);
    abort();
  }
  return path[slot];
}

/* The input as a NUL-terminated string (malloc'd). */
static inline char *fuzz_text(const uint8_t *data, size_t size) {
  char *s = malloc(size + 1);
  if (!s) abort();
  if (size) memcpy(s, data, size);
  s[size] = '\0';
  return s;
}

#endif
