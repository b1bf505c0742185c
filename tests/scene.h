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
