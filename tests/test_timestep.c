/* How many time steps per contact keep the measured coefficient of
 * restitution within 0.01 of the set value, for e = 0.1 to 0.95, head-on
 * bead-wall and bead-bead impacts of a 2 mm bead at 0.5 and 5 m/s, for every
 * contact model of the table (the damping must make e independent of the
 * speed, and of the step once it is fine enough).
 *
 * For each steps-per-contact N the step is dt = tc / N, tc the elastic
 * duration of that very contact (bm_contact_duration; bead-wall lasts
 * 2^(1/5) longer than bead-bead, so N is the wall contact's own resolution,
 * not the engine's steps_per_contact, which takes the shortest pair: N = 5 on
 * a wall is refused). Each sim holds N_PHASE impacts side by side, the touch
 * 1 to 2 steps after the start (phases of the contact against the step
 * grid, spread over one step; the worst counts, for every contact must be
 * right). The table gives the largest |e_measured - e_set| over phases and
 * speeds, and their mean; N_min(model) is the smallest N of the list (and of
 * a few larger ones, measured while a model has none) at which every e,
 * bead-bead and bead-wall, is within 0.01; N* the same found between the
 * columns from the error's 1/N fall. The test fails when the error at
 * N = bm_auto_steps_per_contact(model, e) (the steps per contact of
 * run.dt_s: auto) exceeds 0.01 anywhere, at either speed. */
#include <string.h>
#include <time.h>

#include "check.h"
#include "engine/contact_law.h"
#include "engine/material.h"
#include "scene.h"


#define N_E 8
#define N_N 10   /* the list asked for */
#define N_X 5    /* beyond it, measured only for a model not yet within tol */
#define N_V 2
#define N_PHASE 16
static const double es[N_E] = {0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95};
static const int ns[N_N + N_X] = {5, 6, 8, 10, 12, 15, 20, 25, 30, 40, 50, 60, 70, 80, 100};
static const double vs[N_V] = {0.5, 5.0};
static const double tol = 0.01, diameter = 2e-3;

/* Elastic duration of the impact at v: two equal beads (wall = 0) or a bead
 * on a floor of the same material (wall = 1). */
static double duration(const bm_sim_def *def, double v, int wall) {
  bm_materials mats;
  bm_error err;
  if (bm_materials_init(&mats, def, &err) != BM_OK) {
    fprintf(stderr, "bm_materials_init: %s\n", err.message);
    exit(2);
  }
  const double r = 0.5 * diameter;
  const double mass = mats.def[0].density_kg_m3 * 4.0 / 3.0 * BM_PI * r * r * r;
  bm_contact_law law = {.model = def->contact_model,
                        .linear_kn = def->linear_stiffness_n_m,
                        .linear_kt_ratio = def->linear_tangential_ratio,
                        .v_ref = v,
                        .dt = def->dt_s};
  return wall ? bm_contact_duration(&law, &mats.pair[0][0], r, mass, v)
              : bm_contact_duration(&law, &mats.pair[0][0], 0.5 * r, 0.5 * mass, v);
}

static bm_sim_def impact_def(bm_contact_model model, double e, double v) {
  bm_sim_def def = scene_def(e, 0.0);
  def.contact_model = model;
  def.impact_speed_m_s = v;
  return def;
}

/* tcs[m][l][wall]: the elastic duration of each impact (it does not depend
 * on e), found once: the damping of a restitution costs milliseconds to find
 * and every sim finds it anew */
static double tcs[BM_CONTACT_MODEL_COUNT][N_V][2];

/* |e_measured - e| of head-on impacts at v with n steps per contact:
 * N_PHASE of them side by side in one sim, far apart, the touch (1 + phase)
 * steps after the start for phases spread over (0, 1); out[p]. NAN for all
 * when the sim refuses the step (fewer than 5 steps on its shortest pair:
 * the bead-bead one, shorter than the wall's), for one still in contact or
 * stopped at the end. */
static void impacts(int m, double e, int l, int wall, int n, double out[N_PHASE]) {
  const double v = vs[l], d = diameter;
  bm_sim_def def = impact_def(bm_contact_models[m].model, e, v);
  /* a hair under tc / n, so that n = 5 is not refused by round-off */
  def.dt_s = tcs[m][l][wall] / (n * (1.0 + 1e-9));
  for (int p = 0; p < N_PHASE; ++p) out[p] = NAN;
  /* refused for sure (the engine checks the bead's contact with itself,
   * shorter than the wall's): do not pay for the set-up */
  if (tcs[m][l][0] / def.dt_s < 5.0) return;
  bm_bead_def beads[2 * N_PHASE];
  memset(beads, 0, sizeof beads);
  for (int p = 0; p < N_PHASE; ++p) {
    const double gap = (1.0 + (p + 0.5) / N_PHASE) * v * def.dt_s, y = 3.0 * d * p;
    if (wall) {
      beads[p] = (bm_bead_def){.position_m = {0, y, 0.5 * d + gap}, .velocity_m_s = {0, 0, -v},
                               .diameter_m = d};
    } else {
      beads[2 * p] = (bm_bead_def){.position_m = {0, y, 0}, .velocity_m_s = {0.5 * v, 0, 0},
                                   .diameter_m = d};
      beads[2 * p + 1] = (bm_bead_def){
          .position_m = {d + gap, y, 0}, .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d};
    }
  }
  if (wall) {
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
  }
  def.beads = beads;
  def.n_beads = wall ? N_PHASE : 2 * N_PHASE;
  bm_error err;
  bm_sim *s = bm_sim_create(&def, &err);
  if (!s) return;
  /* the touch after < 2 steps, the contact about n (less with damping), and
   * a margin: then the beads fly apart at constant speed (no gravity) */
  bm_sim_step(s, 3 * n + 10);
  const double *x = bm_sim_positions(s), *vel = bm_sim_velocities(s);
  for (int p = 0; p < N_PHASE && bm_sim_status(s) == BM_STATUS_RUNNING; ++p) {
    double sep, got;
    if (wall) {
      const int i = bm_sim_bead_index(s, p);
      sep = x[3 * i + 2] - 0.5 * d;
      got = vel[3 * i + 2] / v;
    } else {
      const int i = bm_sim_bead_index(s, 2 * p), j = bm_sim_bead_index(s, 2 * p + 1);
      sep = x[3 * j] - x[3 * i] - d;
      got = (vel[3 * j] - vel[3 * i]) / v;
    }
    if (sep > 0.0) out[p] = fabs(got - e);
  }
  bm_sim_free(s);
}

/* Whether column j is measured at speed l: 5 m/s everywhere, 0.5 m/s at
 * every other column of the list (6, 10, 15, 25, 40): the error does not
 * depend on the speed (the largest difference is printed) and each sim costs
 * milliseconds to set up (the damping of its restitution is found anew). */
static int at_speed(int j, int l) { return l == N_V - 1 || (j < N_N && j % 2 == 1); }

/* The worst of the phases, NAN when any is. */
static double worst_of(const double *a, int n) {
  double w = 0.0;
  for (int i = 0; i < n; ++i)
    if (!(a[i] <= w)) w = isnan(w) ? w : a[i];
  return w;
}
static double mean_of(const double *a, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i];
  return s / n;
}

int main(void) {
  const clock_t t0 = clock();
  enum { M = BM_CONTACT_MODEL_COUNT, NJ = N_N + N_X };
  for (int m = 0; m < M; ++m)
    for (int l = 0; l < N_V; ++l)
      for (int wall = 0; wall < 2; ++wall) {
        bm_sim_def def = impact_def(bm_contact_models[m].model, 0.5, vs[l]);
        tcs[m][l][wall] = duration(&def, vs[l], wall);
      }
  /* the duration used here is the engine's: for two beads the shortest pair,
   * the report's contact_time_s */
  for (int m = 0; m < M; ++m)
    for (int l = 0; l < N_V; ++l) {
      bm_sim_def def = impact_def(bm_contact_models[m].model, 0.5, vs[l]);
      def.dt_s = 1e-9;
      bm_bead_def beads[2] = {{.position_m = {0, 0, 0}, .diameter_m = diameter},
                              {.position_m = {2 * diameter, 0, 0}, .diameter_m = diameter}};
      def.beads = beads;
      def.n_beads = 2;
      bm_sim *s = scene_create(&def);
      printf("%s, v = %g m/s: bead-bead %.4g s, bead-wall %.4g s\n", bm_contact_models[m].name,
             vs[l], tcs[m][l][0], tcs[m][l][1]);
      CHECK_REL(tcs[m][l][0], bm_sim_timestep(s).contact_time_s, 1e-12);
      bm_sim_free(s);
    }

  /* worst[m][wall][k][j][l]: the worst phase; mean[..]: their mean over
   * phases and speeds; NAN = not measured, refused or unfinished */
  static double worst[M][2][N_E][NJ][N_V], mean[M][2][N_E][NJ];
  int measured[M][NJ], n_min[M], n_min_mean[M];
  for (int m = 0; m < M; ++m) {
    n_min[m] = n_min_mean[m] = 0;
    for (int j = 0; j < NJ; ++j) {
      measured[m][j] = j < N_N || !n_min[m];
      int all = 1, all_mean = 1;
      for (int wall = 0; wall < 2; ++wall)
        for (int k = 0; k < N_E; ++k) {
          double sum = 0.0;
          int n_sum = 0;
          for (int l = 0; l < N_V; ++l) {
            double out[N_PHASE];
            const int run = measured[m][j] && at_speed(j, l);
            if (run) impacts(m, es[k], l, wall, ns[j], out);
            else for (int p = 0; p < N_PHASE; ++p) out[p] = NAN;
            worst[m][wall][k][j][l] = worst_of(out, N_PHASE);
            if (!run) continue;
            sum += mean_of(out, N_PHASE);
            ++n_sum;
            if (!(worst[m][wall][k][j][l] <= tol)) all = 0;
          }
          mean[m][wall][k][j] = n_sum ? sum / n_sum : NAN;
          if (!(mean[m][wall][k][j] <= tol)) all_mean = 0;
        }
      if (all && !n_min[m]) n_min[m] = ns[j];
      if (all_mean && !n_min_mean[m]) n_min_mean[m] = ns[j];
    }
  }

  printf("\n|e_measured - e_set|, the worst of %d phases of the touch against the step and of\n"
         "v = 5 m/s and 0.5 m/s (that at N = 6, 10, 15, 25, 40), per steps per contact N (the\n"
         "contact's own elastic duration / dt; - = not measured, refuse = the sim refuses the step)\n",
         N_PHASE);
  printf("%-14s %-4s %-5s", "model", "pair", "e");
  for (int j = 0; j < NJ; ++j) printf(" %6d", ns[j]);
  printf("\n");
  for (int m = 0; m < M; ++m)
    for (int wall = 0; wall < 2; ++wall)
      for (int k = 0; k < N_E; ++k) {
        printf("%-14s %-4s %-5g", bm_contact_models[m].name, wall ? "wall" : "bead", es[k]);
        for (int j = 0; j < NJ; ++j) {
          const double a = worst[m][wall][k][j][0], b = worst[m][wall][k][j][1];
          const double w = at_speed(j, 0) ? fmax(a, b) + 0.0 * (a + b) : b; /* NAN sticks */
          if (!measured[m][j]) printf(" %6s", "-");
          else if (isnan(w)) printf(" %6s", "refuse");
          else printf(" %6.4f", w);
        }
        printf("\n");
      }
  printf("\nthe same, the mean over the phases (and the speeds)\n");
  for (int m = 0; m < M; ++m)
    for (int wall = 0; wall < 2; ++wall)
      for (int k = 0; k < N_E; ++k) {
        printf("%-14s %-4s %-5g", bm_contact_models[m].name, wall ? "wall" : "bead", es[k]);
        for (int j = 0; j < NJ; ++j) {
          const double w = mean[m][wall][k][j];
          if (!measured[m][j]) printf(" %6s", "-");
          else if (isnan(w)) printf(" %6s", "refuse");
          else printf(" %6.4f", w);
        }
        printf("\n");
      }
  /* speed independence: the largest difference of the worst phase between
   * the speeds */
  double dv = 0.0;
  for (int m = 0; m < M; ++m)
    for (int wall = 0; wall < 2; ++wall)
      for (int k = 0; k < N_E; ++k)
        for (int j = 0; j < NJ; ++j) {
          const double a = worst[m][wall][k][j][0], b = worst[m][wall][k][j][1];
          if (!isnan(a) && !isnan(b) && fabs(a - b) > dv) dv = fabs(a - b);
        }
  printf("\nlargest difference of the error between 0.5 and 5 m/s: %.2g\n", dv);
  CHECK(dv <= 1e-6);

  /* between the columns: the error falls as 1/N (first order), so the last
   * failing column j gives N* = N_j err_j / tol */
  double n_est[M], worst_est = 0.0;
  for (int m = 0; m < M; ++m) {
    n_est[m] = NAN;
    for (int j = 1; j < NJ; ++j)
      if (ns[j] == n_min[m]) {
        double e_max = 0.0;
        for (int wall = 0; wall < 2; ++wall)
          for (int k = 0; k < N_E; ++k)
            for (int l = 0; l < N_V; ++l)
              if (worst[m][wall][k][j - 1][l] > e_max) e_max = worst[m][wall][k][j - 1][l];
        n_est[m] = fmin(ns[j - 1] * e_max / tol, ns[j]);
      }
    if (!(n_est[m] <= worst_est)) worst_est = n_est[m];
  }
  int worst_n_min = 0;
  for (int m = 0; m < M; ++m) {
    printf("N_min(%s) = ", bm_contact_models[m].name);
    if (n_min[m]) printf("%d", n_min[m]);
    else printf("> %d", ns[NJ - 1]);
    printf(" (the worst phase); ");
    if (n_min_mean[m]) printf("%d", n_min_mean[m]);
    else printf("> %d", ns[NJ - 1]);
    printf(" (the mean over phases); from the 1/N fall, N* = %.1f\n", n_est[m]);
    const int nm = n_min[m] ? n_min[m] : 1000;
    if (nm > worst_n_min) worst_n_min = nm;
  }
  printf("N_min of the worst model = %d (N* = %.1f)\n", worst_n_min, worst_est);

  /* the assertion: at the auto steps per contact every case is within tol,
   * each speed on its own, the worst phase */
  for (int m = 0; m < M; ++m)
    for (int wall = 0; wall < 2; ++wall)
      for (int k = 0; k < N_E; ++k)
        for (int l = 0; l < N_V; ++l) {
          const int n_auto = bm_auto_steps_per_contact(bm_contact_models[m].model, es[k]);
          int auto_j = -1;
          for (int j = 0; j < NJ; ++j)
            if (ns[j] == n_auto) auto_j = j;
          double w;
          if (auto_j >= 0 && measured[m][auto_j] && at_speed(auto_j, l)) {
            w = worst[m][wall][k][auto_j][l];
          } else {
            double out[N_PHASE];
            impacts(m, es[k], l, wall, n_auto, out);
            w = worst_of(out, N_PHASE);
          }
          if (!(w <= tol))
            printf("  at N = %d: %s %s e = %g v = %g m/s: error %.4f > %.2f\n",
                   n_auto, bm_contact_models[m].name, wall ? "wall" : "bead",
                   es[k], vs[l], w, tol);
          CHECK(w <= tol);
        }
  printf("run time %.2f s (CPU)\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
  return check_summary("test_timestep");
}
