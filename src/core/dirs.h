/* Internal: folders. */
#ifndef BM_DIRS_H
#define BM_DIRS_H

#include <stddef.h>

/* mkdir -p: the folder and its parents. 0, or -1 with errno. */
int bm_dir_make(const char *path);

/* 1 when the folder exists and holds anything. */
int bm_dir_has_files(const char *path);

/* The absolute path (symbolic links resolved) of an existing file named
 * path, which when relative is taken from the folder of from_file (NULL or a
 * bare name: from the working folder), into out (size bytes). 0, or -1 with
 * errno (ENOENT: no such file, ENAMETOOLONG). */
int bm_path_resolve(const char *from_file, const char *path, char *out, size_t size);

#endif
