/* A bead that leaves the run stops it with a status naming the bead, and never
 * crashes the cell build (issue 19): a bead thrown at 1e13 m/s, with and
 * without walls; one pushed through a floor plane, or out of a vessel mesh,
 * in one step; a position
 * of 1e12 m or a non-finite one read from a checkpoint. The cell grid itself
 * takes beads 1e12 m and 1e308 m apart. */
#define _POSIX_C_SOURCE 200809L
#include <string.h>
#include <unistd.h>

#include "beadmill/checkpoint.h"
#include "check.h"
#include "cube.h"
#include "engine/neighbor.h"
#include "scene.h"
#include "sim/sim.h"

static bm_sim_def two_beads(bm_bead_def beads[2], double v0) {
  bm_sim_def d = scene_def(0.9, 0.2);
  d.dt_s = 1e-8;
  d.impact_speed_m_s = 2.0;
  beads[0] = (bm_bead_def){.position_m = {0, 0, 0}, .velocity_m_s = {v0, 0, 0}, .diameter_m = 2e-3};
  beads[1] = (bm_bead_def){.position_m = {0.0021, 0, 0}, .velocity_m_s = {-1, 0, 0}, .diameter_m = 2e-3};
  d.beads = beads;
  d.n_beads = 2;
  return d;
}

/* Run a few steps; the status and its detail. */
static bm_status run_steps(bm_sim *s, const char *what) {
  const bm_status st = bm_sim_step(s, 5);
  printf("%s: %s: %s (lost beads %d, steps %lld)\n", what, bm_status_name(st), bm_sim_status_detail(s),
         bm_sim_lost_beads(s), (long long)bm_sim_steps(s));
  return st;
}

int main(void) {
  /* the cell grid: no overflow, every bead in a cell of the grid */
  {
    const double far[] = {1e12, 1e300, 1.7e308};
    for (int k = 0; k < 3; ++k) {
      bm_beads b = {0};
      const double v[3] = {0, 0, 0}, x0[3] = {0, 0, 0}, x1[3] = {far[k], -1e-3, 0},
                   x2[3] = {k == 2 ? -far[k] : 1e-3, 1e-3, 0};
      bm_beads_add(&b, x0, v, v, 1e-3, 6000, 0);
      bm_beads_add(&b, x1, v, v, 1e-3, 6000, 0);
      bm_beads_add(&b, x2, v, v, 1e-3, 6000, 0);
      bm_cells c = {0};
      CHECK(bm_cells_build(&b, 2.3e-3, &c, 1) == 0);
      printf("cells for a bead at %g m: %d x %d x %d of %g m\n", far[k], c.dim[0], c.dim[1], c.dim[2], c.size);
      CHECK(c.dim[0] >= 1 && c.dim[1] >= 1 && c.dim[2] >= 1);
      CHECK(c.n_cells >= 1 && c.n_cells <= 4 * 3 + 1024);
      CHECK(c.cell_start[c.n_cells] == 3);
      for (int i = 0; i < 3; ++i) CHECK(c.bead_cell[i] >= 0 && c.bead_cell[i] < c.n_cells);
      bm_cells_free(&c);
      bm_beads_free(&b);
    }
  }
  /* 1e13 m/s, no walls: the bead is 1e5 m away after one drift */
  {
    bm_bead_def beads[2];
    bm_sim_def d = two_beads(beads, 1e13);
    bm_sim *s = scene_create(&d);
    CHECK(run_steps(s, "1e13 m/s, no walls") == BM_STATUS_BEAD_ESCAPED);
    CHECK(strstr(bm_sim_status_detail(s), "bead 0 ") != NULL);
    CHECK(bm_sim_lost_beads(s) == 1);
    bm_sim_free(s);
  }
  /* the same in a closed box of planes */
  {
    bm_bead_def beads[2];
    bm_sim_def d = two_beads(beads, 1e13);
    scene_box(&d, 0.01, 1);
    for (int k = 0; k < 2; ++k) beads[k].position_m[0] += 0.004, beads[k].position_m[1] = beads[k].position_m[2] = 0.005;
    bm_sim *s = scene_create(&d);
    CHECK(run_steps(s, "1e13 m/s, in a box") == BM_STATUS_BEAD_ESCAPED);
    CHECK(strstr(bm_sim_status_detail(s), "bead 0 ") != NULL);
    bm_sim_free(s);
  }
  /* through the floor in one step, 1 m below it: the floor's own pass finds it */
  {
    bm_bead_def beads[2];
    bm_sim_def d = two_beads(beads, 0.0);
    d.n_planes = 1;
    d.planes[0] = (bm_plane_def){.name = "floor", .point_m = {0, 0, -0.005}, .normal = {0, 0, 1}};
    beads[0].velocity_m_s[2] = -1e8;
    bm_sim *s = scene_create(&d);
    CHECK(run_steps(s, "through the floor") == BM_STATUS_BEAD_ESCAPED);
    CHECK(strstr(bm_sim_status_detail(s), "bead 0 ") != NULL);
    bm_sim_free(s);
  }
  /* a vessel mesh (a closed 10 mm box, beads inside): a bead that jumps its
   * wall in one step (2 cm) is no candidate of any surface; it stops the run */
  {
    char dir[] = "/tmp/bm_escape_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char stl[256];
    snprintf(stl, sizeof stl, "%s/box.stl", dir);
    FILE *f = fopen(stl, "w");
    fprintf(f, "solid box\n");
    for (int t = 0; t < 12; ++t) { /* mm */
      fprintf(f, " facet normal 0 0 0\n  outer loop\n");
      for (int p = 0; p < 3; ++p)
        fprintf(f, "   vertex %g %g %g\n", 10 * cube[t][p][0], 10 * cube[t][p][1], 10 * cube[t][p][2]);
      fprintf(f, "  endloop\n endfacet\n");
    }
    fprintf(f, "endsolid box\n");
    fclose(f);
    for (int k = 0; k < 2; ++k) {
      bm_bead_def beads[2];
      bm_sim_def d = two_beads(beads, 1.0);
      for (int i = 0; i < 2; ++i) beads[i].position_m[0] += 0.004, beads[i].position_m[1] = beads[i].position_m[2] = 0.005;
      if (k) beads[0].velocity_m_s[0] = 0.0, beads[0].velocity_m_s[1] = -2e6; /* 2 cm a step, -y */
      d.n_meshes = 1;
      d.meshes[0] = (bm_mesh_def){.feature_angle_deg = 30.0, .inside = 1};
      snprintf(d.meshes[0].file, sizeof d.meshes[0].file, "%s", stl);
      snprintf(d.meshes[0].name, sizeof d.meshes[0].name, "vessel");
      bm_sim *s = scene_create(&d);
      const bm_status st = run_steps(s, k ? "2e6 m/s out of a vessel mesh" : "1 m/s in a vessel mesh");
      CHECK(st == (k ? BM_STATUS_BEAD_ESCAPED : BM_STATUS_RUNNING));
      if (k) CHECK(strstr(bm_sim_status_detail(s), "bead 0 ") && strstr(bm_sim_status_detail(s), "vessel"));
      CHECK(bm_sim_lost_beads(s) == k);
      bm_sim_free(s);
    }
    unlink(stl);
    rmdir(dir);
  }
  /* a checkpoint holding a bead at 1e12 m, then one at NaN */
  {
    char dir[] = "/tmp/bm_escape_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256];
    snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
    const double bad[2] = {1e12, NAN};
    for (int k = 0; k < 2; ++k) {
      bm_bead_def beads[2];
      bm_sim_def d = two_beads(beads, 1.0);
      bm_sim *s = scene_create(&d);
      bm_sim_step(s, 3);
      s->beads.x[3 * 1 + 1] = bad[k]; /* as a damaged or foreign file could hold */
      bm_error err;
      CHECK(bm_sim_write_checkpoint(s, path, &err) == BM_OK);
      bm_sim_free(s);
      bm_sim *r = bm_sim_create_from_checkpoint(&d, path, &err);
      printf("checkpoint with a coordinate %g m: %s\n", bad[k], r ? "accepted" : err.message);
      CHECK(r == NULL);
      CHECK(strstr(err.message, "bead ") != NULL);
      CHECK(strstr(err.message, k ? "non-finite" : "beyond") != NULL);
      bm_sim_free(r);
    }
    unlink(path);
    rmdir(dir);
  }
  return check_summary("test_escape");
}
