/* Materials, pair constants, and the exact damping for a restitution.
 *
 * The usual closed forms (Tsuji's beta = ln e / sqrt(ln^2 e + pi^2) used by
 * LIGGGHTS) are exact only for the linear model without the no-tension clamp;
 * for Hertz they miss e by several percent. The restitution of the scaled
 * contact equation depends on the damping alone, so we solve that equation
 * numerically once per material pair and invert it by bisection. */
#include "engine/material.h"

#include <math.h>
#include <string.h>

#include "core/error.h"
#include "engine/contact_law.h"

/* x^p and x^q for the two models without pow(). */
static inline double spring_term(double x, double p) { return p == 1.0 ? x : x * sqrt(x); }
static inline double damp_term(double x, double q) { return q == 0.0 ? 1.0 : sqrt(sqrt(x)); }

/* Acceleration of the scaled equation, clamped so the contact never pulls.
 * At x = 0 moving in (the start) the contact is on: the linear model's
 * dashpot A u acts from the first instant (taking 0 there cost RK4's first
 * stage h A / 6 of rebound speed, e 1.7e-5 low at e = 0.5). */
static inline double accel(double x, double u, double a, double p, double q) {
  if (x < 0.0 || (x == 0.0 && u <= 0.0)) return 0.0;
  double f = spring_term(x, p) + a * damp_term(x, q) * u;
  return f > 0.0 ? -f : 0.0;
}

double bm_restitution_for_damping(double a, double p, double q) {
  const double h = 2e-4;
  double x = 0.0, u = 1.0;
  for (int step = 0; step < 2000000; ++step) {
    /* classical RK4 */
    double k1x = u, k1u = accel(x, u, a, p, q);
    double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u, a, p, q);
    double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u, a, p, q);
    double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u, a, p, q);
    double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    double un = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (un < 0.0) {
      /* Rebounding: the contact ends where the clamped force reaches zero
       * (or the overlap does); after that the speed no longer changes. */
      double g0 = x > 0 ? spring_term(x, p) + a * damp_term(x, q) * u : 0.0;
      double g1 = xn > 0 ? spring_term(xn, p) + a * damp_term(xn, q) * un : 0.0;
      if (g1 <= 0.0 || xn <= 0.0) {
        if (u >= 0.0 || g0 <= 0.0) return -un;
        double s = g0 / (g0 - g1); /* linear interpolation inside the step */
        if (xn <= 0.0 && g1 > 0.0) s = x / (x - xn);
        return -(u + s * (un - u));
      }
    }
    x = xn;
    u = un;
  }
  return 0.0; /* overdamped: never rebounds */
}

double bm_damping_for_restitution(double e, double p, double q) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (bm_restitution_for_damping(hi, p, q) > e && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 60 && hi - lo > 1e-13 * hi; ++it) {
    double mid = 0.5 * (lo + hi);
    if (bm_restitution_for_damping(mid, p, q) > e) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

int bm_materials_find(const bm_materials *m, const char *name) {
  for (int i = 0; i < m->n; ++i)
    if (strcmp(m->def[i].name, name) == 0) return i;
  return -1;
}

int bm_materials_find_wall(const bm_materials *m, const char *name) {
  return strcmp(name, BM_RIGID_NAME) == 0 ? BM_RIGID : bm_materials_find(m, name);
}

static const bm_interaction_def *find_interaction(const bm_sim_def *def, const char *a,
                                                  const char *b) {
  for (int k = 0; k < def->n_interactions; ++k) {
    const bm_interaction_def *it = &def->interactions[k];
    if ((strcmp(it->a, a) == 0 && strcmp(it->b, b) == 0) ||
        (strcmp(it->a, b) == 0 && strcmp(it->b, a) == 0))
      return it;
  }
  return &def->default_interaction;
}

bm_error_code bm_materials_init(bm_materials *m, const bm_sim_def *def, bm_error *err) {
  memset(m, 0, sizeof *m);
  if (def->n_materials < 1 || def->n_materials > BM_MAX_MATERIALS)
    return bm_error_set(err, BM_ERR_CASE, "materials: need 1 to %d materials (got %d)",
                        BM_MAX_MATERIALS, def->n_materials);
  m->n = def->n_materials;
  for (int i = 0; i < m->n; ++i) {
    const bm_material_def *d = &def->materials[i];
    if (strcmp(d->name, BM_RIGID_NAME) == 0)
      return bm_error_set(err, BM_ERR_CASE, "materials.%s: the name is kept for rigid walls (a wall's "
                          "material: rigid); give the material another name", d->name);
    if (!(d->density_kg_m3 > 0) || !(d->youngs_modulus_pa > 0) ||
        !(d->poisson_ratio > -1.0 && d->poisson_ratio < 0.5))
      return bm_error_set(err, BM_ERR_CASE,
                          "materials.%s: density and Young's modulus must be > 0 and the "
                          "Poisson ratio in (-1, 0.5)", d->name);
    m->def[i] = *d;
  }
  /* the exponents of the model's contact equation (its row of the table) */
  const bm_contact_model_info *model = bm_contact_model_get(def->contact_model);
  if (!model)
    return bm_error_set(err, BM_ERR_CASE, "contact.model: unknown model %d", (int)def->contact_model);
  const double p = model->damping_p, q = model->damping_q;
  /* the rigid wall: 1/E = 0 in the sums below */
  m->def[BM_RIGID] = (bm_material_def){.name = BM_RIGID_NAME, .density_kg_m3 = INFINITY,
                                       .youngs_modulus_pa = INFINITY, .poisson_ratio = 0.0};
  for (int i = 0; i < m->n; ++i)
    for (int j = i; j <= m->n; ++j) {
      if (j == m->n) j = BM_RIGID; /* the last: each material against a rigid wall */
      const bm_material_def *a = &m->def[i], *b = &m->def[j];
      const bm_interaction_def *it = find_interaction(def, a->name, b->name);
      if (!(it->restitution > 0.0 && it->restitution <= 1.0) || !(it->friction >= 0.0) ||
          !(it->rolling_friction >= 0.0))
        return bm_error_set(err, BM_ERR_CASE,
                            "interactions.%s-%s: restitution must be in (0, 1], friction and "
                            "rolling_friction >= 0", a->name, b->name);
      bm_pair_props pp;
      double na = a->poisson_ratio, nb = b->poisson_ratio;
      const int rigid = j == BM_RIGID;
      pp.y_star = 1.0 / ((1 - na * na) / a->youngs_modulus_pa +
                         (rigid ? 0.0 : (1 - nb * nb) / b->youngs_modulus_pa));
      pp.g_star = 1.0 / (2 * (2 - na) * (1 + na) / a->youngs_modulus_pa +
                         (rigid ? 0.0 : 2 * (2 - nb) * (1 + nb) / b->youngs_modulus_pa));
      pp.rigid = rigid;
      pp.restitution = it->restitution;
      pp.friction = it->friction;
      pp.rolling_friction = it->rolling_friction;
      /* Same restitution in every pair is common: reuse the solve. */
      int reused = 0;
      for (int k = 0; k <= i && !reused; ++k)
        for (int l = k; l <= m->n && !reused; ++l) {
          const int ll = l == m->n ? BM_RIGID : l; /* solved before (i, j) */
          if (k == i && ll >= j) break;
          if (m->pair[k][ll].restitution == pp.restitution) {
            pp.damping = m->pair[k][ll].damping;
            reused = 1;
          }
        }
      if (!reused) pp.damping = bm_damping_for_restitution(pp.restitution, p, q);
      pp.gn_scale = pp.damping * sqrt(2.0 / 3.0) * sqrt(2.0 * pp.y_star);
      pp.gt_scale = pp.damping * sqrt(2.0 / 3.0) * sqrt(8.0 * pp.g_star);
      m->pair[i][j] = m->pair[j][i] = pp;
    }
  return BM_OK;
}
