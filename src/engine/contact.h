/* Internal: the contact force kernel (MODEL.md section 2), shared by bead-bead
 * and bead-wall contacts, and the bead-bead pair loop. */
#ifndef BM_CONTACT_H
#define BM_CONTACT_H

#include <string.h>

#include "beadmill/statistics.h"
#include "engine/material.h"
#include "engine/neighbor.h"
#include "core/vec.h"

struct bm_sim;

/* Model-wide constants of the kernel. */
typedef struct bm_contact_law {
  bm_contact_model model;
  double linear_kn;       /* N/m; 0 = derive from Hertz at v_ref */
  double linear_kt_ratio; /* k_t / k_n */
  double v_ref;           /* m/s, impact speed for the derived linear stiffness */
  double dt;              /* s */
} bm_contact_law;

/* Normal stiffness of the linear model for a pair: given, or such that the
 * peak overlap of a head-on impact at v_ref equals Hertz's. */
static inline double bm_linear_kn(const bm_contact_law *law, const bm_pair_props *pp,
                                  double r_star, double m_star) {
  if (law->linear_kn > 0.0) return law->linear_kn;
  double v2 = law->v_ref * law->v_ref;
  double dmax = pow(15.0 * m_star * v2 / (16.0 * pp->y_star * sqrt(r_star)), 0.4);
  return m_star * v2 / (dmax * dmax);
}

/* Result of one contact evaluation; forces act on bead a, torques are the
 * caller's (lever arm x tangential force, plus rolling). */
typedef struct bm_contact_out {
  double fn;      /* normal force magnitude, N (>= 0) */
  double f[3];    /* total force on a, N */
  double ft[3];   /* tangential force on a, N */
  double mr[3];   /* rolling-resistance torque on a, N m */
  double vn;      /* normal approach speed, m/s (> 0 approaching) */
  double vt2;     /* squared tangential slip speed at the contact point, m^2/s^2 */
} bm_contact_out;

/* Velocity of a's contact point relative to b's: centres' velocities va, vb,
 * spins wa, wb, unit normal n from a to b, lever arms la, lb. */
static inline void bm_relative_velocity(const double va[3], const double vb[3], const double wa[3],
                                        const double wb[3], const double n[3], double la,
                                        double lb, double vrel[3]) {
  double wn_a[3], wn_b[3];
  bm_cross(wa, n, wn_a);
  bm_cross(wb, n, wn_b);
  for (int k = 0; k < 3; ++k) vrel[k] = va[k] - vb[k] + la * wn_a[k] + lb * wn_b[k];
}

/* Spring-dashpot-slider contact. n: unit normal from a to b; delta: overlap
 * (> 0); vrel: velocity of a's contact point relative to b's; wrel: angular
 * velocity of a minus b's; shear: the contact's tangential spring, m,
 * updated in place. The model is an argument of its own, so that a loop
 * over many contacts of one model compiles without the other's branch
 * (and vectorises: bm_contact_beads). */
static inline __attribute__((always_inline)) void
bm_contact_eval_as(bm_contact_model model, const bm_contact_law *law, const bm_pair_props *pp,
                   double r_star, double m_star, double delta, const double n[3],
                   const double vrel[3], const double wrel[3], double shear[3],
                   bm_contact_out *out) {
  double kn, gn, kt, gt;
  if (model == BM_CONTACT_HERTZ_MINDLIN) {
    const double sq = sqrt(r_star * delta), q4 = sqrt(sq), sm = sqrt(m_star);
    kn = (4.0 / 3.0) * pp->y_star * sq;
    kt = 8.0 * pp->g_star * sq;
    /* gamma = A sqrt(2/3) sqrt(m* S), S = 2 Y* sq (normal) or 8 G* sq (tangential);
     * pp->gn_scale = A sqrt(2/3) sqrt(2 Y*), pp->gt_scale = A sqrt(2/3) sqrt(8 G*) */
    gn = pp->gn_scale * sm * q4;
    gt = pp->gt_scale * sm * q4;
  } else {
    kn = bm_linear_kn(law, pp, r_star, m_star);
    kt = law->linear_kt_ratio * kn;
    gn = pp->damping * sqrt(kn * m_star);
    gt = pp->damping * sqrt(kt * m_star);
  }
  double vn = bm_dot(vrel, n);
  double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
  double fn = kn * delta + gn * vn;
  if (fn < 0.0) fn = 0.0; /* no tension at the end of a contact */

  /* Keep the spring in the current tangent plane, with its length: project,
   * then rescale by 1/sqrt(1 - x), x = (s.n)^2/|s|^2, to second order in x
   * (x is the square of the plane's turn in one step, ~1e-8: exact to
   * round-off, and no square root). */
  const double s_old2 = bm_dot(shear, shear);
  if (s_old2 > 0.0) {
    const double sn_ = bm_dot(shear, n);
    const double x = sn_ * sn_ / s_old2;
    const double scale = x < 1e-3 ? 1.0 + x * (0.5 + 0.375 * x) : (x < 1.0 ? 1.0 / sqrt(1.0 - x) : 0.0);
    for (int k = 0; k < 3; ++k) shear[k] = (shear[k] - sn_ * n[k]) * scale;
  }
  for (int k = 0; k < 3; ++k) shear[k] += vt[k] * law->dt;
  double ft[3];
  for (int k = 0; k < 3; ++k) ft[k] = -kt * shear[k] - gt * vt[k];
  double ft2 = bm_dot(ft, ft), lim = pp->friction * fn;
  if (ft2 > lim * lim) {
    /* Coulomb slider: on the limit, spring truncated to match it. */
    double s = lim / sqrt(ft2);
    for (int k = 0; k < 3; ++k) {
      ft[k] *= s;
      shear[k] = kt > 0.0 ? -ft[k] / kt : 0.0;
    }
  }
  for (int k = 0; k < 3; ++k) {
    out->ft[k] = ft[k];
    out->f[k] = -fn * n[k] + ft[k];
    out->mr[k] = 0.0;
  }
  if (pp->rolling_friction > 0.0) {
    /* Constant directional torque against the rolling (not twisting) motion. */
    double wn = bm_dot(wrel, n);
    double wr[3] = {wrel[0] - wn * n[0], wrel[1] - wn * n[1], wrel[2] - wn * n[2]};
    double wr_len = bm_norm(wr);
    if (wr_len > 0.0) {
      double m = pp->rolling_friction * r_star * fn / wr_len;
      for (int k = 0; k < 3; ++k) out->mr[k] = -m * wr[k];
    }
  }
  out->fn = fn;
  out->vn = vn;
  out->vt2 = bm_dot(vt, vt);
}

static inline void bm_contact_eval(const bm_contact_law *law, const bm_pair_props *pp,
                                   double r_star, double m_star, double delta,
                                   const double n[3], const double vrel[3],
                                   const double wrel[3], double shear[3],
                                   bm_contact_out *out) {
  bm_contact_eval_as(law->model, law, pp, r_star, m_star, delta, n, vrel, wrel, shear, out);
}

/* Onset data of a contact touching for the first time: time, contact point
 * xc, the centres' relative speed v. */
static inline void bm_track_begin(bm_contact_track *tr, double time, const double xc[3], double v,
                                  double delta, const bm_contact_out *out) {
  tr->t_begin = time;
  for (int k = 0; k < 3; ++k) tr->x_begin[k] = (float)xc[k];
  tr->vn_begin = (float)out->vn;
  tr->vt_begin = (float)sqrt(out->vt2);
  tr->v_begin = (float)v;
  tr->max_overlap = (float)delta;
  tr->max_fn = (float)out->fn;
}

static inline void bm_track_continue(bm_contact_track *tr, double delta, const bm_contact_out *out) {
  if (delta > tr->max_overlap) tr->max_overlap = (float)delta;
  if (out->fn > tr->max_fn) tr->max_fn = (float)out->fn;
}

/* The power of a contact's forces on the relative motion, W, from what the
 * pair list keeps of them (src/neighbor.h): -fj.(v_a - v_b) + ti.w_a +
 * tj.w_b - pw, with vb, wb, tj NULL for a wall (pw: the power of the
 * wall's own motion, F.v_wall + M.omega). A contact's work over a step is
 * the trapezoid (h/2) (P_old + P_new), both at the half-step velocities and
 * each with the forces, lever arms and wall motion of its own step: that is
 * velocity Verlet's own energy balance, exact for an isolated pair. */
static inline double bm_contact_power(const double fj[3], const double ti[3], const double *tj,
                                      double pw, const double va[3], const double *vb,
                                      const double wa[3], const double *wb) {
  double p = ti[0] * wa[0] + ti[1] * wa[1] + ti[2] * wa[2] - pw;
  if (vb) {
    p -= fj[0] * (va[0] - vb[0]) + fj[1] * (va[1] - vb[1]) + fj[2] * (va[2] - vb[2]);
    p += tj[0] * wb[0] + tj[1] * wb[1] + tj[2] * wb[2];
  } else {
    p -= fj[0] * va[0] + fj[1] * va[1] + fj[2] * va[2];
  }
  return p;
}

/* The record of a contact that ended at t_end; vrel and n as at the end. */
static inline bm_contact_record bm_track_record(const bm_contact_track *tr, int32_t a, int32_t b,
                                                int32_t kind, double mass_a, double mass_b,
                                                double t_end, const double vrel[3],
                                                const double n[3], double work) {
  const double vn = bm_dot(vrel, n);
  const double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
  bm_contact_record r;
  memset(&r, 0, sizeof r); /* padding too: records compare and are written whole */
  r.a = a;
  r.b = b;
  r.kind = kind;
  r.t_begin_s = tr->t_begin;
  r.t_end_s = t_end;
  for (int k = 0; k < 3; ++k) r.x_begin_m[k] = tr->x_begin[k];
  r.mass_a_kg = mass_a;
  r.mass_b_kg = mass_b;
  r.max_overlap_m = tr->max_overlap;
  r.max_normal_force_n = tr->max_fn;
  r.vn_begin_m_s = tr->vn_begin;
  r.vt_begin_m_s = tr->vt_begin;
  r.v_begin_m_s = tr->v_begin;
  r.vn_end_m_s = vn;
  r.vt_end_m_s = bm_norm(vt);
  r.dissipated_j = -work;
  return r;
}

/* Normal spring energy stored at overlap delta, J. */
double bm_contact_elastic_energy(const bm_contact_law *law, const bm_pair_props *pp,
                                 double r_star, double m_star, double delta);

/* Elastic (undamped) head-on contact duration at approach speed v, s. */
double bm_contact_duration(const bm_contact_law *law, const bm_pair_props *pp,
                           double r_star, double m_star, double v);

/* A touching bead-bead pair of the batch being computed: owner, partner,
 * pair index, and its state's index in the part's current stream (-1: new). */
typedef struct bm_contact_job {
  int32_t i, j, p, old;
} bm_contact_job;

/* A thread's batch scratch (grown by that thread only): the jobs, and the
 * kernel's columns (src/contact_batch.h), cap values each. */
typedef struct bm_contact_batch {
  bm_contact_job *job;
  double *col;
  int32_t cap;
} bm_contact_batch;

#define BM_CONTACT_CHUNK 128 /* owners per batch */

/* Bead-bead forces of one step: every listed pair, own sums into f and t
 * (which the body forces have preset), the partners' shares summed afterwards. */
void bm_contact_beads(struct bm_sim *s);

#endif
