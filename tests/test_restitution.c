/* The measured coefficient of restitution equals the input e (0.5 and 0.9),
 * bead-bead and bead-wall, for every contact model of the table, at two
 * impact speeds (the damping must make e independent of speed). */
#include <string.h>

#include "check.h"
#include "engine/contact_law.h"
#include "engine/material.h"
#include "scene.h"

/* Rebound speed over approach speed of a head-on impact at v: two equal beads
 * (wall = 0) or a bead on a floor (wall = 1). */
static double rebound(bm_contact_model model, double e, double v, int wall) {
  bm_sim_def def = scene_def(e, 0.0);
  def.contact_model = model;
  def.impact_speed_m_s = v;
  def.dt_s = 2e-8;
  const double d = 2e-3;
  bm_bead_def beads[2] = {
      {.position_m = {0, 0, 0}, .velocity_m_s = {0.5 * v, 0, 0}, .diameter_m = d},
      {.position_m = {d + 1e-6, 0, 0}, .velocity_m_s = {-0.5 * v, 0, 0}, .diameter_m = d}};
  if (wall) {
    def.n_planes = 1;
    def.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, 0}, .normal = {0, 0, 1}};
    beads[0] = (bm_bead_def){.position_m = {0, 0, 0.5 * d + 1e-6}, .velocity_m_s = {0, 0, -v},
                             .diameter_m = d};
  }
  def.beads = beads;
  def.n_beads = wall ? 1 : 2;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 3000);
  const double *vel = bm_sim_velocities(s);
  double out = wall ? vel[2] / v : (vel[3] - vel[0]) / v;
  bm_sim_free(s);
  return out;
}

int main(void) {
  const double es[2] = {0.5, 0.9}, vs[2] = {0.5, 4.0};
  /* the table: rows in enum order, names found back, an unknown name refused */
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m) {
    const bm_contact_model_info *row = &bm_contact_models[m];
    bm_contact_model found = (bm_contact_model)-1;
    CHECK((int)row->model == m && bm_contact_model_get(row->model) == row);
    CHECK(bm_contact_model_name(row->model) == bm_contact_model_names[m]);
    CHECK(bm_contact_model_find(row->name, &found, NULL) == BM_OK && found == row->model);
    CHECK(row->elastic_energy && row->duration && row->doc && row->doc[0]);
  }
  {
    bm_contact_model found = BM_CONTACT_LINEAR;
    bm_error err;
    CHECK(bm_contact_model_find("hooke", &found, &err) == BM_ERR_CASE && found == BM_CONTACT_LINEAR);
    CHECK(strstr(err.message, "contact.model") && strstr(err.message, "hertz-mindlin"));
    CHECK(bm_contact_model_get((bm_contact_model)BM_CONTACT_MODEL_COUNT) == NULL);
  }
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m)
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) {
        bm_contact_model model = bm_contact_models[m].model;
        printf("%s, e = %g, v = %g m/s\n", bm_contact_models[m].name, es[k], vs[l]);
        CHECK_REL(rebound(model, es[k], vs[l], 0), es[k], 0.01);
        CHECK_REL(rebound(model, es[k], vs[l], 1), es[k], 0.01);
      }
  /* the scaled equation: for the linear model without clamping, the known
   * closed form e = exp(-pi zeta / sqrt(1 - zeta^2)), A = 2 zeta, must hold
   * as long as the clamp does not act, i.e. only approximately; check the
   * inversion instead: forward(inverse(e)) = e */
  for (int m = 0; m < BM_CONTACT_MODEL_COUNT; ++m)
    for (int k = 0; k < 2; ++k) {
      const double p = bm_contact_models[m].damping_p, q = bm_contact_models[m].damping_q;
      double a = bm_damping_for_restitution(es[k], p, q);
      CHECK_REL(bm_restitution_for_damping(a, p, q), es[k], 1e-9);
    }
  return check_summary("test_restitution");
}
