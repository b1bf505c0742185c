/* Internal: contact events. Finished contacts are collected per thread during
 * the force loops and merged in a fixed order after them, so the records do
 * not depend on the thread count. */
#ifndef BM_EVENTS_H
#define BM_EVENTS_H

#include <stddef.h>

#include "beadmill/beadmill.h"

typedef struct bm_record_buffer {
  bm_contact_record *r;
  size_t n, cap;
} bm_record_buffer;

typedef struct bm_events {
  int n_threads;
  bm_record_buffer *per_thread; /* filled during a step */
  bm_record_buffer done;        /* merged, waiting to be taken */
  int64_t finished_bead_bead, finished_bead_wall;
} bm_events;

int bm_events_init(bm_events *e, int n_threads);
void bm_events_free(bm_events *e);
/* Called from inside a force loop by thread `thread`. */
void bm_events_push(bm_events *e, int thread, const bm_contact_record *r);
/* After the force loops: sort this step's records by (a, b) and append them. */
int bm_events_merge(bm_events *e);

#endif
