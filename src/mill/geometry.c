/* Mill geometry: frame, consistency check, free volume, point test, triangle
 * surface and its STL / VTK writers. Everything is derived from bm_mill_def
 * on each call (no state), so the fill, the walls and the output cannot
 * disagree about where a pin is. */
#include "mill/geometry.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/vec.h"
#include "core/wholefile.h"

/* Most pins in one row: far beyond any real agitator, and it keeps the
 * pairwise pin check and the int32 vertex indices far from overflow. */
#define MAX_PINS_PER_ROW 1000
#define MAX_SEGMENTS 100000
#define MIN_SEGMENTS 8
/* Trapezoid nodes for the pin core integral: the integrand is periodic and
 * smooth, so the error falls like q^(2N) with q < 1; 4096 leaves rounding
 * only even for a pin as thick as the shaft (integrand then C^2: h^4 ~ 4e-13). */
#define CORE_NODES 4096

/* ------------------------------------------------------------------ frame */

typedef struct frame {
  double o[3], ax[3], e1[3], e2[3];
} frame;

void bm_mill_frame(const bm_mill_def *m, double axis[3], double e1[3], double e2[3]) {
  double n = bm_norm(m->axis);
  double a[3] = {m->axis[0] / n, m->axis[1] / n, m->axis[2] / n};
  /* +y minus its part along the axis; +z when that is (numerically) nothing,
   * where the direction of the small remainder would be noise */
  double p[3] = {-a[1] * a[0], 1.0 - a[1] * a[1], -a[1] * a[2]};
  double pn = bm_norm(p);
  if (!(pn > 1e-9)) {
    p[0] = -a[2] * a[0];
    p[1] = -a[2] * a[1];
    p[2] = 1.0 - a[2] * a[2];
    pn = bm_norm(p);
  }
  for (int k = 0; k < 3; ++k) {
    axis[k] = a[k];
    e1[k] = p[k] / pn;
  }
  bm_cross(axis, e1, e2);
}

static void mill_frame(const bm_mill_def *m, frame *f) {
  bm_mill_frame(m, f->ax, f->e1, f->e2);
  for (int k = 0; k < 3; ++k) f->o[k] = m->origin_m[k];
}

/* Axial coordinate z and the in-plane coordinates (p along e1, q along e2). */
static void to_local(const frame *f, const double x[3], double *z, double *p, double *q) {
  double d[3] = {x[0] - f->o[0], x[1] - f->o[1], x[2] - f->o[2]};
  *z = bm_dot(d, f->ax);
  *p = bm_dot(d, f->e1);
  *q = bm_dot(d, f->e2);
}

/* ------------------------------------------------------------------- pins */

int bm_mill_pin_count(const bm_mill_def *m) {
  int n = 0;
  for (int i = 0; i < m->n_pin_rows && i < BM_MAX_PIN_ROWS; ++i)
    if (m->pin_rows[i].count > 0) n += m->pin_rows[i].count;
  return n;
}

/* Angle of pin j of row i, rad, from e1 towards e2. */
static double pin_angle(const bm_pin_row_def *row, int j, double angle_rad) {
  return row->angle_deg * (BM_PI / 180.0) + 2.0 * BM_PI * j / row->count + angle_rad;
}

/* Row and index in the row of pin k; -1 when there is no pin k. */
static int pin_locate(const bm_mill_def *m, int k, int *row, int *j) {
  if (k < 0) return -1;
  for (int i = 0; i < m->n_pin_rows && i < BM_MAX_PIN_ROWS; ++i) {
    int c = m->pin_rows[i].count > 0 ? m->pin_rows[i].count : 0;
    if (k < c) {
      *row = i;
      *j = k;
      return 0;
    }
    k -= c;
  }
  return -1;
}

int bm_mill_pin_axis(const bm_mill_def *m, double angle_rad, int k, double base[3],
                     double dir[3]) {
  int i, j;
  if (pin_locate(m, k, &i, &j)) return -1;
  frame f;
  mill_frame(m, &f);
  double phi = pin_angle(&m->pin_rows[i], j, angle_rad);
  double c = cos(phi), s = sin(phi);
  for (int d = 0; d < 3; ++d) {
    base[d] = f.o[d] + m->pin_rows[i].axial_m * f.ax[d];
    dir[d] = c * f.e1[d] + s * f.e2[d];
  }
  return 0;
}

double bm_mill_pin_base(const bm_mill_def *m) {
  double R = 0.5 * m->shaft_diameter_m, a = 0.5 * m->pin_diameter_m;
  return 0.8 * sqrt(R * R - a * a);
}

/* ------------------------------------------------------------------ check */

static int finite_all(const double *v, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* Smallest angle between two directions, in [0, pi]. */
static double angle_between(double x, double y) {
  double d = fmod(fabs(x - y), 2.0 * BM_PI);
  return d > BM_PI ? 2.0 * BM_PI - d : d;
}

bm_error_code bm_mill_check(const bm_mill_def *m, bm_error *err) {
#define FAIL(...) return bm_error_set(err, BM_ERR_SETUP, __VA_ARGS__)
  const double sizes[] = {m->origin_m[0], m->origin_m[1], m->origin_m[2], m->axis[0],
                          m->axis[1], m->axis[2], m->chamber_diameter_m, m->chamber_length_m,
                          m->shaft_diameter_m, m->shaft_start_m, m->shaft_end_m,
                          m->pin_diameter_m, m->pin_reach_m};
  if (!finite_all(sizes, (int)(sizeof sizes / sizeof sizes[0])))
    FAIL("chamber: a size, the origin or the axis is not a finite number");
  if (!(bm_norm(m->axis) > 0.0)) FAIL("chamber.axis: must not be zero");
  const double Rc = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double R = 0.5 * m->shaft_diameter_m, a = 0.5 * m->pin_diameter_m;
  const double s0 = m->shaft_start_m, s1 = m->shaft_end_m;
  /* the case key table declares these ranges too (> 0, >= 0) for file readers */
  if (!(Rc > 0.0)) FAIL("chamber.diameter_mm: must be > 0 (got %g mm)", 2e3 * Rc);
  if (!(L > 0.0)) FAIL("chamber.length_mm: must be > 0 (got %g mm)", 1e3 * L);
  if (!(R > 0.0)) FAIL("agitator.shaft_diameter_mm: must be > 0 (got %g mm)", 2e3 * R);
  if (!(s0 >= 0.0)) FAIL("agitator.shaft_start_mm: must be >= 0 (got %g mm)", 1e3 * s0);
  /* Each message names the keys of the rule, with their values in mm, so
   * that a case reader can point at whichever of them the case gives. */
  if (!(R < Rc))
    FAIL("agitator.shaft_diameter_mm: %g mm must be below chamber.diameter_mm (%g mm)", 2e3 * R,
         2e3 * Rc);
  if (!(s0 < s1))
    FAIL("agitator.shaft_start_mm: %g mm must be below agitator.shaft_end_mm (%g mm)", 1e3 * s0,
         1e3 * s1);
  if (!(s1 <= L))
    FAIL("agitator.shaft_end_mm: %g mm must be at most chamber.length_mm (%g mm)", 1e3 * s1,
         1e3 * L);
  if (m->n_pin_rows < 0 || m->n_pin_rows > BM_MAX_PIN_ROWS)
    FAIL("agitator.pin_rows: %d rows: must be 0 .. %d", m->n_pin_rows, BM_MAX_PIN_ROWS);
  if (m->n_discs < 0 || m->n_discs > BM_MAX_DISCS)
    FAIL("agitator.discs: %d discs: must be 0 .. %d", m->n_discs, BM_MAX_DISCS);

  for (int i = 0; i < m->n_pin_rows; ++i) {
    const bm_pin_row_def *row = &m->pin_rows[i];
    if (row->count < 0 || row->count > MAX_PINS_PER_ROW)
      FAIL("agitator.pin_rows.%d.count: %d: must be 0 .. %d", i, row->count, MAX_PINS_PER_ROW);
    if (!isfinite(row->axial_m) || !isfinite(row->angle_deg))
      FAIL("agitator.pin_rows.%d: axial_mm and angle_deg must be finite", i);
  }
  if (bm_mill_pin_count(m) > 0) {
    if (!(a > 0.0 && a < R))
      FAIL("agitator.pin_diameter_mm: %g mm must be > 0 and below agitator.shaft_diameter_mm "
           "(%g mm) when there are pins", 2e3 * a, 2e3 * R);
    if (!(m->pin_reach_m > R))
      FAIL("agitator.pin_reach_mm: %g mm must be above agitator.shaft_diameter_mm / 2 (%g mm) "
           "when there are pins: the pins must reach beyond the shaft", 1e3 * m->pin_reach_m,
           1e3 * R);
    double corner = sqrt(m->pin_reach_m * m->pin_reach_m + a * a);
    if (!(corner < Rc))
      FAIL("agitator.pin_reach_mm: %g mm: the rims of the pin tips (%g mm from the axis, with "
           "agitator.pin_diameter_mm %g mm) must stay below chamber.diameter_mm / 2 (%g mm)",
           1e3 * m->pin_reach_m, 1e3 * corner, 2e3 * a, 1e3 * Rc);
  }
  for (int i = 0; i < m->n_pin_rows; ++i) {
    const bm_pin_row_def *row = &m->pin_rows[i];
    if (row->count == 0) continue;
    if (!(row->axial_m - a >= s0 && row->axial_m + a <= s1))
      FAIL("agitator.pin_rows.%d.axial_mm: %g mm: the pins must sit on the shaft, from "
           "agitator.shaft_start_mm to agitator.shaft_end_mm (%g .. %g mm), with their "
           "agitator.pin_diameter_mm (%g mm)", i, 1e3 * row->axial_m, 1e3 * s0, 1e3 * s1, 2e3 * a);
    /* two radial pins at angle delta meet only within a / sin(delta/2) of the
     * axis: inside the shaft when that is <= R */
    if (row->count >= 2 && !(a <= R * sin(BM_PI / row->count)))
      FAIL("agitator.pin_rows.%d.count: %d pins of agitator.pin_diameter_mm %g mm on "
           "agitator.shaft_diameter_mm %g mm touch each other outside the shaft; use fewer or "
           "thinner pins", i, row->count, 2e3 * a, 2e3 * R);
  }
  /* rows closer than a pin diameter: the same test pin by pin (conservative,
   * as if the pins were in one plane) */
  for (int i = 0; i < m->n_pin_rows; ++i)
    for (int i2 = i + 1; i2 < m->n_pin_rows; ++i2) {
      const bm_pin_row_def *r1 = &m->pin_rows[i], *r2 = &m->pin_rows[i2];
      if (r1->count == 0 || r2->count == 0 || !(fabs(r1->axial_m - r2->axial_m) < 2.0 * a))
        continue;
      for (int j = 0; j < r1->count; ++j)
        for (int j2 = 0; j2 < r2->count; ++j2) {
          double delta = angle_between(pin_angle(r1, j, 0.0), pin_angle(r2, j2, 0.0));
          if (!(a <= R * sin(0.5 * delta)))
            FAIL("agitator.pin_rows.%d: pin %d of row %d and pin %d of row %d may touch "
                 "outside the shaft (%g mm apart axially, %g deg in angle); move the rows "
                 "apart (axial_mm) or turn one (angle_deg)", i2, j, i, j2, i2,
                 1e3 * fabs(r1->axial_m - r2->axial_m), delta * 180.0 / BM_PI);
        }
    }
  for (int k = 0; k < m->n_discs; ++k) {
    const bm_disc_def *d = &m->discs[k];
    const double v[3] = {d->axial_m, d->diameter_m, d->thickness_m};
    if (!finite_all(v, 3)) FAIL("agitator.discs.%d: sizes must be finite", k);
    if (!(d->diameter_m > 2.0 * R && d->diameter_m < 2.0 * Rc))
      FAIL("agitator.discs.%d.diameter_mm: %g mm must lie between agitator.shaft_diameter_mm "
           "(%g mm) and chamber.diameter_mm (%g mm)", k, 1e3 * d->diameter_m, 2e3 * R, 2e3 * Rc);
    /* the case key table declares the same range for file readers */
    if (!(d->thickness_m > 0.0))
      FAIL("agitator.discs.%d.thickness_mm: must be > 0 (got %g mm)", k, 1e3 * d->thickness_m);
    double lo = d->axial_m - 0.5 * d->thickness_m, hi = d->axial_m + 0.5 * d->thickness_m;
    if (!(lo >= s0 && hi <= s1))
      FAIL("agitator.discs.%d.axial_mm: the disc, %g .. %g mm, must lie on the shaft, from "
           "agitator.shaft_start_mm to agitator.shaft_end_mm (%g .. %g mm)", k, 1e3 * lo, 1e3 * hi,
           1e3 * s0, 1e3 * s1);
    for (int k2 = 0; k2 < k; ++k2) {
      const bm_disc_def *e = &m->discs[k2];
      double lo2 = e->axial_m - 0.5 * e->thickness_m, hi2 = e->axial_m + 0.5 * e->thickness_m;
      if (lo < hi2 && lo2 < hi) FAIL("agitator.discs.%d: overlaps disc %d", k, k2);
    }
    for (int i = 0; i < m->n_pin_rows; ++i) {
      const bm_pin_row_def *row = &m->pin_rows[i];
      if (row->count > 0 && lo < row->axial_m + a && row->axial_m - a < hi)
        FAIL("agitator.discs.%d: overlaps the pins of agitator.pin_rows.%d", k, i);
    }
  }
  return BM_OK;
#undef FAIL
}

/* ----------------------------------------------------------------- volume */

double bm_mill_pin_core_volume(double a, double R) {
  /* w = a sin(t): 2 a^2 int_{-pi/2}^{pi/2} cos^2 t sqrt(R^2 - a^2 sin^2 t) dt,
   * a pi-periodic smooth integrand, where the plain trapezoid rule is
   * spectrally accurate (Simpson or Gauss would be worse here) */
  const double h = BM_PI / CORE_NODES;
  double sum = 0.0;
  for (int i = 0; i < CORE_NODES; ++i) {
    double t = -0.5 * BM_PI + i * h, s = sin(t), c = cos(t);
    double r2 = R * R - a * a * s * s;
    sum += c * c * sqrt(r2 > 0.0 ? r2 : 0.0);
  }
  return 2.0 * a * a * h * sum;
}

double bm_mill_agitator_speed(const bm_mill_def *m, double t) {
  const double full = m->enabled ? m->speed_rpm * 2.0 * BM_PI / 60.0 : 0.0;
  return m->ramp_s > 0.0 && t < m->ramp_s ? full * t / m->ramp_s : full;
}

double bm_mill_free_volume(const bm_mill_def *m) {
  if (bm_mill_check(m, NULL)) return NAN;
  const double Rc = 0.5 * m->chamber_diameter_m, R = 0.5 * m->shaft_diameter_m;
  const double a = 0.5 * m->pin_diameter_m;
  double v = BM_PI * Rc * Rc * m->chamber_length_m;
  v -= BM_PI * R * R * (m->shaft_end_m - m->shaft_start_m);
  const int n_pins = bm_mill_pin_count(m);
  if (n_pins > 0) v -= n_pins * (BM_PI * a * a * m->pin_reach_m - bm_mill_pin_core_volume(a, R));
  for (int k = 0; k < m->n_discs; ++k) {
    double Rd = 0.5 * m->discs[k].diameter_m;
    v -= BM_PI * (Rd * Rd - R * R) * m->discs[k].thickness_m;
  }
  return v;
}

/* ------------------------------------------------------------ point tests */

/* Inside the closed pin of row `row` at angle phi (local coordinates). */
static int in_pin(const bm_mill_def *m, double t_base, double u, double p, double q,
                  double phi) {
  const double a = 0.5 * m->pin_diameter_m;
  if (fabs(u) > a) return 0;
  double c = cos(phi), s = sin(phi);
  double t = p * c + q * s, w = q * c - p * s;
  return t >= t_base && t <= m->pin_reach_m && u * u + w * w <= a * a;
}

static int in_disc(const bm_disc_def *d, double z, double r2) {
  double Rd = 0.5 * d->diameter_m;
  return fabs(z - d->axial_m) <= 0.5 * d->thickness_m && r2 <= Rd * Rd;
}

static int in_shaft(const bm_mill_def *m, double z, double r2) {
  double R = 0.5 * m->shaft_diameter_m;
  return z >= m->shaft_start_m && z <= m->shaft_end_m && r2 <= R * R;
}

int bm_mill_point_in_part(const bm_mill_def *m, double angle_rad, int part, const double x[3]) {
  frame f;
  mill_frame(m, &f);
  double z, p, q;
  to_local(&f, x, &z, &p, &q);
  const double r2 = p * p + q * q, Rc = 0.5 * m->chamber_diameter_m;
  switch (part) {
    case BM_SURFACE_PART_WALL: return r2 >= Rc * Rc;
    case BM_SURFACE_PART_FRONT_LID: return z <= 0.0;
    case BM_SURFACE_PART_BACK_LID: return z >= m->chamber_length_m;
    case BM_SURFACE_PART_SHAFT: return in_shaft(m, z, r2);
    default: break;
  }
  int k = part - BM_SURFACE_PART_PIN0, i, j;
  if (k < 0) return 0;
  if (pin_locate(m, k, &i, &j) == 0)
    return in_pin(m, bm_mill_pin_base(m), z - m->pin_rows[i].axial_m, p, q,
                  pin_angle(&m->pin_rows[i], j, angle_rad));
  k -= bm_mill_pin_count(m);
  if (k < m->n_discs) return in_disc(&m->discs[k], z, r2);
  return 0;
}

int bm_mill_point_free(const bm_mill_def *m, double angle_rad, const double x[3]) {
  frame f;
  mill_frame(m, &f);
  double z, p, q;
  to_local(&f, x, &z, &p, &q);
  const double r2 = p * p + q * q, Rc = 0.5 * m->chamber_diameter_m;
  if (!(z > 0.0 && z < m->chamber_length_m && r2 < Rc * Rc)) return 0;
  if (in_shaft(m, z, r2)) return 0;
  for (int k = 0; k < m->n_discs; ++k)
    if (in_disc(&m->discs[k], z, r2)) return 0;
  /* outside the shaft a pin's part below t_base is never reached, so the
   * base need not be exact here; only rows within a pin radius matter */
  const double a = 0.5 * m->pin_diameter_m, tb = bm_mill_pin_base(m);
  for (int i = 0; i < m->n_pin_rows; ++i) {
    const bm_pin_row_def *row = &m->pin_rows[i];
    double u = z - row->axial_m;
    if (row->count <= 0 || fabs(u) > a) continue;
    for (int j = 0; j < row->count; ++j)
      if (in_pin(m, tb, u, p, q, pin_angle(row, j, angle_rad))) return 0;
  }
  return 1;
}

/* ---------------------------------------------------------------- surface */

/* A cylinder's own frame: point(h, r, t) = o + h u + r (cos t p + sin t q),
 * with p x q = u so that t runs right-handed about u. */
typedef struct part_frame {
  double o[3], u[3], p[3], q[3];
} part_frame;

typedef struct builder {
  bm_surface *s;
  int n; /* segments */
} builder;

static int32_t add_vertex(builder *b, const part_frame *f, double h, double r, double t) {
  double c = r * cos(t), s = r * sin(t);
  double *v = &b->s->vertices[3 * b->s->n_vertices];
  for (int k = 0; k < 3; ++k) v[k] = f->o[k] + h * f->u[k] + c * f->p[k] + s * f->q[k];
  return b->s->n_vertices++;
}

static int32_t add_ring(builder *b, const part_frame *f, double h, double r) {
  int32_t first = b->s->n_vertices;
  for (int i = 0; i < b->n; ++i) add_vertex(b, f, h, r, 2.0 * BM_PI * i / b->n);
  return first;
}

static void add_tri(builder *b, int32_t v0, int32_t v1, int32_t v2, int part) {
  int32_t *t = &b->s->triangles[3 * b->s->n_triangles];
  t[0] = v0;
  t[1] = v1;
  t[2] = v2;
  b->s->part[b->s->n_triangles++] = part;
}

/* Quads between ring r0 (at the lower h) and ring r1; outward: normals away
 * from the cylinder's axis, else towards it. (r0_i, r0_i+1, r1_i+1) turns
 * right-handed about the outward radial direction. */
static void add_side(builder *b, int32_t r0, int32_t r1, int outward, int part) {
  for (int i = 0; i < b->n; ++i) {
    int32_t i1 = (i + 1) % b->n;
    if (outward) {
      add_tri(b, r0 + i, r0 + i1, r1 + i1, part);
      add_tri(b, r0 + i, r1 + i1, r1 + i, part);
    } else {
      add_tri(b, r0 + i, r1 + i1, r0 + i1, part);
      add_tri(b, r0 + i, r1 + i, r1 + i1, part);
    }
  }
}

/* Fan from centre c to ring r; plus_u: normals along +u, else -u. */
static void add_fan(builder *b, int32_t c, int32_t r, int plus_u, int part) {
  for (int i = 0; i < b->n; ++i) {
    int32_t i1 = (i + 1) % b->n;
    if (plus_u)
      add_tri(b, c, r + i, r + i1, part);
    else
      add_tri(b, c, r + i1, r + i, part);
  }
}

/* A closed cylinder from h0 to h1 > h0 of radius r, normals outward. */
static void add_closed_cylinder(builder *b, const part_frame *f, double h0, double h1,
                                double r, int part) {
  int32_t r0 = add_ring(b, f, h0, r), r1 = add_ring(b, f, h1, r);
  int32_t c0 = add_vertex(b, f, h0, 0.0, 0.0), c1 = add_vertex(b, f, h1, 0.0, 0.0);
  add_side(b, r0, r1, 1, part);
  add_fan(b, c0, r0, 0, part);
  add_fan(b, c1, r1, 1, part);
}

void bm_surface_free(bm_surface *s) {
  if (!s) return;
  free(s->vertices);
  free(s->triangles);
  free(s->part);
  memset(s, 0, sizeof *s);
}

bm_error_code bm_mill_surface(const bm_mill_def *m, double angle_rad, int segments, int which,
                              bm_surface *out, bm_error *err) {
  if (!m || !out)
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_mill_surface: NULL mill or surface");
  memset(out, 0, sizeof *out);
  if (segments < MIN_SEGMENTS || segments > MAX_SEGMENTS)
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_mill_surface: segments = %d: must be %d .. %d",
                        segments, MIN_SEGMENTS, MAX_SEGMENTS);
  if (which <= 0 || (which & ~(BM_SURFACE_CHAMBER | BM_SURFACE_AGITATOR)))
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "bm_mill_surface: which = %d: must be BM_SURFACE_CHAMBER and/or "
                        "BM_SURFACE_AGITATOR", which);
  if (!isfinite(angle_rad))
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_mill_surface: the angle is not finite");
  if (bm_mill_check(m, err)) return err ? err->code : BM_ERR_SETUP; /* its code (BM_ERR_SETUP) */
  const double Rc = 0.5 * m->chamber_diameter_m, L = m->chamber_length_m;
  const double R = 0.5 * m->shaft_diameter_m, a = 0.5 * m->pin_diameter_m;
  const int n = segments, n_pins = bm_mill_pin_count(m);
  const int chamber = which & BM_SURFACE_CHAMBER, agitator = which & BM_SURFACE_AGITATOR;
  /* the shaft is closed at both ends, also where an end lies on a lid: a
   * closed solid (its inside known) is what a mesh wall of it needs */
  const int front_face = 1, back_face = 1;
  const double t_base = bm_mill_pin_base(m);
  if (agitator && n_pins > 0) {
    /* the base rim (radius sqrt(t_base^2 + a^2) from the axis) must clear
     * the flats of the faceted shaft, whose inner radius is R cos(pi/n) */
    double inner = R * cos(BM_PI / n);
    if (!(t_base * t_base + a * a < inner * inner))
      return bm_error_set(err, BM_ERR_SETUP,
                          "mill.pin_diameter_m = %g mm: too thick for a %g mm shaft drawn with "
                          "%d segments (use more segments)", 2e3 * a, 2e3 * R, n);
  }

  /* exact counts first: one allocation, no growth */
  int64_t nv = 0, nt = 0;
  if (chamber) {
    nv += 2 * (int64_t)n + 2;
    nt += 4 * (int64_t)n;
  }
  if (agitator) {
    nv += 2 * (int64_t)n + front_face + back_face;
    nt += (2 + front_face + back_face) * (int64_t)n;
    nv += (int64_t)(n_pins + m->n_discs) * (2 * (int64_t)n + 2);
    nt += (int64_t)(n_pins + m->n_discs) * 4 * (int64_t)n;
  }
  if (nv > INT32_MAX / 3 || nt > INT32_MAX / 3)
    return bm_error_set(err, BM_ERR_ARGUMENT,
                        "bm_mill_surface: %lld triangles with %d segments are too many",
                        (long long)nt, n);
  out->vertices = malloc(sizeof(double) * 3 * (size_t)nv);
  out->triangles = malloc(sizeof(int32_t) * 3 * (size_t)nt);
  out->part = malloc(sizeof(int32_t) * (size_t)nt);
  if (!out->vertices || !out->triangles || !out->part) {
    bm_surface_free(out);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory for a mill surface of %lld triangles",
                        (long long)nt);
  }
  builder b = {out, n};
  frame f;
  mill_frame(m, &f);
  part_frame cf; /* chamber: reference direction e1 */
  memcpy(cf.o, f.o, sizeof cf.o);
  memcpy(cf.u, f.ax, sizeof cf.u);
  memcpy(cf.p, f.e1, sizeof cf.p);
  memcpy(cf.q, f.e2, sizeof cf.q);

  if (chamber) {
    int32_t r0 = add_ring(&b, &cf, 0.0, Rc), r1 = add_ring(&b, &cf, L, Rc);
    int32_t c0 = add_vertex(&b, &cf, 0.0, 0.0, 0.0), c1 = add_vertex(&b, &cf, L, 0.0, 0.0);
    add_side(&b, r0, r1, 0, BM_SURFACE_PART_WALL);  /* normals towards the axis */
    add_fan(&b, c0, r0, 1, BM_SURFACE_PART_FRONT_LID); /* +axis, into the chamber */
    add_fan(&b, c1, r1, 0, BM_SURFACE_PART_BACK_LID);  /* -axis */
  }
  if (agitator) {
    /* shaft and discs turn with the agitator, so the whole faceted agitator
     * at angle phi is the one at 0 turned rigidly */
    part_frame af = cf;
    double c = cos(angle_rad), s = sin(angle_rad);
    for (int k = 0; k < 3; ++k) {
      af.p[k] = c * f.e1[k] + s * f.e2[k];
      af.q[k] = c * f.e2[k] - s * f.e1[k];
    }
    int32_t r0 = add_ring(&b, &af, m->shaft_start_m, R), r1 = add_ring(&b, &af, m->shaft_end_m, R);
    add_side(&b, r0, r1, 1, BM_SURFACE_PART_SHAFT);
    if (front_face) add_fan(&b, add_vertex(&b, &af, m->shaft_start_m, 0.0, 0.0), r0, 0, BM_SURFACE_PART_SHAFT);
    if (back_face) add_fan(&b, add_vertex(&b, &af, m->shaft_end_m, 0.0, 0.0), r1, 1, BM_SURFACE_PART_SHAFT);
    for (int k = 0; k < n_pins; ++k) {
      part_frame pf;
      bm_mill_pin_axis(m, angle_rad, k, pf.o, pf.u);
      memcpy(pf.p, f.ax, sizeof pf.p);
      bm_cross(pf.u, f.ax, pf.q); /* ax x (u x ax) = u: right-handed about the pin */
      add_closed_cylinder(&b, &pf, t_base, m->pin_reach_m, a, BM_SURFACE_PART_PIN0 + k);
    }
    for (int k = 0; k < m->n_discs; ++k) {
      const bm_disc_def *d = &m->discs[k];
      add_closed_cylinder(&b, &af, d->axial_m - 0.5 * d->thickness_m,
                          d->axial_m + 0.5 * d->thickness_m, 0.5 * d->diameter_m,
                          BM_SURFACE_PART_PIN0 + n_pins + k);
    }
  }
  return BM_OK;
}

/* ---------------------------------------------------------------- writers */

bm_error_code bm_surface_write_stl(const bm_surface *s, const char *path, const char *solid_name,
                                   bm_error *err) {
  char name[256];
  snprintf(name, sizeof name, "%s", solid_name && solid_name[0] ? solid_name : "beadmill");
  for (char *c = name; *c; ++c)
    if ((unsigned char)*c <= ' ' || (unsigned char)*c >= 127) *c = '_';
  bm_whole_file wf;
  FILE *fp = bm_whole_open(&wf, path, "w", err);
  if (!fp) return BM_ERR_IO;
  int bad = fprintf(fp, "solid %s\n", name) < 0;
  for (int t = 0; t < s->n_triangles && !bad; ++t) {
    const double *v[3];
    for (int k = 0; k < 3; ++k) v[k] = &s->vertices[3 * s->triangles[3 * t + k]];
    double e1[3], e2[3], nrm[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = v[1][k] - v[0][k];
      e2[k] = v[2][k] - v[0][k];
    }
    bm_cross(e1, e2, nrm);
    double len = bm_norm(nrm);
    if (len > 0.0)
      for (int k = 0; k < 3; ++k) nrm[k] /= len;
    bad |= fprintf(fp, "facet normal %.17g %.17g %.17g\n  outer loop\n", nrm[0], nrm[1],
                   nrm[2]) < 0;
    for (int k = 0; k < 3; ++k)
      bad |= fprintf(fp, "    vertex %.17g %.17g %.17g\n", v[k][0], v[k][1], v[k][2]) < 0;
    bad |= fprintf(fp, "  endloop\nendfacet\n") < 0;
  }
  bad |= fprintf(fp, "endsolid %s\n", name) < 0;
  return bm_whole_close(&wf, bad, err) ? BM_ERR_IO : BM_OK;
}

/* Int32 values, ten to a line. */
static int write_ints(FILE *fp, const int32_t *v, int n) {
  int bad = 0;
  for (int i = 0; i < n && !bad; ++i)
    bad = fprintf(fp, "%s%d", i % 10 == 0 ? "\n          " : " ", (int)v[i]) < 0;
  return bad | (fprintf(fp, "\n        ") < 0);
}

bm_error_code bm_surface_write_vtp(const bm_surface *s, const char *path, bm_error *err) {
  bm_whole_file wf;
  FILE *fp = bm_whole_open(&wf, path, "w", err);
  if (!fp) return BM_ERR_IO;
  int bad = fprintf(fp,
                    "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "  <PolyData>\n"
                    "    <Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                    "NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n"
                    "      <Points>\n"
                    "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
                    "format=\"ascii\">",
                    s->n_vertices, s->n_triangles) < 0;
  for (int i = 0; i < s->n_vertices && !bad; ++i)
    bad = fprintf(fp, "\n          %.17g %.17g %.17g", s->vertices[3 * i],
                  s->vertices[3 * i + 1], s->vertices[3 * i + 2]) < 0;
  bad |= fprintf(fp, "\n        </DataArray>\n      </Points>\n      <Polys>\n"
                     "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">") < 0;
  if (!bad) bad = write_ints(fp, s->triangles, 3 * s->n_triangles);
  bad |= fprintf(fp, "</DataArray>\n"
                     "        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">") < 0;
  for (int i = 0; i < s->n_triangles && !bad; ++i)
    bad = fprintf(fp, "%s%d", i % 10 == 0 ? "\n          " : " ", 3 * (i + 1)) < 0;
  bad |= fprintf(fp, "\n        </DataArray>\n      </Polys>\n"
                     "      <CellData Scalars=\"part\">\n"
                     "        <DataArray type=\"Int32\" Name=\"part\" format=\"ascii\">") < 0;
  if (!bad) bad = write_ints(fp, s->part, s->n_triangles);
  bad |= fprintf(fp, "</DataArray>\n      </CellData>\n    </Piece>\n  </PolyData>\n"
                     "</VTKFile>\n") < 0;
  return bm_whole_close(&wf, bad, err) ? BM_ERR_IO : BM_OK;
}
