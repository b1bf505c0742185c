/* Internal: filling a bm_error. */
#ifndef BM_ERROR_H
#define BM_ERROR_H

#include "beadmill/errors.h"

/* Set err (if not NULL) to code with a printf-style message; returns code. */
bm_error_code bm_error_set(bm_error *err, bm_error_code code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
