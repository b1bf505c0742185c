/* Internal: the slurry (MODEL.md section 4): its circular flow, and the drag,
 * buoyancy and pressure-gradient forces it puts on a bead. */
#ifndef BM_SLURRY_H
#define BM_SLURRY_H

#include <float.h>
#include <math.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "core/vec.h"
#include "mill/walls.h"

typedef struct bm_slurry {
  int enabled;
  double rho, mu;          /* kg/m3, Pa s */
  bm_flow_field field;
  bm_drag_law drag_law;
  int buoyancy, pressure_gradient;
  bm_frame frame;          /* the mill's axis */
  double r_i, r_o;         /* shaft and chamber radius, m */
  double t_s, length;      /* front gap (shaft start) and chamber length, m */
  double lid_layer;        /* m */
  double u_gap, u_annulus; /* axial through-flow speed in the gap and beside the shaft, m/s */
  /* reciprocals and products, so the per-bead work has few divisions */
  double couette_k;        /* r_i^2 / (r_o^2 - r_i^2) */
  double inv_t_s, inv_lid; /* 1/t_s, 1/lid_layer (0 when those are 0) */
} bm_slurry;

/* From the definition; field couette or solid-body need the mill. */
bm_error_code bm_slurry_init(bm_slurry *s, const bm_sim_def *def, const bm_frame *frame,
                             bm_error *err);

/* Circular speed v_theta (m/s, along axis x r) at radius r and axial position
 * t from the front lid, agitator at omega (rad/s):
 * - beside the shaft (t >= t_s): Couette, omega r_i^2 (r_o^2/r - r)/(r_o^2 - r_i^2),
 *   times min(1, (L - t)/lid_layer) towards the back lid;
 * - in the front gap (t < t_s): rotor-stator, omega r (r <= r_i) or the Couette
 *   profile (r > r_i), times t / t_s, from 0 at the lid to 1 at the agitator face;
 * - still: 0; solid-body: omega r. */
static inline __attribute__((always_inline)) double
bm_slurry_vtheta_as(bm_flow_field field, int turning, const bm_slurry *s, double r, double inv_r,
                    double t, double omega) {
  /* field and turning (omega != 0 known) are constants in the loop over the
   * beads (src/bodyforce.c): the case's branches then fold away, and the
   * flow itself is written with selects, not branches, so that the loop
   * vectorises */
  if (field == BM_FLOW_STILL || (!turning && omega == 0.0)) return 0.0;
  const double v_rotor = omega * r;
  if (field == BM_FLOW_SOLID_BODY) return v_rotor;
  const double v_couette = r > 0.0 ? omega * s->couette_k * (s->r_o * s->r_o * inv_r - r) : 0.0;
  double v = r <= s->r_i ? v_rotor : v_couette;
  v = r > s->r_o ? 0.0 : v;
  double f_lid = (s->length - t) * s->inv_lid;
  /* no gap (t_s <= 0): the front lid slows the flow too */
  const double front = t * s->inv_lid + (s->t_s <= 0.0 ? 0.0 : INFINITY);
  f_lid = front < f_lid ? front : f_lid;
  f_lid = f_lid > 1.0 ? 1.0 : f_lid;
  const double lid_floor = s->lid_layer > 0.0 ? -INFINITY : 1.0; /* no layer: 1 */
  f_lid = f_lid > lid_floor ? f_lid : lid_floor;
  const double f = t < s->t_s ? t * s->inv_t_s : f_lid;
  return f > 0.0 ? v * f : 0.0;
}

static inline double bm_slurry_vtheta_inv(const bm_slurry *s, double r, double inv_r, double t,
                                          double omega) {
  return bm_slurry_vtheta_as(s->field, 0, s, r, inv_r, t, omega);
}

/* The same with r alone. */
static inline double bm_slurry_vtheta(const bm_slurry *s, double r, double t, double omega) {
  return bm_slurry_vtheta_inv(s, r, r > 0.0 ? 1.0 / r : 0.0, t, omega);
}

/* Slurry velocity at x, m/s, and (for the pressure-gradient force) the
 * centripetal acceleration (u.grad)u = -v_theta^2/r r_hat, m/s2. */
static inline __attribute__((always_inline)) void
bm_slurry_velocity_as(bm_flow_field field, int turning, const bm_slurry *s, const double x[3],
                      double omega, double u[3], double accel[3]) {
  const bm_frame *f = &s->frame;
  const double d[3] = {x[0] - f->origin[0], x[1] - f->origin[1], x[2] - f->origin[2]};
  const double t = bm_dot(d, f->axis);
  double rv[3] = {d[0] - t * f->axis[0], d[1] - t * f->axis[1], d[2] - t * f->axis[2]};
  /* 1/r: r + DBL_MIN is r for any r above 1e-291 m, and keeps 1/r finite on
   * the axis, where rv is 0 and the other uses are guarded by r > 0. No
   * branch and no conditional division, so the loop over the beads
   * vectorises. */
  const double r = bm_norm(rv), inv_r = 1.0 / (r + DBL_MIN);
  const double vt_any = bm_slurry_vtheta_as(field, turning, s, r, inv_r, t, omega);
  const double vt = r > 0.0 ? vt_any : 0.0;
  /* the unit radial and tangential directions; zero on the axis, where
   * inv_r is 0 (no branch) */
  double th[3];
  for (int k = 0; k < 3; ++k) rv[k] *= inv_r;
  bm_cross(f->axis, rv, th);
  const double ua = t < s->t_s ? s->u_gap : s->u_annulus;
  const double ca = -vt * vt * inv_r;
  for (int k = 0; k < 3; ++k) {
    u[k] = vt * th[k] + ua * f->axis[k];
    accel[k] = ca * rv[k];
  }
}

static inline void bm_slurry_velocity(const bm_slurry *s, const double x[3], double omega,
                                      double u[3], double accel[3]) {
  bm_slurry_velocity_as(s->field, 0, s, x, omega, u, accel);
}

/* Drag on a sphere of diameter d, relative velocity ur = slurry - bead:
 * seed: F = 1/2 C_d (pi d^2/4) rho |ur| ur with C_d = 23.5/Re + 4.6/sqrt(Re) + 0.3,
 * written as 1/2 A [23.5 mu/d + 4.6 sqrt(mu rho |ur|/d) + 0.3 rho |ur|] ur so that
 * it is finite, and linear (Stokes-like, 2.94 pi mu d ur), as ur -> 0. */
static inline void bm_slurry_drag(const bm_slurry *s, double d, const double ur[3], double f[3]) {
  const double speed = bm_norm(ur);
  double c; /* force per unit relative velocity, N s/m */
  if (s->drag_law == BM_DRAG_SEED) {
    const double inv_d = 1.0 / d;
    c = 0.125 * BM_PI * d * d *
        (23.5 * s->mu * inv_d + 4.6 * sqrt(s->mu * s->rho * speed * inv_d) + 0.3 * s->rho * speed);
  } else {
    const double re = d * speed * s->rho / s->mu;
    c = re < 1000.0 ? 3.0 * BM_PI * s->mu * d * (1.0 + 0.15 * pow(re, 0.687))
                    : 0.125 * BM_PI * d * d * 0.44 * s->rho * speed;
  }
  for (int k = 0; k < 3; ++k) f[k] = c * ur[k];
}

#endif
