/* Folders: made with their parents; asked whether they hold files. */
#define _XOPEN_SOURCE 700
#include "core/dirs.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int bm_dir_make(const char *path) {
  if (!path[0]) {
    errno = ENOENT;
    return -1;
  }
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; ++p)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  return 0;
}

int bm_dir_has_files(const char *path) {
  DIR *d = opendir(path);
  if (!d) return 0;
  struct dirent *e;
  int any = 0;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) { any = 1; break; }
  closedir(d);
  return any;
}

int bm_path_resolve(const char *from_file, const char *path, char *out, size_t size) {
  char joined[4096];
  const char *slash = from_file ? strrchr(from_file, '/') : NULL;
  if (path[0] == '/' || !slash)
    snprintf(joined, sizeof joined, "%s", path);
  else
    snprintf(joined, sizeof joined, "%.*s/%s", (int)(slash - from_file), from_file, path);
  char *full = realpath(joined, NULL);
  if (!full) return -1;
  const size_t len = strlen(full);
  if (len >= size) {
    free(full);
    errno = ENAMETOOLONG;
    return -1;
  }
  memcpy(out, full, len + 1);
  free(full);
  return 0;
}
