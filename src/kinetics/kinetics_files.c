/* Grinding kinetics files: fits.csv/json, model.json, and a run folder's E_w. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/case.h"
#include "beadmill/kinetics.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json.h"
#include "core/wholefile.h"

/* 2: units in the keys' names (K_p_per_s025, E_w_J_per_kg_s), Dl_given true/false */
#define FITS_FORMAT "beadmill fits 2"
#define MODEL_FORMAT "beadmill model 2"

static void key_num(FILE *f, const char *key, double x) {
  fprintf(f, "\"%s\": ", key);
  bm_json_number(f, x, 17);
}

/* "time_unit", "time_unit_s" and the "quantiles" list: the part fits.json and
 * model.json share (the caller has written ",\n  " before it). */
static void units_and_quantiles_json(FILE *f, const char *time_unit, double scale, int Q,
                                     const int *pct, char names[][8]) {
  fputs("\"time_unit\": ", f);
  bm_json_string(f, time_unit);
  fputs(",\n  ", f);
  key_num(f, "time_unit_s", scale);
  fputs(",\n  \"quantiles\": [", f);
  for (int q = 0; q < Q; ++q) {
    fprintf(f, "%s{\"name\": ", q ? ", " : "");
    bm_json_string(f, names[q]);
    fprintf(f, ", \"percent\": %d}", pct[q]);
  }
  fputs("],\n", f);
}

/* {"D10": x, "D50": y, ...} */
static void per_quantile_json(FILE *f, int Q, char names[][8], const double *values) {
  fputc('{', f);
  for (int q = 0; q < Q; ++q) {
    fprintf(f, "%s", q ? ", " : "");
    key_num(f, names[q], values[q]);
  }
  fputc('}', f);
}

bm_error_code bm_kp_table_write_csv(const char *path, const bm_kp_table *t, bm_error *err) {
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  /* one header row, then data: the model and the data's path are in fits.json */
  fputs("condition,speed_rpm,bead_diameter_mm,quantile,D0_um,Dl_um,Dl_given,K_p_per_s025,"
        "K_p_stderr_per_s025,K_p_per_unit025,R2,points\n", f);
  double per_unit = pow(t->time_scale_s, 0.25); /* K in the data's time unit */
  for (int c = 0; c < t->n_conditions; ++c) {
    const bm_kp_condition *kc = &t->conditions[c];
    for (int q = 0; q < t->n_quantiles; ++q) {
      const bm_kp_fit *k = &kc->fit[q];
      bm_csv_text(f, kc->name);
      fprintf(f, ",%.10g,%.10g,%s,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,%d\n",
              kc->speed_rpm, kc->bead_diameter_m * 1e3, t->quantile_name[q], kc->d0_um[q],
              t->dl_um[q], t->dl_given[q], k->k, k->k_stderr, k->k * per_unit, k->r2, k->n);
    }
  }
  return bm_whole_close(&w, ferror(f), err);
}

bm_error_code bm_kp_table_write_json(const char *path, const bm_kp_table *t, bm_error *err) {
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  fprintf(f, "{\n  \"format\": \"%s\",\n  \"beadmill_version\": ", FITS_FORMAT);
  bm_json_string(f, bm_version());
  fputs(",\n  \"model\": \"(D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25), t in s, K_p in s^-0.25\",\n"
        "  \"data\": ", f);
  bm_json_string(f, t->data_path);
  fputs(",\n  ", f);
  units_and_quantiles_json(f, t->time_unit, t->time_scale_s, t->n_quantiles, t->quantile_pct,
                           (char(*)[8])t->quantile_name);
  fputs("  \"Dl_um\": ", f);
  per_quantile_json(f, t->n_quantiles, (char(*)[8])t->quantile_name, t->dl_um);
  fputs(",\n  \"Dl_given\": {", f);
  for (int q = 0; q < t->n_quantiles; ++q)
    fprintf(f, "%s\"%s\": %s", q ? ", " : "", t->quantile_name[q], t->dl_given[q] ? "true" : "false");
  fputs("},\n  \"conditions\": [", f);
  for (int c = 0; c < t->n_conditions; ++c) {
    const bm_kp_condition *kc = &t->conditions[c];
    fprintf(f, "%s\n    {\"name\": ", c ? "," : "");
    bm_json_string(f, kc->name);
    fputs(", ", f);
    key_num(f, "speed_rpm", kc->speed_rpm);
    fputs(", ", f);
    key_num(f, "bead_diameter_mm", kc->bead_diameter_m * 1e3);
    fputs(",\n     \"fits\": {", f);
    for (int q = 0; q < t->n_quantiles; ++q) {
      const bm_kp_fit *k = &kc->fit[q];
      fprintf(f, "%s\n       \"%s\": {", q ? "," : "", t->quantile_name[q]);
      key_num(f, "D0_um", kc->d0_um[q]);
      fputs(", ", f);
      key_num(f, "K_p_per_s025", k->k);
      fputs(", ", f);
      key_num(f, "K_p_stderr_per_s025", k->k_stderr);
      fputs(", ", f);
      key_num(f, "R2", k->r2);
      fputs(", ", f);
      key_num(f, "rss_um2", k->rss);
      fprintf(f, ", \"points\": %d}", k->n);
    }
    fputs("}}", f);
  }
  fputs("\n  ]\n}\n", f);
  return bm_whole_close(&w, ferror(f), err);
}

static bm_error_code check_format(bm_json *j, const char *want, bm_error *err) {
  char fmt[64];
  yaml_node_t *root = bm_json_root(j);
  if (!root || root->type != YAML_MAPPING_NODE)
    return bm_error_set(err, BM_ERR_DATA, "%s:1: not a JSON object", j->path);
  if (bm_json_str(j, root, "format", fmt, sizeof fmt, err)) return BM_ERR_DATA;
  if (strcmp(fmt, want))
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: format: '%s', expected '%s'", j->path,
                        bm_json_line(bm_json_get(j, root, "format")), fmt, want);
  return BM_OK;
}

static bm_error_code read_quantiles(bm_json *j, int *Q, int *pct, char names[][8], bm_error *err) {
  yaml_node_t *root = bm_json_root(j), *qs = bm_json_get(j, root, "quantiles");
  int n = bm_json_count(qs);
  if (n < 1 || n > BM_KIN_MAX_QUANTILES)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: quantiles: expected a list of 1 to %d",
                        j->path, bm_json_line(qs ? qs : root), BM_KIN_MAX_QUANTILES);
  for (int q = 0; q < n; ++q) {
    yaml_node_t *it = bm_json_item(j, qs, q);
    if (bm_json_str(j, it, "name", names[q], 8, err) || bm_json_int(j, it, "percent", &pct[q], err))
      return BM_ERR_DATA;
  }
  *Q = n;
  return BM_OK;
}

static bm_error_code read_time_unit(bm_json *j, char *unit, double *scale, bm_error *err) {
  yaml_node_t *root = bm_json_root(j);
  if (bm_json_str(j, root, "time_unit", unit, 4, err) ||
      bm_json_num(j, root, "time_unit_s", scale, err))
    return BM_ERR_DATA;
  if (bm_time_unit_s(unit) == 0 || bm_time_unit_s(unit) != *scale)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: time_unit: '%s' with time_unit_s %g; expected "
                        "s (1), min (60) or h (3600)", j->path,
                        bm_json_line(bm_json_get(j, root, "time_unit")), unit, *scale);
  return BM_OK;
}

/* A mapping of quantile name -> number. */
static bm_error_code per_quantile(bm_json *j, yaml_node_t *map, const char *key, int Q,
                                  char names[][8], double *out, bm_error *err) {
  yaml_node_t *m = bm_json_get(j, map, key);
  if (!m || m->type != YAML_MAPPING_NODE)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: missing (a mapping by quantile)", j->path,
                        bm_json_line(m ? m : map), key);
  for (int q = 0; q < Q; ++q)
    if (bm_json_num(j, m, names[q], &out[q], err)) return BM_ERR_DATA;
  return BM_OK;
}

bm_error_code bm_kp_table_read(const char *path, bm_kp_table *t, bm_error *err) {
  memset(t, 0, sizeof *t);
  bm_json j;
  int rc = bm_json_load(&j, path, err);
  if (rc) return rc;
  yaml_node_t *root = bm_json_root(&j);
  rc = check_format(&j, FITS_FORMAT, err);
  if (!rc) rc = bm_json_str(&j, root, "data", t->data_path, sizeof t->data_path, err);
  if (!rc) rc = read_time_unit(&j, t->time_unit, &t->time_scale_s, err);
  if (!rc) rc = read_quantiles(&j, &t->n_quantiles, t->quantile_pct, t->quantile_name, err);
  int Q = t->n_quantiles;
  if (!rc) rc = per_quantile(&j, root, "Dl_um", Q, t->quantile_name, t->dl_um, err);
  yaml_node_t *given = rc ? NULL : bm_json_get(&j, root, "Dl_given");
  if (!rc && (!given || given->type != YAML_MAPPING_NODE))
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: Dl_given: missing (a mapping by quantile)", path,
                      bm_json_line(given ? given : root));
  for (int q = 0; !rc && q < Q; ++q) rc = bm_json_bool(&j, given, t->quantile_name[q], &t->dl_given[q], err);
  yaml_node_t *cs = rc ? NULL : bm_json_get(&j, root, "conditions");
  int n = bm_json_count(cs);
  if (!rc && n < 1)
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: conditions: expected a non-empty list", path,
                      bm_json_line(cs ? cs : root));
  if (!rc && !(t->conditions = calloc((size_t)(n > 0 ? n : 1), sizeof *t->conditions)))
    rc = bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  if (!rc) t->n_conditions = n;
  for (int c = 0; !rc && c < n; ++c) {
    bm_kp_condition *kc = &t->conditions[c];
    yaml_node_t *it = bm_json_item(&j, cs, c);
    double dmm = 0;
    rc = bm_json_str(&j, it, "name", kc->name, sizeof kc->name, err);
    if (!rc) rc = bm_json_num(&j, it, "speed_rpm", &kc->speed_rpm, err);
    if (!rc) rc = bm_json_num(&j, it, "bead_diameter_mm", &dmm, err);
    kc->bead_diameter_m = dmm * 1e-3;
    yaml_node_t *fits = rc ? NULL : bm_json_get(&j, it, "fits");
    for (int q = 0; !rc && q < Q; ++q) {
      yaml_node_t *fq = bm_json_get(&j, fits, t->quantile_name[q]);
      if (!fq) {
        rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: fits.%s: missing", path,
                          bm_json_line(fits ? fits : it), t->quantile_name[q]);
        break;
      }
      bm_kp_fit *k = &kc->fit[q];
      rc = bm_json_num(&j, fq, "D0_um", &kc->d0_um[q], err);
      if (!rc) rc = bm_json_num(&j, fq, "K_p_per_s025", &k->k, err);
      if (!rc) rc = bm_json_num(&j, fq, "K_p_stderr_per_s025", &k->k_stderr, err);
      if (!rc) rc = bm_json_num(&j, fq, "R2", &k->r2, err);
      if (!rc) rc = bm_json_num(&j, fq, "rss_um2", &k->rss, err);
      if (!rc) rc = bm_json_int(&j, fq, "points", &k->n, err);
      if (!rc && !(k->k > 0 && isfinite(k->k) && kc->d0_um[q] > t->dl_um[q] && t->dl_um[q] > 0 &&
                   isfinite(kc->d0_um[q])))
        rc = bm_error_set(err, BM_ERR_DATA,
                          "%s:%d: fits.%s: K_p %g, D0_um %g with D_l %g um: expected K_p > 0 and "
                          "D_0 > D_l > 0", path, bm_json_line(fq), t->quantile_name[q], k->k,
                          kc->d0_um[q], t->dl_um[q]);
    }
  }
  bm_json_free(&j);
  if (rc) bm_kp_table_free(t);
  return rc;
}

/* ------------------------------------------------------------ run folders */

bm_error_code bm_kp_run_read(const char *dir, bm_energy_kind energy, bm_kp_run *r, bm_error *err) {
  memset(r, 0, sizeof *r);
  snprintf(r->dir, sizeof r->dir, "%s", dir);
  char path[4200];
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  bm_error e;
  bm_case *c = bm_case_load(path, NULL, 0, &e);
  if (!c)
    return bm_error_set(err, e.code == BM_ERR_IO ? BM_ERR_IO : BM_ERR_DATA, "%s", e.message);
  const bm_sim_def *d = bm_case_sim_def(c);
  r->speed_rpm = d->mill.speed_rpm;
  r->bead_diameter_m = d->fill.diameter_m;
  int mixture = d->fill.n_sizes > 0, has_mill = d->mill.enabled;
  bm_case_free(c);
  if (!has_mill)
    return bm_error_set(err, BM_ERR_DATA, "%s: chamber.enabled: false; not a mill run", path);
  if (mixture)
    return bm_error_set(err, BM_ERR_DATA,
                        "%s: beads.sizes: a size mixture has no one bead diameter to match a "
                        "condition by",
                        path);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  bm_json j;
  int rc = bm_json_load(&j, path, err);
  if (rc) return rc;
  yaml_node_t *root = bm_json_root(&j);
  const char *key = energy == BM_ENERGY_NORMAL ? "E_w_normal_J_per_kg_s" : "E_w_J_per_kg_s";
  const char *key_se = energy == BM_ENERGY_NORMAL ? "E_w_normal_stderr_J_per_kg_s" : "E_w_stderr_J_per_kg_s";
  rc = bm_json_str(&j, root, "status", r->status, sizeof r->status, err);
  if (!rc) rc = bm_json_num(&j, root, key, &r->e_w, err);
  if (!rc) rc = bm_json_num(&j, root, key_se, &r->e_w_stderr, err);
  if (!rc && !(r->e_w > 0))
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: %g; no measured window (a run shorter than "
                      "its statistics.warmup_s?)", path,
                      bm_json_line(bm_json_get(&j, root, key)), key, r->e_w);
  r->e_w_first_half = r->e_w_second_half = NAN;
  if (!rc && energy == BM_ENERGY_TOTAL) {
    /* The halves are a check only; an older summary may lack them. */
    if (bm_json_get(&j, root, "E_w_first_half_J_per_kg_s")) bm_json_num(&j, root, "E_w_first_half_J_per_kg_s", &r->e_w_first_half, NULL);
    if (bm_json_get(&j, root, "E_w_second_half_J_per_kg_s")) bm_json_num(&j, root, "E_w_second_half_J_per_kg_s", &r->e_w_second_half, NULL);
  }
  bm_json_free(&j);
  return rc;
}

/* ------------------------------------------------------------ model.json */

static void relation_json(FILE *f, const char *name, const bm_relation *r) {
  fprintf(f, "\"%s\": {", name);
  key_num(f, "a", r->a);
  fputs(", ", f);
  key_num(f, "b", r->b);
  fputs(", \"cov\": [", f);
  for (int i = 0; i < 3; ++i) {
    if (i) fputs(", ", f);
    bm_json_number(f, r->cov[i], 17);
  }
  fputs("], ", f);
  key_num(f, "R2", r->r2);
  fputs(", ", f);
  key_num(f, "R2_fit", r->r2_fit);
  fprintf(f, ", \"points\": %d}", r->n);
}

bm_error_code bm_kp_model_write_json(const char *path, const bm_kp_model *m, bm_error *err) {
  bm_whole_file w;
  FILE *f = bm_whole_open(&w, path, "w", err);
  if (!f) return BM_ERR_IO;
  fprintf(f, "{\n  \"format\": \"%s\",\n  \"beadmill_version\": ", MODEL_FORMAT);
  bm_json_string(f, bm_version());
  fputs(",\n  \"relations\": \"linear: K_p = a + b E_w; power: K_p = a E_w^b; cov of (a, b) "
        "or (ln a, b); K_p in s^-0.25, E_w in J/(kg s)\",\n  \"fits\": ", f);
  bm_json_string(f, m->fits_path);
  fprintf(f, ",\n  \"energy\": \"%s\",\n  ",
          m->energy == BM_ENERGY_NORMAL ? "E_w_normal_J_per_kg_s" : "E_w_J_per_kg_s");
  units_and_quantiles_json(f, m->time_unit, m->time_scale_s, m->n_quantiles, m->quantile_pct,
                           (char(*)[8])m->quantile_name);
  fputs("  \"by_quantile\": {", f);
  for (int q = 0; q < m->n_quantiles; ++q) {
    fprintf(f, "%s\n    \"%s\": {", q ? "," : "", m->quantile_name[q]);
    key_num(f, "D0_um", m->d0_um[q]);
    fputs(", ", f);
    key_num(f, "Dl_um", m->dl_um[q]);
    fprintf(f, ", \"chosen\": \"%s\",\n      ", bm_relation_name(m->chosen[q]));
    relation_json(f, "linear", &m->linear[q]);
    fputs(",\n      ", f);
    relation_json(f, "power", &m->power[q]);
    fputs("}", f);
  }
  fputs("\n  },\n  \"points\": [", f);
  for (int i = 0; i < m->n_points; ++i) {
    const bm_kp_point *p = &m->points[i];
    fprintf(f, "%s\n    {\"condition\": ", i ? "," : "");
    bm_json_string(f, p->condition);
    fputs(", \"run\": ", f);
    bm_json_string(f, p->run);
    fputs(", ", f);
    key_num(f, "speed_rpm", p->speed_rpm);
    fputs(", ", f);
    key_num(f, "bead_diameter_mm", p->bead_diameter_m * 1e3);
    fputs(", ", f);
    key_num(f, "E_w_J_per_kg_s", p->e_w);
    fputs(", ", f);
    key_num(f, "E_w_stderr_J_per_kg_s", p->e_w_stderr);
    fputs(",\n     \"K_p_per_s025\": ", f);
    per_quantile_json(f, m->n_quantiles, (char(*)[8])m->quantile_name, p->k);
    fputs(", \"K_p_stderr_per_s025\": ", f);
    per_quantile_json(f, m->n_quantiles, (char(*)[8])m->quantile_name, p->k_stderr);
    fputs("}", f);
  }
  fputs("\n  ]\n}\n", f);
  return bm_whole_close(&w, ferror(f), err);
}

static bm_error_code read_relation(bm_json *j, yaml_node_t *map, const char *key,
                                   bm_relation_kind kind, bm_relation *r, bm_error *err) {
  memset(r, 0, sizeof *r);
  r->kind = kind;
  yaml_node_t *n = bm_json_get(j, map, key);
  if (!n || n->type != YAML_MAPPING_NODE)
    return bm_error_set(err, BM_ERR_DATA, "%s:%d: %s: missing", j->path, bm_json_line(map), key);
  int rc = bm_json_num(j, n, "a", &r->a, err);
  if (!rc) rc = bm_json_num(j, n, "b", &r->b, err);
  if (!rc) rc = bm_json_num(j, n, "R2", &r->r2, err);
  if (!rc) rc = bm_json_num(j, n, "R2_fit", &r->r2_fit, err);
  if (!rc) rc = bm_json_int(j, n, "points", &r->n, err);
  yaml_node_t *cov = rc ? NULL : bm_json_get(j, n, "cov");
  if (!rc && bm_json_count(cov) != 3)
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: %s.cov: expected 3 numbers", j->path,
                      bm_json_line(cov ? cov : n), key);
  char what[64];
  snprintf(what, sizeof what, "%s.cov", key);
  for (int i = 0; !rc && i < 3; ++i) rc = bm_json_node_num(j, bm_json_item(j, cov, i), what, &r->cov[i], err);
  return rc;
}

bm_error_code bm_kp_model_read(const char *path, bm_kp_model *m, bm_error *err) {
  memset(m, 0, sizeof *m);
  bm_json j;
  int rc = bm_json_load(&j, path, err);
  if (rc) return rc;
  yaml_node_t *root = bm_json_root(&j);
  char energy[64] = "";
  rc = check_format(&j, MODEL_FORMAT, err);
  if (!rc) rc = bm_json_str(&j, root, "fits", m->fits_path, sizeof m->fits_path, err);
  if (!rc) rc = bm_json_str(&j, root, "energy", energy, sizeof energy, err);
  if (!rc) {
    if (!strcmp(energy, "E_w_J_per_kg_s")) m->energy = BM_ENERGY_TOTAL;
    else if (!strcmp(energy, "E_w_normal_J_per_kg_s")) m->energy = BM_ENERGY_NORMAL;
    else rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: energy: unknown '%s'", path,
                           bm_json_line(bm_json_get(&j, root, "energy")), energy);
  }
  if (!rc) rc = read_time_unit(&j, m->time_unit, &m->time_scale_s, err);
  if (!rc) rc = read_quantiles(&j, &m->n_quantiles, m->quantile_pct, m->quantile_name, err);
  yaml_node_t *bq = rc ? NULL : bm_json_get(&j, root, "by_quantile");
  for (int q = 0; !rc && q < m->n_quantiles; ++q) {
    yaml_node_t *n = bm_json_get(&j, bq, m->quantile_name[q]);
    if (!n) {
      rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: by_quantile.%s: missing", path,
                        bm_json_line(bq ? bq : root), m->quantile_name[q]);
      break;
    }
    char chosen[16];
    rc = bm_json_num(&j, n, "D0_um", &m->d0_um[q], err);
    if (!rc) rc = bm_json_num(&j, n, "Dl_um", &m->dl_um[q], err);
    if (!rc) rc = bm_json_str(&j, n, "chosen", chosen, sizeof chosen, err);
    if (!rc) rc = read_relation(&j, n, "linear", BM_RELATION_LINEAR, &m->linear[q], err);
    if (!rc) rc = read_relation(&j, n, "power", BM_RELATION_POWER, &m->power[q], err);
    if (!rc && !(m->d0_um[q] > m->dl_um[q] && m->dl_um[q] > 0 && isfinite(m->d0_um[q])))
      rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: by_quantile.%s: D0_um %g, Dl_um %g: expected "
                        "D_0 > D_l > 0", path, bm_json_line(n), m->quantile_name[q], m->d0_um[q],
                        m->dl_um[q]);
    if (!rc) {
      if (!strcmp(chosen, "linear")) m->chosen[q] = BM_RELATION_LINEAR;
      else if (!strcmp(chosen, "power")) m->chosen[q] = BM_RELATION_POWER;
      else rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: chosen: '%s', expected linear or power",
                             path, bm_json_line(bm_json_get(&j, n, "chosen")), chosen);
    }
    const bm_relation *c = m->chosen[q] == BM_RELATION_POWER ? &m->power[q] : &m->linear[q];
    if (!rc && !(isfinite(c->a) && isfinite(c->b)))
      rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: by_quantile.%s.%s: the chosen relation has no "
                        "finite parameters", path, bm_json_line(n), m->quantile_name[q], chosen);
  }
  yaml_node_t *ps = rc ? NULL : bm_json_get(&j, root, "points");
  int n = bm_json_count(ps);
  if (!rc && !(m->points = calloc((size_t)(n > 0 ? n : 1), sizeof *m->points)))
    rc = bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  if (!rc) m->n_points = n;
  if (!rc && n < 3)
    rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: points: %d; a model rests on at least 3", path,
                      bm_json_line(ps ? ps : root), n);
  for (int i = 0; !rc && i < n; ++i) {
    bm_kp_point *p = &m->points[i];
    yaml_node_t *it = bm_json_item(&j, ps, i);
    double dmm = 0;
    rc = bm_json_str(&j, it, "condition", p->condition, sizeof p->condition, err);
    if (!rc) rc = bm_json_str(&j, it, "run", p->run, sizeof p->run, err);
    if (!rc) rc = bm_json_num(&j, it, "speed_rpm", &p->speed_rpm, err);
    if (!rc) rc = bm_json_num(&j, it, "bead_diameter_mm", &dmm, err);
    if (!rc) rc = bm_json_num(&j, it, "E_w_J_per_kg_s", &p->e_w, err);
    if (!rc) rc = bm_json_num(&j, it, "E_w_stderr_J_per_kg_s", &p->e_w_stderr, err);
    if (!rc) rc = per_quantile(&j, it, "K_p_per_s025", m->n_quantiles, m->quantile_name, p->k, err);
    if (!rc)
      rc = per_quantile(&j, it, "K_p_stderr_per_s025", m->n_quantiles, m->quantile_name, p->k_stderr, err);
    p->bead_diameter_m = dmm * 1e-3;
  }
  bm_json_free(&j);
  if (rc) bm_kp_model_free(m);
  return rc;
}
