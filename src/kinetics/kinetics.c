/* Grinding kinetics arithmetic: the fit of Eq. 8, relations K_p(E_w), sizes. */
#include "beadmill/kinetics.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

double bm_kp_normalised(double k, double t_s) { return exp(-k * pow(t_s, 0.25)); }

double bm_kp_size(double d0_um, double dl_um, double k, double t_s) {
  return dl_um + (d0_um - dl_um) * bm_kp_normalised(k, t_s);
}

static double rss_at(int n, const double *x, const double *y, double k) {
  double s = 0;
  for (int i = 0; i < n; ++i) {
    double r = y[i] - exp(-k * x[i]);
    s += r * r;
  }
  return s;
}

bm_error_code bm_kp_fit_normalised(int n, const double *t_s, const double *y, bm_kp_fit *fit,
                                   bm_error *err) {
  memset(fit, 0, sizeof *fit);
  fit->k = fit->k_stderr = fit->r2 = NAN;
  if (n < 0 || (n > 0 && (!t_s || !y)))
    return bm_error_set(err, BM_ERR_ARGUMENT, "K_p fit: bad arguments");
  double *x = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
  if (!x) return bm_error_set(err, BM_ERR_MEMORY, "K_p fit: out of memory");
  double *yy = x + (n > 0 ? n : 1);
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (!isfinite(t_s[i]) || t_s[i] < 0 || !isfinite(y[i])) {
      free(x);
      return bm_error_set(err, BM_ERR_ARGUMENT,
                          "K_p fit: point %d: time %g s, normalised size %g", i + 1, t_s[i], y[i]);
    }
    if (t_s[i] == 0) continue;
    x[m] = pow(t_s[i], 0.25);
    yy[m] = y[i];
    ++m;
  }
  fit->n = m;
  if (m < 2) {
    free(x);
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "K_p fit: %d point%s after t = 0; K_p and its standard error need two",
                        m, m == 1 ? "" : "s");
  }
  /* Start: ln y = -K x through the origin, over the points with y > 0. */
  double sxl = 0, sxx = 0;
  for (int i = 0; i < m; ++i)
    if (yy[i] > 0) {
      sxl += x[i] * log(yy[i]);
      sxx += x[i] * x[i];
    }
  if (!(sxx > 0)) {
    free(x);
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "K_p fit: every normalised size after t = 0 is 0 or below (every size at "
                        "D_l), so K_p has no finite value");
  }
  double k = -sxl / sxx;
  double rss = rss_at(m, x, yy, k);
  /* Gauss-Newton with step halving: one parameter, so each step is exact
   * arithmetic on sums. */
  for (int it = 0; it < 200; ++it) {
    double sjr = 0, sjj = 0;
    for (int i = 0; i < m; ++i) {
      double f = exp(-k * x[i]);
      double j = -x[i] * f;
      sjr += j * (yy[i] - f);
      sjj += j * j;
    }
    if (!(sjj > 0)) break;
    double step = sjr / sjj;
    double k_new = k + step, rss_new = rss_at(m, x, yy, k_new);
    int halvings = 0;
    while (rss_new > rss && halvings < 60) {
      step *= 0.5;
      k_new = k + step;
      rss_new = rss_at(m, x, yy, k_new);
      ++halvings;
    }
    if (rss_new > rss) break;
    int done = fabs(step) <= 1e-15 * fmax(1.0, fabs(k));
    k = k_new;
    rss = rss_new;
    if (done) break;
  }
  double sjj = 0, mean = 0, sst = 0;
  for (int i = 0; i < m; ++i) {
    double j = -x[i] * exp(-k * x[i]);
    sjj += j * j;
    mean += yy[i];
  }
  mean /= m;
  for (int i = 0; i < m; ++i) sst += (yy[i] - mean) * (yy[i] - mean);
  free(x);
  fit->k = k;
  fit->rss = rss;
  fit->k_stderr = sjj > 0 ? sqrt(rss / (m - 1) / sjj) : NAN;
  fit->r2 = sst > 0 ? 1.0 - rss / sst : NAN;
  return BM_OK;
}

/* ------------------------------------------------------------ relations */

const char *bm_relation_name(bm_relation_kind kind) {
  return kind == BM_RELATION_POWER ? "power" : "linear";
}

bm_error_code bm_relation_fit(bm_relation_kind kind, int n, const double *x, const double *y,
                              bm_relation *rel, bm_error *err) {
  memset(rel, 0, sizeof *rel);
  rel->kind = kind;
  rel->a = rel->b = rel->r2 = rel->r2_fit = NAN;
  rel->n = n;
  const char *name = bm_relation_name(kind);
  if (kind != BM_RELATION_LINEAR && kind != BM_RELATION_POWER)
    return bm_error_set(err, BM_ERR_ARGUMENT, "relation: unknown kind %d", (int)kind);
  if (n < 3)
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "%s relation: %d point%s; a fit with an uncertainty needs at least 3",
                        name, n, n == 1 ? "" : "s");
  double *u = malloc(sizeof(double) * 2 * (size_t)n);
  if (!u) return bm_error_set(err, BM_ERR_MEMORY, "%s relation: out of memory", name);
  double *v = u + n;
  for (int i = 0; i < n; ++i) {
    if (!isfinite(x[i]) || !isfinite(y[i])) {
      free(u);
      return bm_error_set(err, BM_ERR_ARGUMENT, "%s relation: point %d is not finite (%g, %g)",
                          name, i + 1, x[i], y[i]);
    }
    if (kind == BM_RELATION_POWER && !(x[i] > 0 && y[i] > 0)) {
      free(u);
      return bm_error_set(err, BM_ERR_ARGUMENT,
                          "power relation: point %d (%g, %g): a power law needs x > 0 and y > 0",
                          i + 1, x[i], y[i]);
    }
    u[i] = kind == BM_RELATION_POWER ? log(x[i]) : x[i];
    v[i] = kind == BM_RELATION_POWER ? log(y[i]) : y[i];
  }
  double mu = 0, mv = 0;
  for (int i = 0; i < n; ++i) {
    mu += u[i];
    mv += v[i];
  }
  mu /= n;
  mv /= n;
  double suu = 0, suv = 0, svv = 0;
  for (int i = 0; i < n; ++i) {
    suu += (u[i] - mu) * (u[i] - mu);
    suv += (u[i] - mu) * (v[i] - mv);
    svv += (v[i] - mv) * (v[i] - mv);
  }
  if (!(suu > 0)) {
    free(u);
    return bm_error_set(err, BM_ERR_ARGUMENT, "%s relation: every x is the same (%g)", name, x[0]);
  }
  double b = suv / suu, p0 = mv - b * mu, rss = 0;
  for (int i = 0; i < n; ++i) {
    double r = v[i] - (p0 + b * u[i]);
    rss += r * r;
  }
  double s2 = rss / (n - 2);
  rel->cov[0] = s2 * (1.0 / n + mu * mu / suu);
  rel->cov[1] = -s2 * mu / suu;
  rel->cov[2] = s2 / suu;
  rel->a = kind == BM_RELATION_POWER ? exp(p0) : p0;
  rel->b = b;
  rel->r2_fit = svv > 0 ? 1.0 - rss / svv : NAN;
  double my = 0, sst = 0, rss_y = 0;
  for (int i = 0; i < n; ++i) my += y[i];
  my /= n;
  for (int i = 0; i < n; ++i) {
    double r = y[i] - bm_relation_eval(rel, x[i]);
    rss_y += r * r;
    sst += (y[i] - my) * (y[i] - my);
  }
  rel->r2 = sst > 0 ? 1.0 - rss_y / sst : NAN;
  free(u);
  return BM_OK;
}

double bm_relation_eval(const bm_relation *rel, double x) {
  if (rel->kind == BM_RELATION_POWER) return x > 0 ? rel->a * pow(x, rel->b) : NAN;
  return rel->a + rel->b * x;
}

/* Variance of the regression's own variable (y, or ln y for power) at x. */
static double fit_variance(const bm_relation *rel, double x, double x_stderr) {
  double u = rel->kind == BM_RELATION_POWER ? log(x) : x;
  double var = rel->cov[0] + 2.0 * u * rel->cov[1] + u * u * rel->cov[2];
  if (x_stderr > 0) {
    double du = rel->kind == BM_RELATION_POWER ? x_stderr / x : x_stderr;
    var += rel->b * rel->b * du * du;
  }
  return var > 0 ? var : 0;
}

double bm_relation_stderr(const bm_relation *rel, double x, double x_stderr) {
  double var = fit_variance(rel, x, x_stderr);
  if (rel->kind == BM_RELATION_POWER) return bm_relation_eval(rel, x) * sqrt(var);
  return sqrt(var);
}

void bm_relation_band(const bm_relation *rel, double x, double x_stderr, double *lo,
                      double *hi) {
  double y = bm_relation_eval(rel, x), s = sqrt(fit_variance(rel, x, x_stderr));
  if (rel->kind == BM_RELATION_POWER) {
    *lo = y * exp(-s);
    *hi = y * exp(s);
  } else {
    *lo = y - s;
    *hi = y + s;
  }
}

/* ------------------------------------------------------------ data sets */

void bm_kp_table_free(bm_kp_table *t) {
  if (!t) return;
  free(t->conditions);
  t->conditions = NULL;
  t->n_conditions = 0;
}

bm_error_code bm_kp_fit_data(const bm_size_data *d, const double *dl_um, bm_kp_table *t,
                             bm_error *err) {
  memset(t, 0, sizeof *t);
  snprintf(t->data_path, sizeof t->data_path, "%s", d->path);
  t->n_quantiles = d->n_quantiles;
  memcpy(t->quantile_pct, d->quantile_pct, sizeof t->quantile_pct);
  memcpy(t->quantile_name, d->quantile_name, sizeof t->quantile_name);
  memcpy(t->time_unit, d->time_unit, sizeof t->time_unit);
  t->time_scale_s = d->time_scale_s;
  int Q = d->n_quantiles;
  for (int q = 0; q < Q; ++q) {
    double g = dl_um ? dl_um[q] : NAN;
    if (isfinite(g)) {
      t->dl_um[q] = g;
      t->dl_given[q] = 1;
      continue;
    }
    double lo = INFINITY;
    for (int c = 0; c < d->n_conditions; ++c)
      for (int i = 0; i < d->conditions[c].n; ++i)
        lo = fmin(lo, d->conditions[c].points[i].d_um[q]);
    t->dl_um[q] = lo;
  }
  t->conditions = calloc((size_t)(d->n_conditions > 0 ? d->n_conditions : 1), sizeof *t->conditions);
  if (!t->conditions) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", d->path);
  t->n_conditions = d->n_conditions;
  int most = 0;
  for (int c = 0; c < d->n_conditions; ++c)
    if (d->conditions[c].n > most) most = d->conditions[c].n;
  double *ts = malloc(sizeof(double) * 2 * (size_t)(most > 0 ? most : 1));
  if (!ts) {
    bm_kp_table_free(t);
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", d->path);
  }
  double *ys = ts + (most > 0 ? most : 1);
  int rc = BM_OK;
  for (int c = 0; c < d->n_conditions && rc == BM_OK; ++c) {
    const bm_size_condition *sc = &d->conditions[c];
    bm_kp_condition *kc = &t->conditions[c];
    snprintf(kc->name, sizeof kc->name, "%s", sc->name);
    kc->speed_rpm = sc->speed_rpm;
    kc->bead_diameter_m = sc->bead_diameter_m;
    for (int q = 0; q < Q && rc == BM_OK; ++q) {
      double d0 = sc->points[sc->i0].d_um[q], dl = t->dl_um[q];
      kc->d0_um[q] = d0;
      const char *how = t->dl_given[q] ? "the given" : "the finest";
      if (!(d0 > dl)) {
        rc = bm_error_set(err, BM_ERR_DATA,
                          "%s:%d: column %d (%s): D_0 = %g um of condition '%s' is not above %s "
                          "D_l = %g um, so the normalised size is undefined",
                          d->path, sc->points[sc->i0].line, d->quantile_column[q],
                          d->quantile_header[q], d0, sc->name, how, dl);
        break;
      }
      for (int i = 0; i < sc->n; ++i) {
        const bm_size_point *p = &sc->points[i];
        if (t->dl_given[q] && !(p->d_um[q] > dl)) {
          rc = bm_error_set(err, BM_ERR_DATA,
                            "%s:%d: column %d (%s): %g um is at or below the given D_l = %g um "
                            "(Eq. 8 approaches D_l and never reaches it)",
                            d->path, p->line, d->quantile_column[q], d->quantile_header[q],
                            p->d_um[q], dl);
          break;
        }
        ts[i] = p->t_s;
        ys[i] = (p->d_um[q] - dl) / (d0 - dl);
      }
      if (rc) break;
      bm_error e;
      if (bm_kp_fit_normalised(sc->n, ts, ys, &kc->fit[q], &e))
        rc = bm_error_set(err, BM_ERR_DATA, "%s:%d: column %d (%s): condition '%s': %s", d->path,
                          sc->points[0].line, d->quantile_column[q], d->quantile_header[q],
                          sc->name, e.message);
      else if (!(kc->fit[q].k > 0))
        rc = bm_error_set(err, BM_ERR_DATA,
                          "%s:%d: column %d (%s): condition '%s': K_p = %g; its sizes do not fall "
                          "with grinding time, which Eq. 8 needs",
                          d->path, sc->points[0].line, d->quantile_column[q],
                          d->quantile_header[q], sc->name, kc->fit[q].k);
    }
  }
  free(ts);
  if (rc) bm_kp_table_free(t);
  return rc;
}

/* ------------------------------------------------------------ the model */

int bm_kp_matches(const bm_kp_condition *c, const bm_kp_run *r) {
  return fabs(c->speed_rpm - r->speed_rpm) <= 0.5 &&
         fabs(c->bead_diameter_m - r->bead_diameter_m) <= 0.01 * c->bead_diameter_m;
}

void bm_kp_model_free(bm_kp_model *m) {
  if (!m) return;
  free(m->points);
  m->points = NULL;
  m->n_points = 0;
}

bm_error_code bm_kp_model_fit(const bm_kp_table *t, int n_runs, const bm_kp_run *runs, int choose,
                              bm_kp_model *m, int *unmatched, bm_error *err) {
  memset(m, 0, sizeof *m); /* fits_path: the caller's to set */
  m->n_quantiles = t->n_quantiles;
  memcpy(m->quantile_pct, t->quantile_pct, sizeof m->quantile_pct);
  memcpy(m->quantile_name, t->quantile_name, sizeof m->quantile_name);
  memcpy(m->time_unit, t->time_unit, sizeof m->time_unit);
  m->time_scale_s = t->time_scale_s;
  memcpy(m->dl_um, t->dl_um, sizeof m->dl_um);
  int Q = t->n_quantiles;
  for (int q = 0; q < Q; ++q) {
    double s = 0;
    for (int c = 0; c < t->n_conditions; ++c) s += t->conditions[c].d0_um[q];
    m->d0_um[q] = t->n_conditions ? s / t->n_conditions : NAN;
  }
  m->points = calloc((size_t)(t->n_conditions > 0 ? t->n_conditions : 1), sizeof *m->points);
  if (!m->points) return bm_error_set(err, BM_ERR_MEMORY, "model: out of memory");
  for (int c = 0; c < t->n_conditions; ++c) {
    const bm_kp_condition *kc = &t->conditions[c];
    int found = -1;
    for (int r = 0; r < n_runs; ++r) {
      if (!bm_kp_matches(kc, &runs[r])) continue;
      if (found >= 0) {
        bm_kp_model_free(m);
        return bm_error_set(err, BM_ERR_DATA,
                            "condition '%s' (%g rpm, %g mm) matches two runs, %s and %s; give "
                            "one run per condition",
                            kc->name, kc->speed_rpm, kc->bead_diameter_m * 1e3, runs[found].dir,
                            runs[r].dir);
      }
      found = r;
    }
    if (unmatched) unmatched[c] = found < 0;
    if (found < 0) continue;
    bm_kp_point *p = &m->points[m->n_points++];
    snprintf(p->condition, sizeof p->condition, "%s", kc->name);
    snprintf(p->run, sizeof p->run, "%s", runs[found].dir);
    p->speed_rpm = kc->speed_rpm;
    p->bead_diameter_m = kc->bead_diameter_m;
    p->e_w = runs[found].e_w;
    p->e_w_stderr = runs[found].e_w_stderr;
    for (int q = 0; q < Q; ++q) {
      p->k[q] = kc->fit[q].k;
      p->k_stderr[q] = kc->fit[q].k_stderr;
    }
  }
  if (m->n_points < 3) {
    int n = m->n_points;
    bm_kp_model_free(m);
    return bm_error_set(err, BM_ERR_DATA,
                        "%d condition%s of %d matched a run (same speed within 0.5 rpm and bead "
                        "diameter within 1 %%); a correlation needs at least 3",
                        n, n == 1 ? "" : "s", t->n_conditions);
  }
  double *x = malloc(sizeof(double) * 2 * (size_t)m->n_points);
  if (!x) {
    bm_kp_model_free(m);
    return bm_error_set(err, BM_ERR_MEMORY, "model: out of memory");
  }
  double *y = x + m->n_points;
  int rc = BM_OK;
  for (int q = 0; q < Q && rc == BM_OK; ++q) {
    for (int i = 0; i < m->n_points; ++i) {
      x[i] = m->points[i].e_w;
      y[i] = m->points[i].k[q];
    }
    bm_error e;
    if (bm_relation_fit(BM_RELATION_LINEAR, m->n_points, x, y, &m->linear[q], &e)) {
      rc = bm_error_set(err, BM_ERR_DATA, "%s: %s", m->quantile_name[q], e.message);
      break;
    }
    int power_ok = bm_relation_fit(BM_RELATION_POWER, m->n_points, x, y, &m->power[q], &e) == BM_OK;
    if (choose == BM_RELATION_POWER && !power_ok) {
      rc = bm_error_set(err, BM_ERR_DATA, "%s: %s", m->quantile_name[q], e.message);
      break;
    }
    if (choose == BM_RELATION_LINEAR || choose == BM_RELATION_POWER)
      m->chosen[q] = (bm_relation_kind)choose;
    else
      m->chosen[q] = power_ok && m->power[q].r2 > m->linear[q].r2 ? BM_RELATION_POWER
                                                                  : BM_RELATION_LINEAR;
  }
  free(x);
  if (rc) bm_kp_model_free(m);
  return rc;
}
