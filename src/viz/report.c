/* report.html: a static page per run folder and per study folder, made from
 * the files there (summary.json, config.yaml, study.csv, the pictures). */
#define _XOPEN_SOURCE 700
#include "beadmill/report.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/error.h"
#include "core/json.h"
#include "core/wholefile.h"

#define NAME_MAX_LEN 256
#define PATH_LEN 4400

/* ---- escaping: every outside text goes through one of these two ---- */

/* Text or an attribute value: the five characters HTML gives meaning. */
static void text(FILE *f, const char *s) {
  for (; s && *s; ++s) switch (*s) {
      case '&': fputs("&amp;", f); break;
      case '<': fputs("&lt;", f); break;
      case '>': fputs("&gt;", f); break;
      case '"': fputs("&quot;", f); break;
      case '\'': fputs("&#39;", f); break;
      default: fputc(*s, f);
    }
}

/* A relative link to a file in the folder: every byte but letters, digits
 * and - . _ ~ / percent-encoded, so a name cannot end the attribute, start
 * a scheme ("javascript:" has its colon encoded) or leave the path. */
static void url(FILE *f, const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
    const int ok = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
                   *p == '-' || *p == '.' || *p == '_' || *p == '~' || *p == '/';
    if (ok) fputc(*p, f);
    else fprintf(f, "%%%02X", *p);
  }
}

/* ---- the folder's files ---- */

typedef struct listing {
  int n;
  char (*names)[NAME_MAX_LEN];
  unsigned char *is_dir;
  long long *size;
} listing;

static int by_name(const void *a, const void *b) { return strcmp(a, b); }

/* The folder's entries, sorted, without hidden ones, temporary files and
 * the page itself. */
static void list_dir(const char *dir, listing *l) {
  memset(l, 0, sizeof *l);
  DIR *d = opendir(dir);
  if (!d) return;
  int cap = 0;
  for (struct dirent *e; (e = readdir(d));) {
    const size_t len = strlen(e->d_name);
    /* not the run's results: temporary files, and the running run's lock */
    if (e->d_name[0] == '.' || len >= NAME_MAX_LEN || !strcmp(e->d_name, "report.html") ||
        !strcmp(e->d_name, "beadmill.lock") || (len > 4 && !strcmp(e->d_name + len - 4, ".tmp")))
      continue;
    if (l->n == cap) {
      cap = cap ? 2 * cap : 64;
      void *p = realloc(l->names, (size_t)cap * sizeof *l->names);
      if (!p) break;
      l->names = p;
    }
    memcpy(l->names[l->n++], e->d_name, len + 1);
  }
  closedir(d);
  if (l->n) qsort(l->names, (size_t)l->n, sizeof *l->names, by_name);
  l->is_dir = calloc((size_t)l->n + 1, 1);
  l->size = calloc((size_t)l->n + 1, sizeof *l->size);
  for (int i = 0; i < l->n && l->is_dir && l->size; ++i) {
    char path[PATH_LEN];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, l->names[i]);
    if (!stat(path, &st)) {
      l->is_dir[i] = S_ISDIR(st.st_mode) ? 1 : 0;
      l->size[i] = (long long)st.st_size;
    }
  }
}

static void list_free(listing *l) {
  free(l->names);
  free(l->is_dir);
  free(l->size);
  memset(l, 0, sizeof *l);
}

static int file_exists(const char *dir, const char *name) {
  char path[PATH_LEN];
  struct stat st;
  if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) return 0;
  return !stat(path, &st) && S_ISREG(st.st_mode);
}

static const char *extension(const char *name) {
  const char *dot = strrchr(name, '.');
  return dot && dot != name ? dot + 1 : "";
}

/* Formats a browser shows in <img>, best first; a picture's other formats
 * (and PDF) are linked beside it. */
static const char *const shown_formats[] = {"png", "svg", "jpg", "jpeg", "gif", "webp"};
#define N_SHOWN (int)(sizeof shown_formats / sizeof shown_formats[0])

static int format_rank(const char *name) {
  const char *ext = extension(name);
  for (int i = 0; i < N_SHOWN; ++i)
    if (!strcmp(ext, shown_formats[i])) return i;
  if (!strcmp(ext, "pdf")) return N_SHOWN;
  return -1;
}

typedef struct caption {
  const char *stem, *text;
} caption;

/* The pictures beadmill draws, in the order a reader looks at them. */
static const caption run_pictures[] = {
    {"front_view", "Front view: the beads within three diameters of the front lid, seen along the axis, "
                   "coloured by speed (the seed's Fig. 3a/b)"},
    {"bottom_view", "Bottom view: the beads at the chamber wall seen from below, the wall unrolled "
                    "(the seed's Fig. 3c/d)"},
    {"side_section", "Side section: the beads near the upright plane through the axis"},
    {"field_map_speed", "Mean bead speed on the (axial, r) plane, averaged over the angle"},
    {"field_map_solid", "Solid fraction on the (axial, r) plane, averaged over the angle"},
    {"wear", "Where the pins wear: tangential (sliding) power per unit area, by position along the pin "
             "and angle from its leading face (the mean of the pins)"},
    {"wear_impact", "Where the pins are hit: impact power per unit area, by position along the pin and "
                    "angle from its leading face (the mean of the pins)"},
    {"profile_bottom", "Mean bead speed along the wall, bottom line from the front to the back lid "
                       "(the seed's Fig. 4)"},
    {"profile_front", "Mean bead speed at the front lid along a radius (the seed's Fig. 4)"},
    {"ew", "E_w per sample interval: is the run steady?"},
    {"power", "Power draw per sample interval"},
    {"spectra", "Impact-energy spectra by what the bead hit"},
    {NULL, NULL}};

static const caption study_pictures[] = {
    {"ew_speed", "Specific impact energy E_w against the agitator speed (the seed's Fig. 8)"},
    {"power_speed", "Agitator power against the beads"},
    {"collisions_speed", "Collision frequency against the agitator speed"},
    {"view_speed_speed", "Mean bead speed at the chamber wall's bottom line (the seed's Fig. 4)"},
    {"profiles_bottom", "Bead speed profiles along the bottom line, every condition"},
    {"profiles_front", "Bead speed profiles at the front lid, every condition"},
    {NULL, NULL}};

static int stem_is(const char *name, const char *stem) {
  const size_t n = strlen(stem);
  return !strncmp(name, stem, n) && name[n] == '.';
}

/* One picture: all files named stem.EXT with a picture format; the best
 * shown in <img>, the others linked. */
static void picture(FILE *f, const listing *l, const char *stem, const char *cap) {
  int best = -1, best_rank = N_SHOWN + 1;
  for (int i = 0; i < l->n; ++i) {
    const int r = format_rank(l->names[i]);
    if (r >= 0 && r < best_rank && !l->is_dir[i] && stem_is(l->names[i], stem)) best = i, best_rank = r;
  }
  if (best < 0) return;
  fputs("<figure>", f);
  if (best_rank < N_SHOWN) {
    fputs("<a href=\"", f);
    url(f, l->names[best]);
    fputs("\"><img src=\"", f);
    url(f, l->names[best]);
    fputs("\" alt=\"", f);
    text(f, cap);
    fputs("\"></a>", f);
  }
  fputs("<figcaption>", f);
  text(f, cap);
  fputs(" <span class=\"files\">", f);
  for (int i = 0; i < l->n; ++i)
    if (format_rank(l->names[i]) >= 0 && !l->is_dir[i] && stem_is(l->names[i], stem)) {
      fputs(" <a href=\"", f);
      url(f, l->names[i]);
      fputs("\">", f);
      text(f, l->names[i]);
      fputs("</a>", f);
    }
  fputs("</span></figcaption></figure>\n", f);
}

/* Every picture in the folder: the known ones in their order, then the
 * others by name, captioned with their file name. */
static void pictures(FILE *f, const listing *l, const caption *known) {
  fputs("<h2>Pictures</h2>\n", f);
  int any = 0;
  for (int i = 0; i < l->n; ++i) any |= format_rank(l->names[i]) >= 0 && !l->is_dir[i];
  if (!any) {
    fputs("<p>No pictures in this folder (output.pictures off, or a build without cairo).</p>\n", f);
    return;
  }
  fputs("<div class=\"pictures\">\n", f);
  for (const caption *c = known; c->stem; ++c) picture(f, l, c->stem, c->text);
  for (int i = 0; i < l->n; ++i) {
    if (format_rank(l->names[i]) < 0 || l->is_dir[i]) continue;
    char stem[NAME_MAX_LEN];
    snprintf(stem, sizeof stem, "%s", l->names[i]);
    *strrchr(stem, '.') = '\0';
    int known_stem = 0, first = 1;
    for (const caption *c = known; c->stem; ++c) known_stem |= !strcmp(c->stem, stem);
    for (int k = 0; k < i; ++k) first &= !(format_rank(l->names[k]) >= 0 && stem_is(l->names[k], stem));
    if (!known_stem && first) picture(f, l, stem, stem);
  }
  fputs("</div>\n", f);
}

/* What the data files of a folder hold (by name, or by how it begins). */
static const caption data_files[] = {
    {"summary.json", "the figures of the run and of its measured window"},
    {"config.yaml", "the effective configuration; runs again as a case file"},
    {"timeseries.csv", "one row per sample interval"},
    {"spectra.csv", "the window's collisions per energy bin"},
    {"trajectory.csv", "bead positions and velocities per frame"},
    {"contacts.csv", "one row per collision event"},
    {"field.csv", "cylindrical bins: solid fraction, velocity, collisions"},
    {"field.vts", "the binned fields for ParaView"},
    {"beads.pvd", "ParaView: the bead frames (open this one)"},
    {"vtk", "ParaView frames and the chamber"},
    {"checkpoint.bin", "the whole state, for --restart"},
    {"checkpoint.json", "what the checkpoint holds"},
    {"probes.bin", "the probes' sums, for a restart"},
    {"probe_", "a probe profile (CSV)"},
    {"study.csv", "the study table"},
    {"study.json", "the study table with the study's settings"},
    {NULL, NULL}};

static int describes(const caption *c, const char *name) {
  const size_t n = strlen(c->stem);
  return !strcmp(name, c->stem) || (c->stem[n - 1] == '_' && !strncmp(name, c->stem, n));
}

static const char *describe(const char *name) {
  for (const caption *c = data_files; c->stem; ++c)
    if (describes(c, name)) return c->text;
  return NULL;
}

static void file_size(FILE *f, long long b) {
  if (b < 1024) fprintf(f, "%lld B", b);
  else if (b < 1024 * 1024) fprintf(f, "%.1f kB", (double)b / 1024);
  else fprintf(f, "%.1f MB", (double)b / (1024.0 * 1024.0));
}

static void file_item(FILE *f, const listing *l, int i) {
  const char *name = l->names[i], *what = describe(name);
  fputs("<li><a href=\"", f);
  url(f, name);
  fputs(l->is_dir[i] ? "/\"><code>" : "\"><code>", f);
  text(f, name);
  fputs(l->is_dir[i] ? "/</code></a>" : "</code></a>", f);
  if (what) {
    fputs(": ", f);
    text(f, what);
  }
  if (!l->is_dir[i]) {
    fputs(" <span class=\"size\">(", f);
    file_size(f, l->size[i]);
    fputs(")</span>", f);
  }
  fputs("</li>\n", f);
}

/* Links to the folder's files that are not pictures, the known ones in the
 * table's order, then the others; folders only when dirs is set (a run's
 * vtk/, not a study's condition folders). */
static void files(FILE *f, const listing *l, int dirs) {
  fputs("<h2>Data files</h2>\n<ul class=\"files\">\n", f);
  for (const caption *c = data_files; c->stem; ++c)
    for (int i = 0; i < l->n; ++i)
      if (format_rank(l->names[i]) < 0 && (dirs || !l->is_dir[i]) && describes(c, l->names[i])) file_item(f, l, i);
  for (int i = 0; i < l->n; ++i)
    if (format_rank(l->names[i]) < 0 && (dirs || !l->is_dir[i]) && !describe(l->names[i])) file_item(f, l, i);
  fputs("</ul>\n", f);
}

/* ---- the page around ---- */

static const char *const style =
    "body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:72em;padding:0 1em;color:#222}"
    "h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}"
    "table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #ddd;padding:.25em .6em;"
    "text-align:left;vertical-align:top}td.n{text-align:right;font-variant-numeric:tabular-nums}"
    "th{background:#f3f3f3}.wide{overflow-x:auto}"
    ".warn{background:#fff4e5;border:1px solid #e8a33d;padding:.6em 1em;margin:1em 0}"
    ".ok{background:#eef8ee;border:1px solid #7bb87b;padding:.6em 1em;margin:1em 0}"
    ".pictures{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0;max-width:34em}"
    "figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em}"
    "span.files a{margin-left:.4em}.size,footer{color:#777;font-size:.9em}code{font-size:.95em}";

/* The head: no script may run, nothing but the folder's own pictures load. */
static void page_begin(FILE *f, const char *kind, const char *title) {
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
        "img-src 'self' file:; style-src 'unsafe-inline'\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
        f);
  fprintf(f, "beadmill %s: ", kind);
  text(f, title);
  fprintf(f, "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>beadmill %s: <code>", style, kind);
  text(f, title);
  fputs("</code></h1>\n", f);
}

static void page_end(FILE *f) {
  fputs("<footer><p>Made by beadmill from the files in this folder. The page loads nothing from the "
        "network.</p></footer>\n</body>\n</html>\n",
        f);
}

static bm_error_code page_close(bm_whole_file *w, bm_error *err) {
  return bm_whole_close(w, ferror(w->f) != 0, err);
}

/* ---- a run's page ---- */

typedef struct doc {
  bm_json j;
  yaml_node_t *root;
} doc;

static int doc_load(doc *d, const char *dir, const char *name, char *why, size_t size) {
  char path[PATH_LEN];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  bm_error e = {0};
  if (bm_json_load(&d->j, path, &e)) {
    snprintf(why, size, "%s", e.message);
    d->root = NULL;
    return -1;
  }
  d->root = bm_json_root(&d->j);
  return 0;
}

static void doc_free(doc *d) {
  if (d->j.loaded) bm_json_free(&d->j);
  d->root = NULL;
}

/* A node by a dotted path of mapping keys; NULL when absent. */
static yaml_node_t *node_at(doc *d, const char *dotted) {
  if (!d->root) return NULL;
  char key[128];
  yaml_node_t *n = d->root;
  for (const char *p = dotted; n && *p;) {
    const char *dot = strchr(p, '.');
    const size_t len = dot ? (size_t)(dot - p) : strlen(p);
    snprintf(key, sizeof key, "%.*s", (int)len, p);
    n = bm_json_get(&d->j, n, key);
    p += len + (dot ? 1 : 0);
  }
  return n;
}

/* summary.json renames some keys (units in the name, the frame named):
 * read the new name, else the old one, so folders of either age work. */
static const char *const renamed[][2] = {{"E_w_stderr_J_per_kg_s", "E_w_stderr"},
                                         {"E_w_normal_stderr_J_per_kg_s", "E_w_normal_stderr"},
                                         {"E_w_by_kind_J_per_kg_s", "E_w_by_kind"},
                                         {"chamber_force_lab_N", "chamber_force_N"}};

static yaml_node_t *summary_key(doc *d, const char *key) {
  yaml_node_t *n = node_at(d, key);
  for (size_t i = 0; !n && i < sizeof renamed / sizeof renamed[0]; ++i)
    if (!strcmp(key, renamed[i][0])) n = node_at(d, renamed[i][1]);
  return n;
}

static const char *scalar(const yaml_node_t *n) {
  return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static double number(const yaml_node_t *n) {
  const char *s = scalar(n);
  char *end;
  const double x = s ? strtod(s, &end) : NAN;
  return s && end != s && !*end ? x : NAN;
}

/* A flag: true/false, or the 1/0 of older folders; -1 when absent. */
static int flag(const yaml_node_t *n) {
  const char *s = scalar(n);
  if (!s) return -1;
  if (!strcmp(s, "true") || !strcmp(s, "1")) return 1;
  if (!strcmp(s, "false") || !strcmp(s, "0")) return 0;
  return -1;
}

static void num(FILE *f, double x) {
  if (isfinite(x)) fprintf(f, "%.5g", x);
  else fputs("&ndash;", f);
}

/* x +- e, the error to two significant digits in plain notation where it
 * reads well (170, 3.2, 0.012). */
static void num_pm(FILE *f, double x, double e) {
  num(f, x);
  if (!isfinite(x) || !isfinite(e)) return;
  const double a = fabs(e);
  if (a >= 1e-3 && a < 1e6) fprintf(f, " &plusmn; %.*f", a >= 10 ? 0 : (int)(1 - floor(log10(a))), e);
  else fprintf(f, " &plusmn; %.2g", e);
}

static void row_begin(FILE *f, const char *label) {
  fputs("<tr><th>", f);
  text(f, label);
  fputs("</th><td>", f);
}

static void row_text(FILE *f, const char *label, const char *value) {
  row_begin(f, label);
  text(f, value ? value : "-");
  fputs("</td></tr>\n", f);
}

/* A figure and its error, e.g. "E_w, J/(kg s)": 50110 +- 170. */
static void row_figure(FILE *f, doc *s, const char *label, const char *key, const char *err_key) {
  row_begin(f, label);
  num_pm(f, number(summary_key(s, key)), err_key ? number(summary_key(s, err_key)) : NAN);
  fputs("</td></tr>\n", f);
}

/* The mill in a line, from config.yaml. */
static void mill_line(FILE *f, doc *c) {
  char buf[512];
  if (flag(node_at(c, "chamber.enabled")) == 1) {
    int pins = 0;
    yaml_node_t *rows = node_at(c, "agitator.pin_rows");
    for (int i = 0; i < bm_json_count(rows); ++i) {
      const double n = number(bm_json_get(&c->j, bm_json_item(&c->j, rows, i), "count"));
      if (isfinite(n)) pins += (int)n;
    }
    snprintf(buf, sizeof buf, "chamber %g mm x %g mm (diameter x length); agitator: shaft %g mm, "
             "%d pin rows (%d pins), %d discs",
             number(node_at(c, "chamber.diameter_mm")), number(node_at(c, "chamber.length_mm")),
             number(node_at(c, "agitator.shaft_diameter_mm")), bm_json_count(rows), pins,
             bm_json_count(node_at(c, "agitator.discs")));
  } else {
    snprintf(buf, sizeof buf, "no chamber");
  }
  text(f, buf);
  const int meshes = bm_json_count(node_at(c, "walls.meshes")), planes = bm_json_count(node_at(c, "walls.planes"));
  if (meshes) fprintf(f, "; %d mesh wall%s", meshes, meshes > 1 ? "s" : "");
  if (planes) fprintf(f, "; %d plane wall%s", planes, planes > 1 ? "s" : "");
}

static void settings(FILE *f, doc *s, doc *c) {
  fputs("<h2>Case</h2>\n<table>\n", f);
  row_text(f, "case file", scalar(summary_key(s, "case")));
  row_begin(f, "status");
  text(f, scalar(summary_key(s, "status")) ? scalar(summary_key(s, "status")) : "-");
  const char *detail = scalar(summary_key(s, "status_detail"));
  if (detail && *detail) {
    fputs(": ", f);
    text(f, detail);
  }
  const char *stop = scalar(summary_key(s, "stop"));
  if (stop) {
    fputs(" (stopped at ", f);
    text(f, stop);
    fputs(")", f);
  }
  fputs("</td></tr>\n", f);
  row_begin(f, "mill");
  mill_line(f, c);
  fputs("</td></tr>\n", f);
  row_begin(f, "beads");
  num(f, number(summary_key(s, "beads")));
  if (bm_json_count(node_at(c, "beads.sizes")) > 0) fprintf(f, ", a mixture of %d sizes", bm_json_count(node_at(c, "beads.sizes")));
  else if (isfinite(number(node_at(c, "beads.diameter_mm")))) fprintf(f, ", %g mm", number(node_at(c, "beads.diameter_mm")));
  if (scalar(node_at(c, "beads.material"))) {
    fputs(", ", f);
    text(f, scalar(node_at(c, "beads.material")));
  }
  fputs("</td></tr>\n", f);
  row_figure(f, s, "agitator speed, rpm", "agitator_speed_rpm", NULL);
  int slurry = flag(summary_key(s, "slurry_enabled"));
  if (slurry < 0) slurry = flag(node_at(c, "slurry.enabled"));
  row_begin(f, "slurry");
  fputs(slurry == 1 ? "on" : slurry == 0 ? "off" : "-", f);
  const char *field = scalar(summary_key(s, "slurry_field")), *law = scalar(summary_key(s, "slurry_drag_law"));
  if (slurry == 1 && field && law) {
    fputs(" (flow: ", f);
    text(f, field);
    fputs(", drag law: ", f);
    text(f, law);
    fputs(")", f);
  }
  fputs("</td></tr>\n", f);
  row_figure(f, s, "time step, s", "dt_s", NULL);
  row_figure(f, s, "simulated time, s", "simulated_time_s", NULL);
  row_begin(f, "warm-up, s");
  num(f, number(summary_key(s, "warmup_s")));
  const char *rule = scalar(summary_key(s, "warmup_rule"));
  if (rule) {
    fputs(" (", f);
    text(f, rule);
    fputs(")", f);
  }
  fputs("</td></tr>\n", f);
  row_figure(f, s, "measured window, s", "measured_s", NULL);
  row_figure(f, s, "wall time, s", "wall_time_s", NULL);
  row_begin(f, "beadmill");
  text(f, scalar(summary_key(s, "beadmill_version")) ? scalar(summary_key(s, "beadmill_version")) : "-");
  fputs(", git ", f);
  text(f, scalar(summary_key(s, "git_hash")) ? scalar(summary_key(s, "git_hash")) : "-");
  fputs("</td></tr>\n</table>\n", f);
}

static void figures(FILE *f, doc *s) {
  fputs("<h2>Figures of the measured window</h2>\n<table>\n", f);
  row_figure(f, s, "E_w, J/(kg s)", "E_w_J_per_kg_s", "E_w_stderr_J_per_kg_s");
  row_figure(f, s, "E_w from the normal speed, J/(kg s)", "E_w_normal_J_per_kg_s", "E_w_normal_stderr_J_per_kg_s");
  row_figure(f, s, "E_w relative standard error", "E_w_rel_error", NULL);
  row_figure(f, s, "E_w first half, J/(kg s)", "E_w_first_half_J_per_kg_s", NULL);
  row_figure(f, s, "E_w second half, J/(kg s)", "E_w_second_half_J_per_kg_s", NULL);
  row_figure(f, s, "power, W", "power_W", "power_stderr_W");
  row_figure(f, s, "torque, N m", "torque_Nm", "torque_stderr_Nm");
  row_figure(f, s, "slurry drag power in the window, W", "drag_power_window_W", NULL);
  row_figure(f, s, "impact power, W", "impact_power_W", NULL);
  row_figure(f, s, "sample mass W, kg", "sample_mass_kg", NULL);
  row_begin(f, "steady");
  const int steady = flag(summary_key(s, "steady")), trend = flag(summary_key(s, "E_w_trend"));
  fputs(steady == 1 ? "yes" : steady == 0 ? "no" : "-", f);
  fputs("; E_w drift across the window ", f);
  num(f, number(summary_key(s, "E_w_drift")));
  fputs(trend == 1 ? " (a trend)" : "", f);
  fputs("</td></tr>\n", f);
  yaml_node_t *force = summary_key(s, "chamber_force_lab_N");
  if (bm_json_count(force) == 3) {
    row_begin(f, "force on the chamber, N (x, y, z)");
    for (int i = 0; i < 3; ++i) {
      if (i) fputs(", ", f);
      num(f, number(bm_json_item(&s->j, force, i)));
    }
    fputs("</td></tr>\n", f);
  }
  fputs("</table>\n", f);

  /* by kind: the kinds the rates name, in their order */
  yaml_node_t *rates = summary_key(s, "collisions_per_s"), *ew = summary_key(s, "E_w_by_kind_J_per_kg_s"),
              *diss = summary_key(s, "dissipated_power_W");
  if (rates && rates->type == YAML_MAPPING_NODE) {
    fputs("<h3>By what the bead hit</h3>\n<table>\n<tr><th>kind</th><th>collisions per s</th>"
          "<th>E_w, J/(kg s)</th><th>dissipated power, W</th></tr>\n",
          f);
    for (yaml_node_pair_t *p = rates->data.mapping.pairs.start; p < rates->data.mapping.pairs.top; ++p) {
      const char *kind = scalar(yaml_document_get_node(&s->j.doc, p->key));
      if (!kind) continue;
      fputs("<tr><th>", f);
      text(f, kind);
      fputs("</th><td class=\"n\">", f);
      num(f, number(yaml_document_get_node(&s->j.doc, p->value)));
      fputs("</td><td class=\"n\">", f);
      num(f, number(bm_json_get(&s->j, ew, kind)));
      fputs("</td><td class=\"n\">", f);
      num(f, number(bm_json_get(&s->j, diss, kind)));
      fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
  }
  yaml_node_t *share = summary_key(s, "E_w_share_above_J");
  if (share && share->type == YAML_MAPPING_NODE) {
    fputs("<h3>Share of E_w from collisions above an impact energy</h3>\n<table>\n"
          "<tr><th>impact energy above, J</th><th>share of E_w</th></tr>\n",
          f);
    for (yaml_node_pair_t *p = share->data.mapping.pairs.start; p < share->data.mapping.pairs.top; ++p) {
      const char *above = scalar(yaml_document_get_node(&s->j.doc, p->key));
      const double x = number(yaml_document_get_node(&s->j.doc, p->value));
      fputs("<tr><th>", f);
      text(f, above ? above : "-");
      fputs("</th><td class=\"n\">", f);
      if (isfinite(x)) fprintf(f, "%.2f %%", 100 * x);
      else fputs("&ndash;", f);
      fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
  }
}

/* Finished and steady, or a warning box that says why not. */
static void steadiness(FILE *f, doc *s, const char *why_missing) {
  if (!s->root) {
    fputs("<div class=\"warn\" role=\"alert\"><strong>No results:</strong> summary.json could not be read (",
          f);
    text(f, why_missing);
    fputs("). The run did not finish, or this is not a run folder.</div>\n", f);
    return;
  }
  const char *status = scalar(summary_key(s, "status"));
  const int steady = flag(summary_key(s, "steady")), trend = flag(summary_key(s, "E_w_trend"));
  const int finished = status && !strcmp(status, "finished");
  if (finished && steady == 1) {
    fputs("<div class=\"ok\">The run finished and is steady: the warm-up lies in the first half, the batch "
          "means are uncorrelated and no trend is left.</div>\n",
          f);
    return;
  }
  fputs("<div class=\"warn\" role=\"alert\"><strong>", f);
  if (!finished) {
    fputs("The run did not finish: status ", f);
    text(f, status ? status : "unknown");
    fputs(".</strong> ", f);
  } else {
    fputs("The run is not steady.</strong> ", f);
  }
  if (steady == 0) fputs("Its statistics are not steady", f);
  else fputs("Its steadiness is unknown", f);
  if (trend == 1) fputs(" (E_w still drifts through the window)", f);
  fputs(": the standard errors understate the uncertainty; a longer run with a longer warm-up is the "
        "remedy (timeseries.csv, ew.png).</div>\n",
        f);
}

bm_error_code bm_report_run(const char *dir, bm_error *err) {
  char path[PATH_LEN], why[BM_MESSAGE_MAX] = "";
  doc s = {0}, c = {0};
  doc_load(&s, dir, "summary.json", why, sizeof why);
  char ignored[BM_MESSAGE_MAX];
  doc_load(&c, dir, "config.yaml", ignored, sizeof ignored);
  listing l;
  list_dir(dir, &l);
  snprintf(path, sizeof path, "%s/report.html", dir);
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (f) {
    const char *name = scalar(summary_key(&s, "case"));
    page_begin(f, "run", name ? name : dir);
    steadiness(f, &s, why);
    if (s.root) {
      settings(f, &s, &c);
      figures(f, &s);
    }
    pictures(f, &l, run_pictures);
    files(f, &l, 1);
    page_end(f);
  }
  list_free(&l);
  doc_free(&s);
  doc_free(&c);
  return f ? page_close(&w, err) : err->code;
}

/* ---- a study's page ---- */

/* The next field of CSV text at *p (quotes, "" for a quote), into out;
 * *row_end set when it ended its row. 0, or -1 at the end of the text. */
static int csv_field(const char **p, char *out, size_t size, int *row_end) {
  const char *s = *p;
  size_t k = 0;
  if (!*s) return -1;
  const int quoted = *s == '"';
  if (quoted) ++s;
  for (; *s; ++s) {
    if (quoted && *s == '"') {
      if (s[1] == '"') ++s;
      else {
        ++s;
        while (*s && *s != ',' && *s != '\n') ++s;
        break;
      }
    } else if (!quoted && (*s == ',' || *s == '\n')) {
      break;
    }
    if (k + 1 < size) out[k++] = *s;
  }
  if (k && out[k - 1] == '\r') --k;
  out[k] = '\0';
  *row_end = *s != ',';
  *p = *s ? s + 1 : s;
  return 0;
}

static char *read_text(const char *path) {
  FILE *in = fopen(path, "rb");
  if (!in) return NULL;
  fseek(in, 0, SEEK_END);
  const long n = ftell(in);
  fseek(in, 0, SEEK_SET);
  char *t = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (t) t[fread(t, 1, (size_t)n, in)] = '\0';
  fclose(in);
  return t;
}

/* A condition's cell: a link to its run page when there is one (a plain
 * folder name: no path, so the link stays in the study). */
static void condition_cell(FILE *f, const char *dir, const char *name) {
  char page[NAME_MAX_LEN + 16];
  /* a longer name is no folder of ours (and is not linked): cut, never overrun */
  snprintf(page, sizeof page, "%.*s/report.html", NAME_MAX_LEN, name);
  const int linkable = *name && !strchr(name, '/') && strcmp(name, ".") && strcmp(name, "..") &&
                       strlen(name) < NAME_MAX_LEN && file_exists(dir, page);
  if (linkable) {
    fputs("<a href=\"", f);
    url(f, page);
    fputs("\">", f);
  }
  text(f, name);
  if (linkable) fputs("</a>", f);
}

/* study.csv as a table, every cell as text; the condition column links. */
static void study_table(FILE *f, const char *dir) {
  char path[PATH_LEN], cell[1024];
  snprintf(path, sizeof path, "%s/study.csv", dir);
  char *csv = read_text(path);
  fputs("<h2>Conditions</h2>\n", f);
  if (!csv) {
    fputs("<div class=\"warn\" role=\"alert\">No study.csv in this folder yet.</div>\n", f);
    return;
  }
  fputs("<div class=\"wide\"><table>\n<tr>", f);
  const char *p = csv;
  int row = 0, col = 0, end = 0, cond_col = -1;
  while (!csv_field(&p, cell, sizeof cell, &end)) {
    if (row == 0 && !strcmp(cell, "condition")) cond_col = col;
    fputs(row == 0 ? "<th>" : col == cond_col ? "<th>" : "<td>", f);
    if (row > 0 && col == cond_col) condition_cell(f, dir, cell);
    else text(f, cell);
    fputs(row == 0 || col == cond_col ? "</th>" : "</td>", f);
    ++col;
    if (end) {
      fputs("</tr>\n", f);
      ++row;
      col = 0;
      if (*p) fputs("<tr>", f);
    }
  }
  if (!end) fputs("</tr>\n", f);
  fputs("</table></div>\n", f);
  free(csv);
}

/* The study's settings and a warning box when conditions are missing, did
 * not finish or are not steady (from study.json). */
static void study_settings(FILE *f, doc *s) {
  if (!s->root) return;
  fputs("<h2>Study</h2>\n<table>\n", f);
  row_text(f, "study file", scalar(node_at(s, "study")));
  row_text(f, "base case", scalar(node_at(s, "case")));
  yaml_node_t *sets = node_at(s, "set");
  row_begin(f, "overrides");
  for (int i = 0; i < bm_json_count(sets); ++i) {
    fputs(i ? ", <code>" : "<code>", f);
    text(f, scalar(bm_json_item(&s->j, sets, i)));
    fputs("</code>", f);
  }
  fputs("</td></tr>\n</table>\n", f);
  yaml_node_t *list = node_at(s, "conditions");
  int n = bm_json_count(list), done = 0, unsteady = 0;
  for (int i = 0; i < n; ++i) {
    yaml_node_t *c = bm_json_item(&s->j, list, i);
    const char *state = scalar(bm_json_get(&s->j, c, "state")), *status = scalar(bm_json_get(&s->j, c, "status"));
    if (state && !strcmp(state, "done") && status && !strcmp(status, "finished")) ++done;
    if (flag(bm_json_get(&s->j, c, "steady")) != 1) ++unsteady;
  }
  if (done < n || unsteady)
    fprintf(f, "<div class=\"warn\" role=\"alert\"><strong>%d of %d conditions finished; %d not steady.</strong> "
            "A condition that is not steady has standard errors that understate its uncertainty (its "
            "own page says more).</div>\n",
            done, n, unsteady);
  else
    fprintf(f, "<div class=\"ok\">All %d conditions finished and are steady.</div>\n", n);
}

bm_error_code bm_report_study(const char *dir, bm_error *err) {
  char path[PATH_LEN], why[BM_MESSAGE_MAX] = "";
  doc s = {0};
  doc_load(&s, dir, "study.json", why, sizeof why);
  listing l;
  list_dir(dir, &l);
  snprintf(path, sizeof path, "%s/report.html", dir);
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (f) {
    const char *name = scalar(node_at(&s, "study"));
    page_begin(f, "study", name ? name : dir);
    study_settings(f, &s);
    study_table(f, dir);
    pictures(f, &l, study_pictures);
    files(f, &l, 0);
    page_end(f);
  }
  list_free(&l);
  doc_free(&s);
  return f ? page_close(&w, err) : err->code;
}

bm_error_code bm_report_folder(const char *dir, bm_error *err) {
  if (!file_exists(dir, "study.csv") && !file_exists(dir, "study.json")) return bm_report_run(dir, err);
  listing l;
  list_dir(dir, &l);
  bm_error_code rc = BM_OK;
  for (int i = 0; i < l.n && !rc; ++i) {
    char sub[PATH_LEN];
    snprintf(sub, sizeof sub, "%s/%s", dir, l.names[i]);
    if (l.is_dir[i] && file_exists(sub, "summary.json")) rc = bm_report_run(sub, err);
  }
  list_free(&l);
  return rc ? rc : bm_report_study(dir, err);
}
