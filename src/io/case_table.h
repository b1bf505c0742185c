/* Internal: what the case reader's files share (case_keys.c, case_tree.c,
 * case_read.c, case_write.c).
 *
 * Case files: YAML -> tree -> --set overrides -> validated bm_sim_def.
 *
 * The YAML is first copied out of libyaml's document (an array of nodes
 * addressed by id, awkward to edit) into a small tree of our own (case_tree.c),
 * so that overrides can be spliced in before validation and keep their own
 * origin ("--set" instead of a line). One descriptor table (bm_case_keys,
 * case_keys.c) lists every key with type, unit, default, doc and where it is
 * stored; the sections that hold named maps or lists (materials,
 * interactions, walls.planes, agitator.pin_rows, agitator.discs, beads.sizes,
 * beads.list) have small item tables of the same shape. The same tables drive
 * reading (case_read.c), `beadmill help case` and the effective configuration
 * (case_write.c), so they cannot drift apart. Checks across keys (the mill's
 * geometry) come from a small table of relations, pass 3 of the reading. */
#ifndef BM_IO_CASE_TABLE_H
#define BM_IO_CASE_TABLE_H

#include <stddef.h>
#include <stdarg.h>

#include "beadmill/case.h"

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))


/* ---------------------------------------------------------------- the tree */

/* Where a key or value came from. Overrides point src at bm_case_set_src and have no
 * line; messages then read "--set KEY: ...". */
typedef struct loc {
  const char *src;
  int line; /* 1-based; 0 = none */
} loc;

/* The source of overrides: a loc whose src is this reads "--set KEY". */
extern const char bm_case_set_src[];

typedef enum node_kind { N_NULL, N_SCALAR, N_MAP, N_SEQ } node_kind;

typedef struct node node;

/* A mapping pair or a sequence item. `at` is the key (mapping) or the item
 * (sequence): errors about a value name the line of its key. */
typedef struct entry {
  char *key; /* NULL in a sequence */
  loc at;
  node *val; /* NULL reads as null */
} entry;

struct node {
  node_kind kind;
  loc at;
  char *text;    /* N_SCALAR */
  entry *items;  /* N_MAP, N_SEQ */
  int n, cap;
};

struct bm_case {
  bm_sim_def sim;
  bm_output_def out;
  bm_bead_def *beads; /* sim.beads points here */
  char *source;
  char **overrides; /* as given, for the effective configuration */
  int n_overrides;
};

/* ---------------------------------------------------------------- the key table */

typedef enum field_type {
  F_NUMBER,   /* double */
  F_INT,      /* int */
  F_SEED,     /* uint64_t */
  F_BOOL,     /* int 0/1 */
  F_VEC3,     /* double[3] */
  F_ENUM,     /* an int-sized enum, by the names in field.names */
  F_NAME,     /* char[BM_NAME_MAX], free text */
  F_FLAGS,    /* an int of bits: a list of names from field.names, bit i for names[i] */
  F_MATERIAL, /* char[BM_NAME_MAX], must name a material */
  F_PATH,     /* char[BM_MESH_PATH_MAX], an existing file; stored absolute (a relative
                 path is from the case file's folder, or from the working folder in --set) */
  /* sections with an item table of their own */
  F_MATERIALS,
  F_INTERACTIONS,
  F_LIST,     /* a list of items in a fixed array of bm_sim_def (field.count_offset..) */
  F_BEADS
} field_type;

/* F_ENUM stores through an int. */
_Static_assert(sizeof(bm_contact_model) == sizeof(int) && sizeof(bm_fill_region) == sizeof(int) &&
                   sizeof(bm_flow_field) == sizeof(int) && sizeof(bm_drag_law) == sizeof(int),
               "enums read as int");
_Static_assert(sizeof(bm_mesh_part) == sizeof(int) && sizeof(bm_mesh_unit) == sizeof(int),
               "enums read as int");

typedef enum target { T_SIM, T_OUT, T_ITEM } target;
typedef enum bound_kind { B_NONE, B_INCL, B_EXCL } bound_kind;
enum { REQUIRED = 1, NONZERO = 2, AUTO = 4 /* F_NUMBER: "auto" stores BM_AUTO */,
       WALL = 8 /* F_MATERIAL: a wall's: "rigid" too, and named when several are listed */ };

typedef struct ctx ctx;

typedef struct field {
  const char *key;      /* full dotted path (top table) or item key */
  field_type type;
  const char *unit;     /* "-" for none */
  const char *def_text; /* NULL: the default is whatever bm_sim_def_default() holds */
  const char *doc;
  target tgt;
  size_t offset;
  bound_kind lo_kind, hi_kind;
  double lo, hi;
  double div; /* stored = value in the file / div (mm -> m); 0 = as is */
  unsigned flags;
  const char *const *names; /* F_ENUM: the name of each value, by value; F_FLAGS: of each bit */
  int n_names;
  const struct field *items; /* F_MATERIALS .. F_BEADS */
  int n_items;
  const char *noun; /* item name in messages ("plane") */
  /* F_LIST: where the item count lives, the item size, the most items, the
   * values an item starts from (NULL: zeros; F_MATERIAL keys start from the
   * first material), and a check of the whole list once read (or NULL). */
  size_t count_offset, item_size;
  int max_items;
  const void *proto;
  int (*check)(ctx *x, const struct field *f, const struct entry *e);
} field;

/* Every key of a case file, in the order of help and the effective file
 * (case_keys.c). */
enum { N_TOP = 73 };
extern const field bm_case_keys[N_TOP];

enum { MAX_DEPTH = 64, PATH_MAX_LEN = 256 };

/* ---------------------------------------------------------------- reading context and errors */

struct ctx {
  bm_error *err;
  const char *name; /* the file in messages */
  bm_sim_def *sim;
  bm_output_def *out;
  bm_case *c;
  bm_sim_def defaults;
  const entry *found[N_TOP];   /* the entry of each top key; NULL = absent */
  const entry *section[N_TOP]; /* the entry of each section, at its first key's index */
};

/* case_keys.c: the table's keys and their values as text */

/* Text that reads back as the same double: the fewest significant digits
 * that do, or %.15g..%.17g where that is no longer ("6000", not "6e+03";
 * "2.1e+10", not "21000000000"). */
void bm_case_fmt_double(char *buf, size_t size, double v);

void bm_case_fmt_bound(char *buf, size_t size, const field *f);

/* Length of the first component of a dotted path. */
size_t bm_case_head_len(const char *path);

int bm_case_is_section(const field *f);

int bm_case_is_list(const field *f);

/* The names of an F_ENUM joined by sep ("box|mill"). */
void bm_case_join_names(char *buf, size_t size, const field *f, const char *sep);

const field *bm_case_key_find(const char *path);

int bm_case_key_index(const char *key);

/* The value of f stored in base, as YAML that reads back identically. */
void bm_case_fmt_value(char *buf, size_t size, const field *f, const void *base);

/* case_tree.c: messages, names, the tree and overrides */

/* "FILE:LINE: PATH: msg", or "--set PATH: msg" for an override. */
int bm_case_vfail(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                  va_list ap);

int bm_case_fail(ctx *x, loc at, const char *path, const char *fmt, ...);

int bm_case_fail_code(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                      ...);

int bm_case_fail_memory(ctx *x);

/* "line 7" or "--set", to point at the other half of a conflict. */
const char *bm_case_describe_loc(loc at, char *buf, size_t size);

char *bm_case_dup_s(const char *s);

int bm_case_same_ci(const char *a, const char *b);

/* " (did you mean 'dt_s'?)" when a candidate is the word plus a suffix, or
 * within 3 edits (and not simply replaced wholesale), else " (known: a, b)". */
void bm_case_suggest(const char *word, const char *const *cands, int n, char *out, size_t size);

void bm_case_node_free(node *n);

const entry *bm_case_map_find(const node *n, const char *key);

/* Parse YAML text into *out (NULL for an empty document). Override values
 * (is_set) get --set locations and path as their key path. */
int bm_case_parse_yaml(ctx *x, const char *text, size_t len, const char *src, int is_set,
                       const char *path0, node **out);

/* Splice "a.b.c=value" into the tree: missing mappings are created, list
 * items are addressed by index and index == length appends. */
int bm_case_apply_override(ctx *x, node **root, const char *arg);

/* case_read.c */
/* A mapping with no keys: an absent or null section reads as this. */
extern const node bm_case_empty_map;

int bm_case_check_plane_names(ctx *x, const field *f, const entry *e);
/* Mesh names unique, and unlike every plane's. */
int bm_case_check_mesh_names(ctx *x, const field *f, const entry *e);

#endif
