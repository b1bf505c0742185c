/* The study table: every condition's keys and figures from its folder
 * (summary.json, probe_*.csv), as study.csv and study.json, and the plots
 * against the agitator speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/plot.h"
#include "beadmill/report.h"
#include "beadmill/statistics.h"
#include "beadmill/study.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json.h"
#include "core/wholefile.h"

/* The figures of one condition (NaN where a folder has none). */
typedef struct row {
  bm_condition_state state;
  char status[32];
  int steady;
  double beads, dt, sim_time, warmup, measured, ew, ew_err, ew_rel, ew_normal;
  double share[BM_N_ABOVE];
  double power, power_err, torque, drag_power;
  double rate_bead, rate_wall; /* collisions per second: bead-bead, with any wall */
  double view_bottom, view_front; /* mean bead speed in the camera's plane along its line */
  double wall_time;
} row;

static double num(bm_json *j, yaml_node_t *map, const char *key) {
  double x = NAN;
  if (bm_json_get(j, map, key) && bm_json_num(j, map, key, &x, NULL)) x = NAN;
  return x;
}

/* The sample-weighted mean of view_speed_m_s in a probe file; NaN without. */
static double probe_mean(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return NAN;
  char line[1024];
  double sw = 0.0, s = 0.0;
  int header = 0;
  while (fgets(line, sizeof line, f)) {
    if (!header) { /* position_m,bead_samples,speed_m_s,view_speed_m_s,... */
      header = 1;
      continue;
    }
    double pos, n, speed, view;
    if (sscanf(line, "%lf,%lf,%lf,%lf", &pos, &n, &speed, &view) == 4 && n > 0 && isfinite(view)) {
      sw += n;
      s += n * view;
    }
  }
  fclose(f);
  return sw > 0.0 ? s / sw : NAN;
}

static void read_row(const bm_study_def *s, int k, row *r) {
  char path[BM_PATH_MAX + 300];
  double *all[] = {&r->beads, &r->dt, &r->sim_time, &r->warmup, &r->measured, &r->ew, &r->ew_err,
                   &r->ew_rel, &r->ew_normal, &r->power, &r->power_err, &r->torque, &r->drag_power,
                   &r->rate_bead, &r->rate_wall, &r->view_bottom, &r->view_front, &r->wall_time};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; ++i) *all[i] = NAN;
  for (int a = 0; a < BM_N_ABOVE; ++a) r->share[a] = NAN;
  r->steady = 0;
  r->state = bm_study_condition_state(s, k);
  snprintf(r->status, sizeof r->status, "%s", r->state == BM_CONDITION_NEW ? "not_started" : "partial");
  snprintf(path, sizeof path, "%s/%s/summary.json", s->out_dir, s->conditions[k].name);
  bm_json j;
  if (bm_json_load(&j, path, NULL)) return;
  yaml_node_t *m = bm_json_root(&j);
  bm_json_str(&j, m, "status", r->status, sizeof r->status, NULL);
  yaml_node_t *st = bm_json_get(&j, m, "steady");
  r->steady = st && st->type == YAML_SCALAR_NODE && !strcmp((const char *)st->data.scalar.value, "true");
  r->beads = num(&j, m, "beads");
  r->dt = num(&j, m, "dt_s");
  r->sim_time = num(&j, m, "simulated_time_s");
  r->warmup = num(&j, m, "warmup_s");
  r->measured = num(&j, m, "measured_s");
  r->ew = num(&j, m, "E_w_J_per_kg_s");
  r->ew_err = num(&j, m, "E_w_stderr_J_per_kg_s");
  r->ew_rel = num(&j, m, "E_w_rel_error");
  r->ew_normal = num(&j, m, "E_w_normal_J_per_kg_s");
  r->power = num(&j, m, "power_W");
  r->power_err = num(&j, m, "power_stderr_W");
  r->torque = num(&j, m, "torque_Nm");
  r->drag_power = num(&j, m, "drag_power_window_W");
  r->wall_time = num(&j, m, "wall_time_total_s"); /* the parts before a resume included */
  yaml_node_t *sh = bm_json_get(&j, m, "E_w_share_above_J");
  for (int a = 0; a < BM_N_ABOVE && sh; ++a) {
    char key[32];
    snprintf(key, sizeof key, "%g", bm_above_edge(a));
    r->share[a] = num(&j, sh, key);
  }
  yaml_node_t *rates = bm_json_get(&j, m, "collisions_per_s");
  if (rates) {
    r->rate_bead = num(&j, rates, "bead");
    r->rate_wall = 0.0;
    for (int kind = 1; kind < BM_N_EVENT_KINDS; ++kind) {
      const double v = num(&j, rates, bm_event_kind_name((bm_event_kind)kind));
      if (isfinite(v)) r->rate_wall += v;
    }
  }
  bm_json_free(&j);
  snprintf(path, sizeof path, "%s/%s/probe_bottom.csv", s->out_dir, s->conditions[k].name);
  r->view_bottom = probe_mean(path);
  snprintf(path, sizeof path, "%s/%s/probe_front.csv", s->out_dir, s->conditions[k].name);
  r->view_front = probe_mean(path);
}

static const char *state_name(bm_condition_state s) {
  return s == BM_CONDITION_DONE ? "done" : s == BM_CONDITION_PARTIAL ? "partial" : "new";
}

/* The columns after a condition's keys: name, then the figures. */
#define N_FIG 20
static const char *const fig_names[N_FIG] = {
    "beads", "dt_s", "simulated_time_s", "warmup_s", "measured_s", "E_w_J_per_kg_s",
    "E_w_stderr_J_per_kg_s", "E_w_rel_error", "E_w_normal_J_per_kg_s", "power_W", "power_stderr_W",
    "torque_Nm", "drag_power_W", "collisions_bead_per_s", "collisions_wall_per_s",
    "view_speed_bottom_m_s", "view_speed_front_m_s", "wall_time_s", "", ""};

static int figs(const row *r, double *v) {
  const double x[] = {r->beads, r->dt, r->sim_time, r->warmup, r->measured, r->ew, r->ew_err, r->ew_rel,
                      r->ew_normal, r->power, r->power_err, r->torque, r->drag_power, r->rate_bead,
                      r->rate_wall, r->view_bottom, r->view_front, r->wall_time};
  const int n = (int)(sizeof x / sizeof x[0]);
  memcpy(v, x, sizeof x);
  return n;
}

static void csv_num(FILE *f, double x) {
  if (isfinite(x)) fprintf(f, ",%.9g", x);
  else fputs(",", f);
}

static bm_error_code write_csv(const bm_study_def *s, const row *rows, bm_error *err) {
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/study.csv", s->out_dir);
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", err);
  if (!f) return BM_ERR_IO;
  /* a column per key that any condition sets (conditions listed one by one
   * may set different keys), in the order they first appear */
  const char **cols = malloc(sizeof *cols * (size_t)s->n_conditions * BM_STUDY_MAX_AXES);
  if (!cols) {
    bm_whole_close(&wf, 1, err); /* removes the temporary file */
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (study table)");
  }
  int nk = 0;
  for (int k = 0; k < s->n_conditions; ++k)
    for (int a = 0; a < s->conditions[k].n_keys; ++a) {
      const char *key = s->conditions[k].keys[a];
      int seen = 0;
      for (int q = 0; q < nk && !seen; ++q) seen = !strcmp(cols[q], key);
      if (!seen) cols[nk++] = key;
    }
  fputs("condition", f);
  for (int a = 0; a < nk; ++a) fprintf(f, ",%s", cols[a]);
  fputs(",state,status,steady", f);
  double v[N_FIG];
  const int nf = figs(&rows[0], v);
  for (int i = 0; i < nf; ++i) fprintf(f, ",%s", fig_names[i]);
  for (int a = 0; a < BM_N_ABOVE; ++a) fprintf(f, ",E_w_share_above_%gJ", bm_above_edge(a));
  fputs("\n", f);
  for (int k = 0; k < s->n_conditions; ++k) {
    const bm_study_condition *c = &s->conditions[k];
    bm_csv_text(f, c->name);
    for (int a = 0; a < nk; ++a) {
      const char *value = "";
      for (int q = 0; q < c->n_keys; ++q)
        if (!strcmp(c->keys[q], cols[a])) value = c->values[q];
      fputs(",", f);
      bm_csv_text(f, value);
    }
    fprintf(f, ",%s,%s,%s", state_name(rows[k].state), rows[k].status, rows[k].steady ? "true" : "false");
    figs(&rows[k], v);
    for (int i = 0; i < nf; ++i) csv_num(f, v[i]);
    for (int a = 0; a < BM_N_ABOVE; ++a) csv_num(f, rows[k].share[a]);
    fputs("\n", f);
  }
  free(cols);
  return bm_whole_close(&wf, ferror(f), err) ? BM_ERR_IO : BM_OK;
}

static bm_error_code write_json(const bm_study_def *s, const row *rows, bm_error *err) {
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/study.json", s->out_dir);
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", err);
  if (!f) return BM_ERR_IO;
  fputs("{\n  \"study\": ", f);
  bm_json_string(f, s->source);
  fputs(",\n  \"case\": ", f);
  bm_json_string(f, s->case_path);
  fputs(",\n  \"set\": [", f);
  for (int i = 0; i < s->n_sets; ++i) {
    fputs(i ? ", " : "", f);
    bm_json_string(f, s->sets[i]);
  }
  fputs("],\n  \"conditions\": [", f);
  double v[N_FIG];
  for (int k = 0; k < s->n_conditions; ++k) {
    const bm_study_condition *c = &s->conditions[k];
    fprintf(f, "%s\n    {\"condition\": ", k ? "," : "");
    bm_json_string(f, c->name);
    fputs(", \"keys\": {", f);
    for (int a = 0; a < c->n_keys; ++a) {
      fputs(a ? ", " : "", f);
      bm_json_string(f, c->keys[a]);
      fputs(": ", f);
      bm_json_string(f, c->values[a]);
    }
    fprintf(f, "}, \"state\": \"%s\", \"status\": ", state_name(rows[k].state));
    bm_json_string(f, rows[k].status);
    fprintf(f, ", \"steady\": %s", rows[k].steady ? "true" : "false");
    const int nf = figs(&rows[k], v);
    for (int i = 0; i < nf; ++i) {
      fprintf(f, ", \"%s\": ", fig_names[i]);
      bm_json_number(f, v[i], 9);
    }
    fputs(", \"E_w_share_above_J\": {", f);
    for (int a = 0; a < BM_N_ABOVE; ++a) {
      fprintf(f, "%s\"%g\": ", a ? ", " : "", bm_above_edge(a));
      bm_json_number(f, rows[k].share[a], 6);
    }
    fputs("}}", f);
  }
  fputs("\n  ]\n}\n", f);
  return bm_whole_close(&wf, ferror(f), err) ? BM_ERR_IO : BM_OK;
}

/* The axis that is the agitator's speed, and the one that groups the
 * curves (the bead size, else the first other axis); -1 when none. */
static void plot_axes(const bm_study_def *s, int *speed, int *group) {
  *speed = *group = -1;
  const bm_study_condition *c = &s->conditions[0];
  for (int a = 0; a < c->n_keys; ++a)
    if (!strcmp(c->keys[a], "agitator.speed_rpm")) *speed = a;
  for (int a = 0; a < c->n_keys; ++a)
    if (a != *speed && !strcmp(c->keys[a], "beads.diameter_mm")) *group = a;
  for (int a = 0; a < c->n_keys && *group < 0; ++a)
    if (a != *speed) *group = a;
}

/* One figure of every condition against the speed, a curve per group value. */
static bm_error_code plot_vs_speed(const bm_study_def *s, const row *rows, int speed, int group,
                                   const char *file, const char *title, const char *y_label,
                                   double (*pick)(const row *, double *err), bm_error *err) {
  const int n = s->n_conditions;
  double *x = malloc(sizeof(double) * 3 * (size_t)n);
  bm_series *series = malloc(sizeof *series * (size_t)n);
  char(*names)[96] = malloc(sizeof *names * (size_t)n);
  int *idx = malloc(sizeof(int) * (size_t)n);
  if (!x || !series || !names || !idx) {
    free(x), free(series), free(names), free(idx);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (study plots)");
  }
  double *y = x + n, *ye = x + 2 * n;
  int ns = 0, used = 0;
  for (int k = 0; k < n; ++k) {
    const char *g = group >= 0 ? s->conditions[k].values[group] : "";
    int seen = 0;
    for (int q = 0; q < k && !seen; ++q) seen = group < 0 || !strcmp(s->conditions[q].values[group], g);
    if (seen) continue;
    /* this group's conditions, by speed */
    int m = 0;
    for (int q = k; q < n; ++q)
      if (group < 0 || !strcmp(s->conditions[q].values[group], g)) idx[m++] = q;
    for (int i = 1; i < m; ++i)
      for (int j = i; j > 0 && atof(s->conditions[idx[j]].values[speed]) < atof(s->conditions[idx[j - 1]].values[speed]); --j) {
        const int t = idx[j];
        idx[j] = idx[j - 1];
        idx[j - 1] = t;
      }
    for (int i = 0; i < m; ++i) {
      x[used + i] = atof(s->conditions[idx[i]].values[speed]);
      y[used + i] = pick(&rows[idx[i]], &ye[used + i]);
    }
    if (group >= 0) snprintf(names[ns], sizeof names[ns], "%s = %s", s->conditions[k].keys[group], g);
    else names[ns][0] = '\0';
    series[ns] = (bm_series){.name = names[ns], .n = m, .x = x + used, .y = y + used, .y_err = ye + used,
                             .style = BM_PLOT_LINE};
    used += m;
    ns++;
  }
  char path[BM_PATH_MAX + 64];
  snprintf(path, sizeof path, "%s/%s", s->out_dir, file);
  bm_plot_def pd = {.title = title, .x_label = "agitator speed, rpm", .y_label = y_label};
  int finite = 0;
  for (int i = 0; i < used; ++i) finite |= isfinite(y[i]);
  bm_error_code rc = finite ? bm_plot_lines(path, &pd, series, ns, err) : BM_OK;
  free(x), free(series), free(names), free(idx);
  return rc;
}

/* A probe file's profile: position (mm) and view speed of the bins with beads. */
static int probe_profile(const char *path, double *x, double *y, int max) {
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char line[1024];
  int n = 0, header = 0;
  while (n < max && fgets(line, sizeof line, f)) {
    if (!header++) continue; /* position_m,bead_samples,speed_m_s,view_speed_m_s,... */
    double pos, cnt, speed, view;
    if (sscanf(line, "%lf,%lf,%lf,%lf", &pos, &cnt, &speed, &view) == 4) {
      x[n] = 1e3 * pos;
      y[n] = cnt > 0 ? view : NAN;
      n++;
    }
  }
  fclose(f);
  return n;
}

/* The seed's Fig. 4: the bead speed along the chamber wall's bottom line, a
 * curve per agitator speed, a picture per value of the grouping axis
 * (profiles_bottom_<value>.png; one picture without one). */
static bm_error_code plot_profiles(const bm_study_def *s, int speed, int group, bm_error *err) {
  enum { MAXB = 512 };
  const int n = s->n_conditions;
  double *x = malloc(sizeof(double) * 2 * MAXB * (size_t)n);
  bm_series *series = malloc(sizeof *series * (size_t)n);
  char(*names)[64] = malloc(sizeof *names * (size_t)n);
  if (!x || !series || !names) {
    free(x), free(series), free(names);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (study plots)");
  }
  bm_error_code rc = BM_OK;
  for (int k = 0; k < n && !rc; ++k) {
    const char *g = group >= 0 ? s->conditions[k].values[group] : "";
    int seen = 0;
    for (int q = 0; q < k && !seen; ++q) seen = group < 0 || !strcmp(s->conditions[q].values[group], g);
    if (seen) continue;
    int ns = 0;
    for (int q = k; q < n; ++q) {
      if (group >= 0 && strcmp(s->conditions[q].values[group], g)) continue;
      char path[BM_PATH_MAX + 300];
      snprintf(path, sizeof path, "%s/%s/probe_bottom.csv", s->out_dir, s->conditions[q].name);
      double *px = x + (size_t)2 * MAXB * ns, *py = px + MAXB;
      const int m = probe_profile(path, px, py, MAXB);
      if (m < 1) continue;
      snprintf(names[ns], sizeof names[ns], "%s rpm", s->conditions[q].values[speed]);
      series[ns] = (bm_series){.name = names[ns], .n = m, .x = px, .y = py, .style = BM_PLOT_LINE};
      ns++;
    }
    if (!ns) continue;
    char file[BM_PATH_MAX + 400], title[200];
    if (group >= 0) {
      snprintf(file, sizeof file, "%s/profiles_bottom_%s.png", s->out_dir, g);
      snprintf(title, sizeof title, "bead speed along the bottom line (seed Fig. 4), %s = %s",
               s->conditions[k].keys[group], g);
    } else {
      snprintf(file, sizeof file, "%s/profiles_bottom.png", s->out_dir);
      snprintf(title, sizeof title, "bead speed along the bottom line (seed Fig. 4)");
    }
    const bm_plot_def pd = {.title = title, .x_label = "distance from the front lid, mm",
                            .y_label = "bead speed in the camera's plane, m/s"};
    rc = bm_plot_lines(file, &pd, series, ns, err);
  }
  free(x), free(series), free(names);
  return rc;
}

static double pick_ew(const row *r, double *e) { *e = r->ew_err; return r->ew; }
static double pick_power(const row *r, double *e) { *e = r->power_err; return r->power; }
static double pick_rate(const row *r, double *e) { *e = NAN; return r->rate_bead + r->rate_wall; }
static double pick_bottom(const row *r, double *e) { *e = NAN; return r->view_bottom; }

bm_error_code bm_study_write_table(const bm_study_def *s, int plots, bm_error *err) {
  if (s->n_conditions < 1) return BM_OK;
  row *rows = calloc((size_t)s->n_conditions, sizeof *rows);
  if (!rows) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (study table)");
  for (int k = 0; k < s->n_conditions; ++k) read_row(s, k, &rows[k]);
  bm_error_code rc = write_csv(s, rows, err);
  if (!rc) rc = write_json(s, rows, err);
  int speed, group;
  plot_axes(s, &speed, &group);
  if (!rc && plots && speed >= 0) {
    rc = plot_vs_speed(s, rows, speed, group, "ew_speed.png", "specific impact energy E_w (seed Fig. 8)",
                       "E_w, J/(kg s)", pick_ew, err);
    if (!rc) rc = plot_vs_speed(s, rows, speed, group, "power_speed.png", "agitator power against the beads",
                                "power, W", pick_power, err);
    if (!rc) rc = plot_vs_speed(s, rows, speed, group, "collisions_speed.png", "collision frequency",
                                "collisions per s", pick_rate, err);
    if (!rc) rc = plot_vs_speed(s, rows, speed, group, "view_speed_speed.png",
                                "mean bead speed at the chamber wall's bottom line (seed Fig. 4)",
                                "bead speed in the camera's plane, m/s", pick_bottom, err);
    if (!rc) rc = plot_profiles(s, speed, group, err);
  }
  if (!rc) rc = bm_report_study(s->out_dir, err); /* after the table and plots it shows */
  free(rows);
  return rc;
}

int bm_study_folder_runs(const char *dir, char ***dirs, int *n, bm_error *err) {
  *dirs = NULL;
  *n = 0;
  char path[BM_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/study.json", dir);
  FILE *probe = fopen(path, "r");
  if (!probe) return 0;
  fclose(probe);
  bm_json j;
  if (bm_json_load(&j, path, err)) return -1;
  yaml_node_t *list = bm_json_get(&j, bm_json_root(&j), "conditions");
  const int m = bm_json_count(list);
  if (!list || m < 1) {
    bm_json_free(&j);
    bm_error_set(err, BM_ERR_DATA, "%s: no conditions", path);
    return -1;
  }
  /* one block: the pointers, then the paths */
  const size_t each = strlen(dir) + 1 + 256;
  char **out = malloc((size_t)m * (sizeof(char *) + each));
  if (!out) {
    bm_json_free(&j);
    bm_error_set(err, BM_ERR_MEMORY, "out of memory");
    return -1;
  }
  char *text = (char *)(out + m);
  for (int i = 0; i < m; ++i) {
    yaml_node_t *c = bm_json_item(&j, list, i);
    char name[256] = "", state[32] = "";
    if (bm_json_str(&j, c, "condition", name, sizeof name, err) || bm_json_str(&j, c, "state", state, sizeof state, err)) {
      free(out);
      bm_json_free(&j);
      return -1;
    }
    if (strcmp(state, "done")) continue;
    out[*n] = text + (size_t)*n * each;
    snprintf(out[*n], each, "%s/%s", dir, name);
    (*n)++;
  }
  bm_json_free(&j);
  *dirs = out;
  return 0;
}
