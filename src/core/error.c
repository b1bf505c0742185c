/* The one list of error codes and their names; version stamps. */
#include "core/error.h"

#include <stdarg.h>
#include <stdio.h>

#include "version.h"

static const struct {
  bm_error_code code;
  const char *name;
} error_names[] = {
    {BM_OK, "ok"},           {BM_ERR_CASE, "case"},         {BM_ERR_IO, "io"},
    {BM_ERR_MEMORY, "memory"}, {BM_ERR_TIMESTEP, "timestep"}, {BM_ERR_SETUP, "setup"},
    {BM_ERR_ARGUMENT, "argument"}, {BM_ERR_DATA, "data"},
};

const char *bm_error_name(bm_error_code code) {
  for (size_t i = 0; i < sizeof error_names / sizeof error_names[0]; ++i)
    if (error_names[i].code == code) return error_names[i].name;
  return "unknown";
}

bm_error_code bm_error_set(bm_error *err, bm_error_code code, const char *fmt, ...) {
  if (err) {
    err->code = code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
  }
  return code;
}

const char *bm_version(void) { return BM_VERSION_STRING; }
const char *bm_git_hash(void) { return BM_GIT_HASH_STRING; }
