/* The nesting depth of a YAML text, on libyaml's event parser (see yaml_depth.h). */
#include "core/yaml_depth.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

/* One open collection: what its current child is called. */
typedef struct level {
  int is_map;
  long count;   /* children (mappings: keys and values) seen so far */
  char key[64]; /* mappings: the current key */
} level;

/* The name of a level's current child ("3", or the key). */
static void level_part(const level *l, char *buf, size_t size) {
  if (l->is_map)
    snprintf(buf, size, "%s", l->key);
  else
    snprintf(buf, size, "%ld", l->count - 1);
}

/* A child event in level l (NULL: the document's root). */
static void level_child(level *l, const yaml_event_t *ev) {
  if (!l) return;
  if (l->is_map && l->count % 2 == 0) {
    if (ev->type == YAML_SCALAR_EVENT)
      snprintf(l->key, sizeof l->key, "%.*s", (int)(ev->data.scalar.length < 63 ? ev->data.scalar.length : 63),
               (const char *)ev->data.scalar.value);
    else
      snprintf(l->key, sizeof l->key, "?");
  }
  l->count++;
}

int bm_yaml_depth_check(const char *text, size_t len, int max_depth, bm_yaml_depth *out) {
  memset(out, 0, sizeof *out);
  if (max_depth < 0) max_depth = 0;
  /* levels 0..max_depth may be open; the one past them is refused */
  level *stack = calloc((size_t)max_depth + 1, sizeof *stack);
  if (!stack) return -1;
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) {
    free(stack);
    return -1;
  }
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  int depth = 0, rc = 0, done = 0;
  while (!done) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&p, &ev)) {
      if (p.error == YAML_MEMORY_ERROR) rc = -1;
      break; /* a syntax error: the loader reports it */
    }
    out->events++;
    level *top = depth > 0 ? &stack[depth - 1] : NULL;
    switch (ev.type) {
    case YAML_SCALAR_EVENT:
    case YAML_ALIAS_EVENT:
      level_child(top, &ev);
      break;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT:
      level_child(top, &ev);
      if (depth > max_depth) {
        out->too_deep = 1;
        out->line = (int)ev.start_mark.line + 1;
        size_t k = 0;
        for (int i = 0; i < depth && k + 1 < sizeof out->path; ++i) {
          char part[64];
          level_part(&stack[i], part, sizeof part);
          int j = snprintf(out->path + k, sizeof out->path - k, "%s%s", k ? "." : "", part);
          if (j < 0) break;
          k += (size_t)j;
        }
        done = 1;
        break;
      }
      stack[depth].is_map = ev.type == YAML_MAPPING_START_EVENT;
      stack[depth].count = 0;
      stack[depth].key[0] = '\0';
      depth++;
      break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
      if (depth > 0) depth--;
      break;
    case YAML_STREAM_END_EVENT:
      done = 1;
      break;
    default:
      break;
    }
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&p);
  free(stack);
  return rc;
}
