/* Internal: pieces of the mill geometry that tests and other modules reach
 * (the public part is include/beadmill/geometry.h). Units: m, m3, rad. */
#ifndef BM_GEOMETRY_H
#define BM_GEOMETRY_H

#include "beadmill/geometry.h"

/* Distance from the chamber axis at which the surface of a pin starts (its
 * flat base, inside the shaft): 0.8 sqrt(R^2 - a^2), R the shaft radius and
 * a the pin radius. Geometry only, so the solid a pin's triangles bound is
 * the same at any facet count. */
double bm_mill_pin_base(const bm_mill_def *m);

/* Volume of the part of a pin (radius a, axis radial from the chamber axis)
 * inside a shaft of radius R > a, counted from the chamber axis:
 * 2 int_{-a}^{a} sqrt(a^2 - w^2) sqrt(R^2 - w^2) dw, m3. */
double bm_mill_pin_core_volume(double a, double R);

/* 1 when x lies in the solid of part id `part` (BM_PART_*): for the chamber
 * parts the region beyond that wall (wall: r >= D/2; front lid: z <= 0; back
 * lid: z >= L), for the agitator parts the closed solid the part's triangles
 * bound (a pin from bm_mill_pin_base to its tip, a disc as a full cylinder).
 * bm_mill_point_free(x) is 1 exactly when x is in no part. 0 for an unknown
 * part id. */
int bm_mill_point_in_part(const bm_mill_def *m, double angle_rad, int part, const double x[3]);

#endif
