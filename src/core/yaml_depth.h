/* Internal: how deep a YAML (or JSON) text nests, measured before it is
 * loaded. libyaml's scanner keeps one possible simple key per open flow
 * collection and walks them all at every token, so a text of 200,000 nested
 * '[' (400 KB) takes time growing with the square of the depth (minutes)
 * inside yaml_parser_load, before any limit on the finished document can
 * act. The check reads the text with libyaml's event parser and stops at
 * the first collection that passes the limit: its cost is bounded by the
 * limit, whatever follows. */
#ifndef BM_YAML_DEPTH_H
#define BM_YAML_DEPTH_H

#include <stddef.h>

typedef struct bm_yaml_depth {
  int too_deep;   /* 1: a collection opens deeper than max_depth */
  int line;       /* 1-based line of that collection's opening */
  long events;    /* parser events consumed (bounded when the text is refused) */
  char path[256]; /* keys and item indices down to it, "run.x.0.0" (cut short if long) */
} bm_yaml_depth;

/* Measure text (len bytes). A collection whose node depth (number of
 * enclosing collections; the root is 0) exceeds max_depth sets too_deep,
 * line and path and stops the parse there. A syntax error also stops it,
 * too_deep 0: the loader that follows reports it. 0, or -1 when out of
 * memory. */
int bm_yaml_depth_check(const char *text, size_t len, int max_depth, bm_yaml_depth *out);

#endif
