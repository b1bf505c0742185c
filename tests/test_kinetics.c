#define _POSIX_C_SOURCE 200809L /* mkdtemp, lstat, opendir */
/* Grinding kinetics (include/beadmill/kinetics.h) against what it promises:
 * - Eq. 8, (D_t - D_l)/(D_0 - D_l) = exp(-K_p t^0.25), fitted to noise-free
 *   data gives K_p back, directly and through a size-data CSV file;
 * - with normal noise on the normalised size, over many seeds, the stated
 *   standard error of K_p is the true scatter, the t-interval covers K_p 95 %
 *   of the time, and the fit is unbiased;
 * - the relations K_p(E_w), linear and power, are exact on exact data, their
 *   stated standard errors are the true scatter, and eval / stderr / band are
 *   the delta-method formulas;
 * - a model built from size data whose K_p = a + b E_w predicts that data,
 *   also after a round trip through model.json (and fits.json);
 * - bad size data are rejected naming the file, line and column;
 * - a run folder's config.yaml and summary.json give speed, bead diameter and
 *   E_w. */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "check.h"

/* measured <= tol, printed either way */
#define CHECK_LE(what, got, tol)                                                \
  do {                                                                          \
    double gl_ = (got), tl_ = (tol);                                            \
    ++check_count;                                                              \
    printf("  %-40s %.3e (tol %.1e)\n", (what), gl_, tl_);                      \
    if (!(gl_ <= tl_)) {                                                        \
      ++check_failures;                                                         \
      fprintf(stderr, "%s:%d: FAILED: %s = %.6g, want <= %.3g\n", __FILE__,     \
              __LINE__, (what), gl_, tl_);                                      \
    }                                                                           \
  } while (0)

/* lo <= measured <= hi, printed either way */
#define CHECK_IN(what, got, lo, hi)                                             \
  do {                                                                          \
    double gi_ = (got), li_ = (lo), hi_ = (hi);                                 \
    ++check_count;                                                              \
    printf("  %-40s %.6g (range [%.6g, %.6g])\n", (what), gi_, li_, hi_);       \
    if (!(gi_ >= li_ && gi_ <= hi_)) {                                          \
      ++check_failures;                                                         \
      fprintf(stderr, "%s:%d: FAILED: %s = %.6g, want in [%.6g, %.6g]\n",       \
              __FILE__, __LINE__, (what), gi_, li_, hi_);                       \
    }                                                                           \
  } while (0)

static const double PI = 3.14159265358979323846;

/* The seed's initial sizes D10, D50, D90, um, and the D_l given for them. */
static const double SEED_D0[3] = {39.55, 56.8, 83.79};
static const double GIVEN_DL[3] = {1.5, 2.5, 4.0};
/* K of D10 and D90 relative to that of D50 (keeps D10 < D50 < D90). */
static const double K_FACTOR[3] = {1.1, 1.0, 0.9};
/* Grinding times of the synthetic data, min. */
static const double T_MIN[8] = {0, 1, 2, 5, 10, 20, 30, 60};
#define N_T ((int)(sizeof T_MIN / sizeof T_MIN[0]))

static char tmpdir[256];

static void path_in(char *out, size_t size, const char *name) {
  snprintf(out, size, "%s/%s", tmpdir, name);
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    fprintf(stderr, "cannot write %s\n", path);
    exit(2);
  }
  fputs(text, f);
  fclose(f);
}

/* Remove a folder and what is in it. */
static int remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st)) return -1;
  if (!S_ISDIR(st.st_mode)) return unlink(path);
  DIR *d = opendir(path);
  if (!d) return -1;
  struct dirent *e;
  int rc = 0;
  while ((e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    char sub[1024];
    snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
    rc |= remove_tree(sub);
  }
  closedir(d);
  return rc | rmdir(path);
}

/* ------------------------------------------------------------ random numbers */

typedef struct rng {
  uint64_t s;
  int have;
  double spare;
} rng;

static rng rng_seed(uint64_t seed) {
  /* splitmix64 of the seed, so neighbouring seeds are unrelated */
  uint64_t z = seed + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  rng r = {z ? z : 1, 0, 0};
  return r;
}

static double rng_uniform(rng *r) { /* (0, 1) */
  r->s ^= r->s << 13;
  r->s ^= r->s >> 7;
  r->s ^= r->s << 17;
  return ((double)(r->s >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static double rng_normal(rng *r) { /* Box-Muller */
  if (r->have) {
    r->have = 0;
    return r->spare;
  }
  double u = rng_uniform(r), v = rng_uniform(r), m = sqrt(-2.0 * log(u));
  r->spare = m * sin(2.0 * PI * v);
  r->have = 1;
  return m * cos(2.0 * PI * v);
}

/* ------------------------------------------------------------ synthetic size data */

typedef struct synth_condition {
  const char *name;
  double speed_rpm, bead_mm;
  double k50; /* K_p of D50, s^-0.25 */
} synth_condition;

static double synth_size(const synth_condition *c, int q, double t_min) {
  return bm_kp_size(SEED_D0[q], GIVEN_DL[q], K_FACTOR[q] * c->k50, t_min * 60.0);
}

/* A size-data CSV of the conditions at T_MIN, sizes to 17 digits. */
static void write_synth_csv(const char *path, int n, const synth_condition *cs) {
  FILE *f = fopen(path, "w");
  if (!f) exit(2);
  fprintf(f, "# synthetic: Eq. 8 exactly, D_l = %g, %g, %g um\n", GIVEN_DL[0], GIVEN_DL[1],
          GIVEN_DL[2]);
  fputs("condition,speed_rpm,bead_diameter_mm,time_min,D10_um,D50_um,D90_um\n", f);
  for (int c = 0; c < n; ++c)
    for (int i = 0; i < N_T; ++i)
      fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", cs[c].name, cs[c].speed_rpm,
              cs[c].bead_mm, T_MIN[i], synth_size(&cs[c], 0, T_MIN[i]),
              synth_size(&cs[c], 1, T_MIN[i]), synth_size(&cs[c], 2, T_MIN[i]));
  fclose(f);
}

/* ------------------------------------------------------------ 1. noise-free K_p */

static void noise_free_normalised(void) {
  printf("noise-free Eq. 8: K_p back from exp(-K t^0.25)\n");
  static const double ks[] = {0.05, 0.3, 1.2};
  static const double times_a[] = {0, 60, 120, 300, 600, 1200, 1800, 3600};
  static const double times_b[] = {0, 30, 90, 600, 7200};
  static const double times_c[] = {15, 45, 600}; /* no t = 0 row */
  const struct {
    const double *t;
    int n;
  } sets[] = {{times_a, 8}, {times_b, 5}, {times_c, 3}};
  double worst_k = 0, worst_r2 = 0, worst_se = 0;
  for (size_t s = 0; s < sizeof sets / sizeof sets[0]; ++s)
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; ++i) {
      double y[8];
      for (int k = 0; k < sets[s].n; ++k) y[k] = exp(-ks[i] * pow(sets[s].t[k], 0.25));
      bm_kp_fit fit;
      bm_error err;
      int rc = bm_kp_fit_normalised(sets[s].n, sets[s].t, y, &fit, &err);
      CHECK(rc == BM_OK);
      int later = 0;
      for (int k = 0; k < sets[s].n; ++k) later += sets[s].t[k] > 0;
      CHECK(fit.n == later);
      worst_k = fmax(worst_k, fabs(fit.k - ks[i]) / ks[i]);
      worst_r2 = fmax(worst_r2, fabs(fit.r2 - 1.0));
      worst_se = fmax(worst_se, fit.k_stderr / ks[i]);
      CHECK(fit.rss >= 0 && fit.rss < 1e-24);
    }
  CHECK_LE("max |K_fit - K|/K", worst_k, 1e-13);
  CHECK_LE("max |R^2 - 1|", worst_r2, 1e-12);
  CHECK_LE("max k_stderr / K", worst_se, 1e-13);

  printf("bm_kp_normalised and bm_kp_size\n");
  CHECK(bm_kp_normalised(0.7, 0.0) == 1.0);
  CHECK_REL(bm_kp_normalised(0.3, 625.0), exp(-0.3 * 5.0), 1e-15);
  CHECK_REL(bm_kp_size(56.8, 2.5, 0.3, 625.0), 2.5 + 54.3 * exp(-1.5), 1e-15);
  CHECK(bm_kp_size(56.8, 2.5, 0.3, 0.0) == 56.8);

  printf("bm_kp_fit_normalised refuses what it cannot fit\n");
  bm_kp_fit fit;
  bm_error err;
  const double t1[] = {0, 60}, y1[] = {1, 0.5};
  CHECK(bm_kp_fit_normalised(2, t1, y1, &fit, &err) == BM_ERR_ARGUMENT);
  printf("    one point after 0: %s\n", err.message);
  const double t2[] = {0, -60, 120}, y2[] = {1, 0.5, 0.4};
  CHECK(bm_kp_fit_normalised(3, t2, y2, &fit, &err) == BM_ERR_ARGUMENT);
  const double t3[] = {0, 60, 120}, y3[] = {1, NAN, 0.4};
  CHECK(bm_kp_fit_normalised(3, t3, y3, &fit, &err) == BM_ERR_ARGUMENT);
  const double t4[] = {0, 60, INFINITY}, y4[] = {1, 0.5, 0.4};
  CHECK(bm_kp_fit_normalised(3, t4, y4, &fit, &err) == BM_ERR_ARGUMENT);
}

static void noise_free_file(void) {
  printf("noise-free size data through a CSV (time_min, given D_l)\n");
  const synth_condition cs[] = {{"1.5mm-600", 600, 1.5, 0.05},
                                {"2mm-1200", 1200, 2.0, 0.3},
                                {"3mm-2400", 2400, 3.0, 1.2}};
  const int n = 3;
  char path[512];
  path_in(path, sizeof path, "noise_free.csv");
  write_synth_csv(path, n, cs);
  bm_size_data d;
  bm_error err;
  int rc = bm_size_data_read(path, &d, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
    return;
  }
  CHECK(d.n_conditions == n && d.n_quantiles == 3);
  if (d.n_conditions != n || d.n_quantiles != 3) {
    bm_size_data_free(&d);
    return;
  }
  CHECK(!strcmp(d.time_unit, "min") && d.time_scale_s == 60.0);
  CHECK(d.quantile_pct[0] == 10 && d.quantile_pct[1] == 50 && d.quantile_pct[2] == 90);
  CHECK(!strcmp(d.quantile_name[2], "D90") && d.quantile_column[0] == 5);
  CHECK(d.condition_column == 1);
  bm_kp_table t;
  rc = bm_kp_fit_data(&d, GIVEN_DL, &t, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
    bm_size_data_free(&d);
    return;
  }
  double worst = 0, worst_r2 = 0, worst_se = 0;
  for (int c = 0; c < n; ++c) {
    const bm_kp_condition *kc = &t.conditions[c];
    CHECK(!strcmp(kc->name, cs[c].name));
    CHECK(kc->speed_rpm == cs[c].speed_rpm);
    CHECK(fabs(kc->bead_diameter_m - cs[c].bead_mm * 1e-3) <= 1e-15);
    for (int q = 0; q < 3; ++q) {
      double k = K_FACTOR[q] * cs[c].k50;
      CHECK(kc->d0_um[q] == SEED_D0[q]);
      CHECK(kc->fit[q].n == N_T - 1);
      worst = fmax(worst, fabs(kc->fit[q].k - k) / k);
      worst_r2 = fmax(worst_r2, fabs(kc->fit[q].r2 - 1.0));
      worst_se = fmax(worst_se, kc->fit[q].k_stderr / k);
    }
  }
  for (int q = 0; q < 3; ++q) CHECK(t.dl_um[q] == GIVEN_DL[q] && t.dl_given[q] == 1);
  CHECK_LE("max |K_fit - K|/K, 3 conditions x 3 D", worst, 1e-13);
  CHECK_LE("max |R^2 - 1|", worst_r2, 1e-12);
  CHECK_LE("max k_stderr / K", worst_se, 1e-13);

  /* D_l not given: the finest size of each quantile in the data */
  bm_kp_table t2;
  const double dl_nan[3] = {NAN, GIVEN_DL[1], NAN};
  rc = bm_kp_fit_data(&d, dl_nan, &t2, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    double finest = INFINITY;
    for (int c = 0; c < n; ++c) finest = fmin(finest, synth_size(&cs[c], 0, 60.0));
    CHECK(t2.dl_um[0] == finest && t2.dl_given[0] == 0);
    CHECK(t2.dl_um[1] == GIVEN_DL[1] && t2.dl_given[1] == 1);
    CHECK(t2.dl_given[2] == 0);
    printf("    D_l from the data: D10 %.9g um (finest row %.9g um)\n", t2.dl_um[0], finest);
    bm_kp_table_free(&t2);
  }
  bm_kp_table_free(&t);
  bm_size_data_free(&d);
  remove(path);
}

/* ------------------------------------------------------------ 2. noisy K_p */

static void noisy_fits(void) {
  const double k_true = 0.3, sigma = 0.01;
  const double t[9] = {0, 60, 120, 300, 600, 1200, 1800, 3600, 7200};
  const int n_t = 9, seeds = 4000;
  const double t975 = 2.3646; /* Student t, 0.975, 7 degrees of freedom */
  printf("noisy Eq. 8: K = %g, sd %g on the normalised size at 8 times > 0, %d seeds\n", k_true,
         sigma, seeds);
  double sum = 0, sum2 = 0, se2 = 0;
  int covered = 0, ok = 0;
  for (int s = 0; s < seeds; ++s) {
    rng r = rng_seed((uint64_t)s + 1000);
    double y[9];
    for (int i = 0; i < n_t; ++i)
      y[i] = bm_kp_normalised(k_true, t[i]) + (t[i] > 0 ? sigma * rng_normal(&r) : 0.0);
    bm_kp_fit fit;
    bm_error err;
    if (bm_kp_fit_normalised(n_t, t, y, &fit, &err) != BM_OK || fit.n != 8) continue;
    ++ok;
    double dk = fit.k - k_true;
    sum += dk;
    sum2 += dk * dk;
    se2 += fit.k_stderr * fit.k_stderr;
    covered += fabs(dk) <= t975 * fit.k_stderr;
  }
  CHECK(ok == seeds);
  double mean = sum / ok, sd = sqrt((sum2 - ok * mean * mean) / (ok - 1));
  double rms_se = sqrt(se2 / ok), frac = (double)covered / ok, se_mean = sd / sqrt((double)ok);
  printf("    sd of K_fit %.4e, rms stated k_stderr %.4e\n", sd, rms_se);
  CHECK_LE("|sd(K_fit) / rms(k_stderr) - 1|", fabs(sd / rms_se - 1.0), 0.10);
  CHECK_IN("fraction within t_0.975,7 k_stderr", frac, 0.93, 0.97);
  printf("    mean K_fit - K %.3e, its standard error %.3e\n", mean, se_mean);
  CHECK_LE("|mean(K_fit - K)| / se(mean)", fabs(mean) / se_mean, 3.0);
  /* Sharper: the stated variance against the true one of the linearised
   * model, sigma^2 / sum J_k^2 (J_k = -x_k exp(-K x_k), x = t^0.25). The mean
   * of s^2 over the seeds scatters by sqrt(2/7/seeds) = 0.85 %; RSS/n instead
   * of RSS/(n-1) would be 12.5 % low. */
  double sjj = 0;
  for (int i = 0; i < n_t; ++i) {
    double x = pow(t[i], 0.25), j = -x * exp(-k_true * x);
    sjj += j * j;
  }
  double var_true = sigma * sigma / sjj;
  printf("    true sd %.4e (linearised), sd of K_fit %.4e\n", sqrt(var_true), sd);
  CHECK_LE("|mean(k_stderr^2) / true var - 1|", fabs(se2 / ok / var_true - 1.0), 0.04);
  CHECK_LE("|var(K_fit) / true var - 1|", fabs(sd * sd / var_true - 1.0), 0.10);
}

/* ------------------------------------------------------------ 3. relations */

static void relations_exact(void) {
  printf("relations on exact data\n");
  const double x[] = {1e4, 3e4, 7e4, 1.2e5, 2e5, 2.8e5, 4e5};
  const int n = 7;
  double y[7];
  bm_relation rel;
  bm_error err;
  for (int i = 0; i < n; ++i) y[i] = 0.02 + 3e-6 * x[i];
  CHECK(bm_relation_fit(BM_RELATION_LINEAR, n, x, y, &rel, &err) == BM_OK);
  CHECK(rel.kind == BM_RELATION_LINEAR && rel.n == n);
  CHECK_REL(rel.a, 0.02, 1e-13);
  CHECK_REL(rel.b, 3e-6, 1e-13);
  CHECK_REL(rel.r2, 1.0, 1e-12);
  CHECK_REL(rel.r2_fit, 1.0, 1e-12);
  CHECK_REL(bm_relation_eval(&rel, 1.5e5), 0.02 + 3e-6 * 1.5e5, 1e-13);
  for (int i = 0; i < n; ++i) y[i] = 2e-3 * pow(x[i], 0.45);
  CHECK(bm_relation_fit(BM_RELATION_POWER, n, x, y, &rel, &err) == BM_OK);
  CHECK(rel.kind == BM_RELATION_POWER && rel.n == n);
  CHECK_REL(rel.a, 2e-3, 1e-13);
  CHECK_REL(rel.b, 0.45, 1e-13);
  CHECK_REL(rel.r2, 1.0, 1e-12);
  CHECK_REL(rel.r2_fit, 1.0, 1e-12);
  CHECK_REL(bm_relation_eval(&rel, 1.5e5), 2e-3 * pow(1.5e5, 0.45), 1e-13);
  CHECK(!strcmp(bm_relation_name(BM_RELATION_LINEAR), "linear"));
  CHECK(!strcmp(bm_relation_name(BM_RELATION_POWER), "power"));

  printf("relations refuse what they cannot fit\n");
  CHECK(bm_relation_fit(BM_RELATION_LINEAR, 2, x, y, &rel, &err) == BM_ERR_ARGUMENT);
  const double same[] = {5, 5, 5}, ys[] = {1, 2, 3}, neg[] = {1, -2, 3};
  CHECK(bm_relation_fit(BM_RELATION_LINEAR, 3, same, ys, &rel, &err) == BM_ERR_ARGUMENT);
  CHECK(bm_relation_fit(BM_RELATION_POWER, 3, ys, neg, &rel, &err) == BM_ERR_ARGUMENT);
  printf("    %s\n", err.message);
  CHECK(bm_relation_fit(BM_RELATION_POWER, 3, neg, ys, &rel, &err) == BM_ERR_ARGUMENT);
  const double nan_y[] = {1, NAN, 3};
  CHECK(bm_relation_fit(BM_RELATION_LINEAR, 3, ys, nan_y, &rel, &err) == BM_ERR_ARGUMENT);
}

static void relations_noisy(void) {
  const double x[] = {1e4, 5e4, 1e5, 2e5, 3e5, 4e5};
  const int n = 6, seeds = 4000;
  const double a = 0.02, b = 3e-6, sigma = 0.01;
  printf("linear relation with sd %g noise in y, %d points, %d seeds\n", sigma, n, seeds);
  double sb = 0, sb2 = 0, sa = 0, sa2 = 0, vb = 0, va = 0, cab = 0, scov = 0;
  int ok = 0;
  for (int s = 0; s < seeds; ++s) {
    rng r = rng_seed((uint64_t)s + 77777);
    double y[6];
    for (int i = 0; i < n; ++i) y[i] = a + b * x[i] + sigma * rng_normal(&r);
    bm_relation rel;
    bm_error err;
    if (bm_relation_fit(BM_RELATION_LINEAR, n, x, y, &rel, &err) != BM_OK) continue;
    ++ok;
    sb += rel.b - b;
    sb2 += (rel.b - b) * (rel.b - b);
    sa += rel.a - a;
    sa2 += (rel.a - a) * (rel.a - a);
    cab += (rel.a - a) * (rel.b - b);
    vb += rel.cov[2];
    va += rel.cov[0];
    scov += rel.cov[1];
  }
  CHECK(ok == seeds);
  double mb = sb / ok, ma = sa / ok;
  double sd_b = sqrt((sb2 - ok * mb * mb) / (ok - 1)), sd_a = sqrt((sa2 - ok * ma * ma) / (ok - 1));
  double emp_cov = (cab - ok * ma * mb) / (ok - 1);
  printf("    sd of b %.4e, rms stated sqrt(cov[2]) %.4e\n", sd_b, sqrt(vb / ok));
  CHECK_LE("|sd(b) / rms(se b) - 1|", fabs(sd_b / sqrt(vb / ok) - 1.0), 0.10);
  printf("    sd of a %.4e, rms stated sqrt(cov[0]) %.4e\n", sd_a, sqrt(va / ok));
  CHECK_LE("|sd(a) / rms(se a) - 1|", fabs(sd_a / sqrt(va / ok) - 1.0), 0.10);
  printf("    cov(a, b) %.4e, mean stated cov[1] %.4e\n", emp_cov, scov / ok);
  CHECK_LE("|cov(a,b) / mean(cov[1]) - 1|", fabs(emp_cov / (scov / ok) - 1.0), 0.10);
  CHECK_LE("|mean(b - b_true)| / se(mean)", fabs(mb) / (sd_b / sqrt((double)ok)), 3.0);
  /* Sharper: var b = sigma^2 / Sxx exactly; the mean of the stated var
   * scatters by sqrt(2/4/seeds) = 1.1 % (s^2 over n - 2 = 4 dof). */
  double mx = 0, sxx = 0;
  for (int i = 0; i < n; ++i) mx += x[i] / n;
  for (int i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx);
  CHECK_LE("|mean(cov[2]) / (sigma^2/Sxx) - 1|", fabs(vb / ok / (sigma * sigma / sxx) - 1.0),
           0.05);
}

static void relations_errors(void) {
  printf("relation standard error and band against the delta method\n");
  bm_relation lin;
  memset(&lin, 0, sizeof lin);
  lin.kind = BM_RELATION_LINEAR;
  lin.a = 0.05;
  lin.b = 2e-6;
  lin.cov[0] = 4e-4;
  lin.cov[1] = -1.5e-9;
  lin.cov[2] = 9e-15;
  lin.n = 5;
  const double x = 1.2e5, sx = 8e3;
  double var = 4e-4 + 2 * x * -1.5e-9 + x * x * 9e-15;
  CHECK_REL(bm_relation_eval(&lin, x), 0.05 + 2e-6 * x, 1e-15);
  CHECK_REL(bm_relation_stderr(&lin, x, 0), sqrt(var), 1e-12);
  CHECK_REL(bm_relation_stderr(&lin, x, sx), sqrt(var + 2e-6 * 2e-6 * sx * sx), 1e-12);
  double lo, hi, y = 0.05 + 2e-6 * x;
  bm_relation_band(&lin, x, sx, &lo, &hi);
  CHECK(lo < y && y < hi);
  CHECK_REL(hi - y, sqrt(var + 2e-6 * 2e-6 * sx * sx), 1e-13);
  CHECK_REL(y - lo, sqrt(var + 2e-6 * 2e-6 * sx * sx), 1e-13);

  bm_relation pw;
  memset(&pw, 0, sizeof pw);
  pw.kind = BM_RELATION_POWER;
  pw.a = 2e-3;
  pw.b = 0.45;
  pw.cov[0] = 0.3;
  pw.cov[1] = -0.025;
  pw.cov[2] = 0.0021;
  pw.n = 5;
  const double u = log(x);
  double yp = 2e-3 * pow(x, 0.45);
  /* y = exp(p0) x^b: dy/dp0 = y, dy/db = y ln x, dy/dx = y b / x */
  double vp = 0.3 + 2 * u * -0.025 + u * u * 0.0021;
  double vpx = vp + (0.45 * sx / x) * (0.45 * sx / x);
  CHECK_REL(bm_relation_eval(&pw, x), yp, 1e-15);
  CHECK_REL(bm_relation_stderr(&pw, x, 0), yp * sqrt(vp), 1e-12);
  CHECK_REL(bm_relation_stderr(&pw, x, sx), yp * sqrt(vpx), 1e-12);
  bm_relation_band(&pw, x, sx, &lo, &hi);
  CHECK(lo > 0 && lo < yp && yp < hi);
  CHECK_REL(lo * hi, yp * yp, 1e-12);
  CHECK_REL(hi / yp, exp(sqrt(vpx)), 1e-12);
  CHECK(isnan(bm_relation_eval(&pw, -1.0)));
}

/* ------------------------------------------------------------ 4. the model */

static int same_relation(const bm_relation *p, const bm_relation *q) {
  return p->kind == q->kind && p->a == q->a && p->b == q->b && p->cov[0] == q->cov[0] &&
         p->cov[1] == q->cov[1] && p->cov[2] == q->cov[2] && p->r2 == q->r2 &&
         p->r2_fit == q->r2_fit && p->n == q->n;
}

/* Max relative error of the model's sizes against the synthetic data. */
static double model_error(const bm_kp_model *m, int n, const double *e_w,
                          const bm_size_data *d) {
  double worst = 0;
  for (int c = 0; c < n; ++c) {
    const bm_size_condition *sc = &d->conditions[c];
    for (int q = 0; q < m->n_quantiles; ++q) {
      const bm_relation *rel = m->chosen[q] == BM_RELATION_POWER ? &m->power[q] : &m->linear[q];
      double k = bm_relation_eval(rel, e_w[c]);
      for (int i = 0; i < sc->n; ++i) {
        double want = sc->points[i].d_um[q];
        double got = bm_kp_size(m->d0_um[q], m->dl_um[q], k, sc->points[i].t_s);
        worst = fmax(worst, fabs(got - want) / want);
      }
    }
  }
  return worst;
}

static void model_round_trip(void) {
  printf("model: K_p = a + b E_w exactly over 4 conditions predicts the data\n");
  const double a = 0.02, b = 3e-6;
  const double e_w[4] = {2e4, 6e4, 1.5e5, 3e5};
  synth_condition cs[4] = {{"1.5mm-600", 600, 1.5, 0},
                           {"2mm-1200", 1200, 2.0, 0},
                           {"3mm-1800", 1800, 3.0, 0},
                           {"2mm-2400", 2400, 2.0, 0}};
  const int n = 4;
  for (int c = 0; c < n; ++c) cs[c].k50 = a + b * e_w[c];
  char path[512], fits_json[512], fits_csv[512], model_json[512];
  path_in(path, sizeof path, "model.csv");
  path_in(fits_json, sizeof fits_json, "fits.json");
  path_in(fits_csv, sizeof fits_csv, "fits.csv");
  path_in(model_json, sizeof model_json, "model.json");
  write_synth_csv(path, n, cs);
  bm_size_data d;
  bm_error err;
  if (bm_size_data_read(path, &d, &err)) {
    CHECK(!"size data read");
    fprintf(stderr, "  %s\n", err.message);
    return;
  }
  CHECK(d.n_conditions == n && d.n_quantiles == 3);
  if (d.n_conditions != n || d.n_quantiles != 3) {
    bm_size_data_free(&d);
    return;
  }
  bm_kp_table t;
  if (bm_kp_fit_data(&d, GIVEN_DL, &t, &err)) {
    CHECK(!"K_p fits");
    fprintf(stderr, "  %s\n", err.message);
    bm_size_data_free(&d);
    return;
  }
  bm_kp_run runs[5];
  memset(runs, 0, sizeof runs);
  for (int c = 0; c < n; ++c) {
    snprintf(runs[c].dir, sizeof runs[c].dir, "runs/%s", cs[c].name);
    runs[c].speed_rpm = cs[c].speed_rpm;
    runs[c].bead_diameter_m = cs[c].bead_mm * 1e-3;
    runs[c].e_w = e_w[c];
    runs[c].e_w_stderr = 0;
  }
  /* listed in another order than the conditions: pairing is by speed and diameter */
  bm_kp_run shuffled[4] = {runs[2], runs[0], runs[3], runs[1]};
  bm_kp_model m;
  int unmatched[4] = {-1, -1, -1, -1};
  int rc = bm_kp_model_fit(&t, 4, shuffled, BM_RELATION_LINEAR, &m, unmatched, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
  } else {
    CHECK(m.n_points == 4);
    for (int c = 0; c < n; ++c) CHECK(unmatched[c] == 0);
    for (int q = 0; q < 3; ++q) {
      CHECK(m.chosen[q] == BM_RELATION_LINEAR);
      CHECK(m.dl_um[q] == GIVEN_DL[q]);
      CHECK_REL(m.d0_um[q], SEED_D0[q], 1e-15);
      printf("    %s: a %.12g (want %.12g), b %.12g (want %.12g), R2 %.15f\n", m.quantile_name[q],
             m.linear[q].a, K_FACTOR[q] * a, m.linear[q].b, K_FACTOR[q] * b, m.linear[q].r2);
      CHECK_REL(m.linear[q].a, K_FACTOR[q] * a, 1e-13);
      CHECK_REL(m.linear[q].b, K_FACTOR[q] * b, 1e-13);
    }
    for (int i = 0; i < m.n_points && i < n; ++i) {
      CHECK(!strcmp(m.points[i].condition, cs[i].name));
      CHECK(!strcmp(m.points[i].run, runs[i].dir));
      CHECK(m.points[i].e_w == e_w[i]);
    }
    CHECK_LE("max rel error of predicted sizes", model_error(&m, n, e_w, &d), 1e-13);

    CHECK(bm_kp_model_write_json(model_json, &m, &err) == BM_OK);
    bm_kp_model back;
    rc = bm_kp_model_read(model_json, &back, &err);
    CHECK(rc == BM_OK);
    if (rc) {
      fprintf(stderr, "  %s\n", err.message);
    } else {
      int same = back.n_quantiles == m.n_quantiles && back.n_points == m.n_points &&
                 back.energy == m.energy && !strcmp(back.time_unit, m.time_unit) &&
                 back.time_scale_s == m.time_scale_s && !strcmp(back.fits_path, m.fits_path);
      for (int q = 0; q < m.n_quantiles; ++q)
        same = same && same_relation(&back.linear[q], &m.linear[q]) &&
               same_relation(&back.power[q], &m.power[q]) && back.chosen[q] == m.chosen[q] &&
               back.d0_um[q] == m.d0_um[q] && back.dl_um[q] == m.dl_um[q] &&
               back.quantile_pct[q] == m.quantile_pct[q] &&
               !strcmp(back.quantile_name[q], m.quantile_name[q]);
      for (int i = 0; same && i < m.n_points; ++i)
        for (int q = 0; q < m.n_quantiles; ++q)
          same = same && back.points[i].k[q] == m.points[i].k[q] &&
                 back.points[i].k_stderr[q] == m.points[i].k_stderr[q] &&
                 back.points[i].e_w == m.points[i].e_w &&
                 !strcmp(back.points[i].condition, m.points[i].condition);
      printf("    model.json read back identical: %s\n", same ? "yes" : "no");
      CHECK(same);
      CHECK_LE("max rel error after model.json", model_error(&back, n, e_w, &d), 1e-13);
      bm_kp_model_free(&back);
    }
    bm_kp_model_free(&m);
  }

  printf("  choose = -1 on exactly linear K_p picks linear\n");
  rc = bm_kp_model_fit(&t, 4, runs, -1, &m, NULL, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    for (int q = 0; q < 3; ++q) {
      CHECK(m.chosen[q] == BM_RELATION_LINEAR);
      CHECK(m.linear[q].r2 > m.power[q].r2);
    }
    bm_kp_model_free(&m);
  }

  printf("  fits.json round trip\n");
  CHECK(bm_kp_table_write_json(fits_json, &t, &err) == BM_OK);
  CHECK(bm_kp_table_write_csv(fits_csv, &t, &err) == BM_OK);
  bm_kp_table tb;
  rc = bm_kp_table_read(fits_json, &tb, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
  } else {
    int same = tb.n_conditions == t.n_conditions && tb.n_quantiles == t.n_quantiles &&
               !strcmp(tb.data_path, t.data_path) && !strcmp(tb.time_unit, t.time_unit) &&
               tb.time_scale_s == t.time_scale_s;
    for (int q = 0; same && q < t.n_quantiles; ++q)
      same = tb.dl_um[q] == t.dl_um[q] && tb.dl_given[q] == t.dl_given[q] &&
             tb.quantile_pct[q] == t.quantile_pct[q];
    for (int c = 0; same && c < t.n_conditions; ++c) {
      const bm_kp_condition *p = &t.conditions[c], *r = &tb.conditions[c];
      same = !strcmp(p->name, r->name) && p->speed_rpm == r->speed_rpm &&
             fabs(p->bead_diameter_m - r->bead_diameter_m) <= 1e-15 * p->bead_diameter_m;
      for (int q = 0; same && q < t.n_quantiles; ++q)
        same = p->fit[q].k == r->fit[q].k && p->fit[q].k_stderr == r->fit[q].k_stderr &&
               p->fit[q].r2 == r->fit[q].r2 && p->fit[q].n == r->fit[q].n &&
               p->d0_um[q] == r->d0_um[q];
    }
    printf("    fits.json read back identical: %s\n", same ? "yes" : "no");
    CHECK(same);
    /* the model from the read-back table is the same model */
    bm_kp_model m1, m2;
    if (bm_kp_model_fit(&t, 4, runs, BM_RELATION_LINEAR, &m1, NULL, &err) == BM_OK) {
      if (bm_kp_model_fit(&tb, 4, runs, BM_RELATION_LINEAR, &m2, NULL, &err) == BM_OK) {
        int s2 = 1;
        for (int q = 0; q < 3; ++q) s2 = s2 && m1.linear[q].a == m2.linear[q].a &&
                                         m1.linear[q].b == m2.linear[q].b;
        CHECK(s2);
        bm_kp_model_free(&m2);
      } else {
        CHECK(!"model from fits.json");
      }
      bm_kp_model_free(&m1);
    }
    bm_kp_table_free(&tb);
  }
  {
    FILE *f = fopen(fits_csv, "r");
    int lines = 0, ch;
    if (f) {
      while ((ch = fgetc(f)) != EOF) lines += ch == '\n';
      fclose(f);
    }
    printf("    fits.csv: %d lines (want %d: one header row, then data)\n", lines, 1 + n * 3);
    CHECK(lines == 1 + n * 3);
  }

  printf("  model errors\n");
  int um[4] = {-1, -1, -1, -1};
  bm_kp_run two[2] = {runs[0], runs[3]};
  rc = bm_kp_model_fit(&t, 2, two, BM_RELATION_LINEAR, &m, um, &err);
  CHECK(rc == BM_ERR_DATA);
  printf("    2 matched: %s\n", err.message);
  CHECK(strstr(err.message, "2 conditions of 4") != NULL);
  bm_kp_run dup[5] = {runs[0], runs[1], runs[2], runs[3], runs[2]};
  snprintf(dup[4].dir, sizeof dup[4].dir, "runs/again");
  dup[4].speed_rpm += 0.3; /* still matches within 0.5 rpm */
  rc = bm_kp_model_fit(&t, 5, dup, BM_RELATION_LINEAR, &m, NULL, &err);
  CHECK(rc == BM_ERR_DATA);
  printf("    two runs: %s\n", err.message);
  CHECK(strstr(err.message, "3mm-1800") && strstr(err.message, "runs/again"));
  /* 3 of 4 matched, and a run that matches no condition */
  bm_kp_run three[4] = {runs[0], runs[1], runs[3], runs[3]};
  three[3].speed_rpm = 900;
  snprintf(three[3].dir, sizeof three[3].dir, "runs/stray");
  for (int c = 0; c < 4; ++c) um[c] = -1;
  rc = bm_kp_model_fit(&t, 4, three, BM_RELATION_LINEAR, &m, um, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    printf("    unmatched flags %d %d %d %d (want 0 0 1 0), %d points\n", um[0], um[1], um[2],
           um[3], m.n_points);
    CHECK(um[0] == 0 && um[1] == 0 && um[2] == 1 && um[3] == 0);
    CHECK(m.n_points == 3);
    CHECK_REL(m.linear[1].b, b, 1e-13);
    bm_kp_model_free(&m);
  }

  printf("  model D_0 is the mean of the conditions' D_0\n");
  {
    bm_kp_table tu = t;
    bm_kp_condition cu[4];
    memcpy(cu, t.conditions, sizeof cu);
    tu.conditions = cu;
    const double shift[4] = {-1.0, 0.5, 2.0, 3.5}; /* mean 1.25 um */
    for (int c = 0; c < 4; ++c)
      for (int q = 0; q < 3; ++q) cu[c].d0_um[q] = SEED_D0[q] + shift[c];
    rc = bm_kp_model_fit(&tu, 4, runs, BM_RELATION_LINEAR, &m, NULL, &err);
    CHECK(rc == BM_OK);
    if (!rc) {
      for (int q = 0; q < 3; ++q) CHECK_REL(m.d0_um[q], SEED_D0[q] + 1.25, 1e-14);
      bm_kp_model_free(&m);
    }
  }

  printf("  bm_kp_matches: 0.5 rpm and 1 %% of the diameter\n");
  bm_kp_run r = runs[1];
  const bm_kp_condition *c2 = &t.conditions[1]; /* 1200 rpm, 2.0 mm */
  CHECK(bm_kp_matches(c2, &r));
  r.speed_rpm = 1200.4;
  CHECK(bm_kp_matches(c2, &r));
  r.speed_rpm = 1200.6;
  CHECK(!bm_kp_matches(c2, &r));
  r.speed_rpm = 1200;
  r.bead_diameter_m = 2.0e-3 * 1.009;
  CHECK(bm_kp_matches(c2, &r));
  r.bead_diameter_m = 2.0e-3 * 1.011;
  CHECK(!bm_kp_matches(c2, &r));

  bm_kp_table_free(&t);
  bm_size_data_free(&d);
  remove(path);
  remove(fits_json);
  remove(fits_csv);
  remove(model_json);
}

/* ------------------------------------------------------------ 5. bad data */

static const char HEADER[] = "condition,speed_rpm,bead_diameter_mm,time_min,D10_um,D50_um,D90_um\n";
#define GOOD_ROWS                                                                       \
  "a,1200,2.0,0,39.55,56.8,83.79\n"                                                     \
  "a,1200,2.0,5,30,41,60\n"                                                             \
  "a,1200,2.0,10,25,35,52\n"

/* Expect BM_ERR_DATA with "PATH:LINE:" and, when col > 0, "column COL (" and
 * what, when not NULL. */
static void expect_bad(const char *label, const char *text, int line, int col, const char *what) {
  char path[512], want[600];
  path_in(path, sizeof path, "bad.csv");
  write_text(path, text);
  bm_size_data d;
  bm_error err;
  memset(&err, 0, sizeof err);
  int rc = bm_size_data_read(path, &d, &err);
  printf("  %-28s %s\n", label, err.message);
  CHECK(rc == BM_ERR_DATA);
  snprintf(want, sizeof want, "%s:%d:", path, line);
  int ok = strstr(err.message, want) != NULL;
  if (col > 0) {
    snprintf(want, sizeof want, "column %d (", col);
    ok = ok && strstr(err.message, want) != NULL;
  }
  if (what) ok = ok && strstr(err.message, what) != NULL;
  if (!ok)
    fprintf(stderr, "    (%s: want line %d, column %d, '%s')\n", label, line, col,
            what ? what : "");
  CHECK(ok);
  if (rc == BM_OK) bm_size_data_free(&d);
  remove(path);
}

static void bad_data(void) {
  printf("bad size data\n");
  char buf[2048];
  expect_bad("no time column",
             "# no time\ncondition,speed_rpm,bead_diameter_mm,D10_um,D50_um,D90_um\n"
             "a,1200,2.0,39.55,56.8,83.79\n",
             2, 0, "missing column time");
  expect_bad("unit time_days",
             "condition,speed_rpm,bead_diameter_mm,time_days,D10_um,D50_um,D90_um\n" GOOD_ROWS, 1,
             4, "time_days");
  expect_bad("unit D50_inch",
             "condition,speed_rpm,bead_diameter_mm,time_min,D10_um,D50_inch,D90_um\n" GOOD_ROWS, 1,
             6, "D50_inch");
  expect_bad("unit bead_diameter_ft",
             "condition,speed_rpm,bead_diameter_ft,time_min,D10_um,D50_um,D90_um\n" GOOD_ROWS, 1,
             3, "bead_diameter_ft");
  expect_bad("unit speed_rps",
             "condition,speed_rps,bead_diameter_mm,time_min,D10_um,D50_um,D90_um\n" GOOD_ROWS, 1,
             2, "speed_rps");
  expect_bad("unknown column",
             "condition,speed_rpm,bead_diameter_mm,time_min,D10_um,D50_um,D90_um,operator\n"
             "a,1200,2.0,0,39.55,56.8,83.79,x\n",
             1, 8, "operator");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,4l,60\n"
           "a,1200,2.0,10,25,35,52\n");
  expect_bad("not a number", buf, 3, 6, "'4l'");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,41,60\n"
           "a,1200,2.0,-10,25,35,52\n");
  expect_bad("negative time", buf, 4, 4, "negative");
  snprintf(buf, sizeof buf, "%s%s%s", HEADER, GOOD_ROWS, "b,600,2.0,0,39.55,56.8,83.79\n");
  expect_bad("one point only", buf, 5, 1, "one point only");
  snprintf(buf, sizeof buf, "%s%s%s", HEADER, GOOD_ROWS,
           "b,600,2.0,0,39.55,56.8,83.79\n"
           "b,600,2.0,5,30,41,60\n");
  expect_bad("one time after 0", buf, 5, 1, "one time after");
  snprintf(buf, sizeof buf, "%s%s%s", HEADER, GOOD_ROWS,
           "b,600,2.0,5,30,41,60\n"
           "b,600,2.0,10,25,35,52\n"
           "b,600,2.0,20,22,31,47\n");
  expect_bad("no t = 0 row", buf, 5, 1, "no t = 0");
  snprintf(buf, sizeof buf, "%s%s%s", HEADER, GOOD_ROWS, "a,1200,2.0,0,39.55,56.8,83.79\n");
  expect_bad("second t = 0 row", buf, 5, 1, "second t = 0");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,41\n"
           "a,1200,2.0,10,25,35,52\n");
  expect_bad("wrong number of fields", buf, 3, 0, "6 fields, the header has 7");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,41,60\n"
           "a,1000,2.0,10,25,35,52\n");
  expect_bad("speed changes", buf, 4, 2, "speed");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,41,60\n"
           "a,1200,1.5,10,25,35,52\n");
  expect_bad("bead diameter changes", buf, 4, 3, "bead diameter");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,42,41,60\n"
           "a,1200,2.0,10,25,35,52\n");
  expect_bad("D10 > D50", buf, 3, 5, "D50");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,-41,60\n"
           "a,1200,2.0,10,25,35,52\n");
  expect_bad("negative size", buf, 3, 6, "size");

  expect_bad("header only", "# nothing\ncondition,speed_rpm,bead_diameter_mm,time_s,D50_um\n\n", 2,
             0, "no data rows");
  expect_bad("no header", "# nothing\n\n", 2, 0, "no header");
  expect_bad("D5O typo", "condition,speed_rpm,bead_diameter_mm,time_s,D5O_um\n", 1, 5, "D5O_um");

  printf("  a size at or below a given D_l (bm_kp_fit_data)\n");
  char path[512], want[600];
  path_in(path, sizeof path, "dl.csv");
  snprintf(buf, sizeof buf, "%s%s", HEADER,
           "a,1200,2.0,0,39.55,56.8,83.79\n"
           "a,1200,2.0,5,30,41,60\n"
           "a,1200,2.0,10,25,35,52\n"
           "b,600,2.0,0,39.55,56.8,83.79\n"
           "b,600,2.0,5,30,41,60\n"
           "b,600,2.0,10,2.0,2.5,52\n");
  write_text(path, buf);
  bm_size_data d;
  bm_error err;
  int rc = bm_size_data_read(path, &d, &err);
  CHECK(rc == BM_OK);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  if (!rc) {
    bm_kp_table t;
    memset(&err, 0, sizeof err);
    rc = bm_kp_fit_data(&d, GIVEN_DL, &t, &err); /* D50's D_l is 2.5 */
    printf("  %-28s %s\n", "size at D_l", err.message);
    CHECK(rc == BM_ERR_DATA);
    snprintf(want, sizeof want, "%s:7:", path);
    CHECK(strstr(err.message, want) && strstr(err.message, "column 6 ("));
    if (!rc) bm_kp_table_free(&t);
    const double dl_high[3] = {1.5, 60.0, 4.0}; /* above D_0 of D50 */
    memset(&err, 0, sizeof err);
    rc = bm_kp_fit_data(&d, dl_high, &t, &err);
    printf("  %-28s %s\n", "D_l above D_0", err.message);
    CHECK(rc == BM_ERR_DATA);
    snprintf(want, sizeof want, "%s:2:", path);
    CHECK(strstr(err.message, want) && strstr(err.message, "column 6 ("));
    if (!rc) bm_kp_table_free(&t);
    bm_size_data_free(&d);
  }
  remove(path);

  printf("  a missing file\n");
  path_in(path, sizeof path, "no_such.csv");
  rc = bm_size_data_read(path, &d, &err);
  CHECK(rc == BM_ERR_IO);
  CHECK(strstr(err.message, path) != NULL);
  printf("    %s\n", err.message);
}

static void accepted_data(void) {
  printf("accepted: comments, blank lines, CRLF, quotes, other column order\n");
  const char text[] =
      "\xEF\xBB\xBF# sizes of a test\r\n"
      "\r\n"
      "  # indented comment\r\n"
      "D90_um, time_h ,condition,D50_um,bead_diameter_um,D10_um,speed_rpm\r\n"
      "83.79,0,\"2 mm \"\"1200\"\"\",56.8,2000,39.55,1200\r\n"
      "\r\n"
      "# between rows\r\n"
      "60,0.5,\"2 mm \"\"1200\"\"\",41,2000,30,1200\r\n"
      "52,1,\"2 mm \"\"1200\"\"\",35,2000,25,1200\r\n"
      "   \r\n"
      "70,1,b,45,1500,33,600\r\n"
      "83.79,0,b,56.8,1500,39.55,600\r\n"
      "65,2,b,44,1500,32,600";
  char path[512];
  path_in(path, sizeof path, "ok.csv");
  write_text(path, text);
  bm_size_data d;
  bm_error err;
  int rc = bm_size_data_read(path, &d, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
    remove(path);
    return;
  }
  CHECK(d.n_conditions == 2 && d.n_quantiles == 3);
  CHECK(!strcmp(d.time_unit, "h") && d.time_scale_s == 3600.0);
  CHECK(d.quantile_pct[0] == 90 && d.quantile_pct[1] == 50 && d.quantile_pct[2] == 10);
  CHECK(d.quantile_column[0] == 1 && d.quantile_column[1] == 4 && d.quantile_column[2] == 6);
  CHECK(d.condition_column == 3);
  if (d.n_conditions != 2) {
    bm_size_data_free(&d);
    remove(path);
    return;
  }
  const bm_size_condition *a = &d.conditions[0], *b = &d.conditions[1];
  printf("    condition names '%s', '%s'\n", a->name, b->name);
  CHECK(!strcmp(a->name, "2 mm \"1200\"") && !strcmp(b->name, "b"));
  CHECK(a->n == 3 && a->i0 == 0 && b->n == 3 && b->i0 == 1);
  CHECK(a->speed_rpm == 1200 && b->speed_rpm == 600);
  CHECK(fabs(a->bead_diameter_m - 2e-3) <= 1e-18 && fabs(b->bead_diameter_m - 1.5e-3) <= 1e-18);
  CHECK(a->points[1].t_s == 1800 && a->points[2].t_s == 3600 && b->points[2].t_s == 7200);
  CHECK(a->points[1].d_um[0] == 60 && a->points[1].d_um[1] == 41 && a->points[1].d_um[2] == 30);
  CHECK(a->points[0].line == 5 && a->points[1].line == 8 && b->points[2].line == 13);
  bm_kp_table t;
  rc = bm_kp_fit_data(&d, NULL, &t, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    CHECK(t.dl_um[2] == 25 && t.dl_given[2] == 0); /* the finest D10 */
    bm_kp_table_free(&t);
  }
  bm_size_data_free(&d);
  remove(path);

  /* nm and mm size units, time_s */
  path_in(path, sizeof path, "units.csv");
  write_text(path,
             "condition,speed_rpm,bead_diameter_m,time_s,D50_nm,D90_mm\n"
             "x,800,0.003,0,56800,0.08379\n"
             "x,800,0.003,300,41000,0.06\n"
             "x,800,0.003,600,35000,0.052\n");
  rc = bm_size_data_read(path, &d, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    CHECK(d.n_quantiles == 2 && !strcmp(d.time_unit, "s"));
    CHECK_REL(d.conditions[0].points[0].d_um[0], 56.8, 1e-15);
    CHECK_REL(d.conditions[0].points[0].d_um[1], 83.79, 1e-15);
    CHECK_REL(d.conditions[0].bead_diameter_m, 3e-3, 1e-15);
    CHECK(d.conditions[0].points[2].t_s == 600);
    bm_size_data_free(&d);
  } else {
    fprintf(stderr, "  %s\n", err.message);
  }
  remove(path);
}

/* Fields of a CSV line, double quotes wrapping a field as the reader takes them. */
static int csv_fields(const char *line) {
  int n = 1, quoted = 0;
  for (const char *p = line; *p && *p != '\n'; ++p) {
    if (*p == '"') quoted = !quoted;
    else if (*p == ',' && !quoted) ++n;
  }
  return n;
}

/* The reader takes a quoted name with a comma in it (the header says names
 * have none): if it does, fits.csv must still be a CSV with one field per
 * column, so the name must come out quoted. */
static void comma_name(void) {
  printf("a condition name with a comma, through fits.csv\n");
  char path[512], csv[512];
  path_in(path, sizeof path, "comma.csv");
  path_in(csv, sizeof csv, "comma_fits.csv");
  write_text(path,
             "condition,speed_rpm,bead_diameter_mm,time_min,D50_um\n"
             "\"2 mm, 1200\",1200,2.0,0,56.8\n"
             "\"2 mm, 1200\",1200,2.0,5,41\n"
             "\"2 mm, 1200\",1200,2.0,10,35\n");
  bm_size_data d;
  bm_error err;
  int rc = bm_size_data_read(path, &d, &err);
  if (rc) {
    printf("    rejected: %s\n", err.message);
    CHECK(rc == BM_ERR_DATA);
    remove(path);
    return;
  }
  printf("    accepted as '%s'\n", d.conditions[0].name);
  bm_kp_table t;
  const double dl[1] = {10.0};
  rc = bm_kp_fit_data(&d, dl, &t, &err);
  CHECK(rc == BM_OK);
  if (!rc) {
    CHECK(bm_kp_table_write_csv(csv, &t, &err) == BM_OK);
    FILE *f = fopen(csv, "r");
    char line[2048];
    int header = -1, row = -1;
    while (f && fgets(line, sizeof line, f)) {
      if (header < 0) header = csv_fields(line);
      else row = csv_fields(line);
    }
    if (f) fclose(f);
    printf("    fits.csv: header %d fields, row %d fields\n", header, row);
    CHECK(header == 12 && row == header);
    bm_kp_table_free(&t);
  }
  bm_size_data_free(&d);
  remove(path);
  remove(csv);
}

/* ------------------------------------------------------------ 6. run folders */

static void run_folder(void) {
  printf("bm_kp_run_read\n");
  char dir[512], path[700];
  path_in(dir, sizeof dir, "run1");
  CHECK(mkdir(dir, 0700) == 0);
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  write_text(path,
             "chamber: {enabled: true}\n"
             "agitator: {speed_rpm: 900}\n"
             "beads: {diameter_mm: 1.5, count: 0, bulk_volume_cm3: 0}\n");
  snprintf(path, sizeof path, "%s/summary.json", dir);
  /* the keys src/io/output.c writes into summary.json */
  write_text(path,
             "{\n"
             "  \"status\": \"completed\",\n"
             "  \"E_w_J_per_kg_s\": 123456.5,\n"
             "  \"E_w_stderr_J_per_kg_s\": 2345.25,\n"
             "  \"E_w_normal_J_per_kg_s\": 98765.125,\n"
             "  \"E_w_normal_stderr_J_per_kg_s\": 1500.5,\n"
             "  \"E_w_first_half_J_per_kg_s\": 120000,\n"
             "  \"E_w_second_half_J_per_kg_s\": 126913\n"
             "}\n");
  bm_kp_run r;
  bm_error err;
  int rc = bm_kp_run_read(dir, BM_ENERGY_TOTAL, &r, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
  } else {
    printf("    %g rpm, %g mm, E_w %g +- %g, halves %g %g, status %s\n", r.speed_rpm,
           r.bead_diameter_m * 1e3, r.e_w, r.e_w_stderr, r.e_w_first_half, r.e_w_second_half,
           r.status);
    CHECK(r.speed_rpm == 900);
    CHECK_REL(r.bead_diameter_m, 1.5e-3, 1e-15);
    CHECK(r.e_w == 123456.5 && r.e_w_stderr == 2345.25);
    CHECK(r.e_w_first_half == 120000 && r.e_w_second_half == 126913);
    CHECK(!strcmp(r.status, "completed"));
    CHECK(!strcmp(r.dir, dir));
  }
  rc = bm_kp_run_read(dir, BM_ENERGY_NORMAL, &r, &err);
  CHECK(rc == BM_OK);
  if (rc) {
    fprintf(stderr, "  %s\n", err.message);
  } else {
    printf("    normal: E_w %g +- %g\n", r.e_w, r.e_w_stderr);
    CHECK(r.e_w == 98765.125 && r.e_w_stderr == 1500.5);
    CHECK(r.speed_rpm == 900);
  }

  /* E_w missing */
  write_text(path,
             "{\n"
             "  \"status\": \"completed\",\n"
             "  \"E_w_stderr_J_per_kg_s\": 2345.25,\n"
             "  \"E_w_normal_J_per_kg_s\": 98765.125,\n"
             "  \"E_w_normal_stderr_J_per_kg_s\": 1500.5\n"
             "}\n");
  memset(&err, 0, sizeof err);
  rc = bm_kp_run_read(dir, BM_ENERGY_TOTAL, &r, &err);
  printf("    missing E_w: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA);
  CHECK(strstr(err.message, "E_w_J_per_kg_s") != NULL);
  CHECK(strstr(err.message, path) != NULL);

  /* no summary.json */
  remove(path);
  rc = bm_kp_run_read(dir, BM_ENERGY_TOTAL, &r, &err);
  printf("    no summary.json: %s\n", err.message);
  CHECK(rc == BM_ERR_IO);
  CHECK(strstr(err.message, "summary.json") != NULL);

  /* no config.yaml */
  char dir2[512];
  path_in(dir2, sizeof dir2, "run_empty");
  CHECK(mkdir(dir2, 0700) == 0);
  rc = bm_kp_run_read(dir2, BM_ENERGY_TOTAL, &r, &err);
  printf("    no config.yaml: %s\n", err.message);
  CHECK(rc == BM_ERR_IO);
  CHECK(strstr(err.message, "config.yaml") != NULL);

  /* a size mixture has no one diameter */
  snprintf(path, sizeof path, "%s/config.yaml", dir2);
  write_text(path,
             "chamber: {enabled: true}\n"
             "agitator: {speed_rpm: 900}\n"
             "beads: {count: 0, bulk_volume_cm3: 0, sizes: [{diameter_mm: 1.5}, {diameter_mm: 2}]}\n");
  rc = bm_kp_run_read(dir2, BM_ENERGY_TOTAL, &r, &err);
  printf("    size mixture: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA);
  CHECK(strstr(err.message, "config.yaml") != NULL);

  /* not a mill */
  snprintf(path, sizeof path, "%s/config.yaml", dir2);
  write_text(path, "beads: {diameter_mm: 1.5, count: 0}\n");
  rc = bm_kp_run_read(dir2, BM_ENERGY_TOTAL, &r, &err);
  printf("    not a mill: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA);
}

/* ------------------------------------------------------------ whole jobs */

/* examples/kinetics/sizes_synthetic.csv beside this file's folder. */
static void example_path(char *out, size_t size) {
  const char *me = __FILE__, *slash = strrchr(me, '/');
  int dir = slash ? (int)(slash - me) : 0;
  snprintf(out, size, "%.*s%s../examples/kinetics/sizes_synthetic.csv", dir, me, slash ? "/" : "");
}

/* The whole file, NUL-terminated (NULL when it cannot be read); *n its length. */
static char *read_whole(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap + 1);
  size_t got;
  while (buf && (got = fread(buf + len, 1, cap - len, f)) > 0) {
    len += got;
    if (len == cap) {
      char *more = realloc(buf, 2 * cap + 1);
      if (!more) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = more;
      cap *= 2;
    }
  }
  fclose(f);
  if (buf) buf[len] = '\0';
  if (n) *n = len;
  return buf;
}

static int file_nonempty(const char *dir, const char *name) {
  char path[1024];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return !stat(path, &st) && S_ISREG(st.st_mode) && st.st_size > 0;
}

static int exists(const char *path) {
  struct stat st;
  return !stat(path, &st);
}

/* Files in a folder, "*.tmp" counted apart (a whole-file writer leaves none). */
static int count_files(const char *dir, const char *suffix, int *tmp) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  struct dirent *e;
  int n = 0;
  size_t ls = strlen(suffix);
  *tmp = 0;
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l > 4 && !strcmp(e->d_name + l - 4, ".tmp")) ++*tmp;
    if (l > ls && !strcmp(e->d_name + l - ls, suffix)) ++n;
  }
  closedir(d);
  return n;
}

static int has_note(const bm_kin_notes *n, bm_kin_note_kind kind, const char *part) {
  for (int i = 0; i < n->n; ++i)
    if (n->list[i].kind == kind && strstr(n->list[i].text, part)) return 1;
  return 0;
}

/* bm_kinetics_fit on the example: the same table, bit for bit, as
 * bm_size_data_read + bm_kp_fit_data, the same fits.csv bytes as
 * bm_kp_table_write_csv, every picture; a full folder refused, --force taken;
 * D_l specs; bad data refused with file and line and no folder made. */
static void fit_job(void) {
  printf("bm_kinetics_fit\n");
  char data[1024], out[512], path[1100], ref[600];
  example_path(data, sizeof data);
  path_in(out, sizeof out, "job/fit");
  bm_fit_options o = bm_fit_options_default();
  o.data_path = data;
  bm_fit_result res;
  bm_error err;
  bm_error_code rc = bm_kinetics_fit(&o, out, &res, &err);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  CHECK(rc == BM_OK && res.tables_written == 1 && res.notes.n == 0);

  bm_size_data d;
  bm_kp_table t;
  memset(&t, 0, sizeof t);
  CHECK(bm_size_data_read(data, &d, &err) == BM_OK);
  CHECK(bm_kp_fit_data(&d, NULL, &t, &err) == BM_OK);
  bm_size_data_free(&d);
  int same = res.table.n_conditions == t.n_conditions && res.table.n_quantiles == t.n_quantiles &&
             t.n_conditions == 14 && t.n_quantiles == 3;
  for (int c = 0; same && c < t.n_conditions; ++c)
    for (int q = 0; q < t.n_quantiles; ++q) {
      const bm_kp_fit *a = &res.table.conditions[c].fit[q], *b = &t.conditions[c].fit[q];
      same &= a->k == b->k && a->k_stderr == b->k_stderr && a->r2 == b->r2 && a->n == b->n &&
              !strcmp(res.table.conditions[c].name, t.conditions[c].name);
    }
  for (int q = 0; same && q < t.n_quantiles; ++q) same &= res.table.dl_um[q] == t.dl_um[q];
  printf("    %d conditions x %d quantiles, K_p the same bit for bit: %s\n", t.n_conditions,
         t.n_quantiles, same ? "yes" : "no");
  CHECK(same);

  path_in(ref, sizeof ref, "job_ref_fits.csv");
  CHECK(bm_kp_table_write_csv(ref, &t, &err) == BM_OK);
  snprintf(path, sizeof path, "%s/fits.csv", out);
  size_t n1 = 0, n2 = 0;
  char *a = read_whole(path, &n1), *b = read_whole(ref, &n2);
  CHECK(a && b && n1 == n2 && n1 > 0 && !memcmp(a, b, n1));
  free(a);
  free(b);
  bm_kp_table back;
  snprintf(path, sizeof path, "%s/fits.json", out);
  CHECK(bm_kp_table_read(path, &back, &err) == BM_OK);
  CHECK(back.n_conditions == t.n_conditions &&
        back.conditions[3].fit[1].k == t.conditions[3].fit[1].k);
  bm_kp_table_free(&back);

  /* Figs. 5 (4 diameters... 3: 1.5, 2, 3 mm), 6 (speeds with two or more
   * diameters: 800, 1200, 1800, 2400 rpm) and 7, for 3 quantiles. */
  int tmp = 0, pngs = count_files(out, ".png", &tmp);
  printf("    %d pictures reported, %d .png in the folder, %d .tmp left\n", res.n_pictures, pngs,
         tmp);
  /* (a build without cairo draws none, and says so by bm_plot_available) */
  CHECK(res.n_pictures == (bm_plot_available() ? 3 * (3 + 4 + 1) : 0) && pngs == res.n_pictures && tmp == 0);
  CHECK(!bm_plot_available() || (file_nonempty(out, "fit_D50_d2mm.png") && file_nonempty(out, "fit_D90_n1200rpm.png") &&
                                 file_nonempty(out, "kp_vs_speed_D10.png")));
  bm_fit_result_free(&res);

  /* the folder now holds files */
  rc = bm_kinetics_fit(&o, out, &res, &err);
  printf("    again without force: %s\n", err.message);
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "already holds files") && !res.tables_written);
  bm_fit_result_free(&res);
  const char *dl[] = {"D50=2.5", "D10=1.5"};
  o.dl = dl;
  o.n_dl = 2;
  o.force = 1;
  rc = bm_kinetics_fit(&o, out, &res, &err);
  CHECK(rc == BM_OK && res.table.dl_um[1] == 2.5 && res.table.dl_given[1] &&
        res.table.dl_um[0] == 1.5 && !res.table.dl_given[2] && res.table.dl_um[2] == t.dl_um[2]);
  bm_fit_result_free(&res);
  bm_kp_table_free(&t);

  /* D_l given wrongly */
  const char *bad_dl[][2] = {{"D50", "expected QUANTILE=MICROMETRES"},
                             {"D50=-1", "expected QUANTILE=MICROMETRES"},
                             {"D42=3", "has no such quantile column"},
                             {"D5=3", "has no such quantile column"}};
  path_in(out, sizeof out, "job/fit_bad");
  for (int i = 0; i < 4; ++i) {
    o.dl = bad_dl[i];
    o.n_dl = 1;
    rc = bm_kinetics_fit(&o, out, &res, &err);
    printf("    --dl %s: %s\n", bad_dl[i][0], err.message);
    CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, bad_dl[i][1]) && !exists(out));
    bm_fit_result_free(&res);
  }
  const char *twice[] = {"D50=2", "D50=3"};
  o.dl = twice;
  o.n_dl = 2;
  rc = bm_kinetics_fit(&o, out, &res, &err);
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "D50 is given twice") && !exists(out));
  bm_fit_result_free(&res);

  /* bad data: the file, line and column, no folder */
  path_in(path, sizeof path, "job_bad.csv");
  write_text(path, "condition,speed_rpm,bead_diameter_mm,time_min,D50_um\n"
                   "a,1200,2,0,50\n"
                   "a,1200,2,5,4O\n"
                   "a,1200,2,10,30\n");
  o = bm_fit_options_default();
  o.data_path = path;
  rc = bm_kinetics_fit(&o, out, &res, &err);
  char want[1200];
  snprintf(want, sizeof want, "%s:3: column 5 (D50_um): '4O' is not a number", path);
  printf("    bad data: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA && !strncmp(err.message, want, strlen(want)) && !exists(out) &&
        !res.tables_written);
  bm_fit_result_free(&res);
  path_in(path, sizeof path, "job_missing.csv");
  rc = bm_kinetics_fit(&o, out, &res, &err);
  CHECK(rc == BM_ERR_IO && strstr(err.message, "job_missing.csv") && !exists(out));
  bm_fit_result_free(&res);
}

/* A run folder as the simulation writes it (the keys bm_kp_run_read reads). */
static void fake_run(const char *dir, double rpm, double mm, const char *status, double e_w,
                     double se, double half1, double half2) {
  char path[700], text[1024];
  CHECK(mkdir(dir, 0700) == 0);
  snprintf(path, sizeof path, "%s/config.yaml", dir);
  snprintf(text, sizeof text,
           "chamber: {enabled: true}\nagitator: {speed_rpm: %g}\n"
           "beads: {diameter_mm: %g, count: 0, bulk_volume_cm3: 0}\n", rpm, mm);
  write_text(path, text);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  snprintf(text, sizeof text,
           "{\"status\": \"%s\", \"E_w_J_per_kg_s\": %.17g, \"E_w_stderr_J_per_kg_s\": %.17g,\n"
           " \"E_w_normal_J_per_kg_s\": %.17g, \"E_w_normal_stderr_J_per_kg_s\": %.17g,\n"
           " \"E_w_first_half_J_per_kg_s\": %.17g, \"E_w_second_half_J_per_kg_s\": %.17g}\n",
           status, e_w, se, 0.8 * e_w, 0.8 * se, half1, half2);
  write_text(path, text);
}

/* bm_kinetics_correlate and bm_kinetics_predict on the example's fit and
 * made-up runs: their files, the model bm_kp_model_fit gives, the notes
 * (unfinished, unsteady, unmatched, extrapolated), refusals. */
static void correlate_predict_jobs(void) {
  printf("bm_kinetics_correlate, bm_kinetics_predict\n");
  char data[1024], fits[600], r1[512], r2[512], r3[512], r4[512], out[512], path[1100];
  example_path(data, sizeof data);
  path_in(fits, sizeof fits, "job/fit/fits.json");
  path_in(r1, sizeof r1, "job_run1200");
  path_in(r2, sizeof r2, "job_run1800");
  path_in(r3, sizeof r3, "job_run2400");
  path_in(r4, sizeof r4, "job_run5000");
  fake_run(r1, 1200, 2, "finished", 2.0e5, 3e3, 1.99e5, 2.01e5);
  fake_run(r2, 1800, 2, "interrupted", 4.5e5, 5e3, 4.0e5, 5.0e5); /* halves 20 s.e. apart */
  fake_run(r3, 2400, 2, "finished", 8.0e5, 9e3, 7.98e5, 8.02e5);
  fake_run(r4, 5000, 2, "finished", 3.0e6, 2e4, 3.0e6, 3.0e6);
  const char *runs[] = {r1, r2, r3, r4};
  bm_correlate_options co = bm_correlate_options_default();
  co.fits_path = fits;
  co.run_dirs = runs;
  co.n_runs = 4;
  path_in(out, sizeof out, "job/model");
  bm_correlate_result cr;
  bm_error err;
  bm_error_code rc = bm_kinetics_correlate(&co, out, &cr, &err);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  CHECK(rc == BM_OK && cr.files_written && cr.model.n_points == 3 && cr.n_pictures == (bm_plot_available() ? 3 : 0));
  for (int i = 0; i < cr.notes.n; ++i)
    printf("    %s: %s\n", cr.notes.list[i].kind == BM_KIN_NOTE ? "note" : "warning",
           cr.notes.list[i].text);
  CHECK(cr.notes.n == 4);
  CHECK(has_note(&cr.notes, BM_KIN_WARNING, "status 'interrupted': E_w over a run that did not"));
  CHECK(has_note(&cr.notes, BM_KIN_WARNING, "E_w is not steady (halves 4e+05 and 5e+05"));
  CHECK(has_note(&cr.notes, BM_KIN_WARNING, "job_run5000 (5000 rpm, 2 mm) matches no condition"));
  CHECK(has_note(&cr.notes, BM_KIN_NOTE, "11 conditions without a run, left out: 2mm-600rpm"));
  CHECK(file_nonempty(out, "model.json") && file_nonempty(out, "correlation.csv") &&
        (!bm_plot_available() || (file_nonempty(out, "correlation_D10.png") && file_nonempty(out, "correlation_D90.png"))));
  /* the same model as the pieces give */
  bm_kp_table t;
  bm_kp_run rr[4];
  bm_kp_model m;
  CHECK(bm_kp_table_read(fits, &t, &err) == BM_OK);
  for (int i = 0; i < 4; ++i) CHECK(bm_kp_run_read(runs[i], BM_ENERGY_TOTAL, &rr[i], &err) == BM_OK);
  CHECK(bm_kp_model_fit(&t, 4, rr, -1, &m, NULL, &err) == BM_OK);
  int same = m.n_points == cr.model.n_points;
  for (int q = 0; same && q < m.n_quantiles; ++q)
    same &= m.linear[q].a == cr.model.linear[q].a && m.linear[q].b == cr.model.linear[q].b &&
            m.power[q].b == cr.model.power[q].b && m.chosen[q] == cr.model.chosen[q];
  CHECK(same && !strcmp(cr.model.fits_path, fits));
  bm_kp_model back;
  snprintf(path, sizeof path, "%s/model.json", out);
  CHECK(bm_kp_model_read(path, &back, &err) == BM_OK);
  CHECK(back.n_points == 3 && back.linear[1].a == m.linear[1].a && back.power[2].b == m.power[2].b);
  bm_kp_model_free(&back);
  size_t n = 0;
  snprintf(path, sizeof path, "%s/correlation.csv", out);
  char *csv = read_whole(path, &n);
  int lines = 0;
  for (size_t i = 0; csv && i < n; ++i) lines += csv[i] == '\n';
  CHECK(csv && lines == 1 + 3 && !strncmp(csv, "condition,run,speed_rpm,bead_diameter_mm,E_w_J_per_kg_s,", 56) &&
        strstr(csv, "\n2mm-1800rpm,"));
  free(csv);
  bm_correlate_result_free(&cr);

  /* refusals: a full folder, too few matched runs (no folder made) */
  rc = bm_kinetics_correlate(&co, out, &cr, &err);
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "already holds files") && !cr.files_written);
  bm_correlate_result_free(&cr);
  co.n_runs = 2;
  path_in(out, sizeof out, "job/model2");
  rc = bm_kinetics_correlate(&co, out, &cr, &err);
  printf("    two runs: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA && strstr(err.message, "2 conditions of 14 matched a run") &&
        !exists(out) && has_note(&cr.notes, BM_KIN_WARNING, "did not finish"));
  bm_correlate_result_free(&cr);

  /* predict the 1200 rpm run, compared with the data's 2mm-1200rpm */
  double times[61];
  for (int i = 0; i < 61; ++i) times[i] = i;
  bm_predict_options po = bm_predict_options_default();
  char model[600];
  path_in(model, sizeof model, "job/model/model.json");
  po.model_path = model;
  po.run_dir = r1;
  po.times = times;
  po.n_times = 61;
  po.data_path = data;
  path_in(out, sizeof out, "job/pred");
  bm_predict_result pr;
  rc = bm_kinetics_predict(&po, out, &pr, &err);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  CHECK(rc == BM_OK && pr.csv_written && pr.n_times == 61 && pr.n_quantiles == 3);
  CHECK(file_nonempty(out, "prediction.csv") && (!bm_plot_available() || file_nonempty(out, "prediction.png")));
  CHECK(pr.notes.n == 0 && !strcmp(pr.time_unit, "min"));
  CHECK(pr.measured_points == 8 && !strcmp(pr.measured_condition, "2mm-1200rpm"));
  int ok = 1;
  for (int q = 0; q < 3; ++q) {
    const bm_relation *rel = m.chosen[q] == BM_RELATION_POWER ? &m.power[q] : &m.linear[q];
    ok &= pr.k[q] == bm_relation_eval(rel, 2.0e5) && pr.relation[q] == m.chosen[q];
    ok &= pr.k_lo[q] <= pr.k[q] && pr.k[q] <= pr.k_hi[q] && pr.has_rms[q];
    /* the band's width: one standard error of K_p at the run's E_w, by the
     * delta method from the relation's covariance and E_w's own error */
    {
      const double x = pr.run.e_w, sx = pr.run.e_w_stderr;
      double want_lo, want_hi;
      if (rel->kind == BM_RELATION_POWER) {
        const double u = log(x), v = rel->cov[0] + 2.0 * u * rel->cov[1] + u * u * rel->cov[2] +
                                     (rel->b * sx / x) * (rel->b * sx / x);
        want_hi = pr.k[q] * exp(sqrt(v));
        want_lo = pr.k[q] / exp(sqrt(v));
      } else {
        const double se = sqrt(rel->cov[0] + 2.0 * x * rel->cov[1] + x * x * rel->cov[2] +
                               rel->b * rel->b * sx * sx);
        want_hi = pr.k[q] + se;
        want_lo = fmax(pr.k[q] - se, 0.0);
      }
      const double e_hi = fabs(pr.k_hi[q] - want_hi) / (want_hi - pr.k[q]);
      const double e_lo = fabs(pr.k_lo[q] - want_lo) / (pr.k[q] - want_lo);
      printf("    %s: band %.6g .. %.6g, delta method %.6g .. %.6g (E_w %.6g +- %.3g); off by %.2g "
             "and %.2g of its half-widths\n", pr.quantile_name[q], pr.k_lo[q], pr.k_hi[q], want_lo,
             want_hi, x, sx, e_lo, e_hi);
      ok &= sx > 0.0 && want_hi > pr.k[q] && e_hi < 1e-12 && e_lo < 1e-12; /* measured 0 */
      for (int i = 1; i < 61; ++i) /* the sizes' band: D with each end of K_p's */
        ok &= pr.d_lo_um[q * 61 + i] == bm_kp_size(m.d0_um[q], m.dl_um[q], pr.k_hi[q], 60.0 * i) &&
              pr.d_hi_um[q * 61 + i] == bm_kp_size(m.d0_um[q], m.dl_um[q], pr.k_lo[q], 60.0 * i) &&
              pr.d_lo_um[q * 61 + i] < pr.d_um[q * 61 + i];
    }
    ok &= pr.d_um[q * 61] == m.d0_um[q]; /* t = 0: D_0 */
    for (int i = 0; i < 61; ++i) {
      double D = pr.d_um[q * 61 + i];
      ok &= pr.d_lo_um[q * 61 + i] <= D && D <= pr.d_hi_um[q * 61 + i];
      ok &= D == bm_kp_size(m.d0_um[q], m.dl_um[q], pr.k[q], 60.0 * i);
      if (i) ok &= D < pr.d_um[q * 61 + i - 1];
    }
    printf("    %s: K_p %.4f (%.4f to %.4f), D at 60 min %.4g um, RMS vs measured %.3g um\n",
           pr.quantile_name[q], pr.k[q], pr.k_lo[q], pr.k_hi[q], pr.d_um[q * 61 + 60],
           pr.rms_um[q]);
    ok &= pr.rms_um[q] > 0 && pr.rms_um[q] < 10;
  }
  CHECK(ok);
  snprintf(path, sizeof path, "%s/prediction.csv", out);
  csv = read_whole(path, &n);
  lines = 0;
  for (size_t i = 0; csv && i < n; ++i) lines += csv[i] == '\n';
  CHECK(csv && lines == 1 + 61 && !strncmp(csv, "time_min,D10_um,D10_lo_um,D10_hi_um,", 36));
  CHECK(file_nonempty(out, "prediction.json"));
  free(csv);
  bm_predict_result_free(&pr);

  /* a run outside the correlated E_w and without a condition in the data,
   * in seconds and with the power relation */
  double secs[3] = {0, 60, 3600};
  po.run_dir = r4;
  po.times = secs;
  po.n_times = 3;
  po.time_unit = "s";
  po.relation = BM_RELATION_POWER;
  po.force = 1;
  rc = bm_kinetics_predict(&po, out, &pr, &err);
  for (int i = 0; i < pr.notes.n; ++i) printf("    warning: %s\n", pr.notes.list[i].text);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  CHECK(rc == BM_OK && pr.notes.n == 2 && pr.measured_points == 0 && !pr.has_rms[0]);
  CHECK(has_note(&pr.notes, BM_KIN_WARNING, "has no condition at 5000 rpm and 2 mm"));
  CHECK(has_note(&pr.notes, BM_KIN_WARNING, "is outside the correlated range"));
  CHECK(pr.relation[0] == BM_RELATION_POWER && !strcmp(pr.time_unit, "s") &&
        pr.d_um[2] == bm_kp_size(m.d0_um[0], m.dl_um[0], pr.k[0], 3600.0));
  bm_predict_result_free(&pr);

  /* refusals: times not rising, an unknown unit, a missing model; no folder */
  path_in(out, sizeof out, "job/pred2");
  double down[2] = {5, 1};
  po.times = down;
  po.n_times = 2;
  rc = bm_kinetics_predict(&po, out, &pr, &err);
  printf("    falling times: %s\n", err.message);
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "rising") && !exists(out));
  bm_predict_result_free(&pr);
  po.times = secs;
  po.n_times = 3;
  po.time_unit = "days";
  rc = bm_kinetics_predict(&po, out, &pr, &err);
  printf("    unit days: %s\n", err.message);
  CHECK(rc == BM_ERR_ARGUMENT && strstr(err.message, "'days'") && !exists(out));
  bm_predict_result_free(&pr);
  po.time_unit = NULL;
  po.model_path = fits; /* a fits file is not a model */
  rc = bm_kinetics_predict(&po, out, &pr, &err);
  printf("    fits.json as a model: %s\n", err.message);
  CHECK(rc == BM_ERR_DATA && strstr(err.message, "fits.json:") && strstr(err.message, "format") &&
        !exists(out));
  bm_predict_result_free(&pr);
  bm_kp_model_free(&m);
  bm_kp_table_free(&t);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/bm_kin_XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 2;
  }
  noise_free_normalised();
  noise_free_file();
  noisy_fits();
  relations_exact();
  relations_noisy();
  relations_errors();
  model_round_trip();
  bad_data();
  accepted_data();
  comma_name();
  run_folder();
  fit_job();
  correlate_predict_jobs();
  int rc = remove_tree(tmpdir);
  CHECK(rc == 0);
  return check_summary("test_kinetics");
}
