/* The steady-state rules of the statistics (statistics.h): MSER-5 finds the
 * end of a synthetic start-up transient (a decaying start plus noise) within
 * its stated accuracy and calls a pure trend unsteady; the batch means pick
 * batches long enough to be uncorrelated. */
#include <math.h>
#include <stdlib.h>

#include "beadmill/statistics.h"
#include "check.h"

/* Gaussian noise from a fixed generator (Box-Muller on a 64-bit LCG). */
static unsigned long long lcg = 12345;
static double uniform(void) {
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((double)(lcg >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2.0 * log(uniform())) * cos(2.0 * 3.14159265358979 * uniform()); }

int main(void) {
  enum { N = 1000 };
  static double x[N];
  /* a transient A exp(-i / tau) on 1 with noise sigma: it falls to the
   * noise at i1 = tau ln(A / sigma); the truncation must fall within a
   * factor of two of i1 (the stated accuracy, docs/model.md), for every one
   * of 50 series */
  const double A = 5.0, tau = 40.0, sigma = 0.3;
  const double i1 = tau * log(A / sigma), i10 = 2.0 * i1;
  int ok = 0, lo = N, hi = 0;
  for (int trial = 0; trial < 50; ++trial) {
    for (int i = 0; i < N; ++i) x[i] = 1.0 + A * exp(-i / tau) + sigma * gauss();
    int steady;
    const int d = bm_mser_truncation(x, N, BM_MSER_BATCH, &steady);
    ok += steady && d >= 0.5 * i1 && d <= i10;
    if (d < lo) lo = d;
    if (d > hi) hi = d;
  }
  printf("decaying start: truncations %d..%d (the transient = the noise at %.0f)\n", lo, hi, i1);
  CHECK(ok == 50);
  /* pure noise: steady, truncation early */
  for (int i = 0; i < N; ++i) x[i] = 1.0 + sigma * gauss();
  int steady;
  int d = bm_mser_truncation(x, N, BM_MSER_BATCH, &steady);
  printf("noise: truncation %d, steady %d\n", d, steady);
  CHECK(steady && d <= N / 4);
  /* a pure trend (and a slow decay that never levels off): unsteady */
  for (int i = 0; i < N; ++i) x[i] = 1.0 - 1e-3 * i + 0.05 * sigma * gauss();
  d = bm_mser_truncation(x, N, BM_MSER_BATCH, &steady);
  printf("trend: truncation %d, steady %d\n", d, steady);
  CHECK(!steady);
  for (int i = 0; i < N; ++i) x[i] = 1.0 + A * exp(-i / (3.0 * N)) + 0.1 * sigma * gauss();
  d = bm_mser_truncation(x, N, BM_MSER_BATCH, &steady);
  printf("slow decay: truncation %d, steady %d\n", d, steady);
  CHECK(!steady);
  /* too short a series: never steady */
  d = bm_mser_truncation(x, 40, BM_MSER_BATCH, &steady);
  CHECK(d == 0 && !steady);

  /* batch means: white noise is uncorrelated at 30 batches, and the error
   * is sigma / sqrt(N) within 30 % (the error of an error from 30 batches) */
  double mean, se, lag1;
  int unc;
  for (int i = 0; i < N; ++i) x[i] = 2.0 + sigma * gauss();
  int b = bm_batch_means_uncorrelated(x, N, &mean, &se, &lag1, &unc);
  printf("white: %d batches, lag1 %.3f, stderr %.4g (sigma/sqrt(N) = %.4g)\n", b, lag1, se, sigma / sqrt(N));
  CHECK(b == 30 && unc);
  CHECK_REL(se, sigma / sqrt((double)N), 0.3);
  /* AR(1) with a correlation time of ~30 values: 30 batches of 33 are
   * correlated; fewer, longer batches are taken, and the error is the
   * AR(1)'s sigma_x sqrt((1 + phi) / (1 - phi) / N) within 40 % */
  const double phi = 0.97;
  double y = 0.0;
  for (int i = 0; i < 10 * N; ++i) {
    y = phi * y + sigma * gauss();
    if (i >= 9 * N) x[i - 9 * N] = y;
  }
  b = bm_batch_means_uncorrelated(x, N, &mean, &se, &lag1, &unc);
  const double sx = sigma / sqrt(1.0 - phi * phi), want = sx * sqrt((1.0 + phi) / (1.0 - phi) / N);
  printf("AR(1) phi = %.2f: %d batches, lag1 %.3f, uncorrelated %d, stderr %.4g (want %.4g)\n", phi, b,
         lag1, unc, se, want);
  CHECK(b < 30);
  CHECK(se > 0.6 * want && se < 1.4 * want);

  /* Student's t: the table's 97.5 % quantiles, checked by integrating the
   * density from 0 to q (Simpson, 20,000 intervals): 0.475 within 2e-4 (the
   * table has 3 decimals) */
  int t_ok = 0;
  for (int dof = 1; dof <= 30; ++dof) {
    const double q = bm_student_t975(dof), nu = dof;
    const double c = exp(lgamma(0.5 * (nu + 1)) - lgamma(0.5 * nu)) / sqrt(nu * 3.14159265358979);
    const int m = 20000;
    double sum = 0.0;
    for (int i = 0; i <= m; ++i) {
      const double u = q * i / m, f = c * pow(1.0 + u * u / nu, -0.5 * (nu + 1));
      sum += f * (i == 0 || i == m ? 1 : i % 2 ? 4 : 2);
    }
    const double area = sum * q / m / 3.0;
    t_ok += fabs(area - 0.475) < 2e-4;
    if (fabs(area - 0.475) >= 2e-4) printf("t975(%d) = %.3f: area %.5f\n", dof, q, area);
  }
  printf("Student t 97.5 %% quantiles: %d of 30 within 2e-4 of 0.475\n", t_ok);
  CHECK(t_ok == 30);
  CHECK(isnan(bm_student_t975(0)));

  /* the trend test, 10 batches of 20 values. White noise of 5 % per value
   * (a drift's standard error is then 1.2 %, so 3 % is 2.5 of them): found
   * in at most 5 % of 200 series (the test's level); of 2 % (3 % is 6
   * standard errors): never. A fall of 20 % across the window is found in
   * every series; a fall of 1 % under noise of 0.1 % is significant but
   * within the tolerance, so not a trend */
  int false_pos = 0, false_pos2 = 0, found = 0, small = 0;
  double drift, tt;
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < 200; ++i) x[i] = 1.0 + 0.05 * gauss();
    false_pos += bm_trend_test(x, 200, 10, 0.03, &drift, &tt);
    for (int i = 0; i < 200; ++i) x[i] = 1.0 + 0.02 * gauss();
    false_pos2 += bm_trend_test(x, 200, 10, 0.03, &drift, &tt);
    for (int i = 0; i < 200; ++i) x[i] = 1.1 - 0.2 * i / 199.0 + 0.05 * gauss();
    found += bm_trend_test(x, 200, 10, 0.03, &drift, &tt) && drift < -0.15 && drift > -0.25;
    for (int i = 0; i < 200; ++i) x[i] = 1.005 - 0.01 * i / 199.0 + 0.001 * gauss();
    small += !bm_trend_test(x, 200, 10, 0.03, &drift, &tt) && fabs(tt) > 2.306;
  }
  printf("trend test, 200 series each: noise of 5 %% %d found, of 2 %% %d, a 20 %% fall %d found, a "
         "significant 1 %% fall %d left within 3 %%\n", false_pos, false_pos2, found, small);
  CHECK(false_pos <= 10);
  CHECK(false_pos2 == 0);
  CHECK(found == 200);
  CHECK(small == 200);
  /* the run that asked for it (3 mm beads, 1000 rpm): 10 batches falling
   * 19 % with t = -3.2 after MSER-5 called the window steady (its timeseries.csv,
   * 0.025 to 0.05 s, 5 rows a batch) */
  const double ew3[10] = {54.3, 55.4, 51.9, 54.9, 55.3, 51.0, 50.3, 54.4, 45.3, 44.7}; /* kJ/(kg s) */
  int trend = bm_trend_test(ew3, 10, 10, 0.03, &drift, &tt);
  printf("3 mm, 1000 rpm batch means: drift %+.1f %%, t %.2f, trend %d\n", 100 * drift, tt, trend);
  CHECK(trend);
  CHECK(!bm_trend_test(ew3, 10, 2, 0.03, &drift, &tt) && isnan(drift));
  return check_summary("test_steady");
}
