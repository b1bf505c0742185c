/* The case file as a tree: messages that name file, line and key, the YAML
 * copied into a tree of our own, and --set overrides spliced into it. */
#include "io/case_table.h"

#include <ctype.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "core/yaml_depth.h"

const char bm_case_set_src[] = "--set";

/* "FILE:LINE: PATH: msg", or "--set PATH: msg" for an override. */
int bm_case_vfail(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                  va_list ap) {
  char *m = x->err->message;
  size_t size = sizeof x->err->message;
  int k;
  if (at.src == bm_case_set_src)
    k = snprintf(m, size, "--set %s: ", path ? path : "");
  else if (at.line > 0)
    k = snprintf(m, size, "%s:%d: ", at.src ? at.src : x->name, at.line);
  else
    k = snprintf(m, size, "%s: ", at.src ? at.src : x->name);
  if (k < 0) k = 0;
  if ((size_t)k < size && at.src != bm_case_set_src && path && path[0]) {
    int j = snprintf(m + k, size - (size_t)k, "%s: ", path);
    if (j > 0) k += j;
  }
  if ((size_t)k < size) vsnprintf(m + k, size - (size_t)k, fmt, ap);
  x->err->code = code;
  return -1;
}

int bm_case_fail(ctx *x, loc at, const char *path, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  bm_case_vfail(x, BM_ERR_CASE, at, path, fmt, ap);
  va_end(ap);
  return -1;
}

int bm_case_fail_code(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                      ...) {
  va_list ap;
  va_start(ap, fmt);
  bm_case_vfail(x, code, at, path, fmt, ap);
  va_end(ap);
  return -1;
}

int bm_case_fail_memory(ctx *x) {
  x->err->code = BM_ERR_MEMORY;
  snprintf(x->err->message, sizeof x->err->message, "%s: out of memory", x->name);
  return -1;
}

/* "line 7" or "--set", to point at the other half of a conflict. */
const char *bm_case_describe_loc(loc at, char *buf, size_t size) {
  if (at.src == bm_case_set_src)
    snprintf(buf, size, "--set");
  else
    snprintf(buf, size, "line %d", at.line);
  return buf;
}

static char *dup_n(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

char *bm_case_dup_s(const char *s) { return dup_n(s, strlen(s)); }

static int lower(int ch) { return tolower((unsigned char)ch); }

int bm_case_same_ci(const char *a, const char *b) {
  for (; *a && lower(*a) == lower(*b); ++a, ++b) {
  }
  return *a == '\0' && *b == '\0';
}

/* Optimal string alignment distance, case-insensitive (a swapped pair of
 * letters is one typo, as is a wrong case). */
static int edit_distance(const char *a, const char *b) {
  enum { MAXL = 48 };
  size_t la = strlen(a), lb = strlen(b);
  if (la >= MAXL || lb >= MAXL) return INT_MAX;
  int d[MAXL][MAXL];
  for (size_t i = 0; i <= la; ++i) d[i][0] = (int)i;
  for (size_t j = 0; j <= lb; ++j) d[0][j] = (int)j;
  for (size_t i = 1; i <= la; ++i)
    for (size_t j = 1; j <= lb; ++j) {
      int cost = lower(a[i - 1]) != lower(b[j - 1]);
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + cost < v) v = d[i - 1][j - 1] + cost;
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]) && d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1;
      d[i][j] = v;
    }
  return d[la][lb];
}

/* " (did you mean 'dt_s'?)" when a candidate is the word plus a suffix, or
 * within 3 edits (and not simply replaced wholesale), else " (known: a, b)". */
void bm_case_suggest(const char *word, const char *const *cands, int n, char *out, size_t size) {
  int best = INT_MAX, bi = -1;
  size_t lw0 = strlen(word);
  for (int i = 0; i < n && lw0; ++i)
    if (strncmp(cands[i], word, lw0) == 0 && cands[i][lw0] == '_') {
      /* The key without its unit suffix: "density" for "density_kg_m3". */
      snprintf(out, size, " (did you mean '%s'?)", cands[i]);
      return;
    }
  for (int i = 0; i < n; ++i) {
    int d = edit_distance(word, cands[i]);
    size_t lw = strlen(word), lc = strlen(cands[i]);
    if (d < best && (size_t)d < (lw > lc ? lw : lc)) best = d, bi = i;
  }
  if (bi >= 0 && best <= 3) {
    snprintf(out, size, " (did you mean '%s'?)", cands[bi]);
    return;
  }
  size_t k = 0;
  out[0] = '\0';
  for (int i = 0; i < n && k + 1 < size; ++i) {
    int j = snprintf(out + k, size - k, "%s%s", i ? ", " : " (known: ", cands[i]);
    if (j < 0) break;
    k += (size_t)j;
  }
  if (n > 0 && k + 1 < size) snprintf(out + k, size - k, ")");
}

void bm_case_node_free(node *n) {
  if (!n) return;
  for (int i = 0; i < n->n; ++i) {
    free(n->items[i].key);
    bm_case_node_free(n->items[i].val);
  }
  free(n->items);
  free(n->text);
  free(n);
}

static node *node_new(ctx *x, node_kind kind, loc at) {
  node *n = calloc(1, sizeof *n);
  if (!n) {
    bm_case_fail_memory(x);
    return NULL;
  }
  n->kind = kind;
  n->at = at;
  return n;
}

/* Append an entry, taking ownership of key and val (freed on failure). */
static entry *node_add(ctx *x, node *n, char *key, loc at, node *val) {
  if (n->n == n->cap) {
    int cap = n->cap ? 2 * n->cap : 4;
    entry *items = realloc(n->items, (size_t)cap * sizeof *items);
    if (!items) {
      free(key);
      bm_case_node_free(val);
      bm_case_fail_memory(x);
      return NULL;
    }
    n->items = items;
    n->cap = cap;
  }
  entry *e = &n->items[n->n++];
  e->key = key;
  e->at = at;
  e->val = val;
  return e;
}

const entry *bm_case_map_find(const node *n, const char *key) {
  for (int i = 0; i < n->n; ++i)
    if (strcmp(n->items[i].key, key) == 0) return &n->items[i];
  return NULL;
}

typedef struct loader {
  ctx *x;
  yaml_document_t *doc;
  const char *src;
  int is_set;
  unsigned char *seen;  /* per libyaml node: already copied once */
  long alias_budget;    /* copies allowed for nodes seen again (alias bombs) */
} loader;

static loc yaml_loc(const loader *L, const yaml_node_t *yn) {
  loc at = {L->is_set ? bm_case_set_src : L->src, L->is_set ? 0 : (int)yn->start_mark.line + 1};
  return at;
}

static void path_push(char *path, size_t plen, const char *part) {
  snprintf(path + plen, PATH_MAX_LEN - plen, "%s%s", plen ? "." : "", part);
}

static int null_text(const char *s) {
  return !*s || strcmp(s, "~") == 0 || strcmp(s, "null") == 0 || strcmp(s, "Null") == 0 ||
         strcmp(s, "NULL") == 0;
}

static node *convert(loader *L, yaml_node_t *yn, int depth, char *path) {
  ctx *x = L->x;
  loc at = yaml_loc(L, yn);
  size_t plen = strlen(path);
  if (depth > MAX_DEPTH) {
    bm_case_fail(x, at, path, "nesting deeper than %d levels", MAX_DEPTH);
    return NULL;
  }
  size_t id = (size_t)(yn - L->doc->nodes.start);
  if (L->seen[id] && --L->alias_budget < 0) {
    bm_case_fail(x, at, path, "too many alias expansions");
    return NULL;
  }
  L->seen[id] = 1;

  if (yn->type == YAML_SCALAR_NODE) {
    const char *s = (const char *)yn->data.scalar.value;
    size_t len = yn->data.scalar.length;
    if (memchr(s, '\0', len)) {
      bm_case_fail(x, at, path, "value contains a NUL character");
      return NULL;
    }
    int is_null = yn->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && null_text(s);
    node *n = node_new(x, is_null ? N_NULL : N_SCALAR, at);
    if (n && !is_null && !(n->text = dup_n(s, len))) {
      bm_case_node_free(n);
      bm_case_fail_memory(x);
      return NULL;
    }
    return n;
  }

  if (yn->type == YAML_SEQUENCE_NODE) {
    node *n = node_new(x, N_SEQ, at);
    if (!n) return NULL;
    int i = 0;
    for (yaml_node_item_t *it = yn->data.sequence.items.start;
         it < yn->data.sequence.items.top; ++it, ++i) {
      yaml_node_t *child = yaml_document_get_node(L->doc, *it);
      char idx[24];
      snprintf(idx, sizeof idx, "%d", i);
      path_push(path, plen, idx);
      node *v = child ? convert(L, child, depth + 1, path) : NULL;
      path[plen] = '\0';
      if (!v || !node_add(x, n, NULL, v->at, v)) {
        if (!child) bm_case_fail(x, at, path, "dangling sequence item");
        bm_case_node_free(n);
        return NULL;
      }
    }
    return n;
  }

  node *n = node_new(x, N_MAP, at);
  if (!n) return NULL;
  for (yaml_node_pair_t *p = yn->data.mapping.pairs.start; p < yn->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(L->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(L->doc, p->value);
    if (!k || !v || k->type != YAML_SCALAR_NODE) {
      bm_case_fail(x, k ? yaml_loc(L, k) : at, path, "mapping keys must be plain names");
      bm_case_node_free(n);
      return NULL;
    }
    const char *key = (const char *)k->data.scalar.value;
    loc kat = yaml_loc(L, k);
    path_push(path, plen, key);
    const entry *dup = bm_case_map_find(n, key);
    if (dup) {
      char where[32];
      bm_case_fail(x, kat, path, "duplicate key '%s' (first at %s)", key,
                   bm_case_describe_loc(dup->at, where, sizeof where));
      bm_case_node_free(n);
      return NULL;
    }
    char *kd = bm_case_dup_s(key);
    node *val = kd ? convert(L, v, depth + 1, path) : NULL;
    path[plen] = '\0';
    if (!kd) bm_case_fail_memory(x);
    if (!val || !node_add(x, n, kd, kat, val)) {
      if (!val) free(kd);
      bm_case_node_free(n);
      return NULL;
    }
  }
  return n;
}

static int syntax_error(ctx *x, yaml_parser_t *p, const char *src, int is_set,
                        const char *path) {
  if (p->error == YAML_MEMORY_ERROR) return bm_case_fail_memory(x);
  const char *problem = p->problem ? p->problem : "malformed YAML";
  char ctxt[160] = "";
  if (p->context)
    snprintf(ctxt, sizeof ctxt, " (%s at line %d)", p->context, (int)p->context_mark.line + 1);
  if (is_set) {
    loc at = {bm_case_set_src, 0};
    return bm_case_fail(x, at, path, "syntax error in value: %s%s", problem, ctxt);
  }
  loc at = {src, (int)p->problem_mark.line + 1};
  return bm_case_fail(x, at, NULL, "syntax error: %s%s", problem, ctxt);
}

/* Parse YAML text into *out (NULL for an empty document). Override values
 * (is_set) get --set locations and path as their key path. */
int bm_case_parse_yaml(ctx *x, const char *text, size_t len, const char *src, int is_set,
                       const char *path0, node **out) {
  yaml_parser_t p;
  yaml_document_t doc;
  int rc = 0;
  *out = NULL;
  /* The depth limit acts before libyaml loads the document, whose time grows
   * with the square of the depth (core/yaml_depth.h). */
  bm_yaml_depth dc;
  if (bm_yaml_depth_check(text, len, MAX_DEPTH, &dc)) return bm_case_fail_memory(x);
  if (dc.too_deep) {
    char path[PATH_MAX_LEN + sizeof dc.path + 2];
    snprintf(path, sizeof path, "%s%s%s", path0 ? path0 : "", path0 && path0[0] && dc.path[0] ? "." : "",
             dc.path);
    loc at = {is_set ? bm_case_set_src : src, is_set ? 0 : dc.line};
    return bm_case_fail(x, at, path, "nesting deeper than %d levels", MAX_DEPTH);
  }
  if (!yaml_parser_initialize(&p)) return bm_case_fail_memory(x);
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  if (!yaml_parser_load(&p, &doc)) {
    rc = syntax_error(x, &p, src, is_set, path0);
    yaml_parser_delete(&p);
    return rc;
  }
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (root) {
    size_t n_nodes = (size_t)(doc.nodes.top - doc.nodes.start);
    loader L = {x, &doc, src, is_set, calloc(n_nodes ? n_nodes : 1, 1), 100000};
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s", path0 ? path0 : "");
    if (!L.seen)
      rc = bm_case_fail_memory(x);
    else if (!(*out = convert(&L, root, 0, path)))
      rc = -1;
    free(L.seen);
  }
  yaml_document_delete(&doc);
  if (rc == 0 && root) {
    /* A second document would be silently ignored; say so instead. */
    if (!yaml_parser_load(&p, &doc)) {
      rc = syntax_error(x, &p, src, is_set, path0);
    } else {
      yaml_node_t *second = yaml_document_get_root_node(&doc);
      if (second) {
        loc at = {is_set ? bm_case_set_src : src, is_set ? 0 : (int)second->start_mark.line + 1};
        rc = bm_case_fail(x, at, path0, "only one YAML document is allowed");
      }
      yaml_document_delete(&doc);
    }
    if (rc) {
      bm_case_node_free(*out);
      *out = NULL;
    }
  }
  yaml_parser_delete(&p);
  return rc;
}

static void trim(char *s) {
  size_t n = strlen(s), b = 0;
  while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  while (isspace((unsigned char)s[b])) ++b;
  memmove(s, s + b, n - b + 1);
}

/* Splice "a.b.c=value" into the tree: missing mappings are created, list
 * items are addressed by index and index == length appends. */
int bm_case_apply_override(ctx *x, node **root, const char *arg) {
  loc set = {bm_case_set_src, 0};
  const char *eq = strchr(arg, '=');
  if (!eq)
    return bm_case_fail_code(x, BM_ERR_ARGUMENT, set, arg,
                             "expected KEY=VALUE, e.g. --set run.dt_s=2e-6");
  char *key = dup_n(arg, (size_t)(eq - arg));
  if (!key) return bm_case_fail_memory(x);
  trim(key);
  size_t klen = strlen(key);
  if (!klen || key[0] == '.' || key[klen - 1] == '.' || strstr(key, "..")) {
    bm_case_fail_code(x, BM_ERR_ARGUMENT, set, arg, "empty key in '%s'", key);
    free(key);
    return -1;
  }
  if (strlen(key) >= PATH_MAX_LEN) {
    bm_case_fail_code(x, BM_ERR_ARGUMENT, set, key, "key too long");
    free(key);
    return -1;
  }

  node *val = NULL;
  if (bm_case_parse_yaml(x, eq + 1, strlen(eq + 1), bm_case_set_src, 1, key, &val)) {
    free(key);
    return -1;
  }

  int rc = 0;
  node **slot = root;
  const char *comp = key;
  for (;;) {
    const char *dot = strchr(comp, '.');
    size_t clen = dot ? (size_t)(dot - comp) : strlen(comp);
    char part[PATH_MAX_LEN], prefix[PATH_MAX_LEN]; /* both shorter than key */
    size_t plen = comp > key ? (size_t)(comp - key) - 1 : 0;
    memcpy(part, comp, clen);
    part[clen] = '\0';
    memcpy(prefix, key, plen);
    prefix[plen] = '\0';
    const field *lf = bm_case_key_find(prefix);

    node *cur = *slot;
    if (!cur || cur->kind == N_NULL) {
      /* What is missing is made as the schema has it: a list for the item
       * lists, a mapping otherwise. */
      int list = lf && bm_case_is_list(lf);
      bm_case_node_free(cur);
      *slot = cur = node_new(x, list ? N_SEQ : N_MAP, set);
      if (!cur) {
        rc = -1;
        break;
      }
    }
    entry *e = NULL;
    if (cur->kind == N_SCALAR) {
      rc = bm_case_fail(x, set, key, "'%s' holds a value, not keys", plen ? prefix : "the case");
      break;
    } else if (cur->kind == N_MAP) {
      for (int i = 0; i < cur->n && !e; ++i)
        if (strcmp(cur->items[i].key, part) == 0) e = &cur->items[i];
      if (!e) {
        char *kd = bm_case_dup_s(part);
        if (!kd) {
          rc = bm_case_fail_memory(x);
          break;
        }
        if (!(e = node_add(x, cur, kd, set, NULL))) {
          rc = -1;
          break;
        }
      }
    } else {
      char *end;
      long idx = -1;
      if (clen > 0 && clen < 10 && strspn(part, "0123456789") == clen)
        idx = strtol(part, &end, 10);
      const char *noun = lf && lf->noun ? lf->noun : "item";
      if (idx < 0) {
        rc = bm_case_fail(x, set, key, "'%s' is a list: expected an item index, got '%s'", prefix, part);
        break;
      }
      if (idx > cur->n) {
        rc = bm_case_fail(x, set, key, "index %ld out of range (%d %s%s)", idx, cur->n, noun,
                          cur->n == 1 ? "" : "s");
        break;
      }
      if (idx == cur->n) {
        if (!(e = node_add(x, cur, NULL, set, NULL))) {
          rc = -1;
          break;
        }
      } else {
        e = &cur->items[idx];
      }
    }
    slot = &e->val;
    if (!dot) {
      e->at = set; /* the value is the override's now, and so are its errors */
      bm_case_node_free(*slot);
      *slot = val;
      val = NULL;
      break;
    }
    comp = dot + 1;
  }
  bm_case_node_free(val);
  free(key);
  return rc;
}
