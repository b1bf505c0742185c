/* beadmill probes: bead velocities where a camera would see them (the seed's
 * Figs. 3 and 4), along user lines and in boxes, and cylindrical binned
 * fields, time-averaged over the samples a run takes in its measured window.
 *
 * Frame (the mill's, see geometry.h): t along the axis from the front lid,
 * rho from the axis, theta from e1 towards e2. The "bottom" is the direction
 * of gravity across the axis. A bead is adjacent to a wall when the gap
 * between its surface and the wall is below half its radius. */
#ifndef BEADMILL_PROBES_H
#define BEADMILL_PROBES_H

#include "beadmill/beadmill.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BM_MAX_PROBE_LINES 8
#define BM_MAX_PROBE_BOXES 8

/* A probe line from a to b: beads whose centre lies within width of the
 * segment, binned along it. */
typedef struct bm_probe_line_def {
  char name[BM_NAME_MAX];
  double a_m[3], b_m[3];
  double width_m; /* 0 = one bead diameter */
  int bins;       /* 0 = 20 */
} bm_probe_line_def;

/* An axis-aligned box: the mean over the beads whose centre is inside. */
typedef struct bm_probe_box_def {
  char name[BM_NAME_MAX];
  double min_m[3], max_m[3];
} bm_probe_box_def;

typedef struct bm_probes_def {
  int wall_bins;          /* bins of the bottom line (axial) and the lid line (radial); 0 = 40 */
  double band_m;          /* half-width of the band around those lines; 0 = one bead diameter */
  double front_angle_deg; /* direction of the lid's radial line from e1; NaN = the bottom */
  int field_bins[3];      /* cylindrical field bins in r, theta, z; 0 = 8, 24, 16 */
  int n_lines;
  bm_probe_line_def lines[BM_MAX_PROBE_LINES];
  int n_boxes;
  bm_probe_box_def boxes[BM_MAX_PROBE_BOXES];
} bm_probes_def;

/* bm_probes_def with every default. */
bm_probes_def bm_probes_def_default(void);

/* The means of one bin over the samples taken. */
typedef struct bm_probe_bin {
  double position_m;     /* bin centre along its line (axial t, radius, or distance from a) */
  double bead_samples;   /* beads counted, summed over the samples */
  double speed_m_s;      /* mean |v| */
  double view_speed_m_s; /* mean speed in the camera's plane (lid: across the axis; wall:
                            along the wall surface); user lines and boxes: |v| */
  double v_axial_m_s, v_radial_m_s, v_theta_m_s; /* mean cylindrical components */
} bm_probe_bin;

typedef struct bm_probes bm_probes;

/* Probes of the mill of sim's definition (lines and boxes work without a
 * mill; the wall probes and the field need one). NULL with err when out of
 * memory or the definition is bad (the message names the probes key). */
bm_probes *bm_probes_create(const bm_probes_def *def, const bm_sim *sim, bm_error *err);
void bm_probes_free(bm_probes *p);

/* Add the beads' current state as one sample; dt_s: the time the sample
 * stands for (for the rates). Events: the per-bead event counts and impact
 * energies of bm_sim_bead_impacts, whose growth since the last sample is
 * put in the bins where the beads are now. */
void bm_probes_sample(bm_probes *p, const bm_sim *sim, double dt_s);

int bm_probes_samples(const bm_probes *p);

/* The means of a profile into out (room for max bins): which = 0 the bottom
 * line along the chamber wall (axial), 1 the radial line on the front lid,
 * 2 + k user line k. Returns the bins written (0: no such profile). */
int bm_probes_profile(const bm_probes *p, int which, bm_probe_bin *out, int max);
/* The mean over box k (position_m 0). */
bm_probe_bin bm_probes_box(const bm_probes *p, int k);

/* CSV files in dir: probe_bottom.csv, probe_front.csv, probe_lines.csv,
 * probe_boxes.csv, field.csv (cylindrical bins: centres, solid fraction, mean
 * velocity, collisions and impact energy per second and per m3), and
 * field.vts for ParaView. Whole files (tmp + rename). */
int bm_probes_write(const bm_probes *p, const char *dir, bm_error *err);

#ifdef __cplusplus
}
#endif
#endif
