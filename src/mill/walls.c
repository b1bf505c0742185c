/* Bead-wall candidates and forces. */
#include "mill/walls.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/geometry.h"
#include "core/error.h"
#include "core/threads.h"
#include "engine/contact_life.h"
#include "mill/stl.h"

/* ---- mesh surfaces ---- */

void bm_wall_mesh_to_part(const bm_wall *w, const double st[3], const double x[3], double out[3]) {
  if (!w->rotating) {
    for (int k = 0; k < 3; ++k) out[k] = x[k];
    return;
  }
  const double d[3] = {x[0] - w->point[0], x[1] - w->point[1], x[2] - w->point[2]};
  const double t = bm_dot(d, w->normal), p = bm_dot(d, w->e1), q = bm_dot(d, w->e2);
  const double p2 = st[0] * p + st[1] * q, q2 = -st[1] * p + st[0] * q; /* turned back */
  for (int k = 0; k < 3; ++k) out[k] = w->point[k] + t * w->normal[k] + p2 * w->e1[k] + q2 * w->e2[k];
}

/* A vector of the mesh's frame in the world's. */
static void part_to_world(const bm_wall *w, const double st[3], const double v[3], double out[3]) {
  if (!w->rotating) {
    for (int k = 0; k < 3; ++k) out[k] = v[k];
    return;
  }
  const double t = bm_dot(v, w->normal), p = bm_dot(v, w->e1), q = bm_dot(v, w->e2);
  const double p2 = st[0] * p - st[1] * q, q2 = st[1] * p + st[0] * q;
  for (int k = 0; k < 3; ++k) out[k] = t * w->normal[k] + p2 * w->e1[k] + q2 * w->e2[k];
}

/* The distance and world normal (into the bead space) of contact c of a
 * bead at xl (part frame) of radius r: INFINITY when it touches but is a
 * duplicate another surface holds. */
static double mesh_contact_result(const bm_wall *w, const double st[3], const double xl[3],
                                  const bm_mesh_contact *c, double r, double nrm[3]) {
  const double d = fabs(c->dist);
  double v[3];
  if (d > 0.0) {
    const double s = (c->dist < 0.0 ? -1.0 : 1.0) / d;
    for (int k = 0; k < 3; ++k) v[k] = (xl[k] - c->q[k]) * s;
  } else {
    for (int k = 0; k < 3; ++k) v[k] = w->mesh->normal[c->tri][k];
  }
  part_to_world(w, st, v, nrm);
  return !c->touching && d < r ? INFINITY : c->dist;
}

double bm_wall_mesh_distance(const bm_wall *w, const double st[3], const double x[3], double nrm[3]) {
  double xl[3];
  bm_wall_mesh_to_part(w, st, x, xl);
  bm_mesh_contact c[BM_MESH_MAX_CONTACTS];
  const int n = bm_mesh_wall_contacts(w->mesh, xl, INFINITY, c, BM_MESH_MAX_CONTACTS);
  for (int e = 0; e < n; ++e)
    if (c[e].surface == w->surface) return mesh_contact_result(w, st, xl, &c[e], INFINITY, nrm);
  nrm[0] = nrm[1] = nrm[2] = 0.0;
  return INFINITY;
}

void bm_wall_state(const bm_wall *w, const bm_frame *f, double angle, double st[3]) {
  if (w->kind == BM_WALL_MESH) {
    st[0] = w->rotating ? cos(angle) : 1.0;
    st[1] = w->rotating ? sin(angle) : 0.0;
    st[2] = 0.0;
  } else if (w->swept) {
    bm_wall_pin_axis(w, f, angle, st);
  } else {
    for (int k = 0; k < 3; ++k) st[k] = w->normal[k];
  }
}

int bm_wall_point_clear(const bm_wall *w, const double x[3], double clear) {
  if (w->kind != BM_WALL_MESH) {
    double nrm[3];
    return bm_wall_distance(w, x, nrm) >= clear;
  }
  if (w->surface != 0) return 1; /* the whole mesh is checked at its first surface */
  const bm_mesh_wall *m = w->mesh;
  if (bm_mesh_wall_distance(m, x) < clear) return 0;
  return bm_mesh_wall_inside(m, x) == m->beads_inside;
}

/* The surfaces of a mesh (its first wall w0) that bead x (reach r + skin)
 * may touch before the next rebuild, appended to out as wall indices. */
static int32_t mesh_candidates(const bm_wall *w0, int32_t first, const bm_frame *f, const double x[3],
                               double reach, int32_t *out) {
  const int ns = w0->mesh->n_surface;
  int32_t got = 0;
  if (w0->rotating) { /* the rings they sweep */
    const double d[3] = {x[0] - f->origin[0], x[1] - f->origin[1], x[2] - f->origin[2]};
    const double t = bm_dot(d, f->axis);
    const double rv[3] = {d[0] - t * f->axis[0], d[1] - t * f->axis[1], d[2] - t * f->axis[2]};
    const double rho = bm_norm(rv);
    for (int s = 0; s < ns; ++s) {
      const bm_wall *w = w0 + s;
      if (t > w->t_lo - reach && t < w->t_hi + reach && rho > w->rho_lo - reach && rho < w->rho_hi + reach)
        out[got++] = first + s;
    }
    return got;
  }
  uint8_t near[BM_MAX_WALLS];
  memset(near, 0, (size_t)ns);
  if (bm_mesh_wall_near(w0->mesh, x, reach, near) == 0) return 0;
  for (int s = 0; s < ns; ++s)
    if (near[s]) out[got++] = first + s;
  return got;
}

static void rotate_deg(double v[3], const double deg[3]) {
  for (int a = 0; a < 3; ++a) { /* about x, then y, then z */
    if (deg[a] == 0.0) continue;
    const double c = cos(deg[a] * BM_PI / 180.0), s = sin(deg[a] * BM_PI / 180.0);
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    const double vi = v[i], vj = v[j];
    v[i] = c * vi - s * vj;
    v[j] = s * vi + c * vj;
  }
}

/* The STL of md read and placed into mesh; errors name the key and file. */
static bm_error_code read_placed(const bm_mesh_def *md, int k, const bm_mill_def *mill, bm_mesh *mesh,
                                 bm_error *err) {
  if (md->turning && !(mill && mill->enabled))
    return bm_error_set(err, BM_ERR_CASE, "walls.meshes.%d.turning: a turning mesh needs the mill "
                        "(a chamber section) to turn about", k);
  if (bm_mesh_read_stl(md->file, md->unit == BM_MESH_M ? 1.0 : 1e-3, mesh, err)) {
    char msg[BM_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    return bm_error_set(err, err->code, "walls.meshes.%d.file: %s", k, msg);
  }
  for (int t = 0; t < mesh->n_tri; ++t)
    for (int c = 0; c < 3; ++c) {
      rotate_deg(mesh->v[t][c], md->rotation_deg);
      for (int a = 0; a < 3; ++a) mesh->v[t][c][a] += md->offset_m[a];
    }
  return BM_OK;
}

/* What a placed mesh (box lo..hi, every piece closed or not) must be for its
 * case: closed for side inside, and where the chamber is (a mesh that misses
 * it most likely has the wrong unit). */
static bm_error_code check_placed(const bm_mesh_def *md, int k, const double lo_m[3], const double hi_m[3],
                                  int all_closed, const bm_mill_def *mill, double reach, bm_error *err) {
  if (md->inside && !all_closed)
    return bm_error_set(err, BM_ERR_CASE, "walls.meshes.%d.side: inside needs a closed mesh, and %s "
                        "is not (beadmill check names its open edges)", k, md->file);
  if (!(mill && mill->enabled)) return BM_OK;
  double axis[3], e1[3], e2[3], lo[3], hi[3], size = 0.0;
  bm_mill_frame(mill, axis, e1, e2);
  const double rc_m = 0.5 * mill->chamber_diameter_m;
  for (int a = 0; a < 3; ++a) {
    const double p0 = mill->origin_m[a], p1 = mill->origin_m[a] + mill->chamber_length_m * axis[a];
    const double side = rc_m * sqrt(fmax(0.0, 1.0 - axis[a] * axis[a]));
    lo[a] = fmin(p0, p1) - side, hi[a] = fmax(p0, p1) + side;
    if (hi_m[a] - lo_m[a] > size) size = hi_m[a] - lo_m[a];
  }
  int misses = 0;
  for (int a = 0; a < 3; ++a) misses |= hi_m[a] < lo[a] - reach || lo_m[a] > hi[a] + reach;
  const double mill_size = mill->chamber_length_m + mill->chamber_diameter_m;
  if (misses || size > 20.0 * mill_size || size < 2e-3 * mill_size)
    return bm_error_set(err, BM_ERR_CASE, "walls.meshes.%d.unit: %s spans (%.4g, %.4g, %.4g) to (%.4g, %.4g, "
                        "%.4g) m read in %s, %s the chamber: is the unit right?", k, md->file, lo_m[0],
                        lo_m[1], lo_m[2], hi_m[0], hi_m[1], hi_m[2], md->unit == BM_MESH_M ? "m" : "mm",
                        misses ? "which misses" : size > mill_size ? "far larger than" : "far smaller than");
  return BM_OK;
}

bm_error_code bm_walls_check_mesh(const bm_mesh_def *md, int k, const bm_mill_def *mill, bm_error *err) {
  bm_mesh mesh;
  bm_error_code rc = read_placed(md, k, mill, &mesh, err);
  if (rc) return rc;
  bm_mesh_topology topo;
  rc = bm_mesh_topology_check(&mesh, &topo, err);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = mesh.v[0][0][a];
  for (int t = 0; t < mesh.n_tri; ++t)
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) lo[a] = fmin(lo[a], mesh.v[t][c][a]), hi[a] = fmax(hi[a], mesh.v[t][c][a]);
  bm_mesh_free(&mesh);
  return rc ? rc : check_placed(md, k, lo, hi, topo.closed, mill, 0.0, err);
}

bm_error_code bm_walls_add_mesh(const bm_mesh_def *md, int k, int material, double reach,
                                const bm_frame *frame, const bm_mill_def *mill, bm_mesh_wall *mw,
                                bm_wall *walls, int *n, bm_error *err) {
  bm_mesh mesh;
  bm_error_code rc = read_placed(md, k, mill, &mesh, err);
  if (rc) return rc;
  const bm_mesh_wall_opts opts = {.beads_inside = md->inside, .feature_angle = md->feature_angle_deg * BM_PI / 180.0,
                                  .reach = reach};
  rc = bm_mesh_wall_build(&mesh, &opts, mw, err);
  bm_mesh_free(&mesh);
  if (rc) {
    char msg[BM_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    return bm_error_set(err, rc, "walls.meshes.%d.file: %s: %s", k, md->file, msg);
  }
  int closed = 0;
  for (int p = 0; p < mw->n_piece; ++p) closed += mw->piece_closed[p];
  rc = check_placed(md, k, mw->lo, mw->hi, closed == mw->n_piece, mill, reach, err);
  if (rc) {
    bm_mesh_wall_free(mw);
    return rc;
  }
  if (*n + mw->n_surface > BM_MAX_WALLS) {
    rc = bm_error_set(err, BM_ERR_CASE, "walls.meshes.%d: %s has %d surfaces, and a case may have %d "
                      "walls in all: raise walls.meshes.%d.feature_angle_deg", k, md->file, mw->n_surface,
                      BM_MAX_WALLS, k);
    bm_mesh_wall_free(mw);
    return rc;
  }
  const int first = *n;
  for (int s = 0; s < mw->n_surface; ++s) {
    bm_wall *w = &walls[(*n)++];
    *w = (bm_wall){.kind = BM_WALL_MESH, .part = BM_PART_MESH, .index = s, .material = material,
                   .mesh = mw, .mesh_index = k, .surface = s,
                   .rotating = md->turning, .swept = md->turning};
    snprintf(w->name, BM_NAME_MAX, "%s", md->name);
    static const bm_event_kind kinds[] = {BM_EVENT_CHAMBER, BM_EVENT_CHAMBER, BM_EVENT_LID, BM_EVENT_SHAFT,
                                          BM_EVENT_PIN, BM_EVENT_DISC, BM_EVENT_PLANE};
    w->event_kind = md->part == BM_MESH_PART_AUTO && md->turning ? BM_EVENT_DISC : kinds[md->part];
    if (frame) {
      for (int a = 0; a < 3; ++a) {
        w->point[a] = frame->origin[a];
        w->normal[a] = frame->axis[a];
        w->e1[a] = frame->e1[a];
        w->e2[a] = frame->e2[a];
      }
    }
    w->rho_lo = w->t_lo = INFINITY;
    w->rho_hi = w->t_hi = -INFINITY;
  }
  if (frame) /* the rings the surfaces sweep, about the mill's axis */
    for (int t = 0; t < mw->n_tri; ++t) {
      bm_wall *w = &walls[first + mw->surface[t]];
      double longest = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double *p = mw->v[t][c], *q = mw->v[t][(c + 1) % 3];
        const double e[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        if (bm_norm(e) > longest) longest = bm_norm(e);
      }
      for (int c = 0; c < 3; ++c) {
        const double *p = mw->v[t][c];
        const double d[3] = {p[0] - frame->origin[0], p[1] - frame->origin[1], p[2] - frame->origin[2]};
        const double ta = bm_dot(d, frame->axis);
        const double rv[3] = {d[0] - ta * frame->axis[0], d[1] - ta * frame->axis[1], d[2] - ta * frame->axis[2]};
        const double rho = bm_norm(rv);
        w->t_lo = fmin(w->t_lo, ta), w->t_hi = fmax(w->t_hi, ta);
        w->rho_hi = fmax(w->rho_hi, rho);
        w->rho_lo = fmin(w->rho_lo, fmax(0.0, rho - longest)); /* no point of it is nearer the axis */
      }
    }
  return BM_OK;
}

/* A bead's place in the frame: along the axis, and its distance from it. */
static inline void frame_place(const bm_frame *f, const double x[3], double *along, double *off) {
  const double d[3] = {x[0] - f->origin[0], x[1] - f->origin[1], x[2] - f->origin[2]};
  const double t = bm_dot(d, f->axis);
  const double rv[3] = {d[0] - t * f->axis[0], d[1] - t * f->axis[1], d[2] - t * f->axis[2]};
  *along = t;
  *off = bm_norm(rv);
}

/* A swept wall's place along the axis. */
static inline double wall_along(const bm_wall *w, const bm_frame *f) {
  return bm_dot((const double[3]){w->point[0] - f->origin[0], w->point[1] - f->origin[1],
                                  w->point[2] - f->origin[2]},
                f->axis);
}

/* bm_wall_candidate of a swept wall, with the bead's place (frame_place) and
 * the wall's (wall_along): first the ring the pin sweeps (|axial - a| < pin
 * radius, radius from the axis < tip), which most beads are outside: cheaper
 * than the distance. */
static inline int swept_candidate(const bm_wall *w, const double state[3], const double x[3], double along,
                                  double off, double a, double reach, double sweep) {
  double nrm[3];
  if (!(fabs(along - a) < w->radius + reach + sweep && off < w->t1 + reach + sweep)) return 0;
  return bm_wall_distance_at(w, state, x, nrm) < reach + sweep;
}

int bm_wall_candidate(const bm_wall *w, const bm_frame *f, const double state[3], const double x[3],
                      double reach, double sweep) {
  double nrm[3];
  if (!w->swept) return bm_wall_distance(w, x, nrm) < reach;
  double along, off;
  frame_place(f, x, &along, &off);
  return swept_candidate(w, state, x, along, off, wall_along(w, f), reach, sweep);
}

double bm_wall_sweep_radius(const bm_wall *w, const bm_frame *f) {
  if (!w->swept || w->kind == BM_WALL_MESH) return 0.0;
  /* the pin's base point off the axis, then along the pin, then its radius */
  const double d[3] = {w->point[0] - f->origin[0], w->point[1] - f->origin[1], w->point[2] - f->origin[2]};
  const double t = bm_dot(d, f->axis);
  const double rv[3] = {d[0] - t * f->axis[0], d[1] - t * f->axis[1], d[2] - t * f->axis[2]};
  return bm_norm(rv) + fmax(fabs(w->t0), fabs(w->t1)) + w->radius;
}

/* The one definition of the mill's frame is bm_mill_frame (geometry), so that
 * walls, fill and exported surfaces agree. */
static void frame_init(const bm_mill_def *m, bm_frame *f) {
  for (int k = 0; k < 3; ++k) f->origin[k] = m->origin_m[k];
  bm_mill_frame(m, f->axis, f->e1, f->e2);
}

static bm_wall *new_wall(bm_wall *walls, int *n, bm_wall_kind kind, bm_wall_part part, int index,
                         const char *name, int material) {
  bm_wall *w = &walls[(*n)++];
  *w = (bm_wall){.kind = kind, .part = part, .index = index, .material = material};
  snprintf(w->name, BM_NAME_MAX, "%s", name);
  return w;
}

bm_error_code bm_walls_add_mill(const bm_mill_def *m, int chamber_material, int agitator_material,
                                bm_wall *walls, int *n, bm_frame *f, bm_error *err) {
  int pins = 0;
  for (int r = 0; r < m->n_pin_rows; ++r) pins += m->pin_rows[r].count;
  if (*n + 4 + pins + m->n_discs > BM_MAX_WALLS)
    return bm_error_set(err, BM_ERR_CASE, "agitator.pin_rows: more than %d wall parts in all",
                        BM_MAX_WALLS);
  if (bm_mill_check(m, err)) return BM_ERR_SETUP;
  frame_init(m, f);
  const double rc = 0.5 * m->chamber_diameter_m, rs = 0.5 * m->shaft_diameter_m;
  bm_wall *w;
  if (m->chamber_meshed) goto agitator;
  w = new_wall(walls, n, BM_WALL_CYLINDER_INSIDE, BM_PART_CHAMBER, 0, "chamber", chamber_material);
  for (int k = 0; k < 3; ++k) { w->point[k] = f->origin[k]; w->normal[k] = f->axis[k]; }
  w->radius = rc;
  w = new_wall(walls, n, BM_WALL_PLANE, BM_PART_FRONT_LID, 0, "front_lid", chamber_material);
  for (int k = 0; k < 3; ++k) { w->point[k] = f->origin[k]; w->normal[k] = f->axis[k]; }
  w = new_wall(walls, n, BM_WALL_PLANE, BM_PART_BACK_LID, 0, "back_lid", chamber_material);
  for (int k = 0; k < 3; ++k) {
    w->point[k] = f->origin[k] + m->chamber_length_m * f->axis[k];
    w->normal[k] = -f->axis[k];
  }
agitator:
  if (m->agitator_meshed) return BM_OK;
  w = new_wall(walls, n, BM_WALL_SOLID_CYLINDER, BM_PART_SHAFT, 0, "shaft", agitator_material);
  for (int k = 0; k < 3; ++k) { w->point[k] = f->origin[k]; w->normal[k] = f->axis[k]; }
  w->radius = rs;
  w->t0 = m->shaft_start_m;
  w->t1 = m->shaft_end_m;
  w->rotating = 1;
  int k_pin = 0;
  for (int r = 0; r < m->n_pin_rows; ++r)
    for (int j = 0; j < m->pin_rows[r].count; ++j) {
      char name[BM_NAME_MAX];
      snprintf(name, sizeof name, "pin%d", k_pin + 1);
      w = new_wall(walls, n, BM_WALL_SOLID_CYLINDER, BM_PART_PIN, k_pin++, name, agitator_material);
      for (int k = 0; k < 3; ++k) w->point[k] = f->origin[k] + m->pin_rows[r].axial_m * f->axis[k];
      w->phi = (m->pin_rows[r].angle_deg + 360.0 * j / m->pin_rows[r].count) * BM_PI / 180.0;
      bm_wall_pin_axis(w, f, 0.0, w->normal);
      w->radius = 0.5 * m->pin_diameter_m;
      w->t0 = 0.0; /* from the axis: the part inside the shaft is never reached */
      w->t1 = m->pin_reach_m;
      w->rotating = w->swept = 1;
    }
  for (int d = 0; d < m->n_discs; ++d) {
    char name[BM_NAME_MAX];
    snprintf(name, sizeof name, "disc%d", d + 1);
    w = new_wall(walls, n, BM_WALL_SOLID_CYLINDER, BM_PART_DISC, d, name, agitator_material);
    for (int k = 0; k < 3; ++k) { w->point[k] = f->origin[k]; w->normal[k] = f->axis[k]; }
    w->radius = 0.5 * m->discs[d].diameter_m;
    w->t0 = m->discs[d].axial_m - 0.5 * m->discs[d].thickness_m;
    w->t1 = m->discs[d].axial_m + 0.5 * m->discs[d].thickness_m;
    w->rotating = 1;
  }
  return BM_OK;
}

int bm_walls_build_candidates(const bm_wall *walls, int n_walls, const bm_frame *frame,
                              const double (*state)[3], const bm_beads *b, double skin,
                              double sweep, const bm_pairlist *keep, const bm_contact_set *old,
                              bm_pairlist *out, int track, int threads) {
  const int n = b->n;
  if (bm_pairlist_reserve(out, n, 0)) return -1;
  int32_t *start = out->start;
  start[0] = 0;
  /* one test per bead and wall, in chunks (bm_pairlist_gather) */
  const int n_chunks = (n + BM_BUILD_CHUNK - 1) / BM_BUILD_CHUNK;
  int32_t **buf = calloc((size_t)(n_chunks > 0 ? n_chunks : 1), sizeof *buf);
  if (!buf) return -1;
  int failed = 0;
  /* the swept walls' places along the axis, once */
  double along_w[BM_MAX_WALLS];
  for (int w = 0; w < n_walls; ++w) along_w[w] = walls[w].swept ? wall_along(&walls[w], frame) : 0.0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(| : failed)
  for (int c = 0; c < n_chunks; ++c) {
    const int i0 = c * BM_BUILD_CHUNK, i1 = i0 + BM_BUILD_CHUNK < n ? i0 + BM_BUILD_CHUNK : n;
    int32_t cap = 2 * (i1 - i0) + n_walls, used = 0; /* grown on demand */
    int32_t *mine = malloc(sizeof(int32_t) * (size_t)cap);
    for (int i = i0; i < i1 && mine; ++i) {
      mine = bm_chunk_room(mine, &cap, used, n_walls);
      if (!mine) break;
      int32_t got = 0;
      /* in wall order; with keep, all but the analytic swept walls as they were */
      int32_t q = keep ? keep->start[i] : 0;
      const int32_t q1 = keep ? keep->start[i + 1] : 0;
      const double *x = &b->x[3 * i], reach = b->radius[i] + skin;
      double along, off; /* the bead's place, once for all swept walls */
      frame_place(frame, x, &along, &off);
      for (int w = 0; w < n_walls; ++w) {
        const bm_wall *wall = &walls[w];
        if (keep && !(wall->swept && wall->kind != BM_WALL_MESH)) {
          while (q < q1 && keep->other[q] < w) ++q;
          if (q < q1 && keep->other[q] == w) mine[used + got++] = w;
        } else if (wall->kind == BM_WALL_MESH) { /* the mesh's surfaces at once */
          got += mesh_candidates(wall, w, frame, x, reach, &mine[used + got]);
          w += wall->mesh->n_surface - 1;
        } else if (wall->swept ? swept_candidate(wall, state[w], x, along, off, along_w[w], reach, sweep)
                               : bm_wall_candidate(wall, frame, state[w], x, reach, sweep)) {
          mine[used + got++] = w;
        }
      }
      start[i + 1] = got;
      used += got;
    }
    buf[c] = mine;
    if (!mine) failed = 1;
  }
  if (bm_pairlist_gather(out, n, buf, failed, threads)) return -1;
  /* parts of whole blocks: the force loop's sums are per block */
  if (bm_pairlist_set_parts(out, threads, BM_WALL_BLOCK, track, old)) return -1;
  return bm_pairlist_carry(old, out, threads) < 0 ? -1 : 0;
}

int bm_walls_memo_layout(const bm_wall *walls, const bm_pairlist *l, bm_mesh_memos *m) {
  const int32_t np = l->start[l->n_owner];
  if (np + 1 > m->slot_cap) {
    int32_t *grown = realloc(m->slot, sizeof *grown * (size_t)(np + 1));
    if (!grown) return -1;
    m->slot = grown, m->slot_cap = np + 1;
  }
  int32_t runs = 0;
  for (int i = 0; i < l->n_owner; ++i) {
    const bm_mesh_wall *last = NULL;
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) {
      const bm_wall *w = &walls[l->other[p]];
      if (w->kind != BM_WALL_MESH) {
        m->slot[p] = -1;
        continue;
      }
      if (w->mesh != last) last = w->mesh, ++runs;
      m->slot[p] = runs - 1;
    }
  }
  if (runs + 1 > m->memo_cap) {
    const int32_t cap = runs + runs / 4 + 16;
    bm_mesh_memo *grown = realloc(m->memo, sizeof *grown * (size_t)cap);
    if (!grown) return -1;
    m->memo = grown, m->memo_cap = cap;
  }
  for (int32_t k = 0; k < runs; ++k) m->memo[k].cell = -1;
  return 0;
}

void bm_mesh_memos_free(bm_mesh_memos *m) {
  free(m->slot), free(m->memo);
  memset(m, 0, sizeof *m);
}

/* A thread's last mesh query: the contacts of one bead with one mesh, for
 * the pairs of its surfaces that follow (a bead's pairs are in wall order,
 * a mesh's surfaces consecutive walls). */
typedef struct mesh_cache {
  int bead;
  const bm_mesh_wall *mesh;
  int n;
  double xl[3];
  bm_mesh_contact c[BM_MESH_MAX_CONTACTS];
} mesh_cache;

static double mesh_cached(mesh_cache *mc, const bm_wall *w, const double st[3], int i, const double x[3],
                          double r, bm_mesh_memo *memo, double nrm[3]) {
  if (mc->bead != i || mc->mesh != w->mesh) {
    mc->bead = i;
    mc->mesh = w->mesh;
    bm_wall_mesh_to_part(w, st, x, mc->xl);
    mc->n = memo ? bm_mesh_wall_contacts_memo(w->mesh, mc->xl, r, memo, mc->c, BM_MESH_MAX_CONTACTS)
                 : bm_mesh_wall_contacts(w->mesh, mc->xl, r, mc->c, BM_MESH_MAX_CONTACTS);
  }
  for (int e = 0; e < mc->n; ++e)
    if (mc->c[e].surface == w->surface) return mesh_contact_result(w, st, mc->xl, &mc->c[e], r, nrm);
  nrm[0] = nrm[1] = nrm[2] = 0.0;
  return INFINITY;
}

void bm_walls_forces(const bm_contact_pass *pass, const bm_wall_pass *wp) {
  bm_beads *b = pass->beads;
  bm_pairlist *l = pass->pairs;
  const bm_wall *walls = wp->walls;
  const double *wall_axis = wp->axis;
  const int n = b->n;
  const double frac = pass->max_overlap_fraction;
  int escaped = INT_MAX, worst = INT_MAX;
  const double omega = wp->omega;
  const double *o = wp->frame->origin, *ax = wp->frame->axis;
  /* The agitator's torque and the chamber's force are summed per fixed block
   * of beads, then over the blocks in order: the same sums for any number of
   * threads. */
  const int n_blocks = (n + BM_WALL_BLOCK - 1) / BM_WALL_BLOCK, track = l->track;
  int lost = 0;
#pragma omp parallel num_threads(pass->threads) reduction(min : escaped, worst) reduction(| : lost)
  {
    const int thread = omp_get_thread_num(), nt = omp_get_num_threads();
    const bm_contact_life life = bm_contact_pass_life(pass, thread);
    mesh_cache mc = {.bead = -1};
    for (int part = thread; part < l->n_parts; part += nt) {
      const bm_state_stream *rd = &l->cur[part];
      bm_state_stream *wr = &l->next[part];
      const double t_part = omp_get_wtime();
      int32_t rk = 0, w = 0;
      if (bm_stream_reserve(wr, rd->n + rd->n / 16 + 16, track)) lost = 1;
      /* a part is whole blocks, the last one short at the end; an empty part
       * (it may sit at the end, past the last block's start) has none */
      const int blk_end = l->part[part] < l->part[part + 1] ? (l->part[part + 1] + BM_WALL_BLOCK - 1) / BM_WALL_BLOCK : 0;
      for (int blk = l->part[part] / BM_WALL_BLOCK; blk < blk_end; ++blk) {
        double torque = 0.0, force[3] = {0.0, 0.0, 0.0};
        const int i_end = (blk + 1) * BM_WALL_BLOCK < n ? (blk + 1) * BM_WALL_BLOCK : n;
        const int32_t *restrict start = l->start;
        for (int i = blk * BM_WALL_BLOCK; i < i_end; ++i) {
          const int32_t p0 = start[i], p1 = start[i + 1];
          if (p0 == p1) continue; /* most beads: no wall near */
          const double ri = b->radius[i];
          double *restrict fi = &b->f[3 * i], *restrict ti = &b->t[3 * i];
          const double *restrict vi = &b->v[3 * i], *restrict wi = &b->w[3 * i], *restrict xi = &b->x[3 * i];
          for (int32_t p = p0; p < p1; ++p) {
            const bm_wall *wall = &walls[l->other[p]];
            double nw[3];
            const double *state = &wall_axis[3 * l->other[p]];
            const double dist = wall->kind == BM_WALL_MESH
                                    ? mesh_cached(&mc, wall, state, i, xi, ri,
                                                  wp->mesh_memos ? &wp->mesh_memos->memo[wp->mesh_memos->slot[p]] : NULL, nw)
                                                          : bm_wall_distance_at(wall, state, xi, nw);
            if (dist < 0.0 && i < escaped) escaped = i;
            /* contact normal from the bead to the wall */
            const double nn[3] = {-nw[0], -nw[1], -nw[2]};
            const double delta = ri - dist;
            const int was = l->touching[p];
            if (delta <= 0.0 && !was) continue; /* the common case: near, not touching */
            if (delta <= 0.0 && wall->kind == BM_WALL_MESH) /* ended: the normal for its record */
              bm_wall_mesh_distance(wall, state, xi, nw);
            const int32_t ko = bm_contact_life_read(was, &rk);
            const bm_contact_state *old = was ? &rd->cs[ko] : NULL;
            const bm_contact_track *old_track = was && track ? &rd->track[ko] : NULL;
            const double lever = ri - delta > 0.0 ? ri - delta : 0.0;
            /* velocity of the bead's contact point relative to the wall's, whose own
             * velocity is omega axis x (c - origin) at the surface point c */
            double wxn[3], vrel[3], wrel[3], vc[3], vc_wall[3] = {0.0, 0.0, 0.0};
            bm_cross(wi, nn, wxn);
            const double arm = delta > 0.0 ? lever : ri;
            for (int k = 0; k < 3; ++k) {
              vrel[k] = vi[k] + arm * wxn[k];
              wrel[k] = wi[k];
              vc[k] = vi[k];
            }
            if (wall->rotating && omega != 0.0) {
              const double c[3] = {xi[0] - dist * nw[0] - o[0], xi[1] - dist * nw[1] - o[1],
                                   xi[2] - dist * nw[2] - o[2]};
              bm_cross(ax, c, vc_wall);
              for (int k = 0; k < 3; ++k) {
                vrel[k] -= omega * vc_wall[k];
                vc[k] -= omega * vc_wall[k];
                wrel[k] -= omega * ax[k];
              }
            }
            const int kind = wall->event_kind;
            if (delta <= 0.0) { /* the contact ends: the last half of its last step's work */
              l->touching[p] = 0;
              const double work = bm_contact_life_end(&life, i, -1 - l->other[p], kind, old,
                                                      bm_contact_power(old->fj, old->ti, NULL, old->pw,
                                                                       vi, NULL, wi, NULL));
              if (life.records)
                bm_contact_life_record(&life, old_track, b->id[i], -1 - l->other[p], kind,
                                       1.0 / b->inv_mass[i], 0.0, vrel, nn, work);
              continue;
            }
            if (w == wr->cap && bm_stream_reserve(wr, w + 1, track)) { /* no memory: broken physics */
              lost = 1;
              l->touching[p] = 0;
              continue;
            }
            const bm_pair_props *pp = &pass->mat->pair[b->material[i]][wall->material];
            bm_contact_out out;
            bm_contact_state *c = &wr->cs[w];
            wr->other[w] = l->other[p];
            for (int k = 0; k < 3; ++k) c->shear[k] = was ? old->shear[k] : 0.0;
            bm_contact_eval(pass->law, pp, ri, 1.0 / b->inv_mass[i], delta, nn, vrel, wrel, c->shear, &out);
            double nxft[3];
            double *fj = c->fj, *tq = c->ti;
            const double p_old = was ? bm_contact_power(old->fj, old->ti, NULL, old->pw, vi, NULL, wi, NULL) : 0.0;
            bm_cross(nn, out.ft, nxft);
            for (int k = 0; k < 3; ++k) {
              tq[k] = lever * nxft[k] + out.mr[k];
              fi[k] += out.f[k];
              ti[k] += tq[k];
              fj[k] = -out.f[k];
            }
            double pw = 0.0;
            if (wall->rotating) {
              /* the agitator gives the bead this angular momentum about its axis */
              const double r[3] = {xi[0] - o[0], xi[1] - o[1], xi[2] - o[2]};
              double rxf[3];
              bm_cross(r, out.f, rxf);
              torque += bm_dot(rxf, ax) + bm_dot(tq, ax);
              /* and this power, F.v_wall(c) + M_roll.omega (= torque x omega) */
              pw = omega * (bm_dot(out.f, vc_wall) + bm_dot(out.mr, ax));
            } else if (kind == BM_EVENT_CHAMBER || kind == BM_EVENT_LID) {
              for (int k = 0; k < 3; ++k) force[k] -= out.f[k];
            }
            c->pw = pw;
            const double p_new = bm_contact_power(fj, tq, NULL, pw, vi, NULL, wi, NULL);
            c->work = bm_contact_life_work(was, was ? old->work : 0.0, p_old, p_new, pass->dt);
            if (wp->wear && wall->rotating && wp->wear->part_of_wall[l->other[p]] >= 0) {
              /* wear, at the surface point: the onset's impact, the step's slip work */
              const int wpart = wp->wear->part_of_wall[l->other[p]];
              const double cs[3] = {xi[0] - dist * nw[0], xi[1] - dist * nw[1], xi[2] - dist * nw[2]};
              const int bin = bm_wear_bin_of(wp->wear, wpart, wall->swept ? state : wall->normal, cs, nw);
              const double vn = bm_dot(vrel, nn);
              const double vt[3] = {vrel[0] - vn * nn[0], vrel[1] - vn * nn[1], vrel[2] - vn * nn[2]};
              bm_wear_tangential(wp->wear, thread, bin, -bm_dot(out.ft, vt) * pass->dt);
              if (!was) {
                const double m = 1.0 / b->inv_mass[i], v2 = bm_norm(vc);
                bm_wear_onset(wp->wear, thread, wpart, bin, 0.5 * m * v2 * v2);
              }
            }
            bm_contact_track *tr = track ? &wr->track[w] : NULL;
            if (!was) { /* onset: a collision event */
              bm_contact_life_begin(&life, i, -1 - l->other[p], kind, 1.0 / b->inv_mass[i], bm_norm(vc),
                                    &out, delta, xi, lever, nn, tr);
            } else {
              bm_contact_life_continue(tr, old_track, delta, &out);
            }
            ++w;
            l->touching[p] = 1;
            bm_contact_life_check_overlap(delta, frac, ri, i, &worst);
          }
        }
        wp->blocks[blk] = (bm_wall_sums){torque, {force[0], force[1], force[2]}};
      }
      wr->n = w;
      l->part_time[part] += omp_get_wtime() - t_part;
    }
  }
  bm_pairlist_swap_streams(l);
  if (lost) l->state_lost = 1;
  double torque = 0.0, force[3] = {0.0, 0.0, 0.0};
  for (int blk = 0; blk < n_blocks; ++blk) {
    torque += wp->blocks[blk].torque;
    for (int k = 0; k < 3; ++k) force[k] += wp->blocks[blk].force[k];
  }
  *wp->agitator_torque = torque;
  for (int k = 0; k < 3; ++k) wp->chamber_force[k] = force[k];
  if (escaped != INT_MAX && *wp->escaped_bead < 0) {
    *wp->escaped_bead = escaped;
    for (int32_t p = l->start[escaped]; p < l->start[escaped + 1]; ++p) {
      double nw[3];
      if (bm_wall_distance_at(&walls[l->other[p]], &wall_axis[3 * l->other[p]], &b->x[3 * escaped], nw) < 0.0) {
        *wp->escaped_wall = l->other[p];
        break;
      }
    }
  }
  if (worst != INT_MAX && *pass->overlap_bead < 0) {
    double nw[3], dmax = 0.0;
    int other = -1;
    for (int32_t p = l->start[worst]; p < l->start[worst + 1]; ++p) {
      double delta = b->radius[worst] - bm_wall_distance_at(&walls[l->other[p]], &wall_axis[3 * l->other[p]], &b->x[3 * worst], nw);
      if (delta > dmax) { dmax = delta; other = -1 - l->other[p]; }
    }
    *pass->overlap_bead = worst;
    *pass->overlap_other = other;
    *pass->overlap_value = dmax;
  }
}

bm_event_kind bm_wall_part_event_kind(bm_wall_part part) {
  switch (part) {
    case BM_PART_CHAMBER: return BM_EVENT_CHAMBER;
    case BM_PART_FRONT_LID:
    case BM_PART_BACK_LID: return BM_EVENT_LID;
    case BM_PART_SHAFT: return BM_EVENT_SHAFT;
    case BM_PART_PIN: return BM_EVENT_PIN;
    case BM_PART_DISC: return BM_EVENT_DISC;
    case BM_PART_PLANE:
    default: return BM_EVENT_PLANE;
  }
}

/* The volume inside both closed pieces pa of a and pb of b, m3: the points
 * of a lattice of n^3 cells over their boxes' overlap inside both. */
static double pieces_overlap(const bm_mesh_wall *a, int pa, const bm_mesh_wall *b, int pb, int n) {
  double lo[3], hi[3], cell = 1.0;
  for (int k = 0; k < 3; ++k) {
    lo[k] = fmax(a->piece_lo[pa][k], b->piece_lo[pb][k]);
    hi[k] = fmin(a->piece_hi[pa][k], b->piece_hi[pb][k]);
    if (!(hi[k] > lo[k])) return 0.0;
    cell *= (hi[k] - lo[k]) / n;
  }
  int64_t in = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double x[3] = {lo[0] + (i + 0.5) * (hi[0] - lo[0]) / n, lo[1] + (j + 0.5) * (hi[1] - lo[1]) / n,
                             lo[2] + (k + 0.5) * (hi[2] - lo[2]) / n};
        in += bm_mesh_wall_inside_piece(a, x, pa) && bm_mesh_wall_inside_piece(b, x, pb);
      }
  return (double)in * cell;
}

double bm_walls_free_volume(const bm_mill_def *m, const bm_mesh_wall *meshes, int n_meshes, double *overlap) {
  double region = 0.0, solids = 0.0, shared = 0.0;
  int bounded = 0;
  if (m->enabled) {
    const double rc = 0.5 * m->chamber_diameter_m, cylinder = BM_PI * rc * rc * m->chamber_length_m;
    if (!m->chamber_meshed) region = cylinder, bounded = 1;
    if (!m->agitator_meshed) solids += cylinder - bm_mill_free_volume(m);
  }
  for (int k = 0; k < n_meshes; ++k)
    for (int p = 0; p < meshes[k].n_piece; ++p) {
      if (!meshes[k].piece_closed[p]) continue;
      if (meshes[k].beads_inside) region += meshes[k].piece_volume[p], bounded = 1;
      else solids += meshes[k].piece_volume[p];
    }
  /* solids that overlap (a pin into a shaft) count once */
  for (int k = 0; k < n_meshes; ++k)
    for (int p = 0; p < meshes[k].n_piece; ++p)
      for (int k2 = k; k2 < n_meshes; ++k2)
        for (int p2 = k2 == k ? p + 1 : 0; p2 < meshes[k2].n_piece; ++p2) {
          if (meshes[k].beads_inside || meshes[k2].beads_inside) continue;
          if (!meshes[k].piece_closed[p] || !meshes[k2].piece_closed[p2]) continue;
          shared += pieces_overlap(&meshes[k], p, &meshes[k2], p2, BM_MESH_OVERLAP_LATTICE);
        }
  if (overlap) *overlap = shared;
  return bounded ? region - solids + shared : NAN;
}
