/* JSON writing helpers and a reader on libyaml's document API. */
#include "core/json.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/yaml_depth.h"

void bm_json_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
    else fputc(*s, f);
  }
  fputc('"', f);
}

void bm_json_number(FILE *f, double x, int digits) {
  if (isfinite(x)) fprintf(f, "%.*g", digits, x);
  else fputs("null", f);
}

/* The deepest nesting a beadmill JSON file may have (they nest a few levels);
 * deeper is refused before libyaml loads it (core/yaml_depth.h). */
enum { JSON_MAX_DEPTH = 64 };

/* The whole file in memory (*text, *len); BM_OK or an error naming it. */
static int read_all(const char *path, char **text, size_t *len, bm_error *err) {
  *text = NULL;
  *len = 0;
  FILE *f = fopen(path, "rb");
  if (!f) return bm_error_set(err, BM_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  size_t cap = 0, n = 0;
  char *buf = NULL;
  for (;;) {
    if (n == cap) {
      size_t ncap = cap ? 2 * cap : 65536;
      char *b = realloc(buf, ncap);
      if (!b) {
        free(buf);
        fclose(f);
        return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
      }
      buf = b;
      cap = ncap;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(buf);
    return bm_error_set(err, BM_ERR_IO, "%s: cannot read", path);
  }
  *text = buf;
  *len = n;
  return BM_OK;
}

int bm_json_load(bm_json *j, const char *path, bm_error *err) {
  memset(j, 0, sizeof *j);
  snprintf(j->path, sizeof j->path, "%s", path);
  char *text;
  size_t len;
  int rc = read_all(path, &text, &len, err);
  if (rc) return rc;
  bm_yaml_depth dc;
  if (bm_yaml_depth_check(text, len, JSON_MAX_DEPTH, &dc)) {
    free(text);
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  }
  if (dc.too_deep) {
    free(text);
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: not valid JSON: nesting deeper than %d levels", path,
                        dc.line, JSON_MAX_DEPTH);
  }
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) {
    free(text);
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  }
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  int ok = yaml_parser_load(&p, &j->doc);
  rc = BM_OK;
  if (!ok) {
    if (p.error == YAML_READER_ERROR) /* bad bytes: the reader knows the offset, not the line */
      rc = bm_error_set(err, BM_ERR_DATA, "%s: byte %lu: not valid JSON: %s", path,
                        (unsigned long)p.problem_offset, p.problem ? p.problem : "bad text");
    else
      rc = bm_error_set(err, BM_ERR_DATA, "%s:%lu: not valid JSON: %s", path,
                        (unsigned long)p.problem_mark.line + 1, p.problem ? p.problem : "syntax error");
  } else if (!yaml_document_get_root_node(&j->doc)) {
    yaml_document_delete(&j->doc);
    rc = bm_error_set(err, BM_ERR_DATA, "%s:1: empty file", path);
  } else {
    j->loaded = 1;
  }
  yaml_parser_delete(&p);
  free(text);
  return rc;
}

void bm_json_free(bm_json *j) {
  if (j && j->loaded) yaml_document_delete(&j->doc);
  if (j) j->loaded = 0;
}

yaml_node_t *bm_json_root(bm_json *j) { return yaml_document_get_root_node(&j->doc); }

int bm_json_line(const yaml_node_t *n) { return n ? (int)n->start_mark.line + 1 : 1; }

yaml_node_t *bm_json_get(bm_json *j, yaml_node_t *map, const char *key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(&j->doc, p->key);
    if (k && k->type == YAML_SCALAR_NODE && k->data.scalar.length == strlen(key) &&
        !memcmp(k->data.scalar.value, key, k->data.scalar.length))
      return yaml_document_get_node(&j->doc, p->value);
  }
  return NULL;
}

int bm_json_count(const yaml_node_t *seq) {
  if (!seq || seq->type != YAML_SEQUENCE_NODE) return 0;
  return (int)(seq->data.sequence.items.top - seq->data.sequence.items.start);
}

yaml_node_t *bm_json_item(bm_json *j, yaml_node_t *seq, int i) {
  if (i < 0 || i >= bm_json_count(seq)) return NULL;
  return yaml_document_get_node(&j->doc, seq->data.sequence.items.start[i]);
}

static yaml_node_t *need(bm_json *j, yaml_node_t *map, const char *key, bm_error *err) {
  yaml_node_t *v = bm_json_get(j, map, key);
  if (!v) {
    bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: missing", j->path, bm_json_line(map), key);
    return NULL;
  }
  if (v->type != YAML_SCALAR_NODE) {
    bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: not a single value", j->path, bm_json_line(v), key);
    return NULL;
  }
  return v;
}

int bm_json_num(bm_json *j, yaml_node_t *map, const char *key, double *x, bm_error *err) {
  yaml_node_t *v = need(j, map, key, err);
  if (!v) return BM_ERR_DATA;
  return bm_json_node_num(j, v, key, x, err);
}

int bm_json_node_num(bm_json *j, yaml_node_t *v, const char *what, double *x, bm_error *err) {
  if (!v || v->type != YAML_SCALAR_NODE)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: not a number", j->path, bm_json_line(v), what);
  const char *key = what;
  const char *s = (const char *)v->data.scalar.value;
  if (!strcmp(s, "null") && v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE) {
    *x = NAN;
    return BM_OK;
  }
  char *end;
  errno = 0;
  double d = strtod(s, &end);
  if (!*s || *end || errno == ERANGE || v->data.scalar.style != YAML_PLAIN_SCALAR_STYLE)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: not a number (%s)", j->path,
                        bm_json_line(v), key, s);
  *x = d;
  return BM_OK;
}

int bm_json_int(bm_json *j, yaml_node_t *map, const char *key, int *x, bm_error *err) {
  double d = 0; /* set by bm_json_num on success; GCC -O3 cannot see that */
  int rc = bm_json_num(j, map, key, &d, err);
  if (rc) return rc;
  if (!(d == floor(d) && fabs(d) < 2e9))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: not a whole number (%g)", j->path,
                        bm_json_line(bm_json_get(j, map, key)), key, d);
  *x = (int)d;
  return BM_OK;
}

int bm_json_str(bm_json *j, yaml_node_t *map, const char *key, char *out, size_t size,
                bm_error *err) {
  yaml_node_t *v = need(j, map, key, err);
  if (!v) return BM_ERR_DATA;
  if (v->data.scalar.length >= size)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: longer than %zu characters", j->path,
                        bm_json_line(v), key, size - 1);
  memcpy(out, v->data.scalar.value, v->data.scalar.length);
  out[v->data.scalar.length] = '\0';
  return BM_OK;
}

int bm_json_bool(bm_json *j, yaml_node_t *map, const char *key, int *x, bm_error *err) {
  yaml_node_t *v = need(j, map, key, err);
  if (!v) return BM_ERR_DATA;
  const char *s = (const char *)v->data.scalar.value;
  const int plain = v->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
  if (plain && (!strcmp(s, "true") || !strcmp(s, "false"))) {
    *x = s[0] == 't';
    return BM_OK;
  }
  return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: not true or false (%s)", j->path,
                      bm_json_line(v), key, s);
}
