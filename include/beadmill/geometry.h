/* beadmill mill geometry: the frame of a bm_mill_def, a triangle surface of
 * the chamber and the agitator (for ParaView, for STL-based codes such as
 * LIGGGHTS), the free volume, a point-in-bead-space test and the progress of
 * long fills.
 *
 * Units: metres, cubic metres, radians. Nothing here looks at
 * bm_mill_def.enabled: the geometry of the definition is described whether or
 * not the simulation uses it.
 *
 * Frame (as bm_mill_def says): the chamber axis runs from origin_m (centre of
 * the front lid) along the normalised axis; z = (x - origin_m) . axis is the
 * distance from the front lid (0 .. chamber_length_m). e1 is +y made
 * perpendicular to the axis, or +z when the axis is (anti)parallel to y;
 * e2 = axis x e1, so (e1, e2, axis) is right-handed. Angles go from e1
 * towards e2; the agitator turns right-handed about the axis, so at agitator
 * angle phi pin j of a row sits at angle_deg + 360 j / count (degrees) + phi.
 *
 * Solids (what the bead space excludes):
 *   shaft  r <= D_shaft/2 for shaft_start_m <= z <= shaft_end_m;
 *   pin    a cylinder of diameter pin_diameter_m whose axis is the radial ray
 *          at the pin's angle in the plane z = axial_m, from inside the shaft
 *          out to a flat tip at distance pin_reach_m from the chamber axis;
 *   disc   a solid coaxial cylinder of diameter_m, thickness_m, centred on
 *          axial_m (its part inside the shaft is shaft anyway).
 * Pins and discs must not overlap each other (bm_mill_check refuses the
 * layouts where they could), so their volumes simply add up. */
#ifndef BEADMILL_GEOMETRY_H
#define BEADMILL_GEOMETRY_H

#include "beadmill/export.h"

#include <stdint.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* The unit axis and the unit vectors e1, e2 of the mill (see above). An
 * axis counts as parallel to y when its part perpendicular to y is below
 * 1e-9 of its length. */
void bm_mill_frame(const bm_mill_def *m, double axis[3], double e1[3], double e2[3]);

/* The agitator's angular speed at time t, rad/s (right-handed about the
 * axis): agitator.speed_rpm, reached linearly over agitator.ramp_s from rest
 * at t = 0; 0 without a mill. The one place rpm becomes rad/s. */
double bm_mill_agitator_speed(const bm_mill_def *m, double t);

/* The slurry's velocity (m/s, 3 per point) at n points x (m, 3 per point) at
 * simulated time t (the agitator's speed with its ramp), as the simulation of
 * def sees it; for `beadmill flow`. def is one that bm_sim_def_check accepts.
 * BM_OK or an error naming the key (a dry case: slurry.enabled). */
bm_error_code bm_slurry_field(const bm_sim_def *def, double t, int n, const double *x, double *u,
                              bm_error *err);

/* Whether the mill is geometrically consistent: positive finite sizes, shaft
 * inside the chamber (0 <= shaft_start < shaft_end <= length, shaft diameter
 * below the chamber's), pins thinner than the shaft, reaching beyond it, tip
 * corners (radius sqrt(reach^2 + (d_pin/2)^2)) inside the chamber, every pin
 * and disc axially within the shaft, discs wider than the shaft and no wider
 * than the chamber, and no two pins, two discs or a pin and a disc that could
 * touch (pins of rows closer than a pin diameter must be far enough apart in
 * angle that they cannot meet outside the shaft; a conservative test).
 * Returns BM_OK, or BM_ERR_SETUP with err starting with the offending case
 * key ("agitator.pin_rows.0.count: ..."). Part of bm_sim_def_check. */
bm_error_code bm_mill_check(const bm_mill_def *m, bm_error *err);

/* Number of pins: the sum of the rows' counts. Pin k counts through rows in
 * order, then through the pins of a row (j = 0 .. count-1). */
int bm_mill_pin_count(const bm_mill_def *m);

/* Pin k at agitator angle angle_rad: base = the point of the chamber axis in
 * the pin's plane (origin_m + axial_m axis), dir = the unit radial direction
 * of the pin's axis. The pin's tip centre is base + pin_reach_m dir.
 * Returns 0, or -1 when k is out of range. */
int bm_mill_pin_axis(const bm_mill_def *m, double angle_rad, int k, double base[3],
                     double dir[3]);

/* ------------------------------------------------------------- volumes */

/* Volume of the bead space, m3: chamber pi (D/2)^2 L - shaft pi R^2
 * (shaft_end - shaft_start) - for each pin the part outside the shaft - for
 * each disc the annulus pi (R_disc^2 - R^2) thickness. The part of a pin
 * (radius a) outside the curved shaft (radius R) is exactly
 *   pi a^2 reach - 2 int_{-a}^{a} sqrt(a^2 - w^2) sqrt(R^2 - w^2) dw,
 * the integral done with the periodic trapezoid rule in w = a sin(t)
 * (exponentially convergent; to rounding, about 1e-15 relative).
 *
 * The default MiniZeta gives 319.342 cm3 (chamber 453.960 - shaft 131.553 -
 * pins 3.065; bench/liggghts/DETAILS.md rounds the pins to pi a^2 (reach - R)
 * = 3.05 and so states 319.35). The seed states 350 cm3 for the real mill:
 * its agitator is partly hollow, with openings beads pass through, and our
 * pin size and layout are assumptions (the seed gives neither), so the
 * default agitator displaces about 31 cm3 more than the real one.
 * Returns NaN for a mill that fails bm_mill_check. */
double bm_mill_free_volume(const bm_mill_def *m);

/* 1 when x (m) lies in the bead space at agitator angle angle_rad: strictly
 * inside the chamber (0 < z < L, r < D/2) and outside the shaft, every pin
 * and every disc (points on a surface are not free); else 0. For a mill that
 * passes bm_mill_check. Cheap: the pins are only looked at for points within
 * a pin radius of a row's plane and outside the shaft. */
int bm_mill_point_free(const bm_mill_def *m, double angle_rad, const double x[3]);

/* ------------------------------------------------------------- surface */

#define BM_SURFACE_CHAMBER 1  /* cylinder wall and the two lids */
#define BM_SURFACE_AGITATOR 2 /* shaft, pins and discs */

/* Part ids of bm_surface.part. Pin k is part BM_SURFACE_PART_PIN0 + k, disc k is
 * part BM_SURFACE_PART_PIN0 + bm_mill_pin_count() + k. */
enum {
  BM_SURFACE_PART_WALL = 0,      /* chamber cylinder wall */
  BM_SURFACE_PART_FRONT_LID = 1, /* lid at z = 0 */
  BM_SURFACE_PART_BACK_LID = 2,  /* lid at z = L */
  BM_SURFACE_PART_SHAFT = 3,     /* shaft side, front face, back face */
  BM_SURFACE_PART_PIN0 = 4
};

/* A triangle surface. Every triangle's normal (v1 - v0) x (v2 - v0) points
 * into the bead space, out of the solid it bounds: towards the axis on the
 * chamber wall, into the chamber on the lids, away from the shaft, pins and
 * discs. Vertices are shared within the chamber (wall and lids meet at the
 * rims) and within each agitator part, never between parts of the agitator.
 *
 * Each solid is closed (every edge used once in each direction) except the
 * shaft where it reaches a lid: no face is made there (it would lie on the
 * lid), so the shaft side's rim on that lid is an open edge. Pins and discs
 * are closed solids that overlap the shaft: a pin starts with a flat base
 * at t_base = 0.8 sqrt(R^2 - a^2) from the axis (19.86 mm for the default;
 * the LIGGGHTS deck uses 20 mm), deep enough that its base lies inside
 * even the faceted shaft, and a disc is a full cylinder through the shaft.
 * Their parts inside the shaft cannot be reached by a bead; this keeps
 * every edge manifold (LIGGGHTS refuses others) at the cost of meshes that
 * intersect.
 *
 * Facets: every circle has `segments` vertices at angles 2 pi i / segments
 * from the part's reference direction (e1 for the chamber; e1 turned by the
 * agitator angle for shaft and discs, so the agitator turns rigidly; the
 * axis for a pin); all vertices lie on the analytic surfaces, so the faceted
 * solids are slightly smaller (area factor sin(2 pi/n) / (2 pi/n)). A
 * cylinder side is one ring of quads split in two; flat faces are fans from
 * their centre. Per circle-bounded solid: 4 n triangles (shaft: 2 n plus n
 * per face); the default mill at 72 segments has 288 chamber and 2808
 * agitator triangles. */
typedef struct bm_surface {
  int n_vertices, n_triangles;
  double *vertices;    /* 3 per vertex, m */
  int32_t *triangles;  /* 3 vertex indices per triangle */
  int32_t *part;       /* per triangle, BM_PART_* (see above) */
} bm_surface;

/* Build the surface at agitator angle angle_rad. segments: facets around a
 * full circle, 8 .. 100000, the same for every circle (72 is the LIGGGHTS
 * deck's chamber and shaft; it used 16 around a pin);
 * which: BM_SURFACE_CHAMBER, BM_SURFACE_AGITATOR or both OR-ed. Part ids do
 * not depend on which. out is overwritten (free an older surface first).
 * BM_OK, or an error code with err: BM_ERR_ARGUMENT for segments or which,
 * BM_ERR_SETUP for a mill that fails bm_mill_check or a pin too thick for
 * the faceted shaft, BM_ERR_MEMORY. */
bm_error_code bm_mill_surface(const bm_mill_def *m, double angle_rad, int segments, int which,
                              bm_surface *out, bm_error *err);

/* Release the arrays and zero the struct; safe on a zeroed or freed one. */
void bm_surface_free(bm_surface *s);

/* ASCII STL ("solid NAME" ... "endsolid NAME"), one facet per triangle with
 * its unit normal, coordinates in m with 17 significant digits. solid_name:
 * NULL gives "beadmill"; blanks become '_' so the header stays one token.
 * Written to path.tmp and renamed into place. BM_OK, or BM_ERR_IO with err
 * naming the file (path.tmp removed). */
bm_error_code bm_surface_write_stl(const bm_surface *s, const char *path, const char *solid_name,
                                   bm_error *err);

/* VTK XML PolyData (.vtp), ASCII inline data: points (Float64, m), polys
 * (connectivity and offsets, Int32) and the cell-data array "part" (Int32),
 * the active scalars, so ParaView colours by part. Written like the STL. */
bm_error_code bm_surface_write_vtp(const bm_surface *s, const char *path, bm_error *err);

/* Progress of a long fill inside bm_sim_create (a random box fill of
 * 100,000 beads near its limit takes minutes): fn, when set, is called about
 * every every_s of wall time (<= 0: 1 s), the first after that, with the beads
 * placed of the count asked (one size class at a time) and the attempts made
 * of those allowed. NULL (the default): none. Process-wide: set it before
 * creating simulations; it calls from the thread that creates them. */
typedef void (*bm_fill_progress_fn)(int placed, int count, long long attempts, long long max_attempts,
                                    void *user);
void bm_fill_set_progress(bm_fill_progress_fn fn, void *user, double every_s);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
