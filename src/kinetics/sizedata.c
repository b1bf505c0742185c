/* Size data: the CSV of particle sizes vs grinding time (format in kinetics.h). */
#define _POSIX_C_SOURCE 200809L /* getline */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/kinetics.h"
#include "core/error.h"

#define MAX_FIELDS 64

enum { COL_CONDITION, COL_SPEED, COL_DIAMETER, COL_TIME, COL_QUANTILE };

typedef struct column {
  int role;      /* COL_* */
  int q;         /* quantile index for COL_QUANTILE */
  double scale;  /* to s, m or um */
  char name[64];
} column;

typedef struct reader {
  const char *path;
  int line;
  bm_error *err;
} reader;

/* Split a CSV line into fields in place; double quotes may wrap a field ("" is
 * a quote). Returns the field count, or -1 for more than MAX_FIELDS or an
 * unclosed quote. */
static int split(char *s, char **f) {
  int n = 0;
  char *p = s;
  for (;;) {
    if (n == MAX_FIELDS) return -1;
    while (*p == ' ' || *p == '\t') ++p;
    char *out = p;
    f[n++] = out;
    if (*p == '"') {
      ++p;
      for (;;) {
        if (!*p) return -1;
        if (*p == '"' && p[1] == '"') { *out++ = '"'; p += 2; continue; }
        if (*p == '"') { ++p; break; }
        *out++ = *p++;
      }
      while (*p == ' ' || *p == '\t') ++p;
      if (*p && *p != ',') return -1;
    } else {
      while (*p && *p != ',') *out++ = *p++;
      while (out > f[n - 1] && (out[-1] == ' ' || out[-1] == '\t')) --out;
    }
    char sep = *p;
    *out = '\0';
    if (sep != ',') return n;
    ++p;
  }
}

static int header_error(reader *R, int col, const char *name, const char *what) {
  return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: column %d (%s): %s", R->path, R->line, col,
                      name, what);
}

/* "NAME_UNIT" with UNIT one of units[]; the scale of the unit, or 0 when the
 * name is NAME but the unit is not known (or missing), -1 when it is not NAME. */
static double unit_of(const char *field, const char *stem, const char *const *units,
                      const double *scales, int n) {
  size_t ls = strlen(stem);
  if (strncmp(field, stem, ls)) return -1;
  if (field[ls] == '\0') return 0;
  if (field[ls] != '_') return -1;
  for (int i = 0; i < n; ++i)
    if (!strcmp(field + ls + 1, units[i])) return scales[i];
  return 0;
}

static const char *const t_units[] = {"s", "min", "h"};
static const double t_scales[] = {1.0, 60.0, 3600.0};

double bm_time_unit_s(const char *unit) {
  for (int k = 0; k < 3; ++k)
    if (!strcmp(unit, t_units[k])) return t_scales[k];
  return 0;
}

/* Names go into JSON files, which must be UTF-8. */
static int valid_utf8(const unsigned char *s) {
  while (*s) {
    int n = *s < 0x80 ? 0 : (*s & 0xE0) == 0xC0 ? 1 : (*s & 0xF0) == 0xE0 ? 2 : (*s & 0xF8) == 0xF0 ? 3 : -1;
    if (n < 0 || (n == 1 && *s < 0xC2)) return 0;
    ++s;
    for (int k = 0; k < n; ++k, ++s)
      if ((*s & 0xC0) != 0x80) return 0;
  }
  return 1;
}

static int parse_header(reader *R, char **f, int nf, column *cols, bm_size_data *d) {
  static const char *const l_units[] = {"mm", "um", "m"};
  static const double l_scales[] = {1e-3, 1e-6, 1.0};
  static const char *const d_units[] = {"um", "nm", "mm"};
  static const double d_scales[] = {1.0, 1e-3, 1e3};
  static const char *const r_units[] = {"rpm"};
  static const double r_scales[] = {1.0};
  int seen[4] = {0, 0, 0, 0};
  char msg[256];
  for (int i = 0; i < nf; ++i) {
    column *c = &cols[i];
    snprintf(c->name, sizeof c->name, "%s", f[i]);
    const char *s = f[i];
    double sc;
    if (!strcmp(s, "condition")) {
      c->role = COL_CONDITION;
      c->scale = 1;
      d->condition_column = i + 1;
    } else if ((sc = unit_of(s, "speed", r_units, r_scales, 1)) >= 0) {
      if (sc == 0) return header_error(R, i + 1, s, "unknown unit; write speed_rpm");
      c->role = COL_SPEED;
      c->scale = sc;
    } else if ((sc = unit_of(s, "bead_diameter", l_units, l_scales, 3)) >= 0) {
      if (sc == 0)
        return header_error(R, i + 1, s,
                            "unknown unit; write bead_diameter_mm, bead_diameter_um or bead_diameter_m");
      c->role = COL_DIAMETER;
      c->scale = sc;
    } else if ((sc = unit_of(s, "time", t_units, t_scales, 3)) >= 0) {
      if (sc == 0) return header_error(R, i + 1, s, "unknown unit; write time_s, time_min or time_h");
      c->role = COL_TIME;
      c->scale = sc;
      for (int k = 0; k < 3; ++k)
        if (sc == t_scales[k]) snprintf(d->time_unit, sizeof d->time_unit, "%s", t_units[k]);
      d->time_scale_s = sc;
    } else if (s[0] == 'D' && isdigit((unsigned char)s[1])) {
      char *end;
      long pct = strtol(s + 1, &end, 10);
      if (pct < 1 || pct > 99 || end - (s + 1) > 2)
        return header_error(R, i + 1, s, "a size quantile is D1 .. D99 (percent passing)");
      if (*end != '_' && *end != '\0')
        return header_error(R, i + 1, s, "not a size quantile: write D1_um .. D99_um (or _nm, _mm)");
      char stem[8];
      snprintf(stem, sizeof stem, "D%ld", pct);
      sc = unit_of(s, stem, d_units, d_scales, 3);
      if (sc <= 0) {
        snprintf(msg, sizeof msg, "unknown unit; write %s_um, %s_nm or %s_mm", stem, stem, stem);
        return header_error(R, i + 1, s, msg);
      }
      for (int q = 0; q < d->n_quantiles; ++q)
        if (d->quantile_pct[q] == pct) return header_error(R, i + 1, s, "this quantile appears twice");
      if (d->n_quantiles == BM_KIN_MAX_QUANTILES) {
        snprintf(msg, sizeof msg, "more than %d size quantiles", BM_KIN_MAX_QUANTILES);
        return header_error(R, i + 1, s, msg);
      }
      c->role = COL_QUANTILE;
      c->q = d->n_quantiles;
      c->scale = sc;
      d->quantile_pct[c->q] = (int)pct;
      snprintf(d->quantile_name[c->q], sizeof d->quantile_name[c->q], "%s", stem);
      d->quantile_column[c->q] = i + 1;
      snprintf(d->quantile_header[c->q], sizeof d->quantile_header[c->q], "%s", s);
      ++d->n_quantiles;
      continue;
    } else {
      return header_error(R, i + 1, s,
                          "unknown column; the columns are condition, speed_rpm, bead_diameter_mm, "
                          "time_s|time_min|time_h and size quantiles such as D50_um");
    }
    if (seen[c->role]) return header_error(R, i + 1, s, "this column appears twice");
    seen[c->role] = 1;
  }
  static const char *const need[] = {"condition", "speed_rpm", "bead_diameter_mm",
                                     "time_s, time_min or time_h"};
  for (int r = 0; r < 4; ++r)
    if (!seen[r])
      return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: missing column %s (the header has %d columns)",
                          R->path, R->line, need[r], nf);
  if (d->n_quantiles == 0)
    return bm_error_set(R->err, BM_ERR_DATA,
                        "%s:%d: missing size columns: at least one quantile such as D50_um",
                        R->path, R->line);
  return BM_OK;
}

static int number(reader *R, int col, const column *c, const char *s, double *x) {
  errno = 0;
  char *end;
  double v = strtod(s, &end);
  if (!*s || *end || errno == ERANGE || !isfinite(v))
    return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: column %d (%s): '%s' is not a number",
                        R->path, R->line, col, c->name, s);
  if (!isfinite(v * c->scale))
    return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: column %d (%s): '%s' is out of range",
                        R->path, R->line, col, c->name, s);
  *x = v * c->scale;
  return BM_OK;
}

static bm_size_condition *condition_for(bm_size_data *d, const char *name, int *cap) {
  for (int i = 0; i < d->n_conditions; ++i)
    if (!strcmp(d->conditions[i].name, name)) return &d->conditions[i];
  if (d->n_conditions == *cap) {
    int nc = *cap ? 2 * *cap : 8;
    bm_size_condition *p = realloc(d->conditions, sizeof *p * (size_t)nc);
    if (!p) return NULL;
    d->conditions = p;
    *cap = nc;
  }
  bm_size_condition *c = &d->conditions[d->n_conditions++];
  memset(c, 0, sizeof *c);
  snprintf(c->name, sizeof c->name, "%s", name);
  c->i0 = -1;
  return c;
}

static int add_point(bm_size_condition *c, const bm_size_point *p) {
  if ((c->n & (c->n - 1)) == 0) { /* grow at powers of two */
    int nc = c->n ? 2 * c->n : 4;
    bm_size_point *q = realloc(c->points, sizeof *q * (size_t)nc);
    if (!q) return -1;
    c->points = q;
  }
  c->points[c->n++] = *p;
  return 0;
}

void bm_size_data_free(bm_size_data *d) {
  if (!d) return;
  for (int i = 0; i < d->n_conditions; ++i) free(d->conditions[i].points);
  free(d->conditions);
  d->conditions = NULL;
  d->n_conditions = 0;
}

static int parse_row(reader *R, char **f, int nf, const column *cols, int ncols,
                     bm_size_data *d, int *cap) {
  if (nf != ncols)
    return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: %d field%s, the header has %d columns",
                        R->path, R->line, nf, nf == 1 ? "" : "s", ncols);
  bm_size_point p;
  memset(&p, 0, sizeof p);
  p.line = R->line;
  const char *name = NULL;
  int name_col = 0, speed_col = 0, diam_col = 0;
  double speed = 0, diam = 0;
  for (int i = 0; i < nf; ++i) {
    const column *c = &cols[i];
    double x = 0;
    if (c->role == COL_CONDITION) {
      if (!f[i][0])
        return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: column %d (condition): empty name",
                            R->path, R->line, i + 1);
      if (strlen(f[i]) >= BM_KIN_NAME_MAX)
        return bm_error_set(R->err, BM_ERR_DATA,
                            "%s:%d: column %d (condition): name longer than %d characters",
                            R->path, R->line, i + 1, BM_KIN_NAME_MAX - 1);
      if (!valid_utf8((const unsigned char *)f[i]))
        return bm_error_set(R->err, BM_ERR_DATA,
                            "%s:%d: column %d (condition): the name is not UTF-8 text (save the "
                            "file as UTF-8)", R->path, R->line, i + 1);
      name = f[i];
      name_col = i + 1;
      continue;
    }
    int rc = number(R, i + 1, c, f[i], &x);
    if (rc) return rc;
    const char *bad = NULL;
    switch (c->role) {
      case COL_SPEED: speed = x; speed_col = i + 1; if (!(x > 0)) bad = "the speed must be > 0"; break;
      case COL_DIAMETER: diam = x; diam_col = i + 1; if (!(x > 0)) bad = "the bead diameter must be > 0"; break;
      case COL_TIME: p.t_s = x; if (x < 0) bad = "negative grinding time"; break;
      default: p.d_um[c->q] = x; if (!(x > 0)) bad = "a size must be > 0"; break;
    }
    if (bad)
      return bm_error_set(R->err, BM_ERR_DATA, "%s:%d: column %d (%s): %s (%s)", R->path,
                          R->line, i + 1, c->name, bad, f[i]);
  }
  /* Finer quantiles cannot be coarser: catches swapped columns. */
  for (int a = 0; a < d->n_quantiles; ++a)
    for (int b = 0; b < d->n_quantiles; ++b)
      if (d->quantile_pct[a] < d->quantile_pct[b] && p.d_um[a] > p.d_um[b])
        return bm_error_set(R->err, BM_ERR_DATA,
                            "%s:%d: column %d (%s): %g um is above %s = %g um; a finer quantile "
                            "cannot be larger",
                            R->path, R->line, d->quantile_column[a], d->quantile_header[a],
                            p.d_um[a], d->quantile_name[b], p.d_um[b]);
  bm_size_condition *c = condition_for(d, name, cap);
  if (!c) return bm_error_set(R->err, BM_ERR_MEMORY, "%s: out of memory", R->path);
  if (c->n == 0) {
    c->speed_rpm = speed;
    c->bead_diameter_m = diam;
  } else if (speed != c->speed_rpm) {
    return bm_error_set(R->err, BM_ERR_DATA,
                        "%s:%d: column %d (%s): condition '%s' has speed %g rpm here but %g rpm "
                        "on line %d",
                        R->path, R->line, speed_col, cols[speed_col - 1].name, name, speed,
                        c->speed_rpm, c->points[0].line);
  } else if (diam != c->bead_diameter_m) {
    return bm_error_set(R->err, BM_ERR_DATA,
                        "%s:%d: column %d (%s): condition '%s' has bead diameter %g mm here but "
                        "%g mm on line %d",
                        R->path, R->line, diam_col, cols[diam_col - 1].name, name, diam * 1e3,
                        c->bead_diameter_m * 1e3, c->points[0].line);
  }
  if (p.t_s == 0) {
    if (c->i0 >= 0)
      return bm_error_set(R->err, BM_ERR_DATA,
                          "%s:%d: column %d (condition): condition '%s' has a second t = 0 row "
                          "(the first is on line %d); D_0 must be one measurement",
                          R->path, R->line, name_col, name, c->points[c->i0].line);
    c->i0 = c->n;
  }
  if (add_point(c, &p)) return bm_error_set(R->err, BM_ERR_MEMORY, "%s: out of memory", R->path);
  return BM_OK;
}

bm_error_code bm_size_data_read(const char *path, bm_size_data *d, bm_error *err) {
  memset(d, 0, sizeof *d);
  snprintf(d->path, sizeof d->path, "%s", path);
  FILE *f = fopen(path, "r");
  if (!f) return bm_error_set(err, BM_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
  reader R = {path, 0, err};
  column cols[MAX_FIELDS];
  int ncols = 0, cap = 0, rc = BM_OK, header_line = 0;
  char *buf = NULL;
  size_t bufn = 0;
  ssize_t len;
  char *fields[MAX_FIELDS];
  while (rc == BM_OK && (len = getline(&buf, &bufn, f)) >= 0) {
    ++R.line;
    while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) buf[--len] = '\0';
    char *s = buf;
    if (R.line == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
      s += 3; /* a spreadsheet's byte-order mark */
    char *t = s;
    while (*t == ' ' || *t == '\t') ++t;
    if (!*t || *t == '#') continue;
    int nf = split(s, fields);
    if (nf < 0) {
      rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: more than %d fields, or an unclosed quote",
                        path, R.line, MAX_FIELDS);
      break;
    }
    if (!ncols) {
      header_line = R.line;
      rc = parse_header(&R, fields, nf, cols, d);
      ncols = nf;
      continue;
    }
    rc = parse_row(&R, fields, nf, cols, ncols, d, &cap);
  }
  free(buf);
  if (rc == BM_OK && ferror(f)) rc = bm_error_set(err, BM_ERR_IO, "%s: read error", path);
  fclose(f);
  if (rc == BM_OK && !ncols)
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: no header line (condition,speed_rpm,...)", path,
                      R.line > 0 ? R.line : 1);
  if (rc == BM_OK && d->n_conditions == 0)
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: no data rows after the header", path, header_line);
  for (int i = 0; rc == BM_OK && i < d->n_conditions; ++i) {
    const bm_size_condition *c = &d->conditions[i];
    int later = 0;
    for (int k = 0; k < c->n; ++k) later += c->points[k].t_s > 0;
    if (c->i0 < 0)
      rc = bm_error_set(err, BM_ERR_DATA,
                        "%s:%d: column %d (condition): condition '%s' has no t = 0 row, so no D_0",
                        path, c->points[0].line, d->condition_column, c->name);
    else if (later < 2)
      rc = bm_error_set(err, BM_ERR_DATA,
                        "%s:%d: column %d (condition): condition '%s' has %s; K_p and its "
                        "standard error need t = 0 and at least two later times",
                        path, c->points[0].line, d->condition_column, c->name,
                        c->n == 1 ? "one point only" : "one time after t = 0 only");
  }
  if (rc) bm_size_data_free(d);
  return rc;
}
