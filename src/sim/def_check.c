/* bm_sim_def_check: the one consistency check of a definition, for a
 * definition read from a case file and one built in code alike. Each message
 * starts with the case key it is about, so that the case reader can put the
 * key's file and line in front of it. */
#include <math.h>
#include <stdio.h>

#include "beadmill/geometry.h"
#include "sim/sim.h"
#include "core/error.h"
#include "mill/fill.h"

static double norm3(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

bm_error_code bm_sim_def_check_steps(const bm_sim_def *d, double dt, bm_error *err) {
  const double least = bm_sim_def_least_duration_s(d), most = bm_sim_def_max_duration_s(d);
  const double steps = most / dt;
  if (steps <= BM_MAX_STEPS) return BM_OK;
  /* the key that sets the run's length first, then the step */
  const char *key = most > least ? "run.max_duration_s" : least > d->duration_s ? "run.min_revolutions"
                                                                                : "run.duration_s";
  return bm_error_set(err, BM_ERR_CASE,
                      "%s: %g s at run.dt_s = %g s%s is %.3g steps, more than the %.3g (2^53) a run "
                      "counts exactly: give a longer run.dt_s or a shorter %s",
                      key, most, dt, d->dt_s == BM_AUTO ? " (auto)" : "", steps, BM_MAX_STEPS, key);
}

bm_error_code bm_sim_def_check(const bm_sim_def *d, bm_error *err) {
  /* the case key table declares the same range (run.dt_s > 0) for file readers */
  if ((!(d->dt_s > 0.0) || !isfinite(d->dt_s)) && d->dt_s != BM_AUTO)
    return bm_error_set(err, BM_ERR_CASE, "run.dt_s: must be > 0 or auto (got %g)", d->dt_s);
  if (d->dt_s != BM_AUTO) { /* auto: once the step is chosen (bm_sim_new_empty) */
    bm_error_code rc = bm_sim_def_check_steps(d, d->dt_s, err);
    if (rc) return rc;
  }
  if (d->stats.target_rel_error < 0.0 || !(d->stats.target_rel_error < 1.0))
    return bm_error_set(err, BM_ERR_CASE, "statistics.target_rel_error: must be >= 0 and < 1 (got %g)",
                        d->stats.target_rel_error);
  /* the case key table declares the same range for file readers */
  if (!(d->max_overlap_fraction > 0.0))
    return bm_error_set(err, BM_ERR_CASE, "contact.max_overlap_fraction: must be > 0");
  if (d->n_planes > BM_MAX_PLANES)
    return bm_error_set(err, BM_ERR_CASE, "walls.planes: at most %d planes", BM_MAX_PLANES);
  for (int w = 0; w < d->n_planes; ++w) {
    const double len = norm3(d->planes[w].normal);
    if (!(len > 0.0) || !isfinite(len))
      return bm_error_set(err, BM_ERR_CASE, "walls.planes.%d.normal: must not be zero", w);
  }
  if (d->mill.enabled) {
    bm_error_code rc = bm_mill_check(&d->mill, err);
    if (rc) return rc;
  }
  if (d->n_meshes < 0 || d->n_meshes > BM_MAX_MESHES)
    return bm_error_set(err, BM_ERR_CASE, "walls.meshes: at most %d meshes", BM_MAX_MESHES);
  for (int k = 0; k < d->n_meshes; ++k) {
    const bm_mesh_def *md = &d->meshes[k];
    if (!(md->feature_angle_deg > 0.0 && md->feature_angle_deg < 180.0))
      return bm_error_set(err, BM_ERR_CASE, "walls.meshes.%d.feature_angle_deg: must be in (0, 180)", k);
    bm_error_code rc = bm_walls_check_mesh(md, k, &d->mill, err);
    if (rc) return rc;
  }
  const bm_slurry_def *sl = &d->slurry;
  if (sl->enabled) {
    /* the case key table declares these two ranges too, for file readers */
    if (!(sl->density_kg_m3 > 0.0))
      return bm_error_set(err, BM_ERR_CASE, "slurry.density_kg_m3: must be > 0");
    if (!(sl->viscosity_pa_s > 0.0))
      return bm_error_set(err, BM_ERR_CASE, "slurry.viscosity_pa_s: must be > 0");
    if (!d->mill.enabled && sl->field != BM_FLOW_STILL)
      return bm_error_set(err, BM_ERR_CASE,
                          "slurry.field: a circular flow (any field but still) needs the mill, "
                          "but chamber.enabled is false; use field: still (or chamber.enabled: "
                          "true, or slurry.enabled: false)");
  }
  /* whether or not beads fill it: a case that names the mill's region means the mill */
  if (d->fill.region == BM_FILL_MILL && !d->mill.enabled)
    return bm_error_set(err, BM_ERR_CASE,
                        "beads.region: mill needs the mill, but chamber.enabled is false; give "
                        "a chamber section or chamber.enabled: true, or use region: box");
  /* the case key table declares the bead diameters' range (> 0) too, for file readers */
  for (int i = 0; i < d->n_beads; ++i)
    if (!(d->beads[i].diameter_m > 0.0))
      return bm_error_set(err, BM_ERR_CASE, "beads.list.%d.diameter_mm: must be > 0", i);
  if (bm_fill_count(&d->fill) > 0) {
    double cd[BM_MAX_SIZES];
    int cc[BM_MAX_SIZES];
    const int n_classes = bm_fill_classes(&d->fill, cd, cc);
    for (int k = 0; k < n_classes; ++k) /* declared in the case key table too */
      if (!(cd[k] > 0.0))
        return bm_error_set(err, BM_ERR_CASE, "%s: must be > 0",
                            d->fill.n_sizes ? "beads.sizes.diameter_mm" : "beads.diameter_mm");
  }
  return BM_OK;
}
