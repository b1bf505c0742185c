/* Internal: analytic walls. Each wall part is a primitive with a signed
 * distance (positive on the beads' side) and an outward normal; contact with a
 * bead uses the same kernel as bead-bead contact with R* = r, m* = m. */
#ifndef BM_WALLS_H
#define BM_WALLS_H

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/statistics.h"
#include "core/vec.h"
#include "engine/contact.h"
#include "engine/neighbor.h"
#include "mill/mesh_wall.h"
#include "stats/wear.h"

#define BM_MAX_WALLS 1024

typedef enum bm_wall_kind {
  BM_WALL_PLANE = 0,       /* beads on the side the normal points to */
  BM_WALL_CYLINDER_INSIDE, /* beads inside radius about the axis (the chamber wall) */
  BM_WALL_SOLID_CYLINDER,  /* beads outside a closed cylinder (shaft, pin, disc) */
  BM_WALL_MESH             /* one surface of a mesh (src/mill/mesh_wall.h) */
} bm_wall_kind;

/* Which part of the mill a wall is; every contact and event knows it. */
typedef enum bm_wall_part {
  BM_PART_PLANE = 0, /* a plane of the scene */
  BM_PART_CHAMBER,
  BM_PART_FRONT_LID,
  BM_PART_BACK_LID,
  BM_PART_SHAFT,
  BM_PART_PIN,
  BM_PART_DISC,
  BM_PART_MESH
} bm_wall_part;

typedef struct bm_wall {
  bm_wall_kind kind;
  bm_wall_part part;
  int index;        /* pin k or disc k within its part */
  char name[BM_NAME_MAX];
  int material;
  int event_kind;   /* bm_event_kind of its contacts */
  int rotating;     /* part of the agitator: surface velocity omega x r */
  int swept;        /* rotating and not axisymmetric (a pin): the surface moves */
  double point[3];  /* plane: a point on it; cylinders: a point on the axis, m */
  double normal[3]; /* plane: unit normal towards the beads; cylinders: unit axis */
  double radius;    /* cylinders, m */
  double t0, t1;    /* solid cylinder: extent along the axis from point, m */
  /* pins: the rotating frame; the axis is cos(phi + angle) e1 + sin(phi + angle) e2 */
  double phi;       /* rad */
  /* mesh surfaces (a mesh's surfaces are consecutive walls from its
   * surface 0): the mesh, the surface; a turning one also the mill's frame (point: origin,
   * normal: axis, e1, e2) and the ring its surface sweeps (radius from the
   * axis rho_lo..rho_hi, axial t_lo..t_hi from the origin), m */
  const bm_mesh_wall *mesh;
  int mesh_index;   /* k of walls.meshes */
  int surface;
  double e1[3], e2[3];
  double rho_lo, rho_hi, t_lo, t_hi;
} bm_wall;

/* The mill's frame: the axis origin and unit vectors (axis, e1, e2). */
typedef struct bm_frame {
  double origin[3], axis[3], e1[3], e2[3];
} bm_frame;

/* Signed distance from x to a closed cylinder (axis point c, unit axis u,
 * radius r, extent t0..t1 along u): positive outside; nrm is the unit normal
 * from the nearest surface point towards x (edges and faces included). */
static inline double bm_solid_cylinder_distance(const double c[3], const double u[3], double r,
                                                double t0, double t1, const double x[3],
                                                double nrm[3]) {
  const double d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
  const double t = bm_dot(d, u);
  double rv[3] = {d[0] - t * u[0], d[1] - t * u[1], d[2] - t * u[2]};
  const double rho = bm_norm(rv);
  if (rho > 0.0) {
    for (int k = 0; k < 3; ++k) rv[k] /= rho;
  } else { /* on the axis: any perpendicular will do */
    const double a[3] = {fabs(u[0]) < 0.9 ? 1.0 : 0.0, fabs(u[0]) < 0.9 ? 0.0 : 1.0, 0.0};
    const double ta = bm_dot(a, u);
    for (int k = 0; k < 3; ++k) rv[k] = a[k] - ta * u[k];
    const double l = bm_norm(rv);
    for (int k = 0; k < 3; ++k) rv[k] /= l;
  }
  const double dr = rho - r;
  double dt, sign;
  if (t < t0) { dt = t0 - t; sign = -1.0; }
  else if (t > t1) { dt = t - t1; sign = 1.0; }
  else { dt = 0.0; sign = 0.0; }
  if (dt == 0.0) {
    if (dr >= 0.0) { /* beside the side wall */
      for (int k = 0; k < 3; ++k) nrm[k] = rv[k];
      return dr;
    }
    /* inside: the nearest of side wall and end faces */
    const double to0 = t - t0, to1 = t1 - t;
    if (-dr <= to0 && -dr <= to1) {
      for (int k = 0; k < 3; ++k) nrm[k] = rv[k];
      return dr;
    }
    const double s = to0 < to1 ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) nrm[k] = s * u[k];
    return -(to0 < to1 ? to0 : to1);
  }
  if (dr <= 0.0) { /* in front of an end face */
    for (int k = 0; k < 3; ++k) nrm[k] = sign * u[k];
    return dt;
  }
  const double dist = sqrt(dr * dr + dt * dt); /* off the rim */
  for (int k = 0; k < 3; ++k) nrm[k] = (dr * rv[k] + sign * dt * u[k]) / dist;
  return dist;
}

/* The current axis of a swept wall (a pin) at agitator angle. */
static inline void bm_wall_pin_axis(const bm_wall *w, const bm_frame *f, double angle,
                                    double u[3]) {
  const double c = cos(w->phi + angle), s = sin(w->phi + angle);
  for (int k = 0; k < 3; ++k) u[k] = c * f->e1[k] + s * f->e2[k];
}

/* A mesh surface's distance (bm_wall_distance_at): through its mesh's
 * contact query, so the distance is INFINITY where another surface or
 * triangle holds the contact (src/mill/mesh_wall.h). */
double bm_wall_mesh_distance(const bm_wall *w, const double state[3], const double x[3], double nrm[3]);

/* A point of the mesh's frame for world point x: turned back by the
 * agitator's angle (state: cos, sin of it) for a turning mesh. */
void bm_wall_mesh_to_part(const bm_wall *w, const double state[3], const double x[3], double out[3]);

/* Signed distance from x to the wall surface, m, and the unit normal pointing
 * from the surface towards x (into the bead space). state: the wall's
 * motion now, from bm_wall_state: the current axis of a swept wall (a pin),
 * cos and sin of the agitator's angle for a turning mesh (ignored
 * otherwise). */
static inline double bm_wall_distance_at(const bm_wall *w, const double u_pin[3],
                                         const double x[3], double nrm[3]) {
  switch (w->kind) {
    case BM_WALL_MESH:
      return bm_wall_mesh_distance(w, u_pin, x, nrm);
    case BM_WALL_PLANE: {
      const double d[3] = {x[0] - w->point[0], x[1] - w->point[1], x[2] - w->point[2]};
      for (int k = 0; k < 3; ++k) nrm[k] = w->normal[k];
      return bm_dot(d, w->normal);
    }
    case BM_WALL_CYLINDER_INSIDE: {
      const double d[3] = {x[0] - w->point[0], x[1] - w->point[1], x[2] - w->point[2]};
      const double t = bm_dot(d, w->normal);
      double rv[3] = {d[0] - t * w->normal[0], d[1] - t * w->normal[1], d[2] - t * w->normal[2]};
      const double rho = bm_norm(rv);
      if (rho > 0.0)
        for (int k = 0; k < 3; ++k) nrm[k] = -rv[k] / rho;
      else
        nrm[0] = nrm[1] = nrm[2] = 0.0;
      return w->radius - rho;
    }
    case BM_WALL_SOLID_CYLINDER:
    default:
      return bm_solid_cylinder_distance(w->point, w->swept ? u_pin : w->normal, w->radius, w->t0,
                                        w->t1, x, nrm);
  }
}

/* The wall's motion state at agitator angle (see bm_wall_distance_at). */
void bm_wall_state(const bm_wall *w, const bm_frame *f, double angle, double state[3]);

/* The same at agitator angle 0 (set-up: the fill). */
static inline double bm_wall_distance(const bm_wall *w, const double x[3], double nrm[3]) {
  double state[3] = {w->normal[0], w->normal[1], w->normal[2]};
  if (w->kind == BM_WALL_MESH) state[0] = 1.0, state[1] = state[2] = 0.0;
  return bm_wall_distance_at(w, state, x, nrm);
}

/* Whether x (m) is clear of wall w by clear at agitator angle 0: farther
 * than clear from its surface and, for a mesh, on the beads' side of its
 * closed pieces (outside their solids, or inside a vessel). For the fill. */
int bm_wall_point_clear(const bm_wall *w, const double x[3], double clear);

/* The surfaces of mesh md (file read and placed, index k in
 * walls.meshes) as walls appended to walls (n in, n out), its mesh built into
 * mw for queries within reach (m). frame: the mill's (NULL without a mill;
 * a turning mesh needs it). BM_OK or an error naming the key and the file. */
/* The checks of bm_walls_add_mesh that need no beads (the file read and
 * placed, closed where side inside needs it, where the chamber is): for
 * bm_sim_def_check. */
bm_error_code bm_walls_check_mesh(const bm_mesh_def *md, int k, const bm_mill_def *mill, bm_error *err);

bm_error_code bm_walls_add_mesh(const bm_mesh_def *md, int k, int material, double reach,
                                const bm_frame *frame, const bm_mill_def *mill, bm_mesh_wall *mw,
                                bm_wall *walls, int *n, bm_error *err);

/* Whether bead centre x may touch wall w before the next rebuild: its
 * distance is below reach (the bead's radius and the skin); for a swept wall
 * (a pin) at its position now (state, bm_wall_state), below reach + sweep,
 * the most its surface may move before the next rebuild of the list. */
int bm_wall_candidate(const bm_wall *w, const bm_frame *f, const double state[3], const double x[3],
                      double reach, double sweep);

/* How far from the mill's axis a swept wall's farthest point lies, m (0 for
 * other walls): turned by an angle a, no point of it moves farther than this
 * times a. */
double bm_wall_sweep_radius(const bm_wall *w, const bm_frame *f);

/* The walls of a mill: chamber wall, front and back lid, shaft, pins, discs,
 * appended to walls (n in, n out). Returns BM_OK or an error naming the key. */
bm_error_code bm_walls_add_mill(const bm_mill_def *m, int chamber_material, int agitator_material,
                                bm_wall *walls, int *n, bm_frame *frame, bm_error *err);

/* Candidate walls of each bead (bm_wall_candidate with reach r + skin, the
 * swept walls at state, each wall's bm_wall_state now, and sweep). keep: NULL,
 * or a list of the same beads whose candidates of the walls that are not
 * analytic swept walls (static walls, meshes) are kept as they are, only
 * the swept walls' found anew (they move; the beads' part of the skin is
 * the same list's). Contact state carried from old. 0 or -1 (no memory). */
int bm_walls_build_candidates(const bm_wall *walls, int n_walls, const bm_frame *frame,
                              const double (*state)[3], const bm_beads *b, double skin,
                              double sweep, const bm_pairlist *keep, const bm_contact_set *old,
                              bm_pairlist *out, int track, int threads);

/* The mesh queries' memos (bm_mesh_memo) of a candidate list: one per run
 * of a bead's pairs with one mesh (a mesh's surfaces are consecutive walls),
 * in pair order, so that the force pass reads them in order, as it reads the
 * pairs, and not scattered over the beads. */
typedef struct bm_mesh_memos {
  int32_t *slot;           /* per pair: its run's memo, -1 for a pair with an analytic wall */
  bm_mesh_memo *memo;      /* per run */
  int32_t slot_cap, memo_cap;
} bm_mesh_memos;

/* Lays out m for the candidates l (just built), every memo empty. 0 or -1 (no memory). */
int bm_walls_memo_layout(const bm_wall *walls, const bm_pairlist *l, bm_mesh_memos *m);
void bm_mesh_memos_free(bm_mesh_memos *m);

/* Beads per block of the wall loop's fixed-order sums. */
#define BM_WALL_BLOCK 256

/* One block's share of the agitator's torque and of the chamber's force. */
typedef struct bm_wall_sums {
  double torque;   /* N m about the mill axis, given to the beads */
  double force[3]; /* N, of the beads on the chamber wall and lids */
} bm_wall_sums;

/* What the wall pass needs besides a contact pass's inputs: the walls and
 * their motion, and where its own results go. */
typedef struct bm_wall_pass {
  const bm_wall *walls;     /* indexed by the candidates' partner index */
  const double *axis;       /* 3 per wall: its current axis (a pin's turns) */
  const bm_frame *frame;    /* the mill's axis frame */
  double omega;             /* rad/s, the agitator's speed now */
  bm_wall_sums *blocks;     /* scratch, one per BM_WALL_BLOCK beads */
  double *agitator_torque;  /* out: N m, given to the beads about the axis */
  double *chamber_force;    /* out [3]: N, of the beads on the chamber wall and lids */
  bm_mesh_memos *mesh_memos; /* of pass->pairs (bm_walls_memo_layout); NULL: none kept */
  bm_wear *wear;            /* the agitator's wear sums; NULL: not counted this step */
  /* The first bead (lowest index) found outside a wall, unless one is set
   * already (*escaped_bead >= 0), and that wall. */
  int *escaped_bead, *escaped_wall;
} bm_wall_pass;

/* Bead-wall forces of one step over pass->pairs (the wall candidates), added
 * to f and t; every kind of wall goes through the same contact life
 * (src/engine/contact_life.h). */
void bm_walls_forces(const bm_contact_pass *pass, const bm_wall_pass *walls);

/* The bead space's volume, m3: the chamber (analytic, or the closed pieces
 * of meshes with the beads inside) less the analytic agitator and the
 * closed pieces of the other meshes (an open piece's volume is not known), their
 * overlaps counted once (*overlap,
 * sampled on a lattice of BM_MESH_OVERLAP_LATTICE^3 cells over each pair's
 * common box); solids are taken to lie inside the chamber and meshes not to
 * overlap the analytic parts. NaN when nothing bounds the beads. */
#define BM_MESH_OVERLAP_LATTICE 64
double bm_walls_free_volume(const bm_mill_def *m, const bm_mesh_wall *meshes, int n_meshes, double *overlap);

/* The collision-event kind that a wall part's contacts count as. */
bm_event_kind bm_wall_part_event_kind(bm_wall_part part);

#endif
