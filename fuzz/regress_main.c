/* The fuzz harnesses without libFuzzer: every file of the folders given
 * (fuzz/regressions/NAME: inputs that once crashed, kept fixed; and
 * fuzz/corpus/NAME, the seeds) is fed to LLVMFuzzerTestOneInput once. Built
 * with the normal compiler for the default suite. */
#include "fuzz.h"

#include <dirent.h>

static int feed(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    perror(path);
    return -1;
  }
  size_t cap = 4096, n = 0;
  uint8_t *buf = malloc(cap);
  for (;;) {
    if (!buf) abort();
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (n < cap) break;
    cap *= 2;
    buf = realloc(buf, cap);
  }
  fclose(f);
  LLVMFuzzerTestOneInput(buf, n);
  free(buf);
  return 0;
}

int main(int argc, char **argv) {
  int files = 0, bad = 0;
  for (int a = 1; a < argc; ++a) {
    DIR *d = opendir(argv[a]);
    if (!d) {
      perror(argv[a]);
      return 1;
    }
    struct dirent *e;
    while ((e = readdir(d))) {
      if (e->d_name[0] == '.') continue;
      char path[4096];
      snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
      printf("%s\n", path);
      fflush(stdout);
      bad |= feed(path) != 0;
      ++files;
    }
    closedir(d);
  }
  printf("%d inputs, none crashed\n", files);
  return bad || files == 0;
}
