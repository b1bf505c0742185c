/* Internal: folders. */
#ifndef BM_DIRS_H
#define BM_DIRS_H

/* mkdir -p: the folder and its parents. 0, or -1 with errno. */
int bm_dir_make(const char *path);

/* 1 when the folder exists and holds anything. */
int bm_dir_has_files(const char *path);

#endif
