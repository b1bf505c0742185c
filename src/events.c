#include "events.h"

#include <stdlib.h>
#include <string.h>

int bm_events_init(bm_events *e, int n_threads) {
  memset(e, 0, sizeof *e);
  e->per_thread = calloc((size_t)n_threads, sizeof *e->per_thread);
  if (!e->per_thread) return -1;
  e->n_threads = n_threads;
  return 0;
}

void bm_events_free(bm_events *e) {
  if (e->per_thread)
    for (int t = 0; t < e->n_threads; ++t) free(e->per_thread[t].r);
  free(e->per_thread);
  free(e->done.r);
  memset(e, 0, sizeof *e);
}

static int buffer_push(bm_record_buffer *b, const bm_contact_record *r) {
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 64;
    bm_contact_record *q = realloc(b->r, cap * sizeof *q);
    if (!q) return -1;
    b->r = q;
    b->cap = cap;
  }
  b->r[b->n++] = *r;
  return 0;
}

void bm_events_push(bm_events *e, int thread, const bm_contact_record *r) {
  /* A failed push loses a record, never the run; bm_events_merge reports it. */
  (void)buffer_push(&e->per_thread[thread], r);
}

static int record_order(const void *pa, const void *pb) {
  const bm_contact_record *a = pa, *b = pb;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  if (a->b != b->b) return a->b < b->b ? -1 : 1;
  return 0;
}

int bm_events_merge(bm_events *e) {
  size_t first = e->done.n;
  for (int t = 0; t < e->n_threads; ++t) {
    bm_record_buffer *b = &e->per_thread[t];
    for (size_t k = 0; k < b->n; ++k) {
      if (b->r[k].b >= 0) e->finished_bead_bead++; else e->finished_bead_wall++;
      if (buffer_push(&e->done, &b->r[k])) return -1;
    }
    b->n = 0;
  }
  if (e->done.n - first > 1)
    qsort(e->done.r + first, e->done.n - first, sizeof *e->done.r, record_order);
  return 0;
}
