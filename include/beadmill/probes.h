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

#include "beadmill/export.h"

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/sim.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* The probe definitions (bm_probes_def, lines, boxes) are in definition.h,
 * part of bm_sim_def. */

/* bm_probes_def with every default. */
bm_probes_def bm_probes_def_default(void);

/* The means of one bin over the samples taken. */
typedef struct bm_probe_bin {
  double position_m;     /* bin centre along its line (axial t, radius, or distance from a) */
  double bead_samples;   /* beads counted, summed over the samples */
  double speed_m_s;      /* mean |v| */
  double view_speed_m_s; /* mean speed in the camera's plane (lid: across the axis; wall:
                            along the wall surface); user lines and boxes: |v| */
  double v_axial_m_s, v_radial_m_s, v_theta_m_s; /* mean cylindrical components (without a
                                                    mill: the lab's vx, vy, vz) */
  double speed_sd_m_s;   /* standard deviation of |v| among the bin's bead samples (over n,
                            not n - 1: 0 for one sample); NaN without samples */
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

/* The sums so far to path (through path.tmp), and back into probes made from
 * the same definition and beads (a restarted run goes on with them). Load
 * refuses a file of other sizes (BM_ERR_SETUP) and leaves p as it was.
 * BM_OK; BM_ERR_IO for a file that cannot be written or read, or is
 * truncated; the message names the file. */
bm_error_code bm_probes_save(const bm_probes *p, const char *path, bm_error *err);
bm_error_code bm_probes_load(bm_probes *p, const char *path, bm_error *err);

/* The means of a profile into out (room for max bins): which = 0 the bottom
 * line along the chamber wall (axial), 1 the radial line on the front lid,
 * 2 + k user line k. Returns the bins written (0: no such profile). */
int bm_probes_profile(const bm_probes *p, int which, bm_probe_bin *out, int max);
/* The mean over box k (position_m 0). */
bm_probe_bin bm_probes_box(const bm_probes *p, int k);

/* CSV files in dir, each one header row of names with units, then data:
 * probe_bottom.csv, probe_front.csv, probe_lines.csv, probe_boxes.csv,
 * field.csv (cylindrical bins: centres, solid fraction, mean velocity,
 * collisions and impact energy per second and per m3); probes.json, what the
 * CSV files cannot say (samples, the time they stand for, what position_m
 * and theta_rad are measured from, the frame); and field.vts for ParaView.
 * Whole files (tmp + rename). BM_OK, or BM_ERR_IO / BM_ERR_MEMORY naming the
 * file. */
bm_error_code bm_probes_write(const bm_probes *p, const char *dir, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
