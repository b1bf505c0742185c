/* Shared set-ups for the physics tests: small scenes built in code. */
#ifndef BM_TEST_SCENE_H
#define BM_TEST_SCENE_H

#include <stdlib.h>
#include <string.h>

#include "beadmill/beadmill.h"

/* A definition with no gravity, frictionless, restitution e. */
static inline bm_sim_def scene_def(double e, double friction) {
  bm_sim_def d = bm_sim_def_default();
  d.gravity_m_s2[2] = 0.0;
  d.default_interaction.restitution = e;
  d.default_interaction.friction = friction;
  d.threads = 1;
  return d;
}

static inline bm_sim *scene_create(const bm_sim_def *d) {
  bm_error err;
  bm_sim *s = bm_sim_create(d, &err);
  if (!s) {
    fprintf(stderr, "bm_sim_create: %s\n", err.message);
    exit(2);
  }
  return s;
}

/* Plane walls of the cube [0, L]^3: the four sides and the floor, and the
 * lid when closed. */
static inline void scene_box(bm_sim_def *d, double L, int closed) {
  const double n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  d->n_planes = closed ? 6 : 5;
  for (int w = 0; w < d->n_planes; ++w) {
    d->planes[w] = (bm_plane_def){.name = "side"};
    for (int k = 0; k < 3; ++k) {
      d->planes[w].normal[k] = n[w][k];
      d->planes[w].point_m[k] = n[w][k] < 0 ? L : 0.0;
    }
  }
}

/* Hertz for a head-on impact at approach speed v: peak overlap, peak force,
 * and duration t_c = 2.94322 delta_max / v (the integral of the elastic
 * equation, 2 * 1.47161). */
static inline void hertz_analytic(double y_star, double r_star, double m_star, double v,
                                  double *dmax, double *fmax, double *tc) {
  *dmax = pow(15.0 * m_star * v * v / (16.0 * y_star * sqrt(r_star)), 0.4);
  *fmax = 4.0 / 3.0 * y_star * sqrt(r_star) * pow(*dmax, 1.5);
  *tc = 2.94322 * *dmax / v;
}

#endif
