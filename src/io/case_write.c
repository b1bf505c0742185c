/* Writing a case: the effective configuration (config.yaml) and `beadmill
 * help case`, both from the key table. */
#include "io/case_table.h"

#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/wholefile.h"

enum { COMMENT_COL = 40 };

static void write_comment(FILE *fp, int col, const field *f) {
  for (; col < COMMENT_COL; ++col) fputc(' ', fp);
  if (strcmp(f->unit, "-") != 0)
    fprintf(fp, "   # %s; %s\n", f->unit, f->doc);
  else
    fprintf(fp, "   # %s\n", f->doc);
}

static void write_kv(FILE *fp, int indent, const char *lead, const char *key, const field *f,
                     const void *base) {
  char val[2 * BM_MESH_PATH_MAX + 8];
  bm_case_fmt_value(val, sizeof val, f, base);
  int col = fprintf(fp, "%*s%s%s: %s", indent, "", lead, key, val);
  write_comment(fp, col, f);
}

static void write_items_block(FILE *fp, int indent, const char *first_lead, const field *items,
                              int n, const void *base) {
  size_t ll = strlen(first_lead);
  for (int i = 0; i < n; ++i)
    write_kv(fp, i ? indent + (int)ll : indent, i ? "" : first_lead, items[i].key, &items[i], base);
}

static void write_special(FILE *fp, const field *f, const bm_case *c) {
  const bm_sim_def *s = &c->sim;
  switch (f->type) {
  case F_MATERIALS:
    fprintf(fp, "materials:   # %s\n", f->doc);
    for (int i = 0; i < s->n_materials; ++i) {
      fprintf(fp, "  %s:\n", s->materials[i].name);
      write_items_block(fp, 4, "", f->items, f->n_items, &s->materials[i]);
    }
    break;
  case F_INTERACTIONS:
    fprintf(fp, "interactions:   # %s\n  default:\n", f->doc);
    write_items_block(fp, 4, "", f->items, f->n_items, &s->default_interaction);
    for (int i = 0; i < s->n_interactions; ++i) {
      fprintf(fp, "  %s-%s:\n", s->interactions[i].a, s->interactions[i].b);
      write_items_block(fp, 4, "", f->items, f->n_items, &s->interactions[i]);
    }
    break;
  case F_LIST: {
    int n = *(const int *)((const char *)s + f->count_offset);
    const char *array = (const char *)s + f->offset;
    fprintf(fp, "  %s:%s   # %s\n", f->key + bm_case_head_len(f->key) + 1, n ? "" : " []", f->doc);
    for (int i = 0; i < n; ++i)
      write_items_block(fp, 4, "- ", f->items, f->n_items, array + (size_t)i * f->item_size);
    break;
  }
  case F_BEADS:
    /* One flow mapping per bead: a list can hold many thousands. */
    fprintf(fp, "  list:%s   # %s; keys:", s->n_beads ? "" : " []", f->doc);
    for (int k = 0; k < f->n_items; ++k)
      fprintf(fp, "%s %s%s%s%s", k ? "," : "", f->items[k].key,
              strcmp(f->items[k].unit, "-") ? " (" : "",
              strcmp(f->items[k].unit, "-") ? f->items[k].unit : "",
              strcmp(f->items[k].unit, "-") ? ")" : "");
    fputc('\n', fp);
    for (int i = 0; i < s->n_beads; ++i) {
      fprintf(fp, "    - {");
      for (int k = 0; k < f->n_items; ++k) {
        char val[256];
        bm_case_fmt_value(val, sizeof val, &f->items[k], &s->beads[i]);
        fprintf(fp, "%s%s: %s", k ? ", " : "", f->items[k].key, val);
      }
      fprintf(fp, "}\n");
    }
    break;
  default: break;
  }
}

/* Header text on one line: control characters would end the comment. */
static void write_clean(FILE *fp, const char *s) {
  for (; *s; ++s) fputc((unsigned char)*s < 0x20 ? '?' : *s, fp);
}

static void write_config(FILE *fp, const bm_case *c) {
  fprintf(fp, "# beadmill effective configuration\n# version: %s  git: %s\n# source: ",
          bm_version(), bm_git_hash());
  write_clean(fp, c->source);
  fputc('\n', fp);
  if (c->n_overrides == 0) fprintf(fp, "# overrides: none\n");
  for (int i = 0; i < c->n_overrides; ++i) {
    fprintf(fp, "# --set ");
    write_clean(fp, c->overrides[i]);
    fputc('\n', fp);
  }
  const char *prev = "";
  size_t prev_len = 0;
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &bm_case_keys[i];
    size_t sl = bm_case_head_len(f->key);
    int whole = f->key[sl] == '\0';
    if (!whole && (sl != prev_len || strncmp(prev, f->key, sl) != 0))
      fprintf(fp, "%.*s:\n", (int)sl, f->key);
    prev = f->key;
    prev_len = whole ? 0 : sl;
    if (bm_case_is_section(f))
      write_special(fp, f, c);
    else
      write_kv(fp, 2, "", f->key + sl + 1, f, f->tgt == T_SIM ? (const void *)&c->sim
                                                              : (const void *)&c->out);
  }
}

bm_error_code bm_case_write_effective(const bm_case *c, const char *path, bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  if (!c || !path)
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_case_write_effective: NULL argument");
  bm_whole_file wf;
  FILE *fp = bm_whole_open(&wf, path, "w", err);
  if (!fp) return err->code;
  write_config(fp, c);
  if (bm_whole_close(&wf, 0, err)) return err->code;
  err->code = BM_OK;
  err->message[0] = '\0';
  return BM_OK;
}

static const char help_intro[] =
    "beadmill case files\n"
    "\n"
    "A case file is YAML: sections of keys. Every key is optional unless marked\n"
    "required; an absent key takes its default. A section or list may be left\n"
    "empty; a number, name or flag may not. Unknown keys are errors.\n"
    "\n"
    "Example (case.yaml):\n"
    "\n"
    "  run:\n"
    "    duration_s: 0.05\n"
    "    dt_s: 1e-6\n"
    "  materials:\n"
    "    zirconia: {density_kg_m3: 6000}\n"
    "    steel: {density_kg_m3: 7800, youngs_modulus_pa: 200e9, poisson_ratio: 0.29}\n"
    "  interactions:\n"
    "    default: {restitution: 0.8, friction: 0.2}\n"
    "    zirconia-steel: {restitution: 0.7}\n"
    "  walls:\n"
    "    planes:\n"
    "      - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1], material: steel}\n"
    "  beads:\n"
    "    diameter_mm: 2\n"
    "    count: 200\n"
    "    box_min_m: [-0.01, -0.01, 0.001]\n"
    "    box_max_m: [0.01, 0.01, 0.03]\n"
    "    list:\n"
    "      - {position_m: [0, 0, 0.04], velocity_m_s: [0, 0, -1]}\n"
    "\n"
    "Any key can be set from the command line, the value in YAML syntax; list\n"
    "items go by index, and the index equal to the length appends an item:\n"
    "\n"
    "  --set run.dt_s=2e-6   --set contact.model=linear   --set run.gravity_m_s2=[0,0,0]\n"
    "  --set walls.planes.0.normal=[0,0,1]   --set beads.list.1.velocity_m_s=[1,0,0]\n"
    "  --set agitator.speed_rpm=1800   --set beads.diameter_mm=1.5   --set agitator.pin_rows=[]\n"
    "\n"
    "The mill (a chamber with an agitator of shaft, pins and discs) is there when\n"
    "the case has a chamber or an agitator section, or chamber.enabled: true; its\n"
    "defaults are the seed's NETZSCH MiniZeta. Its beads fill it by bulk volume:\n"
    "beads.bulk_volume_cm3 with beads.packing_fraction. See examples/minizeta.yaml.\n"
    "\n"
    "The slurry (drag and buoyancy on the beads) is there when the case has a\n"
    "slurry section, or slurry.enabled: true; its circular flow (couette or\n"
    "solid-body) needs the mill, slurry.field: still does not.\n"
    "\n"
    "Every run writes config.yaml: the effective configuration, every key with\n"
    "its value, which loads back to the same run.\n";

static const char *type_name(const field *f, char *buf, size_t size) {
  switch (f->type) {
  case F_NUMBER: return (f->flags & AUTO) ? "number or auto" : "number";
  case F_INT:
  case F_SEED: return "integer";
  case F_BOOL: return "true/false";
  case F_VEC3: return "3 numbers";
  case F_ENUM: bm_case_join_names(buf, size, f, "|"); return buf;
  case F_NAME: return "text";
  case F_FLAGS: {
    char names[128];
    bm_case_join_names(names, sizeof names, f, "|");
    snprintf(buf, size, "list of %s", names);
    return buf;
  }
  case F_PATH: return "file";
  case F_MATERIAL: return "material name";
  case F_MATERIALS:
  case F_INTERACTIONS: return "mapping";
  default: return "list";
  }
}

static void help_key(FILE *out, const char *path, const field *f, const void *defaults) {
  char def[256], range[96], type[160];
  if (f->def_text)
    snprintf(def, sizeof def, "%s", f->def_text);
  else if (defaults)
    bm_case_fmt_value(def, sizeof def, f, defaults);
  else
    def[0] = '\0';
  bm_case_fmt_bound(range, sizeof range, f);
  if (f->type == F_INT && f->lo_kind && f->hi_kind)
    snprintf(range, sizeof range, "%g..%g", f->lo, f->hi);
  fprintf(out, "  %s  (%s%s%s)", path, type_name(f, type, sizeof type), strcmp(f->unit, "-") ? ", " : "",
          strcmp(f->unit, "-") ? f->unit : "");
  if (def[0]) fprintf(out, "  %s%s", strcmp(def, "required") ? "default " : "", def);
  if (range[0]) fprintf(out, "  range %s", range);
  fprintf(out, "\n      %s\n", f->doc);
}

void bm_case_print_help(FILE *out) {
  bm_sim_def d = bm_sim_def_default();
  fputs(help_intro, out);
  const char *prev = "";
  size_t prev_len = 0;
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &bm_case_keys[i];
    size_t sl = bm_case_head_len(f->key);
    if (sl != prev_len || strncmp(prev, f->key, sl) != 0) fprintf(out, "\n%.*s:\n", (int)sl, f->key);
    prev = f->key;
    prev_len = sl;
    if (!bm_case_is_section(f)) {
      help_key(out, f->key, f, &d);
      continue;
    }
    help_key(out, f->key, f, NULL);
    const void *item_defaults = NULL;
    const char *item = "N";
    if (f->type == F_MATERIALS) item_defaults = &d.materials[0], item = "NAME";
    if (f->type == F_INTERACTIONS) item_defaults = &d.default_interaction, item = "default|A-B";
    if (f->type == F_LIST) item_defaults = f->proto;
    for (int k = 0; k < f->n_items; ++k) {
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s.%s", f->key, item, f->items[k].key);
      help_key(out, path, &f->items[k], item_defaults);
    }
  }
}
