/* The commands beside run, as library calls: the slurry's flow along two
 * lines, the mill's surfaces, a finished run's pictures remade. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/checkpoint.h"
#include "beadmill/geometry.h"
#include "beadmill/pictures.h"
#include "beadmill/run.h"
#include "core/dirs.h"
#include "core/error.h"
#include "core/wholefile.h"

bm_error_code bm_flow_write_csv(const bm_sim_def *def, double axial_m, double radius_m, double time_s,
                                int points, const char *path, double *axial_used_m,
                                double *radius_used_m, bm_error *err) {
  const bm_mill_def *m = &def->mill;
  if (!m->enabled || !def->slurry.enabled)
    return bm_error_set(err, BM_ERR_CASE, "the flow needs a mill and a slurry (chamber and slurry sections)");
  if (points < 2) return bm_error_set(err, BM_ERR_ARGUMENT, "the flow needs 2 points or more per line");
  const double ro = 0.5 * m->chamber_diameter_m, ri = 0.5 * m->shaft_diameter_m;
  const double t_ax = isnan(axial_m) ? 0.5 * (m->shaft_start_m + m->chamber_length_m) : axial_m;
  const double r_ax = isnan(radius_m) ? 0.5 * (ri + ro) : radius_m;
  *axial_used_m = t_ax;
  *radius_used_m = r_ax;
  double ax[3], e1[3], e2[3];
  bm_mill_frame(m, ax, e1, e2);
  const int n = points;
  double *x = malloc(sizeof(double) * 6 * (size_t)n), *u = malloc(sizeof(double) * 6 * (size_t)n);
  if (!x || !u) {
    free(x);
    free(u);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (%d flow points)", 2 * n);
  }
  for (int i = 0; i < n; ++i) {
    const double f = (double)i / (n - 1);
    for (int j = 0; j < 3; ++j) {
      /* the radial line along e1 at axial t_ax; the axial line at radius r_ax along e1 */
      x[3 * i + j] = m->origin_m[j] + t_ax * ax[j] + f * ro * e1[j];
      x[3 * (n + i) + j] = m->origin_m[j] + f * m->chamber_length_m * ax[j] + r_ax * e1[j];
    }
  }
  bm_error_code rc = bm_sim_def_check(def, err);
  if (!rc) rc = bm_slurry_field(def, time_s, 2 * n, x, u, err);
  bm_whole_file w;
  FILE *f = rc ? NULL : bm_whole_open(&w, path, "w", err);
  if (!rc && !f) rc = err->code;
  if (f) {
    fprintf(f, "line,r_m,axial_m,v_theta_m_s,u_axial_m_s\n");
    for (int i = 0; i < 2 * n; ++i) {
      const double *ui = &u[3 * i];
      double d[3], rv[3];
      for (int j = 0; j < 3; ++j) d[j] = x[3 * i + j] - m->origin_m[j];
      const double t = d[0] * ax[0] + d[1] * ax[1] + d[2] * ax[2];
      for (int j = 0; j < 3; ++j) rv[j] = d[j] - t * ax[j];
      const double r = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
      /* theta direction = axis x e1 = e2 on these lines */
      fprintf(f, "%s,%.9g,%.9g,%.9g,%.9g\n", i < n ? "radial" : "axial", r, t,
              ui[0] * e2[0] + ui[1] * e2[1] + ui[2] * e2[2], ui[0] * ax[0] + ui[1] * ax[1] + ui[2] * ax[2]);
    }
    if (bm_whole_close(&w, 0, err)) rc = err->code;
  }
  free(x);
  free(u);
  return rc;
}

bm_error_code bm_geometry_write(const bm_mill_def *m, double angle_rad, int segments, const char *dir,
                                int triangles[3], bm_error *err) {
  if (!m->enabled) return bm_error_set(err, BM_ERR_CASE, "the case has no mill (no chamber section)");
  if (bm_mill_check(m, err)) return err->code;
  if (bm_dir_make(dir)) return bm_error_set(err, BM_ERR_IO, "cannot create %s: %s", dir, strerror(errno));
  const struct { int which; const char *name; } parts[3] = {
      {BM_SURFACE_CHAMBER, "chamber"}, {BM_SURFACE_AGITATOR, "agitator"},
      {BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR, "mill"}};
  for (int p = 0; p < 3; ++p) {
    bm_surface surf;
    char path[BM_PATH_MAX + 32];
    if (bm_mill_surface(m, angle_rad, segments, parts[p].which, &surf, err)) return err->code;
    int bad = 0;
    snprintf(path, sizeof path, "%s/%s.stl", dir, parts[p].name);
    if (p < 2 && bm_surface_write_stl(&surf, path, parts[p].name, err)) bad = 1;
    snprintf(path, sizeof path, "%s/%s.vtp", dir, parts[p].name);
    if (!bad && bm_surface_write_vtp(&surf, path, err)) bad = 1;
    triangles[p] = surf.n_triangles;
    bm_surface_free(&surf);
    if (bad) return err->code;
  }
  return BM_OK;
}

bm_error_code bm_run_remake_pictures(const char *dir, bm_error *err) {
  return bm_run_remake_pictures_as(dir, 0, err);
}

bm_error_code bm_run_remake_pictures_as(const char *dir, int formats, bm_error *err) {
  char cfg[BM_PATH_MAX + 32], ckpt[BM_PATH_MAX + 32];
  snprintf(cfg, sizeof cfg, "%s/config.yaml", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.bin", dir);
  bm_case *c = bm_case_load(cfg, NULL, 0, err);
  if (!c) return err->code;
  bm_error_code rc = BM_OK;
  bm_sim *sim = bm_sim_create_from_checkpoint(bm_case_sim_def(c), ckpt, err);
  if (!formats) formats = bm_pictures_formats(dir);
  if (!sim || bm_pictures_views_as(sim, dir, formats, err) || bm_pictures_plots_as(dir, formats, err))
    rc = err->code;
  bm_sim_free(sim);
  bm_case_free(c);
  return rc;
}
