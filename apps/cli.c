/* Shared pieces of the command-line tool: folders and error exits. */
#include "cli.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int bm_cli_make_dirs(const char *path) {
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

int bm_cli_dir_has_files(const char *path) {
  DIR *d = opendir(path);
  if (!d) return 0;
  struct dirent *e;
  int any = 0;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) { any = 1; break; }
  closedir(d);
  return any;
}

int bm_cli_fail(const bm_error *err) {
  fprintf(stderr, "beadmill: error: %s\n", err->message);
  return 2;
}

int bm_cli_out_dir(const char *dir, int force) {
  if (bm_cli_dir_has_files(dir) && !force) {
    fprintf(stderr, "beadmill: error: %s already holds files; use --force to replace them or --out "
            "to choose another folder (nothing was written)\n", dir);
    return 0;
  }
  if (bm_cli_make_dirs(dir)) {
    fprintf(stderr, "beadmill: error: %s: cannot create: %s\n", dir, strerror(errno));
    return 0;
  }
  return 1;
}
