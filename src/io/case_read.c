/* Reading a case: the values of the tree checked against the key table and
 * stored in a bm_sim_def, checks across keys, and loading files and text. */
#include "io/case_table.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/sim.h"
#include "core/dirs.h"

static int valid_material_name(const char *s) {
  if (!*s) return 0;
  for (; *s; ++s)
    if (!isalnum((unsigned char)*s) && *s != '_') return 0;
  return 1;
}

const node bm_case_empty_map = {N_MAP, {NULL, 0}, NULL, NULL, 0, 0};

static void *field_base(ctx *x, const field *f, void *item) {
  return f->tgt == T_SIM ? (void *)x->sim : f->tgt == T_OUT ? (void *)x->out : item;
}

static const char *kind_name(const node *v) {
  return v->kind == N_MAP ? "a mapping" : v->kind == N_SEQ ? "a list" : "a value";
}

/* Strict: the whole text is the number, and it is finite. */
static int parse_double(const char *s, double *out) {
  char *end;
  if (!*s || isspace((unsigned char)*s)) return -1;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

int bm_case_check_mesh_names(ctx *x, const field *f, const entry *e) {
  const bm_sim_def *s = x->sim;
  for (int i = 0; i < s->n_meshes; ++i) {
    char sub[PATH_MAX_LEN], w[32];
    snprintf(sub, sizeof sub, "%s.%d.name", f->key, i);
    for (int k = 0; k < i; ++k)
      if (strcmp(s->meshes[k].name, s->meshes[i].name) == 0)
        return bm_case_fail(x, e->val->items[i].at, sub, "duplicate mesh name '%s' (first at %s)",
                            s->meshes[i].name, bm_case_describe_loc(e->val->items[k].at, w, sizeof w));
    for (int k = 0; k < s->n_planes; ++k)
      if (strcmp(s->planes[k].name, s->meshes[i].name) == 0)
        return bm_case_fail(x, e->val->items[i].at, sub, "'%s' is a plane's name too", s->meshes[i].name);
  }
  return 0;
}

static int check_range(ctx *x, const field *f, double v, const char *text, loc at,
                       const char *path) {
  double lo = f->lo, hi = f->hi;
  int bad_lo = (f->lo_kind == B_INCL && !(v >= lo)) || (f->lo_kind == B_EXCL && !(v > lo));
  int bad_hi = (f->hi_kind == B_INCL && !(v <= hi)) || (f->hi_kind == B_EXCL && !(v < hi));
  if (!bad_lo && !bad_hi) return 0;
  char b[40], range[96] = "";
  if (f->lo_kind && f->hi_kind) {
    char r[80];
    bm_case_fmt_bound(r, sizeof r, f);
    snprintf(range, sizeof range, ", range %s", r);
  }
  if (bad_lo) {
    bm_case_fmt_double(b, sizeof b, lo);
    return bm_case_fail(x, at, path, "must be %s %s (got %s)%s", f->lo_kind == B_EXCL ? ">" : ">=", b,
                        text, range);
  }
  bm_case_fmt_double(b, sizeof b, hi);
  return bm_case_fail(x, at, path, "must be %s %s (got %s)%s", f->hi_kind == B_EXCL ? "<" : "<=", b,
                      text, range);
}

static int read_vec3(ctx *x, const node *v, loc at, const char *path, double out[3]) {
  if (v->kind != N_SEQ || v->n != 3) {
    if (v->kind == N_SEQ)
      return bm_case_fail(x, at, path, "expected a list of 3 numbers (got %d item%s)", v->n,
                          v->n == 1 ? "" : "s");
    if (v->kind == N_SCALAR)
      return bm_case_fail(x, at, path, "expected a list of 3 numbers (got '%s')", v->text);
    return bm_case_fail(x, at, path, "expected a list of 3 numbers (got %s)", kind_name(v));
  }
  for (int i = 0; i < 3; ++i) {
    const node *it = v->items[i].val;
    if (it && it->kind == N_SCALAR && parse_double(it->text, &out[i]) == 0) continue;
    char what[PATH_MAX_LEN];
    if (it && it->kind == N_SCALAR)
      snprintf(what, sizeof what, "'%s'", it->text);
    else
      snprintf(what, sizeof what, "%s", !it || it->kind == N_NULL ? "empty" : kind_name(it));
    return bm_case_fail(x, at, path, "expected a list of 3 numbers (item %d is %s)", i, what);
  }
  return 0;
}

static int find_material(const bm_sim_def *s, const char *name) {
  for (int i = 0; i < s->n_materials; ++i)
    if (strcmp(s->materials[i].name, name) == 0) return i;
  return -1;
}

static int unknown_material(ctx *x, loc at, const char *path, const char *name) {
  const char *cands[BM_MAX_MATERIALS];
  char hint[BM_MESSAGE_MAX / 2];
  for (int i = 0; i < x->sim->n_materials; ++i) cands[i] = x->sim->materials[i].name;
  bm_case_suggest(name, cands, x->sim->n_materials, hint, sizeof hint);
  return bm_case_fail(x, at, path, "unknown material '%s'%s", name, hint);
}

static int read_special(ctx *x, const field *f, const entry *e);

/* The one reader: the value of entry e, checked against field f, stored
 * where f says (item is the struct of a map or list item). */
static int read_field(ctx *x, const field *f, const entry *e, const char *path, void *item) {
  if (bm_case_is_section(f)) return read_special(x, f, e);
  const node *v = e->val;
  loc at = e->at;
  if (!v || v->kind == N_NULL) return bm_case_fail(x, at, path, "missing value");
  void *p = (char *)field_base(x, f, item) + f->offset;
  const char *s = v->kind == N_SCALAR ? v->text : NULL;

  switch (f->type) {
  case F_NUMBER: {
    double d;
    if ((f->flags & AUTO) && s && strcmp(s, "auto") == 0) {
      *(double *)p = BM_AUTO;
      return 0;
    }
    if (!s) return bm_case_fail(x, at, path, "expected a number (got %s)", kind_name(v));
    if (parse_double(s, &d)) return bm_case_fail(x, at, path, "expected a number (got '%s')", s);
    if (check_range(x, f, d, s, at, path)) return -1;
    *(double *)p = f->div > 0 ? d / f->div : d;
    return 0;
  }
  case F_INT: {
    char *end;
    if (!s) return bm_case_fail(x, at, path, "expected an integer (got %s)", kind_name(v));
    errno = 0;
    long long k = strtoll(s, &end, 10);
    if (!*s || isspace((unsigned char)*s) || end == s || *end)
      return bm_case_fail(x, at, path, "expected an integer (got '%s')", s);
    if (errno == ERANGE || k > INT_MAX || k < INT_MIN)
      return bm_case_fail(x, at, path, "must be between %d and %d (got %s)", INT_MIN, INT_MAX, s);
    if (check_range(x, f, (double)k, s, at, path)) return -1;
    *(int *)p = (int)k;
    return 0;
  }
  case F_SEED: {
    char *end;
    if (!s) return bm_case_fail(x, at, path, "expected an integer (got %s)", kind_name(v));
    errno = 0;
    unsigned long long k = strtoull(s, &end, 10);
    if (!isdigit((unsigned char)s[0]) && s[0] != '+')
      return s[0] == '-' ? bm_case_fail(x, at, path, "must be >= 0 (got %s)", s)
                         : bm_case_fail(x, at, path, "expected an integer (got '%s')", s);
    if (end == s || *end) return bm_case_fail(x, at, path, "expected an integer (got '%s')", s);
#if ULLONG_MAX > UINT64_MAX
    if (k > UINT64_MAX) errno = ERANGE;
#endif
    if (errno == ERANGE)
      return bm_case_fail(x, at, path, "must be <= %" PRIu64 " (got %s)", UINT64_MAX, s);
    *(uint64_t *)p = (uint64_t)k;
    return 0;
  }
  case F_BOOL: {
    static const char *const yes[] = {"true", "yes", "on"}, *const no[] = {"false", "no", "off"};
    for (int i = 0; s && i < 3; ++i) {
      if (bm_case_same_ci(s, yes[i]) || bm_case_same_ci(s, no[i])) {
        *(int *)p = bm_case_same_ci(s, yes[i]);
        return 0;
      }
    }
    if (!s) return bm_case_fail(x, at, path, "expected true or false (got %s)", kind_name(v));
    return bm_case_fail(x, at, path, "expected true or false (got '%s')", s);
  }
  case F_VEC3: {
    double w[3];
    if (read_vec3(x, v, at, path, w)) return -1;
    if ((f->flags & NONZERO) && w[0] == 0 && w[1] == 0 && w[2] == 0)
      return bm_case_fail(x, at, path, "must not be zero (got [0, 0, 0])");
    memcpy(p, w, sizeof w);
    return 0;
  }
  case F_ENUM: {
    for (int i = 0; s && i < f->n_names; ++i)
      if (strcmp(s, f->names[i]) == 0) {
        *(int *)p = i;
        return 0;
      }
    char names[160];
    bm_case_join_names(names, sizeof names, f, ", ");
    return bm_case_fail(x, at, path, "expected one of: %s (got %s%s%s)", names, s ? "'" : "",
                        s ? s : kind_name(v), s ? "'" : "");
  }
  case F_FLAGS: { /* a list of names (or one name), at least one, each once or more */
    char names[160];
    bm_case_join_names(names, sizeof names, f, ", ");
    const int n = v->kind == N_SEQ ? v->n : 1;
    if ((v->kind != N_SEQ && !s) || n == 0)
      return bm_case_fail(x, at, path, "expected a list of some of: %s (got %s)", names,
                          n == 0 ? "an empty list" : kind_name(v));
    int bits = 0;
    for (int k = 0; k < n; ++k) {
      const node *it = v->kind == N_SEQ ? v->items[k].val : v;
      const char *w = it && it->kind == N_SCALAR ? it->text : NULL;
      int i = 0;
      while (w && i < f->n_names && strcmp(w, f->names[i]) != 0) ++i;
      if (!w || i == f->n_names)
        return bm_case_fail(x, at, path, "expected a list of some of: %s (item %d is %s%s%s)", names, k,
                            w ? "'" : "", w ? w : "not a name", w ? "'" : "");
      bits |= 1 << i;
    }
    *(int *)p = bits;
    return 0;
  }
  case F_NAME:
  case F_MATERIAL:
    if (!s) return bm_case_fail(x, at, path, "expected a name (got %s)", kind_name(v));
    if (f->type == F_MATERIAL && find_material(x->sim, s) < 0 &&
        !((f->flags & WALL) && strcmp(s, "rigid") == 0)) {
      if (strcmp(s, "rigid") == 0)
        return bm_case_fail(x, at, path, "rigid is a wall's material, not a bead's");
      return unknown_material(x, at, path, s);
    }
    if (strlen(s) >= BM_NAME_MAX)
      return bm_case_fail(x, at, path, "too long (at most %d characters)", BM_NAME_MAX - 1);
    for (const char *c = s; *c; ++c)
      if ((unsigned char)*c < 0x20 || *c == 0x7f)
        return bm_case_fail(x, at, path, "must not contain control characters");
    snprintf((char *)p, BM_NAME_MAX, "%s", s);
    return 0;
  case F_PATH: {
    if (!s || !*s) return bm_case_fail(x, at, path, "expected a file name (got %s)", s ? "''" : kind_name(v));
    for (const char *c = s; *c; ++c)
      if ((unsigned char)*c < 0x20 || *c == 0x7f)
        return bm_case_fail(x, at, path, "must not contain control characters");
    const char *from = at.src == bm_case_set_src ? NULL : at.src;
    if (bm_path_resolve(from, s, (char *)p, BM_MESH_PATH_MAX)) {
      const int why = errno;
      const int rel = from && s[0] != '/' && strchr(from, '/');
      return bm_case_fail(x, at, path, "cannot use '%s': %s%s%.*s%s", s,
                          why == ENAMETOOLONG ? "path too long" : strerror(why),
                          rel ? " (a relative path is from the folder " : "",
                          rel ? (int)(strrchr(from, '/') - from) : 0, rel ? from : "", rel ? ")" : "");
    }
    return 0;
  }
  default:
    return bm_case_fail(x, at, path, "internal: unhandled field type");
  }
}

/* A map or list item: keys from the item table, unknown keys refused,
 * required keys checked. A null item reads as an empty one. */
static int read_item(ctx *x, const field *tab, int n_tab, const entry *e, const char *path,
                     void *base) {
  const node *v = e->val && e->val->kind != N_NULL ? e->val : &bm_case_empty_map;
  const char *cands[16];
  for (int i = 0; i < n_tab; ++i) cands[i] = tab[i].key;
  if (v->kind != N_MAP) {
    char hint[BM_MESSAGE_MAX / 2];
    bm_case_suggest("", cands, n_tab, hint, sizeof hint);
    return bm_case_fail(x, e->at, path, "expected a mapping of keys%s (got %s)", hint, kind_name(v));
  }
  unsigned seen = 0;
  for (int k = 0; k < v->n; ++k) {
    const entry *ke = &v->items[k];
    char sub[PATH_MAX_LEN];
    snprintf(sub, sizeof sub, "%s.%s", path, ke->key);
    int i = 0;
    while (i < n_tab && strcmp(tab[i].key, ke->key) != 0) ++i;
    if (i == n_tab) {
      char hint[BM_MESSAGE_MAX / 2];
      bm_case_suggest(ke->key, cands, n_tab, hint, sizeof hint);
      return bm_case_fail(x, ke->at, sub, "unknown key '%s'%s", ke->key, hint);
    }
    if (read_field(x, &tab[i], ke, sub, base)) return -1;
    seen |= 1u << i;
  }
  for (int i = 0; i < n_tab; ++i)
    if ((tab[i].flags & REQUIRED) && !(seen & (1u << i)))
      return bm_case_fail(x, e->at, path, "missing required key '%s'", tab[i].key);
  return 0;
}

/* A section that may be left empty: absent or null reads as empty. */
static const node *container(const entry *e) {
  return !e || !e->val || e->val->kind == N_NULL ? NULL : e->val;
}

static int read_materials(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (e) {
    if (v && v->kind != N_MAP)
      return bm_case_fail(x, e->at, f->key, "expected a mapping of material names to properties");
    int n = v ? v->n : 0;
    if (n == 0) return bm_case_fail(x, e->at, f->key, "at least one material is required");
    if (n > BM_MAX_MATERIALS)
      return bm_case_fail(x, v->items[BM_MAX_MATERIALS].at, f->key, "too many materials (%d, at most %d)",
                          n, BM_MAX_MATERIALS);
    for (int i = 0; i < n; ++i) {
      const entry *me = &v->items[i];
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s", f->key, me->key);
      if (!valid_material_name(me->key))
        return bm_case_fail(x, me->at, path, "material names may contain only letters, digits and '_'");
      if (strcmp(me->key, "rigid") == 0)
        return bm_case_fail(x, me->at, path, "the name rigid is kept for rigid walls (a wall's "
                            "material: rigid); give the material another name");
      if (strlen(me->key) >= BM_NAME_MAX)
        return bm_case_fail(x, me->at, path, "material name too long (at most %d characters)",
                            BM_NAME_MAX - 1);
      bm_material_def m = x->defaults.materials[0];
      snprintf(m.name, sizeof m.name, "%s", me->key);
      if (read_item(x, f->items, f->n_items, me, path, &m)) return -1;
      s->materials[i] = m;
    }
    s->n_materials = n;
  }
  if (s->n_materials < 1) {
    loc none = {NULL, 0};
    return bm_case_fail(x, none, f->key, "at least one material is required");
  }
  /* "The first material" is the default of the keys that name one. */
  for (int i = 0; i < N_TOP; ++i)
    if (bm_case_keys[i].type == F_MATERIAL)
      snprintf((char *)field_base(x, &bm_case_keys[i], NULL) + bm_case_keys[i].offset, BM_NAME_MAX,
               "%s", s->materials[0].name);
  return 0;
}

static int read_interactions(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (!v) return 0;
  if (v->kind != N_MAP)
    return bm_case_fail(x, e->at, f->key, "expected a mapping: default or A-B -> properties");
  char path[PATH_MAX_LEN];
  const entry *def = bm_case_map_find(v, "default");
  if (def) {
    snprintf(path, sizeof path, "%s.default", f->key);
    if (read_item(x, f->items, f->n_items, def, path, &s->default_interaction)) return -1;
  }
  loc where[BM_MAX_INTERACTIONS];
  const char *keys[BM_MAX_INTERACTIONS];
  int n = 0;
  for (int i = 0; i < v->n; ++i) {
    const entry *ie = &v->items[i];
    if (ie == def) continue;
    snprintf(path, sizeof path, "%s.%s", f->key, ie->key);
    const char *dash = strchr(ie->key, '-');
    if (!dash || dash == ie->key || !dash[1] || strchr(dash + 1, '-'))
      return bm_case_fail(x, ie->at, path,
                          "expected 'default' or two material names joined by '-' (e.g. zirconia-steel)");
    char a[PATH_MAX_LEN], b[PATH_MAX_LEN];
    snprintf(a, sizeof a, "%.*s", (int)(dash - ie->key), ie->key);
    snprintf(b, sizeof b, "%s", dash + 1);
    /* a bead's material against another's, or against a rigid wall ("A-rigid") */
    int ia = find_material(s, a), ib = find_material(s, b);
    if (ia < 0 && strcmp(a, "rigid") == 0 && ib >= 0) {
      snprintf(a, sizeof a, "%s", s->materials[ib].name);
      snprintf(b, sizeof b, "rigid");
      ia = ib;
      ib = -2;
    } else if (ib < 0 && strcmp(b, "rigid") == 0 && ia >= 0) {
      ib = -2;
    }
    if (ia < 0) return unknown_material(x, ie->at, path, a);
    if (ib == -1) return unknown_material(x, ie->at, path, b);
    for (int k = 0; k < n; ++k) {
      const bm_interaction_def *o = &s->interactions[k];
      if ((strcmp(o->a, a) == 0 && strcmp(o->b, b) == 0) ||
          (strcmp(o->a, b) == 0 && strcmp(o->b, a) == 0)) {
        char w[32];
        return bm_case_fail(x, ie->at, path, "same pair as '%s' (%s)", keys[k],
                            bm_case_describe_loc(where[k], w, sizeof w));
      }
    }
    if (n == BM_MAX_INTERACTIONS)
      return bm_case_fail(x, ie->at, path, "too many interactions (at most %d)", BM_MAX_INTERACTIONS);
    bm_interaction_def d = s->default_interaction;
    memcpy(d.a, s->materials[ia].name, sizeof d.a);
    if (ib >= 0) memcpy(d.b, s->materials[ib].name, sizeof d.b);
    else snprintf(d.b, sizeof d.b, "rigid");
    if (read_item(x, f->items, f->n_items, ie, path, &d)) return -1;
    where[n] = ie->at;
    keys[n] = ie->key;
    s->interactions[n++] = d;
  }
  s->n_interactions = n;
  return 0;
}

/* An F_LIST section: absent keeps the default items, empty or null means
 * none; each item starts from f->proto and the first material. */
static int read_list(ctx *x, const field *f, const entry *e) {
  if (!e) return 0;
  const node *v = container(e);
  char *array = (char *)x->sim + f->offset;
  int *count = (int *)((char *)x->sim + f->count_offset);
  if (v && v->kind != N_SEQ) return bm_case_fail(x, e->at, f->key, "expected a list of %ss", f->noun);
  int n = v ? v->n : 0;
  if (n > f->max_items)
    return bm_case_fail(x, v->items[f->max_items].at, f->key, "too many %ss (%d, at most %d)", f->noun,
                        n, f->max_items);
  for (int i = 0; i < n; ++i) {
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s.%d", f->key, i);
    void *item = array + (size_t)i * f->item_size;
    if (f->proto)
      memcpy(item, f->proto, f->item_size);
    else
      memset(item, 0, f->item_size);
    for (int k = 0; k < f->n_items; ++k)
      if (f->items[k].type == F_MATERIAL)
        snprintf((char *)item + f->items[k].offset, BM_NAME_MAX, "%s", x->sim->materials[0].name);
    if (read_item(x, f->items, f->n_items, &v->items[i], path, item)) return -1;
  }
  *count = n;
  return f->check ? f->check(x, f, e) : 0;
}

int bm_case_check_plane_names(ctx *x, const field *f, const entry *e) {
  const bm_sim_def *s = x->sim;
  for (int i = 0; i < s->n_planes; ++i)
    for (int k = 0; k < i; ++k)
      if (strcmp(s->planes[k].name, s->planes[i].name) == 0) {
        char sub[PATH_MAX_LEN], w[32];
        snprintf(sub, sizeof sub, "%s.%d.name", f->key, i);
        return bm_case_fail(x, e->val->items[i].at, sub, "duplicate plane name '%s' (first at %s)",
                            s->planes[i].name, bm_case_describe_loc(e->val->items[k].at, w, sizeof w));
      }
  return 0;
}

static int read_beads(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (!v) return 0;
  if (v->kind != N_SEQ) return bm_case_fail(x, e->at, f->key, "expected a list of beads");
  if (v->n == 0) return 0;
  bm_bead_def *beads = calloc((size_t)v->n, sizeof *beads);
  if (!beads) return bm_case_fail_memory(x);
  free(x->c->beads);
  x->c->beads = beads;
  for (int i = 0; i < v->n; ++i) {
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s.%d", f->key, i);
    bm_bead_def *b = &beads[i];
    b->diameter_m = s->fill.diameter_m;
    snprintf(b->material, sizeof b->material, "%s", s->fill.material);
    if (read_item(x, f->items, f->n_items, &v->items[i], path, b)) return -1;
  }
  s->beads = beads;
  s->n_beads = v->n;
  return 0;
}

static int read_special(ctx *x, const field *f, const entry *e) {
  switch (f->type) {
  case F_MATERIALS: return read_materials(x, f, e);
  case F_INTERACTIONS: return read_interactions(x, f, e);
  case F_LIST: return read_list(x, f, e);
  case F_BEADS: return read_beads(x, f, e);
  default: return bm_case_fail(x, e->at, f->key, "internal: not a section");
  }
}

/* One side of a check across keys: a top key ("chamber.diameter_mm") or the
 * key of list item i ("agitator.pin_rows.N.axial_mm"), with its stored value
 * (numbers), its text in the file's units, and where the case gives it. */
typedef struct operand {
  double v;
  char text[64];
  char path[PATH_MAX_LEN + 48];
  loc at;
  int given; /* 0: a default, at no line */
} operand;

static void operand_get(const ctx *x, const char *key, int item, operand *o) {
  const char *n = strstr(key, ".N.");
  const field *f;
  const void *base;
  memset(o, 0, sizeof *o);
  if (!n) {
    int i = bm_case_key_index(key);
    assert(i >= 0);
    f = &bm_case_keys[i];
    base = f->tgt == T_OUT ? (const void *)x->out : (const void *)x->sim;
    snprintf(o->path, sizeof o->path, "%s", key);
    if (x->found[i]) o->at = x->found[i]->at, o->given = 1;
  } else {
    char list[PATH_MAX_LEN];
    snprintf(list, sizeof list, "%.*s", (int)(n - key), key);
    int li = bm_case_key_index(list);
    assert(li >= 0 && bm_case_keys[li].type == F_LIST);
    const field *lf = &bm_case_keys[li];
    int k = 0;
    while (k < lf->n_items && strcmp(lf->items[k].key, n + 3) != 0) ++k;
    assert(k < lf->n_items);
    f = &lf->items[k];
    base = (const char *)x->sim + lf->offset + (size_t)item * lf->item_size;
    snprintf(o->path, sizeof o->path, "%s.%d.%s", list, item, f->key);
    const node *v = container(x->found[li]);
    if (v && v->kind == N_SEQ && item < v->n) {
      const node *it = v->items[item].val;
      const entry *ke = it && it->kind == N_MAP ? bm_case_map_find(it, f->key) : NULL;
      o->at = ke ? ke->at : v->items[item].at;
      o->given = 1;
    }
  }
  o->v = f->type == F_NUMBER ? *(const double *)((const char *)base + f->offset) : 0;
  bm_case_fmt_value(o->text, sizeof o->text, f, base);
}

/* A failed check across keys: the message goes to the first of the n
 * operands that the case gives, else to the first one (with no line). */
static int blame(ctx *x, const operand *o, int n, const char *fmt, ...) {
  const operand *b = &o[0];
  for (int i = n - 1; i >= 0; --i)
    if (o[i].given) b = &o[i];
  va_list ap;
  va_start(ap, fmt);
  bm_case_vfail(x, BM_ERR_CASE, b->at, b->path, fmt, ap);
  va_end(ap);
  return -1;
}

/* The entry of a section ("chamber") in the case, or NULL. */
static const entry *section_entry(const ctx *x, const char *name) {
  size_t n = strlen(name);
  for (int i = 0; i < N_TOP; ++i)
    if (strncmp(bm_case_keys[i].key, name, n) == 0 && bm_case_keys[i].key[n] == '.')
      return x->section[i];
  return NULL;
}

static int check_across(ctx *x);

static int validate(ctx *x, const node *root) {
  if (!root || root->kind == N_NULL) root = &bm_case_empty_map;
  char secs[N_TOP][BM_NAME_MAX];
  const char *sec_names[N_TOP];
  int n_secs = 0;
  for (int i = 0; i < N_TOP; ++i) {
    size_t sl = bm_case_head_len(bm_case_keys[i].key);
    if (n_secs && strncmp(secs[n_secs - 1], bm_case_keys[i].key, sl) == 0 &&
        secs[n_secs - 1][sl] == '\0')
      continue;
    snprintf(secs[n_secs], BM_NAME_MAX, "%.*s", (int)sl, bm_case_keys[i].key);
    sec_names[n_secs] = secs[n_secs];
    ++n_secs;
  }
  if (root->kind != N_MAP) {
    char hint[BM_MESSAGE_MAX / 2];
    bm_case_suggest("", sec_names, n_secs, hint, sizeof hint);
    return bm_case_fail(x, root->at, NULL, "expected a mapping of sections%s", hint);
  }

  /* Pass 1: every key is known; remember where each one is. */
  for (int r = 0; r < root->n; ++r) {
    const entry *se = &root->items[r];
    int si = 0;
    while (si < n_secs && strcmp(sec_names[si], se->key) != 0) ++si;
    if (si == n_secs) {
      char hint[BM_MESSAGE_MAX / 2];
      bm_case_suggest(se->key, sec_names, n_secs, hint, sizeof hint);
      return bm_case_fail(x, se->at, se->key, "unknown key '%s'%s", se->key, hint);
    }
    int whole = bm_case_key_index(se->key);
    if (whole >= 0) {
      x->found[whole] = se;
      continue;
    }
    const node *sec = container(se);
    const char *cands[N_TOP];
    int first = -1, nc = 0;
    size_t sl = strlen(se->key);
    for (int i = 0; i < N_TOP; ++i)
      if (strncmp(bm_case_keys[i].key, se->key, sl) == 0 && bm_case_keys[i].key[sl] == '.') {
        if (first < 0) first = i;
        cands[nc++] = bm_case_keys[i].key + sl + 1;
      }
    x->section[first] = se;
    if (!sec) continue;
    if (sec->kind != N_MAP) {
      char hint[BM_MESSAGE_MAX / 2];
      bm_case_suggest("", cands, nc, hint, sizeof hint);
      return bm_case_fail(x, se->at, se->key, "expected a mapping of keys%s (got %s)", hint,
                          kind_name(sec));
    }
    for (int k = 0; k < sec->n; ++k) {
      const entry *ke = &sec->items[k];
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s", se->key, ke->key);
      int i = bm_case_key_index(path);
      if (i < 0) {
        char hint[BM_MESSAGE_MAX / 2];
        bm_case_suggest(ke->key, cands, nc, hint, sizeof hint);
        return bm_case_fail(x, ke->at, path, "unknown key '%s'%s", ke->key, hint);
      }
      x->found[i] = ke;
    }
  }

  /* Pass 2: read in table order (dependencies come first). */
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &bm_case_keys[i];
    if (bm_case_is_section(f)) {
      if (read_special(x, f, x->found[i])) return -1;
    } else if (x->found[i]) {
      if (read_field(x, f, x->found[i], f->key, NULL)) return -1;
    }
  }

  /* Pass 3: defaults that depend on other keys, and checks across keys. */
  return check_across(x);
}

/* With several materials listed, every wall names its own (the reader fills
 * in the first one, which used to stand for it unsaid): a missing key is an
 * error at the wall's section or list item. */
static int check_wall_materials(ctx *x) {
  const bm_sim_def *s = x->sim;
  if (s->n_materials < 2) return 0;
  char names[BM_MESSAGE_MAX / 2] = "";
  for (int i = 0, k = 0; i < s->n_materials && (size_t)k < sizeof names; ++i)
    k += snprintf(names + k, sizeof names - (size_t)k, "%s%s", i ? ", " : "", s->materials[i].name);
  const struct { const char *key, *section; int used; } parts[] = {
      {"chamber.material", "chamber", s->mill.enabled && !s->mill.chamber_meshed},
      {"agitator.material", "agitator", s->mill.enabled && !s->mill.agitator_meshed}};
  for (int k = 0; k < 2; ++k) {
    if (!parts[k].used || x->found[bm_case_key_index(parts[k].key)]) continue;
    const entry *se = section_entry(x, parts[k].section);
    loc at = se ? se->at : (loc){NULL, 0};
    return bm_case_fail(x, at, parts[k].key, "not given, and the case lists %d materials (%s): name the "
                        "%s's material (one of them, or rigid)", s->n_materials, names, parts[k].section);
  }
  const char *lists[] = {"walls.planes", "walls.meshes"};
  for (int k = 0; k < 2; ++k) {
    const int li = bm_case_key_index(lists[k]);
    const node *v = li >= 0 ? container(x->found[li]) : NULL;
    if (!v || v->kind != N_SEQ) continue;
    for (int i = 0; i < v->n; ++i) {
      const node *it = v->items[i].val;
      if (!it || it->kind != N_MAP || bm_case_map_find(it, "material")) continue;
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%d.material", lists[k], i);
      return bm_case_fail(x, v->items[i].at, path, "not given, and the case lists %d materials (%s): "
                          "name the wall's material (one of them, or rigid)", s->n_materials, names);
    }
  }
  return 0;
}

static int check_across(ctx *x) {
  bm_sim_def *s = x->sim;
  const entry *chamber = section_entry(x, "chamber"), *agitator = section_entry(x, "agitator");
  if (!x->found[bm_case_key_index("chamber.enabled")]) s->mill.enabled = chamber || agitator;
  const entry *slurry = section_entry(x, "slurry");
  if (!x->found[bm_case_key_index("slurry.enabled")]) s->slurry.enabled = slurry != NULL;
  if (!x->found[bm_case_key_index("beads.region")])
    s->fill.region = s->mill.enabled ? BM_FILL_MILL : BM_FILL_BOX;

  /* The rules across keys that a definition built in code meets too (the
   * mill's geometry, what needs the mill) are bm_sim_def_check's, in pass 4;
   * here only the reader's own. */
  operand o[4];
  char w[32], w2[32];
  if (s->fill.count > 0 && s->fill.bulk_volume_m3 > 0) {
    operand_get(x, "beads.bulk_volume_cm3", 0, &o[0]);
    operand_get(x, "beads.count", 0, &o[1]);
    return blame(x, o, 2,
                 "give one of beads.count and beads.bulk_volume_cm3, not both (beads.count: %s "
                 "at %s, beads.bulk_volume_cm3: %s at %s)",
                 o[1].text, bm_case_describe_loc(o[1].at, w, sizeof w), o[0].text,
                 bm_case_describe_loc(o[0].at, w2, sizeof w2));
  }
  if ((s->fill.count > 0 || s->fill.bulk_volume_m3 > 0) && s->fill.region == BM_FILL_BOX) {
    static const char axis[] = "xyz";
    for (int k = 0; k < 3; ++k) {
      if (s->fill.box_min_m[k] < s->fill.box_max_m[k]) continue;
      operand_get(x, "beads.box_max_m", 0, &o[0]);
      operand_get(x, "beads.box_min_m", 0, &o[1]);
      operand_get(x, "beads.count", 0, &o[2]);
      operand_get(x, "beads.bulk_volume_cm3", 0, &o[3]);
      char lo[40], hi[40];
      bm_case_fmt_double(lo, sizeof lo, s->fill.box_min_m[k]);
      bm_case_fmt_double(hi, sizeof hi, s->fill.box_max_m[k]);
      return blame(x, o, 4,
                   "beads.box_min_m must be < beads.box_max_m in every coordinate when beads "
                   "fill the box (%c: %s >= %s)",
                   axis[k], lo, hi);
    }
  }
  if (check_wall_materials(x)) return -1;
  bm_output_def *out = x->out;
  /* output.interval_s is the statistics' sample interval: one default for both */
  s->stats.sample_interval_s = out->interval_s;
  out->interval_s = s->stats.sample_interval_s = bm_stats_def_sample_interval_s(s);
  if (out->trajectory_interval_s == 0) out->trajectory_interval_s = out->interval_s;
  if (out->vtk_interval_s == 0) out->vtk_interval_s = s->duration_s / 10;
  s->record_contacts = out->contacts ? 1 : 0;
  s->refuse_list_overlaps = 1; /* beads.list is placed by hand: an overlap is a mistake */
  return 0;
}

/* Where the case gives key ("run.dt_s", "agitator.pin_rows.0.count",
 * "chamber"): the line of the key, else of its list item, list or section;
 * none when the key keeps its default. */
static loc key_loc(const ctx *x, const char *key) {
  loc none = {NULL, 0};
  int i = bm_case_key_index(key);
  if (i >= 0) return x->found[i] ? x->found[i]->at : none;
  for (int li = 0; li < N_TOP; ++li) {
    const field *lf = &bm_case_keys[li];
    size_t n = strlen(lf->key);
    if (!bm_case_is_list(lf) || strncmp(key, lf->key, n) != 0 || key[n] != '.') continue;
    const node *v = container(x->found[li]);
    char *end;
    long item = strtol(key + n + 1, &end, 10);
    if (!v || v->kind != N_SEQ || end == key + n + 1 || item < 0 || item >= v->n)
      return x->found[li] ? x->found[li]->at : none;
    const node *it = v->items[item].val;
    const entry *ke = *end == '.' && it && it->kind == N_MAP ? bm_case_map_find(it, end + 1) : NULL;
    return ke ? ke->at : v->items[item].at;
  }
  const entry *se = section_entry(x, key);
  return se ? se->at : none;
}

static int loc_given(loc at) { return at.src != NULL || at.line > 0; }

/* The next case key named in a message from *p on: a word with a '.' in it
 * ("chamber.diameter_mm", "agitator.pin_rows.1.axial_mm"); 0 at the end. */
static int next_key(const char **p, char *key, size_t size) {
  const char *s = *p;
  while (*s) {
    while (*s && !islower((unsigned char)*s)) {
      /* a number ("37.2") is no key: skip it whole */
      if (isdigit((unsigned char)*s))
        while (isalnum((unsigned char)*s) || *s == '.') ++s;
      else
        ++s;
    }
    const char *b = s;
    while (isalnum((unsigned char)*s) || *s == '_' || *s == '.') ++s;
    size_t n = (size_t)(s - b);
    while (n && b[n - 1] == '.') --n;
    if (n && n < size && memchr(b, '.', n)) {
      memcpy(key, b, n);
      key[n] = '\0';
      *p = s;
      return 1;
    }
  }
  *p = s;
  return 0;
}

/* Pass 4: the library's own check of the definition (bm_sim_def_check, the
 * rules a definition built in code meets too, the rules across keys among
 * them); its message starts with the key, which gets the key's file and line
 * in front. A rule across keys names its other keys: where the case does not
 * give the first key, the message goes to the first named key it gives (the
 * whole message after it), else to the first key's section; the other named
 * keys the case gives are shown with their lines. */
static int check_definition(ctx *x) {
  bm_error e;
  bm_error_code code = bm_sim_def_check(x->sim, &e);
  if (code == BM_OK) return 0;
  char key[PATH_MAX_LEN] = "", named[PATH_MAX_LEN];
  const char *msg = e.message, *colon = strstr(e.message, ": ");
  if (colon && (size_t)(colon - e.message) < sizeof key &&
      !memchr(e.message, ' ', (size_t)(colon - e.message))) {
    snprintf(key, sizeof key, "%.*s", (int)(colon - e.message), e.message);
    msg = colon + 2;
  }
  const char *path = key;
  loc at = key_loc(x, key);
  const char *p = msg;
  while (key[0] && !loc_given(at) && next_key(&p, named, sizeof named)) {
    loc l = key_loc(x, named);
    if (!loc_given(l)) continue;
    at = l;
    path = named;
    msg = e.message;
  }
  if (key[0] && !loc_given(at)) {
    char head[PATH_MAX_LEN];
    snprintf(head, sizeof head, "%.*s", (int)bm_case_head_len(key), key);
    const entry *se = section_entry(x, head);
    if (se) at = se->at;
  }
  char lines[BM_MESSAGE_MAX] = "", seen[8][PATH_MAX_LEN];
  int n_seen = 0;
  size_t k = 0;
  for (p = msg; n_seen < 8 && next_key(&p, seen[n_seen], sizeof seen[0]);) {
    int dup = strcmp(seen[n_seen], path) == 0;
    for (int i = 0; i < n_seen && !dup; ++i) dup = strcmp(seen[i], seen[n_seen]) == 0;
    loc l = key_loc(x, seen[n_seen]);
    if (dup || !loc_given(l)) continue;
    char w[32];
    int j = snprintf(lines + k, sizeof lines - k, "%s%s at %s", n_seen ? ", " : " (",
                     seen[n_seen], bm_case_describe_loc(l, w, sizeof w));
    if (j < 0 || (size_t)j >= sizeof lines - k) break;
    k += (size_t)j;
    ++n_seen;
  }
  /* the mill's rules come as BM_ERR_SETUP from a definition built in code:
   * read from a case, every rule of the definition is one of the case */
  if (code == BM_ERR_SETUP) code = BM_ERR_CASE;
  return bm_case_fail_code(x, code, at, path, "%s%s%s", msg, lines, n_seen ? ")" : "");
}

void bm_case_free(bm_case *c) {
  if (!c) return;
  for (int i = 0; i < c->n_overrides; ++i) free(c->overrides[i]);
  free(c->overrides);
  free(c->beads);
  free(c->source);
  free(c);
}

static bm_case *load_text(const char *text, size_t len, const char *name, const char *source,
                          const char *const *overrides, int n_overrides, bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  err->code = BM_OK;
  err->message[0] = '\0';
  ctx x;
  memset(&x, 0, sizeof x);
  x.err = err;
  x.name = name;
  loc set = {bm_case_set_src, 0};
  if (n_overrides < 0 || (n_overrides > 0 && !overrides)) {
    bm_case_fail_code(&x, BM_ERR_ARGUMENT, set, "", "bad override list");
    return NULL;
  }
  for (int i = 0; i < n_overrides; ++i)
    if (!overrides[i]) {
      bm_case_fail_code(&x, BM_ERR_ARGUMENT, set, "", "override %d is NULL", i);
      return NULL;
    }

  bm_case *c = calloc(1, sizeof *c);
  if (!c || !(c->source = bm_case_dup_s(source)) ||
      !(c->overrides = calloc(n_overrides > 0 ? (size_t)n_overrides : 1, sizeof(char *)))) {
    bm_case_free(c);
    bm_case_fail_memory(&x);
    return NULL;
  }
  for (int i = 0; i < n_overrides; ++i) {
    if (!(c->overrides[i] = bm_case_dup_s(overrides[i]))) {
      bm_case_free(c);
      bm_case_fail_memory(&x);
      return NULL;
    }
    c->n_overrides = i + 1;
  }
  x.c = c;
  x.sim = &c->sim;
  x.out = &c->out;
  x.defaults = bm_sim_def_default();
  c->sim = x.defaults;
  c->out.pictures = c->out.vtk = c->out.probes = 1;
  c->out.picture_formats = 1; /* png */

  node *root = NULL;
  int rc = bm_case_parse_yaml(&x, text, len, name, 0, NULL, &root);
  for (int i = 0; rc == 0 && i < n_overrides; ++i) rc = bm_case_apply_override(&x, &root, overrides[i]);
  if (rc == 0) rc = validate(&x, root);
  if (rc == 0) rc = check_definition(&x);
  bm_case_node_free(root);
  if (rc) {
    bm_case_free(c);
    return NULL;
  }
  c->sim.beads = c->beads;
  return c;
}

bm_case *bm_case_load_string(const char *text, const char *name, const char *const *overrides,
                             int n_overrides, bm_error *err) {
  if (!text) text = "";
  return load_text(text, strlen(text), name ? name : "-", "-", overrides, n_overrides, err);
}

bm_case *bm_case_load(const char *path, const char *const *overrides, int n_overrides,
                      bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  if (!path) return load_text("", 0, "(defaults)", "(defaults)", overrides, n_overrides, err);
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    err->code = BM_ERR_IO;
    snprintf(err->message, sizeof err->message, "cannot read '%s': %s", path, strerror(errno));
    return NULL;
  }
  size_t len = 0, cap = 4096;
  char *buf = malloc(cap);
  while (buf) {
    if (len == cap) {
      char *nb = realloc(buf, cap *= 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
    }
    size_t got = fread(buf + len, 1, cap - len, fp);
    len += got;
    if (got == 0) break;
  }
  int bad = !buf || ferror(fp);
  int saved = errno;
  fclose(fp);
  if (bad) {
    free(buf);
    err->code = buf ? BM_ERR_IO : BM_ERR_MEMORY;
    snprintf(err->message, sizeof err->message, "cannot read '%s': %s", path,
             buf ? strerror(saved) : "out of memory");
    return NULL;
  }
  bm_case *c = load_text(buf, len, path, path, overrides, n_overrides, err);
  free(buf);
  return c;
}

const bm_sim_def *bm_case_sim_def(const bm_case *c) { return c ? &c->sim : NULL; }
const bm_output_def *bm_case_output(const bm_case *c) { return c ? &c->out : NULL; }
const char *bm_case_source(const bm_case *c) { return c ? c->source : NULL; }
