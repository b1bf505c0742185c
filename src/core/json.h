/* Internal: JSON files. Writing: strings and numbers. Reading: through
 * libyaml (JSON is YAML's flow style), so line numbers come with every node. */
#ifndef BM_JSON_H
#define BM_JSON_H

#include <stddef.h>
#include <stdio.h>
#include <yaml.h>

#include "beadmill/errors.h"

/* A JSON string with the escapes a path, name or message can need. */
void bm_json_string(FILE *f, const char *s);
/* A number with that many significant digits (17 reads back exactly); null
 * for NaN and infinities, which JSON lacks. */
void bm_json_number(FILE *f, double x, int digits);

typedef struct bm_json {
  yaml_document_t doc;
  char path[4096];
  int loaded;
} bm_json;

/* Load path. BM_OK, or BM_ERR_IO (cannot read) / BM_ERR_DATA ("PATH:LINE:
 * not valid JSON: ..."). */
int bm_json_load(bm_json *j, const char *path, bm_error *err);
void bm_json_free(bm_json *j);

yaml_node_t *bm_json_root(bm_json *j);
/* The value of key in a mapping node; NULL when absent or node is not one. */
yaml_node_t *bm_json_get(bm_json *j, yaml_node_t *map, const char *key);
/* Items of a sequence node (0 when not a sequence) and item i. */
int bm_json_count(const yaml_node_t *seq);
yaml_node_t *bm_json_item(bm_json *j, yaml_node_t *seq, int i);
/* The line of a node (1-based). */
int bm_json_line(const yaml_node_t *n);

/* Values of a mapping's keys. A missing key or a value of another type is
 * BM_ERR_DATA "PATH:LINE: KEY: missing" / "...: not a number"; null reads as
 * NaN. */
int bm_json_num(bm_json *j, yaml_node_t *map, const char *key, double *x, bm_error *err);
/* The number a scalar node holds (what names it in the message). */
int bm_json_node_num(bm_json *j, yaml_node_t *node, const char *what, double *x, bm_error *err);
int bm_json_int(bm_json *j, yaml_node_t *map, const char *key, int *x, bm_error *err);
int bm_json_str(bm_json *j, yaml_node_t *map, const char *key, char *out, size_t size,
                bm_error *err);
/* A JSON boolean (true or false, unquoted) as 1 or 0; anything else, 0/1
 * included, is BM_ERR_DATA "...: not true or false". */
int bm_json_bool(bm_json *j, yaml_node_t *map, const char *key, int *x, bm_error *err);

#endif
