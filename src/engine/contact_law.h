/* Internal: the contact law (MODEL.md section 2), composed of small inline
 * sub-models: normal stiffness, damping, tangential (Mindlin spring and
 * Coulomb slider, the spring kept in the tangent plane) and rolling
 * resistance. Bead pairs (src/engine/contact_batch.c) and every kind of wall
 * (src/mill/walls.c) call the same bm_contact_eval_as.
 *
 * The model is chosen at compile time where it matters: bm_contact_eval_as
 * takes it as an argument of its own, so that a loop over many contacts of
 * one model (bm_contact_batch_eval) compiles without the others' branches and
 * vectorises. No function pointers per contact.
 *
 * Adding a contact model: its enum value (include/beadmill/beadmill.h), one
 * row of BM_CONTACT_MODEL_TABLE below, one coefficient function
 * (bm_contact_coef_NAME) and its case in bm_contact_coef_as; the batch loop
 * gets its specialised copy in bm_contact_batch_eval. */
#ifndef BM_CONTACT_LAW_H
#define BM_CONTACT_LAW_H

#include <math.h>

#include "core/vec.h"
#include "engine/material.h" /* and through it bm_contact_model, bm_error */

/* The contact models, one row each: X(enum, name in case files, exponents p
 * and q of the dimensionless contact equation x'' = -x^p - A x^q x' from
 * which the damping A of a restitution is found (bm_damping_for_restitution),
 * stem of its functions in src/engine/contact_law.c (STEM_energy,
 * STEM_duration), one-line doc). The one list of them: the table
 * bm_contact_models and the names array are generated from it. */
#define BM_CONTACT_MODEL_TABLE(X)                                                        \
  X(BM_CONTACT_HERTZ_MINDLIN, "hertz-mindlin", 1.5, 0.25, hertz_mindlin,                 \
    "Hertz normal and Mindlin tangential stiffness, viscoelastic damping")              \
  X(BM_CONTACT_LINEAR, "linear", 1.0, 0.0, linear,                                      \
    "constant normal and tangential stiffness (spring-dashpot)")

struct bm_contact_law;

/* One row of the table. */
typedef struct bm_contact_model_info {
  bm_contact_model model;
  const char *name;     /* as in case files and outputs ("hertz-mindlin") */
  double damping_p;     /* exponents of the contact equation, see above */
  double damping_q;
  const char *doc;      /* one line, for help and summaries */
  /* normal spring energy at overlap delta, J, and elastic head-on contact
   * duration at approach speed v, s (set-up and diagnostics, not the step) */
  double (*elastic_energy)(const struct bm_contact_law *law, const bm_pair_props *pp,
                           double r_star, double m_star, double delta);
  double (*duration)(const struct bm_contact_law *law, const bm_pair_props *pp,
                     double r_star, double m_star, double v);
} bm_contact_model_info;

#define BM_CONTACT_MODEL_COUNT_X_(e, n, p, q, f, d) +1
enum { BM_CONTACT_MODEL_COUNT = 0 BM_CONTACT_MODEL_TABLE(BM_CONTACT_MODEL_COUNT_X_) };

/* The table, indexed by bm_contact_model, and its names column in the same
 * order (for a reader's list of choices: NULL-free, BM_CONTACT_MODEL_COUNT). */
extern const bm_contact_model_info bm_contact_models[BM_CONTACT_MODEL_COUNT];
extern const char *const bm_contact_model_names[BM_CONTACT_MODEL_COUNT];

/* The row of a model, or NULL for a value outside the table. */
const bm_contact_model_info *bm_contact_model_get(bm_contact_model model);
/* The name of a model ("hertz-mindlin"), or "?" outside the table. Public
 * too (beadmill/case.h): the shared library exports it. */
BM_API_BEGIN
const char *bm_contact_model_name(bm_contact_model model);
BM_API_END
/* The model of a name; BM_OK, or BM_ERR_CASE (model untouched, err naming
 * the key contact.model and the choices) for a name not in the table. */
bm_error_code bm_contact_model_find(const char *name, bm_contact_model *model, bm_error *err);

/* Model-wide constants of the kernel. */
typedef struct bm_contact_law {
  bm_contact_model model;
  double linear_kn;       /* N/m; 0 = derive from Hertz at v_ref */
  double linear_kt_ratio; /* k_t / k_n */
  double v_ref;           /* m/s, impact speed for the derived linear stiffness */
  double dt;              /* s */
} bm_contact_law;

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

/* The coefficients of one contact at its overlap: what a model decides. */
typedef struct bm_contact_coef {
  double kn, kt; /* normal and tangential stiffness, N/m */
  double gn, gt; /* normal and tangential damping, N s/m */
} bm_contact_coef;

/* ---- Sub-models: stiffness ---- */

/* Hertz normal stiffness dF/d(delta) = (4/3) Y* sqrt(R* delta), N/m; sq =
 * sqrt(R* delta), m. */
static inline __attribute__((always_inline)) double
bm_normal_hertz_kn(const bm_pair_props *pp, double sq) {
  return (4.0 / 3.0) * pp->y_star * sq;
}

/* Mindlin tangential stiffness 8 G* sqrt(R* delta), N/m. */
static inline __attribute__((always_inline)) double
bm_tangential_mindlin_kt(const bm_pair_props *pp, double sq) {
  return 8.0 * pp->g_star * sq;
}

/* Normal stiffness of the linear model for a pair: given, or such that the
 * peak overlap of a head-on impact at v_ref equals Hertz's, N/m. A given k_n
 * is two equal bodies' springs in series (each 2 k_n); against a rigid wall
 * the bead's alone is left: 2 k_n. The derived one has it from Y*. */
static inline double bm_linear_kn(const bm_contact_law *law, const bm_pair_props *pp,
                                  double r_star, double m_star) {
  if (law->linear_kn > 0.0) return pp->rigid ? 2.0 * law->linear_kn : law->linear_kn;
  double v2 = law->v_ref * law->v_ref;
  double dmax = pow(15.0 * m_star * v2 / (16.0 * pp->y_star * sqrt(r_star)), 0.4);
  return m_star * v2 / (dmax * dmax);
}

/* Linear tangential stiffness, a fixed share of the normal one, N/m. */
static inline __attribute__((always_inline)) double
bm_tangential_linear_kt(const bm_contact_law *law, double kn) {
  return law->linear_kt_ratio * kn;
}

/* ---- Sub-models: damping ---- */

/* Hertz viscoelastic damping gamma = A sqrt(2/3) sqrt(m* S), S = 2 Y* sq
 * (normal) or 8 G* sq (tangential), N s/m: scale = pp->gn_scale or
 * pp->gt_scale (= A sqrt(2/3) sqrt(2 Y*) or sqrt(8 G*)), sm = sqrt(m*),
 * q4 = (R* delta)^(1/4). */
static inline __attribute__((always_inline)) double
bm_damping_hertz(double scale, double sm, double q4) {
  return scale * sm * q4;
}

/* Linear dashpot gamma = A sqrt(k m*), N s/m. */
static inline __attribute__((always_inline)) double
bm_damping_linear(const bm_pair_props *pp, double k, double m_star) {
  return pp->damping * sqrt(k * m_star);
}

/* ---- The models: coefficients from the sub-models ---- */

static inline __attribute__((always_inline)) void
bm_contact_coef_hertz_mindlin(const bm_pair_props *pp, double r_star, double m_star,
                              double delta, bm_contact_coef *c) {
  const double sq = sqrt(r_star * delta), q4 = sqrt(sq), sm = sqrt(m_star);
  c->kn = bm_normal_hertz_kn(pp, sq);
  c->kt = bm_tangential_mindlin_kt(pp, sq);
  c->gn = bm_damping_hertz(pp->gn_scale, sm, q4);
  c->gt = bm_damping_hertz(pp->gt_scale, sm, q4);
}

static inline __attribute__((always_inline)) void
bm_contact_coef_linear(const bm_contact_law *law, const bm_pair_props *pp, double r_star,
                       double m_star, bm_contact_coef *c) {
  c->kn = bm_linear_kn(law, pp, r_star, m_star);
  c->kt = bm_tangential_linear_kt(law, c->kn);
  c->gn = bm_damping_linear(pp, c->kn, m_star);
  c->gt = bm_damping_linear(pp, c->kt, m_star);
}

/* The coefficients of model (a constant where the caller is specialised). */
static inline __attribute__((always_inline)) void
bm_contact_coef_as(bm_contact_model model, const bm_contact_law *law, const bm_pair_props *pp,
                   double r_star, double m_star, double delta, bm_contact_coef *c) {
  switch (model) {
    case BM_CONTACT_HERTZ_MINDLIN:
      bm_contact_coef_hertz_mindlin(pp, r_star, m_star, delta, c);
      break;
    case BM_CONTACT_LINEAR:
    default:
      bm_contact_coef_linear(law, pp, r_star, m_star, c);
      break;
  }
}

/* ---- Sub-models shared by every model: forces ---- */

/* Normal force magnitude kn delta + gn vn, N, clamped at zero: no tension at
 * the end of a contact. */
static inline __attribute__((always_inline)) double
bm_normal_force(const bm_contact_coef *c, double delta, double vn) {
  double fn = c->kn * delta + c->gn * vn;
  if (fn < 0.0) fn = 0.0;
  return fn;
}

/* Keep the spring in the current tangent plane (unit normal n), with its
 * length: project, then rescale by 1/sqrt(1 - x), x = (s.n)^2/|s|^2, to
 * second order in x (x is the square of the plane's turn in one step, ~1e-8:
 * exact to round-off, and no square root). */
static inline __attribute__((always_inline)) void
bm_tangential_spring_to_plane(double shear[3], const double n[3]) {
  const double s_old2 = bm_dot(shear, shear);
  if (s_old2 > 0.0) {
    const double sn_ = bm_dot(shear, n);
    const double x = sn_ * sn_ / s_old2;
    const double scale = x < 1e-3 ? 1.0 + x * (0.5 + 0.375 * x) : (x < 1.0 ? 1.0 / sqrt(1.0 - x) : 0.0);
    for (int k = 0; k < 3; ++k) shear[k] = (shear[k] - sn_ * n[k]) * scale;
  }
}

/* Tangential force ft on a, N: the spring (shear, m, turned into the plane and
 * stretched by the slip vt over dt) and dashpot, then the Coulomb slider: on
 * the limit friction fn, the spring truncated to match it. */
static inline __attribute__((always_inline)) void
bm_tangential_force(const bm_contact_coef *c, const bm_pair_props *pp, double fn, double dt,
                    const double n[3], const double vt[3], double shear[3], double ft[3]) {
  bm_tangential_spring_to_plane(shear, n);
  for (int k = 0; k < 3; ++k) shear[k] += vt[k] * dt;
  for (int k = 0; k < 3; ++k) ft[k] = -c->kt * shear[k] - c->gt * vt[k];
  double ft2 = bm_dot(ft, ft), lim = pp->friction * fn;
  if (ft2 > lim * lim) {
    double s = lim / sqrt(ft2);
    for (int k = 0; k < 3; ++k) {
      ft[k] *= s;
      shear[k] = c->kt > 0.0 ? -ft[k] / c->kt : 0.0;
    }
  }
}

/* Rolling resistance: a constant directional torque mr (N m, on a) against
 * the rolling (not twisting) part of wrel, of size mu_r R* fn. mr is left as
 * it is without rolling friction or rolling. */
static inline __attribute__((always_inline)) void
bm_rolling_torque(const bm_pair_props *pp, double r_star, double fn, const double n[3],
                  const double wrel[3], double mr[3]) {
  if (pp->rolling_friction > 0.0) {
    double wn = bm_dot(wrel, n);
    double wr[3] = {wrel[0] - wn * n[0], wrel[1] - wn * n[1], wrel[2] - wn * n[2]};
    double wr_len = bm_norm(wr);
    if (wr_len > 0.0) {
      double m = pp->rolling_friction * r_star * fn / wr_len;
      for (int k = 0; k < 3; ++k) mr[k] = -m * wr[k];
    }
  }
}

/* Velocity of a's contact point relative to b's: centres' velocities va, vb
 * (or their difference dv = va - vb, the same arithmetic), spins wa, wb, unit
 * normal n from a to b, lever arms la, lb. */
static inline __attribute__((always_inline)) void
bm_relative_velocity_dv(const double dv[3], const double wa[3], const double wb[3], const double n[3],
                        double la, double lb, double vrel[3]) {
  double wn_a[3], wn_b[3];
  bm_cross(wa, n, wn_a);
  bm_cross(wb, n, wn_b);
  for (int k = 0; k < 3; ++k) vrel[k] = dv[k] + la * wn_a[k] + lb * wn_b[k];
}

static inline void bm_relative_velocity(const double va[3], const double vb[3], const double wa[3],
                                        const double wb[3], const double n[3], double la,
                                        double lb, double vrel[3]) {
  const double dv[3] = {va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]};
  bm_relative_velocity_dv(dv, wa, wb, n, la, lb, vrel);
}

/* Spring-dashpot-slider contact of model: the sub-models composed. n: unit
 * normal from a to b; delta: overlap (> 0); vrel: velocity of a's contact
 * point relative to b's; wrel: angular velocity of a minus b's; shear: the
 * contact's tangential spring, m, updated in place. */
static inline __attribute__((always_inline)) void
bm_contact_eval_as(bm_contact_model model, const bm_contact_law *law, const bm_pair_props *pp,
                   double r_star, double m_star, double delta, const double n[3],
                   const double vrel[3], const double wrel[3], double shear[3],
                   bm_contact_out *out) {
  bm_contact_coef c;
  bm_contact_coef_as(model, law, pp, r_star, m_star, delta, &c);
  double vn = bm_dot(vrel, n);
  double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
  const double fn = bm_normal_force(&c, delta, vn);
  double ft[3];
  bm_tangential_force(&c, pp, fn, law->dt, n, vt, shear, ft);
  for (int k = 0; k < 3; ++k) {
    out->ft[k] = ft[k];
    out->f[k] = -fn * n[k] + ft[k];
    out->mr[k] = 0.0;
  }
  bm_rolling_torque(pp, r_star, fn, n, wrel, out->mr);
  out->fn = fn;
  out->vn = vn;
  out->vt2 = bm_dot(vt, vt);
}

/* The same with the law's model (one contact at a time: walls). */
static inline void bm_contact_eval(const bm_contact_law *law, const bm_pair_props *pp,
                                   double r_star, double m_star, double delta,
                                   const double n[3], const double vrel[3],
                                   const double wrel[3], double shear[3],
                                   bm_contact_out *out) {
  bm_contact_eval_as(law->model, law, pp, r_star, m_star, delta, n, vrel, wrel, shear, out);
}

/* Normal spring energy stored at overlap delta, J. */
double bm_contact_elastic_energy(const bm_contact_law *law, const bm_pair_props *pp,
                                 double r_star, double m_star, double delta);

/* Elastic (undamped) head-on contact duration at approach speed v, s. */
double bm_contact_duration(const bm_contact_law *law, const bm_pair_props *pp,
                           double r_star, double m_star, double v);

#endif
