/* beadmill pictures of a run (PNG, SVG, PDF, through plot.h).
 *
 * Views, from the bead state, coloured by speed from 0 to the 99th
 * percentile of the shown beads' speeds (stated on the colour bar), with a
 * 10 mm scale bar:
 *   front_view.png   through the front lid along the axis, the layers within
 *                    three bead diameters of the lid (the seed's Fig. 3a/b);
 *                    the pins outlined, an arrow for the agitator's turning
 *   bottom_view.png  through the chamber wall from below, the wall unrolled
 *                    (axial distance across, arc length from the bottom up),
 *                    the beads within three diameters of the wall (Fig. 3c/d);
 *                    an axis in mm from the front lid, the lids and the pin
 *                    rows marked
 *   side_section.png the beads within three radii of the upright plane through
 *                    the axis, axial distance across (where the agitator sweeps);
 *                    the same axis and marks, the pins near the plane outlined
 * Plots, from a run folder's CSV files:
 *   profile_bottom.png, profile_front.png  the probe profiles (Fig. 4), with
 *                    +-1 SD bars when probe_*.csv has speed_sd_m_s
 *   ew.png, power.png                      E_w and the power per sample interval,
 *                    the warm-up shaded, the window's mean +- standard error
 *                    (summary.json); no power.png without a turning agitator
 *   spectra.png                            impact-energy spectra by kind
 *   field_map_speed.png, field_map_solid.png  field.csv averaged over the
 *                    angle on the (axial, r) plane: bead speed (weighted by
 *                    bead samples) and solid fraction
 *   wear.png, wear_impact.png  wear.csv's pin side bins, the mean over the
 *                    pins of the tangential (sliding) and the impact power
 *                    per area, W/m2, by the distance from the pin's root
 *                    (mm, up) and the angle from its leading face (deg,
 *                    -180..180 across, the leading face dashed in the
 *                    middle); none without pin rows (a disc mill, no mill)
 * Each in the formats asked (NAME.png, NAME.svg, NAME.pdf). Whole files
 * (tmp + rename). */
#ifndef BEADMILL_PICTURES_H
#define BEADMILL_PICTURES_H

#include "beadmill/export.h"

#include "beadmill/errors.h"
#include "beadmill/plot.h"
#include "beadmill/sim.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* The formats a run folder's pictures are written in: the sum of the
 * BM_PLOT_* bits (plot.h) named by output.picture_formats in dir/config.yaml
 * (png, svg, pdf), or BM_PLOT_PNG when it names none (or there is none). */
int bm_pictures_formats(const char *dir);

/* The three views of sim's beads now, into dir (a mill only; else nothing),
 * in each of formats (BM_PLOT_* bits; NAME.png, NAME.svg, NAME.pdf).
 * BM_OK, or the error of the picture that failed (BM_ERR_IO, BM_ERR_MEMORY). */
bm_error_code bm_pictures_views_as(const bm_sim *sim, const char *dir, int formats, bm_error *err);

/* The plots from the CSV files in dir (those that are there; a plot with
 * nothing to draw yet is left out), in each of formats. BM_OK, or the error
 * of the plot that failed. */
bm_error_code bm_pictures_plots_as(const char *dir, int formats, bm_error *err);

/* The same in the run's formats (bm_pictures_formats(dir)). */
bm_error_code bm_pictures_views(const bm_sim *sim, const char *dir, bm_error *err);
bm_error_code bm_pictures_plots(const char *dir, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
