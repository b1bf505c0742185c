/* The table of contact models and the law's non-inline parts. */
#include "engine/contact_law.h"

#include <stdio.h>
#include <string.h>

#include "core/error.h"

static double hertz_mindlin_energy(const bm_contact_law *law, const bm_pair_props *pp,
                                   double r_star, double m_star, double delta) {
  (void)law;
  (void)m_star;
  return (8.0 / 15.0) * pp->y_star * sqrt(r_star) * pow(delta, 2.5);
}

static double hertz_mindlin_duration(const bm_contact_law *law, const bm_pair_props *pp,
                                     double r_star, double m_star, double v) {
  (void)law;
  /* Hertz: t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) */
  return 2.86824 * pow(m_star * m_star / (r_star * pp->y_star * pp->y_star * v), 0.2);
}

static double linear_energy(const bm_contact_law *law, const bm_pair_props *pp, double r_star,
                            double m_star, double delta) {
  return 0.5 * bm_linear_kn(law, pp, r_star, m_star) * delta * delta;
}

static double linear_duration(const bm_contact_law *law, const bm_pair_props *pp, double r_star,
                              double m_star, double v) {
  (void)v;
  return BM_PI * sqrt(m_star / bm_linear_kn(law, pp, r_star, m_star));
}

#define ROW_(e, n, p, q, f, d) \
  [e] = {.model = e, .name = n, .damping_p = p, .damping_q = q, .doc = d, \
         .elastic_energy = f##_energy, .duration = f##_duration},
const bm_contact_model_info bm_contact_models[BM_CONTACT_MODEL_COUNT] = {
    BM_CONTACT_MODEL_TABLE(ROW_)};
#undef ROW_

#define NAME_(e, n, p, q, f, d) [e] = n,
const char *const bm_contact_model_names[BM_CONTACT_MODEL_COUNT] = {BM_CONTACT_MODEL_TABLE(NAME_)};
#undef NAME_

const bm_contact_model_info *bm_contact_model_get(bm_contact_model model) {
  return (int)model >= 0 && (int)model < BM_CONTACT_MODEL_COUNT ? &bm_contact_models[model] : NULL;
}

const char *bm_contact_model_name(bm_contact_model model) {
  const bm_contact_model_info *m = bm_contact_model_get(model);
  return m ? m->name : "?";
}

bm_error_code bm_contact_model_find(const char *name, bm_contact_model *model, bm_error *err) {
  char choices[256] = "";
  for (int k = 0; k < BM_CONTACT_MODEL_COUNT; ++k) {
    if (name && strcmp(name, bm_contact_models[k].name) == 0) {
      *model = bm_contact_models[k].model;
      return BM_OK;
    }
    const size_t used = strlen(choices);
    snprintf(choices + used, sizeof choices - used, "%s%s", k ? ", " : "", bm_contact_models[k].name);
  }
  return bm_error_set(err, BM_ERR_CASE, "contact.model: unknown model '%s' (one of %s)",
                      name ? name : "", choices);
}

double bm_contact_elastic_energy(const bm_contact_law *law, const bm_pair_props *pp,
                                 double r_star, double m_star, double delta) {
  if (delta <= 0.0) return 0.0;
  return bm_contact_models[law->model].elastic_energy(law, pp, r_star, m_star, delta);
}

double bm_contact_duration(const bm_contact_law *law, const bm_pair_props *pp,
                           double r_star, double m_star, double v) {
  return bm_contact_models[law->model].duration(law, pp, r_star, m_star, v);
}
