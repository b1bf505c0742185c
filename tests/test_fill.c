/* A random box fill that cannot fit is refused before a bead is placed, with
 * the keys, the solid fraction asked and the limit; one that comes near its
 * limit stops once the rest cannot be placed in the attempts allowed, and a
 * long fill reports its progress. Before, a fill of 20,000 beads at 0.87
 * tried its 2e7 attempts (5 to 13 s) and one of 100,000 at 0.35 its 1e8 (2 min),
 * both in silence. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "scene.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* count beads of 2 mm in the box [0, a] x [0, a] x [0, h] (metres), no walls */
static bm_sim_def box_def(int count, double a, double h) {
  bm_sim_def d = scene_def(0.8, 0.2);
  d.fill.count = count;
  d.fill.diameter_m = 2e-3;
  for (int k = 0; k < 3; ++k) d.fill.box_min_m[k] = 0.0;
  d.fill.box_max_m[0] = d.fill.box_max_m[1] = a;
  d.fill.box_max_m[2] = h;
  return d;
}

static double fraction(int count, double a, double h) {
  return count * 3.14159265358979323846 / 6.0 * 8e-9 / (a * a * h);
}

#ifndef OLD_BUILD
static int progress_calls, progress_bad;
static void on_progress(int placed, int count, long long attempts, long long max_attempts, void *user) {
  (void)user;
  if (progress_calls++ == 0)
    printf("  progress: %d of %d placed, %lld of %lld attempts\n", placed, count, attempts, max_attempts);
  if (placed < 0 || placed > count || attempts <= 0 || attempts > max_attempts) progress_bad = 1;
}
#endif

int main(void) {
  /* 1. far above jamming (0.87 of a 20 x 20 x 30 bead box): refused at once */
  {
    bm_sim_def d = box_def(20000, 0.04, 0.06);
    bm_error err = {0};
    double t0 = now_s();
    bm_sim *s = bm_sim_create(&d, &err);
    double t = now_s() - t0;
    printf("20000 beads, fraction %.3f: %.3f s: %s\n", fraction(20000, 0.04, 0.06), t, err.message);
    CHECK(s == NULL);
    bm_sim_free(s);
    CHECK(strstr(err.message, "beads.count: 20000 beads of 2 mm are a solid fraction of 0.873 of the box "
                              "(beads.box_min_m/box_max_m, 96 cm^3), above 0.383") != NULL);
    /* nothing placed: the time of the check, not of 2e7 attempts (13 s before) */
    CHECK(t < 1.0);
  }
  /* 2. just above jamming, 0.393: refused too */
  {
    bm_sim_def d = box_def(9000, 0.04, 0.06);
    bm_error err = {0};
    bm_sim *s = bm_sim_create(&d, &err);
    printf("9000 beads, fraction %.3f: %s\n", fraction(9000, 0.04, 0.06), err.message);
    CHECK(s == NULL && strstr(err.message, "solid fraction of 0.393") && strstr(err.message, "above 0.383"));
    bm_sim_free(s);
  }
  /* 3. a box under 10 beads wide (4 x 4 x 50 beads): the bound is random
   * close packing; 0.45 is not refused up front, the fill tries and fails
   * (it places about 0.3) */
  {
    const int n = 0.45 / fraction(1, 0.008, 0.1);
    bm_sim_def d = box_def(n, 0.008, 0.1);
    bm_error err = {0};
    bm_sim *s = bm_sim_create(&d, &err);
    printf("%d beads in a narrow box, fraction %.3f: %s\n", n, fraction(n, 0.008, 0.1), err.message);
    CHECK(s == NULL && strstr(err.message, "placed only") && !strstr(err.message, "above 0."));
    bm_sim_free(s);
    /* the same box at 0.65: above random close packing, refused at once */
    const int m = 0.65 / fraction(1, 0.008, 0.1);
    d = box_def(m, 0.008, 0.1);
    s = bm_sim_create(&d, &err);
    printf("%d beads in a narrow box, fraction %.3f: %s\n", m, fraction(m, 0.008, 0.1), err.message);
    CHECK(s == NULL && strstr(err.message, "above 0.640, random close packing (the box is under 10 beads wide)"));
    bm_sim_free(s);
  }
  /* 4. between what the fill reaches (0.33 in a box 10 beads wide) and
   * jamming: 0.37 stops early, once the rate of the last attempts cannot
   * place the rest in the attempts left */
  {
    const int n = 0.37 / fraction(1, 0.02, 0.02);
    bm_sim_def d = box_def(n, 0.02, 0.02);
    bm_error err = {0};
    double t0 = now_s();
    bm_sim *s = bm_sim_create(&d, &err);
    printf("%d beads, fraction %.3f: %.3f s: %s\n", n, fraction(n, 0.02, 0.02), now_s() - t0, err.message);
    CHECK(s == NULL && strstr(err.message, "placed only") && strstr(err.message, "stopped after"));
    long long tried = 0, allowed = 0;
    const char *p = strstr(err.message, "stopped after ");
    if (p) sscanf(p, "stopped after %lld attempts", &tried);
    p = strstr(err.message, "cannot be placed in the ");
    if (p) sscanf(p, "cannot be placed in the %lld allowed", &allowed);
    printf("  %lld attempts of %lld allowed\n", tried, allowed);
    CHECK(allowed == 1000LL * n + 100000 && tried > 0 && tried < allowed);
    bm_sim_free(s);
  }
#ifndef OLD_BUILD
  /* 5. a fill that takes over a second (7,500 beads at 0.327 in the box
   * 20 beads wide, near the 0.34 it reaches) reports its progress and
   * succeeds */
  {
    const double every = 0.05;
    bm_fill_set_progress(on_progress, NULL, every);
    const int n = 7500;
    bm_sim_def d = box_def(n, 0.04, 0.06);
    bm_error err = {0};
    double t0 = now_s();
    bm_sim *s = bm_sim_create(&d, &err);
    double t = now_s() - t0;
    printf("%d beads, fraction %.3f: %.3f s, %d progress calls %s\n", n, fraction(n, 0.04, 0.06), t,
           progress_calls, s ? "" : err.message);
    CHECK(s != NULL && bm_sim_bead_count(s) == n);
    CHECK(!progress_bad);
    /* one call each 0.05 s, the first after 0.05 s (checked each 20,000
     * attempts, about 2 ms: within a few of t / 0.05) */
    printf("  %d calls in %.3f s at one each %.2f s\n", progress_calls, t, every);
    CHECK(progress_calls >= 1 && progress_calls >= (int)(0.7 * t / every) - 2 && progress_calls <= (int)(t / every) + 1);
    bm_sim_free(s);
    bm_fill_set_progress(NULL, NULL, 0.0);
  }
#endif
  return check_summary("test_fill");
}
