/* Internal: CSV text fields. */
#ifndef BM_CSV_H
#define BM_CSV_H

#include <stdio.h>

/* Write s as one CSV field: as it is, or in double quotes (with "" for a
 * quote) when it holds a comma, a quote or a line break. */
void bm_csv_text(FILE *f, const char *s);

#endif
