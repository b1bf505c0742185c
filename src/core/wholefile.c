/* Whole files: PATH.tmp renamed into place; their output folders. */
#define _POSIX_C_SOURCE 200809L /* mkdir, opendir */
#include "core/wholefile.h"

#include <dirent.h>
#include <errno.h>
#include <string.h>
#include <sys/stat.h>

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
  if (rename(w->tmp, w->path))
    return bm_error_set(err, BM_ERR_IO, "%s: cannot rename into place: %s", w->path, strerror(errno));
  return BM_OK;
}

/* 1 when the folder exists and holds anything. */
static int dir_has_files(const char *path) {
  DIR *d = opendir(path);
  if (!d) return 0;
  struct dirent *e;
  int any = 0;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      any = 1;
      break;
    }
  closedir(d);
  return any;
}

/* mkdir -p; 0 or -1 with errno. */
static int make_dirs(const char *path) {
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

bm_error_code bm_whole_dir_prepare(const char *dir, int force, bm_error *err) {
  if (!force && dir_has_files(dir))
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s already holds files; use --force to replace them "
                        "or --out to choose another folder (nothing was written)", dir);
  if (make_dirs(dir))
    return bm_error_set(err, BM_ERR_IO, "%s: cannot create: %s", dir, strerror(errno));
  return BM_OK;
}
