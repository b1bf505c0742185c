#include "mill/slurry.h"

#include <string.h>

#include "beadmill/geometry.h"
#include "core/error.h"

bm_error_code bm_slurry_init(bm_slurry *s, const bm_sim_def *def, const bm_frame *frame,
                             bm_error *err) {
  memset(s, 0, sizeof *s);
  const bm_slurry_def *d = &def->slurry;
  (void)err; /* no failure left here: the checks are bm_sim_def_check's */
  if (!d->enabled) return BM_OK;
  s->enabled = 1;
  s->rho = d->density_kg_m3;
  s->mu = d->viscosity_pa_s;
  s->field = d->field;
  s->drag_law = d->drag_law;
  s->buoyancy = d->buoyancy;
  s->pressure_gradient = d->pressure_gradient;
  if (!def->mill.enabled) {
    s->frame.axis[0] = 1.0; /* any frame: the still slurry has no direction */
    s->frame.e1[1] = 1.0;
    s->frame.e2[2] = 1.0;
    return BM_OK;
  }
  s->frame = *frame;
  s->r_i = 0.5 * def->mill.shaft_diameter_m;
  s->r_o = 0.5 * def->mill.chamber_diameter_m;
  s->t_s = def->mill.shaft_start_m;
  s->length = def->mill.chamber_length_m;
  s->lid_layer = d->lid_layer_m;
  const double q = d->flow_rate_m3_s;
  s->u_gap = q / (BM_PI * s->r_o * s->r_o);
  s->u_annulus = q / (BM_PI * (s->r_o * s->r_o - s->r_i * s->r_i));
  s->couette_k = s->r_i * s->r_i / (s->r_o * s->r_o - s->r_i * s->r_i);
  s->inv_t_s = s->t_s > 0.0 ? 1.0 / s->t_s : 0.0;
  s->inv_lid = s->lid_layer > 0.0 ? 1.0 / s->lid_layer : 0.0;
  return BM_OK;
}

bm_error_code bm_slurry_field(const bm_sim_def *def, double t, int n, const double *x, double *u,
                              bm_error *err) {
  bm_frame frame = {{0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  if (def->mill.enabled) {
    for (int k = 0; k < 3; ++k) frame.origin[k] = def->mill.origin_m[k];
    bm_mill_frame(&def->mill, frame.axis, frame.e1, frame.e2);
  }
  bm_slurry s;
  bm_error_code rc = bm_slurry_init(&s, def, &frame, err);
  if (rc) return rc;
  if (!s.enabled) return bm_error_set(err, BM_ERR_CASE, "slurry.enabled: the case is dry");
  const double omega = bm_mill_agitator_speed(&def->mill, t);
  for (int i = 0; i < n; ++i) {
    double acc[3];
    bm_slurry_velocity(&s, &x[3 * i], omega, &u[3 * i], acc);
  }
  return BM_OK;
}
