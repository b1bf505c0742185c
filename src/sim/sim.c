/* The simulation object: creation and checks, the step pipeline, accessors. */
#include "sim/sim.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/geometry.h"
#include "mill/bodyforce.h"
#include "core/error.h"
#include "mill/fill.h"
#include "engine/integrate.h"
#include "core/rng.h"
#include "core/steps.h"
#include "core/threads.h"

bm_sim_def bm_sim_def_default(void) {
  bm_sim_def d;
  memset(&d, 0, sizeof d);
  d.dt_s = 1.1e-6;
  d.duration_s = 0.01;
  d.seed = 1;
  d.contact_model = BM_CONTACT_HERTZ_MINDLIN;
  d.linear_tangential_ratio = 2.0 / 7.0;
  d.max_overlap_fraction = 0.2;
  d.gravity_m_s2[2] = -9.81;
  d.n_materials = 1;
  snprintf(d.materials[0].name, BM_NAME_MAX, "zirconia");
  d.materials[0].density_kg_m3 = 6000.0;
  d.materials[0].youngs_modulus_pa = 21e9;
  d.materials[0].poisson_ratio = 0.30;
  d.default_interaction.restitution = 0.8;
  d.default_interaction.friction = 0.2;
  d.fill.diameter_m = 2e-3;
  d.fill.packing_fraction = 0.6;
  bm_mill_def *m = &d.mill;
  m->axis[0] = 1.0;
  m->chamber_diameter_m = 85e-3;
  m->chamber_length_m = 80e-3;
  m->shaft_diameter_m = 50e-3;
  m->shaft_start_m = 13e-3;
  m->shaft_end_m = 80e-3;
  m->pin_diameter_m = 6e-3;
  m->pin_reach_m = 37e-3;
  m->n_pin_rows = 3;
  for (int r = 0; r < 3; ++r)
    m->pin_rows[r] = (bm_pin_row_def){.axial_m = 30e-3 + 20e-3 * r, .count = 3, .angle_deg = 60.0 * r};
  m->speed_rpm = 1200.0;
  d.slurry.density_kg_m3 = 1029.0;
  d.slurry.viscosity_pa_s = 1.1e-3;
  d.slurry.lid_layer_m = 5e-3;
  d.slurry.buoyancy = 1;
  d.slurry.solids_mass_fraction = 0.05;
  d.stats.warmup_s = BM_AUTO;
  d.probes.front_angle_deg = NAN; /* the bottom */
  return d;
}

double bm_stats_def_warmup_s(const bm_sim_def *d) {
  return d->stats.warmup_s >= 0.0 ? d->stats.warmup_s : NAN;
}

double bm_sim_def_least_duration_s(const bm_sim_def *d) {
  double t = d->duration_s;
  if (d->min_revolutions > 0.0 && d->mill.enabled && d->mill.speed_rpm > 0.0)
    t = fmax(t, d->mill.ramp_s + d->min_revolutions * 60.0 / d->mill.speed_rpm);
  return t;
}

double bm_sim_def_max_duration_s(const bm_sim_def *d) {
  const double least = bm_sim_def_least_duration_s(d);
  if (!(d->stats.target_rel_error > 0.0)) return least;
  return d->max_duration_s > least ? d->max_duration_s : 10.0 * least;
}

double bm_stats_def_sample_interval_s(const bm_sim_def *d) {
  return d->stats.sample_interval_s > 0.0 ? d->stats.sample_interval_s : d->duration_s / 100.0;
}

static const char *status_names[] = {"running", "finished", "interrupted", "bead_escaped",
                                     "overlap_too_large", "non_finite", "out_of_memory", "unsteady",
                                     "output_failed"};

const char *bm_status_name(bm_status status) {
  if ((int)status < 0 || (size_t)status >= sizeof status_names / sizeof status_names[0])
    return "unknown";
  return status_names[status];
}

/* A bead's material index by name; "" means the first material. */
static int material_index(const bm_sim *s, const char *name, const char *what, bm_error *err) {
  if (name[0] == '\0') return 0;
  int m = bm_materials_find(&s->mat, name);
  if (m < 0)
    bm_error_set(err, BM_ERR_CASE, "%s: unknown material '%s'%s", what, name,
                 strcmp(name, BM_RIGID_NAME) ? "" : " (rigid is for walls only)");
  return m;
}

/* A wall's material index by name: a listed material or BM_RIGID; "" only
 * when one material is listed (it is then that one). */
static int wall_material_index(const bm_sim *s, const char *name, const char *what, bm_error *err) {
  if (name[0] == '\0' && s->mat.n > 1) {
    bm_error_set(err, BM_ERR_CASE, "%s: not given, and %d materials are listed: name the wall's "
                 "material (one of them, or rigid)", what, s->mat.n);
    return -1;
  }
  if (name[0] == '\0') return 0;
  int m = bm_materials_find_wall(&s->mat, name);
  if (m < 0) bm_error_set(err, BM_ERR_CASE, "%s: unknown material '%s'", what, name);
  return m;
}

static double bead_speed(const double *v) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* The fastest bead (its centre plus its rim's turning speed), m/s, and the
 * speed of a fall across the beads' extent, m/s. */
static void bead_speeds_now(const bm_sim *s, double *vmax, double *fall) {
  const bm_beads *b = &s->beads;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  *vmax = 0.0;
  for (int i = 0; i < b->n; ++i) {
    double v = bead_speed(&b->v[3 * i]) + b->radius[i] * bead_speed(&b->w[3 * i]);
    if (v > *vmax) *vmax = v;
    for (int k = 0; k < 3; ++k) {
      if (b->x[3 * i + k] < lo[k]) lo[k] = b->x[3 * i + k];
      if (b->x[3 * i + k] > hi[k]) hi[k] = b->x[3 * i + k];
    }
  }
  double extent = 0.0;
  for (int k = 0; k < 3; ++k)
    if (b->n && hi[k] - lo[k] > extent) extent = hi[k] - lo[k];
  *fall = sqrt(2.0 * bead_speed(s->gravity) * extent);
}

/* Fastest expected impact when the case gives none: twice the fastest initial
 * bead (head-on), or the speed of a fall across the beads' extent, at least
 * 0.1 m/s. The linear law's reference speed (its derived stiffness), so
 * results depend on it: the bead pairs' check speed. */
static double estimate_impact_speed(const bm_sim *s) {
  double vmax, fall;
  bead_speeds_now(s, &vmax, &fall);
  double v = 2.0 * vmax;
  if (fall > v) v = fall;
  return v > 0.1 ? v : 0.1;
}

/* The fastest surface speed of wall w: an agitator part's at the agitator's
 * full speed (its farthest point from the axis), 0 for a still wall. */
static double wall_speed(const bm_sim *s, const bm_wall *w) {
  if (!w->rotating) return 0.0;
  const double omega = fabs(s->def.mill.speed_rpm) * 2.0 * BM_PI / 60.0;
  if (w->kind == BM_WALL_MESH) return omega * w->rho_hi;
  /* a pin reaches out to t1 from the axis; the shaft and a disc to their radius */
  return omega * (w->swept ? w->t1 : w->radius);
}

static double smallest_restitution(const bm_sim_def *d);

/* The time-step check. The contacts that can happen: bead pairs (two beads
 * at least; the smallest bead of each material present against the smallest
 * of each) and each bead material against each wall. Their elastic
 * durations at the fastest expected impact: contact.impact_speed_m_s (or
 * auto's speed) for every contact when given; else, for a pair, twice the
 * fastest bead or a fall across the beads (estimate_impact_speed), for a
 * wall the fastest bead plus the wall's own speed (wall_speed), or the fall,
 * at least 0.1 m/s. Fewer than BM_TIMESTEP_MIN_STEPS steps on the shortest:
 * refused (unstable); fewer than bm_auto_steps_per_contact(model, the
 * smallest e): a warning, the restitution is then off by more than 0.01. */
static bm_error_code check_timestep(bm_sim *s, bm_error *err) {
  bm_timestep_report *ts = &s->timestep;
  const bm_beads *b = &s->beads;
  const double given = s->auto_impact_speed > 0   ? s->auto_impact_speed
                       : s->def.impact_speed_m_s > 0 ? s->def.impact_speed_m_s
                                                     : 0.0;
  const double v_pair = given > 0.0 ? given : estimate_impact_speed(s);
  double vmax, fall;
  bead_speeds_now(s, &vmax, &fall);
  ts->auto_dt = s->auto_impact_speed > 0;
  s->law.v_ref = v_pair;
  ts->impact_speed_m_s = v_pair;
  ts->contact_time_s = INFINITY;
  ts->rayleigh_time_s = INFINITY;
  ts->steps_per_contact = INFINITY;
  ts->steps_needed = bm_auto_steps_per_contact(s->def.contact_model, smallest_restitution(&s->def));
  ts->advised_dt_s = INFINITY;
  ts->warning = 0;
  /* the smallest bead of each material */
  int imin[BM_MAX_MATERIALS], count[BM_MAX_MATERIALS];
  for (int m = 0; m < s->mat.n; ++m) imin[m] = -1, count[m] = 0;
  for (int i = 0; i < b->n; ++i) {
    const int m = b->material[i];
    count[m]++;
    if (imin[m] < 0 || b->radius[i] < b->radius[imin[m]]) imin[m] = i;
  }
  for (int m = 0; m < s->mat.n; ++m) {
    if (imin[m] < 0) continue;
    const double r = b->radius[imin[m]], mass = 1.0 / b->inv_mass[imin[m]];
    for (int n = m; n < s->mat.n; ++n) {
      if (imin[n] < 0 || (n == m && count[m] < 2)) continue;
      const double rn = b->radius[imin[n]], mn = 1.0 / b->inv_mass[imin[n]];
      const double tc = bm_contact_duration(&s->law, &s->mat.pair[m][n], r * rn / (r + rn),
                                            mass * mn / (mass + mn), v_pair);
      if (!(tc >= ts->contact_time_s)) ts->contact_time_s = tc, ts->impact_speed_m_s = v_pair;
    }
    for (int w = 0; w < s->n_walls; ++w) {
      const double vw = given > 0.0 ? given : fmax(fmax(vmax + wall_speed(s, &s->walls[w]), fall), 0.1);
      const double tc = bm_contact_duration(&s->law, &s->mat.pair[m][s->walls[w].material], r, mass, vw);
      if (!(tc >= ts->contact_time_s)) ts->contact_time_s = tc, ts->impact_speed_m_s = vw;
    }
    const bm_material_def *md = &s->mat.def[m];
    double shear = md->youngs_modulus_pa / (2.0 * (1.0 + md->poisson_ratio));
    double tr = BM_PI * r * sqrt(md->density_kg_m3 / shear) / (0.1631 * md->poisson_ratio + 0.8766);
    if (tr < ts->rayleigh_time_s) ts->rayleigh_time_s = tr;
  }
  if (ts->contact_time_s == INFINITY) return BM_OK; /* no contact can happen */
  ts->steps_per_contact = ts->contact_time_s / s->dt;
  /* two significant digits, rounded down, as run.dt_s: auto's: the advice holds */
  const double dt = ts->contact_time_s / ts->steps_needed;
  if (dt > 0.0 && isfinite(dt)) {
    const double scale = pow(10.0, floor(log10(dt)) - 1.0);
    ts->advised_dt_s = floor(dt / scale * (1.0 + 1e-12)) * scale;
    if (!(ts->advised_dt_s > 0.0)) ts->advised_dt_s = dt;
  } else {
    ts->advised_dt_s = NAN; /* no step resolves it */
  }
  ts->warning = !(ts->steps_per_contact >= ts->steps_needed);
  if (!(ts->advised_dt_s > 0.0))
    return bm_error_set(err, BM_ERR_TIMESTEP,
                        "run.dt_s: no step resolves the shortest contact (%.3g s at the fastest "
                        "expected impact, %.3g m/s): check the beads' velocities and "
                        "contact.impact_speed_m_s", ts->contact_time_s, ts->impact_speed_m_s);
  if (!(ts->steps_per_contact >= BM_TIMESTEP_MIN_STEPS))
    return bm_error_set(err, BM_ERR_TIMESTEP,
                        "run.dt_s: %g s resolves the shortest contact (%.3g s at the fastest "
                        "expected impact, %.3g m/s) with only %.2f steps; at least %g are needed "
                        "for a stable run and %d for the restitution within 0.01: use run.dt_s <= %.2g",
                        s->dt, ts->contact_time_s, ts->impact_speed_m_s, ts->steps_per_contact,
                        BM_TIMESTEP_MIN_STEPS, ts->steps_needed, ts->advised_dt_s);
  return BM_OK;
}

/* The skin: skin_m if set, else BM_SKIN_DIAMETERS smallest diameters (dmin
 * infinite: no beads). */
static double skin_of(double skin_m, double dmin) {
  return skin_m > 0.0 ? skin_m : (isfinite(dmin) ? BM_SKIN_DIAMETERS * dmin : 1e-4);
}

/* The reach of the mesh walls' grids: the largest bead radius plus the
 * skin, both as the definition will give them (bm_sim_finish_setup). */
static double mesh_reach(const bm_sim_def *d) {
  double dmin = INFINITY, dmax = 0.0;
  for (int i = 0; i < d->n_beads && d->beads; ++i) {
    dmin = fmin(dmin, d->beads[i].diameter_m);
    dmax = fmax(dmax, d->beads[i].diameter_m);
  }
  if (bm_fill_count(&d->fill) > 0) {
    double cd[BM_MAX_SIZES];
    int cc[BM_MAX_SIZES];
    const int n = bm_fill_classes(&d->fill, cd, cc);
    for (int k = 0; k < n; ++k) dmin = fmin(dmin, cd[k]), dmax = fmax(dmax, cd[k]);
  }
  return 0.5 * dmax + skin_of(d->skin_m, dmin);
}

static bm_error_code setup_walls(bm_sim *s, bm_error *err) {
  s->n_walls = s->def.n_planes;
  for (int w = 0; w < s->def.n_planes; ++w) {
    const bm_plane_def *pd = &s->def.planes[w];
    bm_wall *wall = &s->walls[w];
    wall->kind = BM_WALL_PLANE;
    snprintf(wall->name, BM_NAME_MAX, "%s", pd->name[0] ? pd->name : "plane");
    double len = bead_speed(pd->normal); /* > 0: bm_sim_def_check */
    for (int k = 0; k < 3; ++k) {
      wall->point[k] = pd->point_m[k];
      wall->normal[k] = pd->normal[k] / len;
    }
    char what[64];
    snprintf(what, sizeof what, "walls.planes.%d.material", w);
    wall->material = wall_material_index(s, pd->material, what, err);
    if (wall->material < 0) return BM_ERR_CASE;
  }
  const bm_mill_def *m = &s->def.mill;
  if (m->enabled) {
    /* a meshed part's material is its meshes' */
    int cm = m->chamber_meshed && !m->chamber_material[0]
                 ? 0 : wall_material_index(s, m->chamber_material, "chamber.material", err);
    if (cm < 0) return BM_ERR_CASE;
    int am = m->agitator_meshed && !m->agitator_material[0]
                 ? 0 : wall_material_index(s, m->agitator_material, "agitator.material", err);
    if (am < 0) return BM_ERR_CASE;
    bm_error_code rc = bm_walls_add_mill(m, cm, am, s->walls, &s->n_walls, &s->frame, err);
    if (rc) return rc;
  }
  for (int w = 0; w < s->n_walls; ++w) s->walls[w].event_kind = bm_wall_part_event_kind(s->walls[w].part);
  const double reach = s->mesh_reach;
  for (int k = 0; k < s->def.n_meshes; ++k) {
    const bm_mesh_def *md = &s->def.meshes[k];
    char what[64];
    snprintf(what, sizeof what, "walls.meshes.%d.material", k);
    const int mat = wall_material_index(s, md->material, what, err);
    if (mat < 0) return BM_ERR_CASE;
    bm_error_code rc = bm_walls_add_mesh(md, k, mat, reach, m->enabled ? &s->frame : NULL, m, &s->meshes[k],
                                         s->walls, &s->n_walls, err);
    if (rc) return rc;
    s->n_meshes = k + 1;
  }
  for (int w = 0; w < s->n_walls; ++w) bm_wall_state(&s->walls[w], &s->frame, 0.0, s->wall_axis[w]);
  /* once: with meshes it samples where solids overlap */
  s->free_overlap_m3 = 0.0;
  s->free_volume_m3 = s->n_meshes ? bm_walls_free_volume(m, s->meshes, s->n_meshes, &s->free_overlap_m3)
                      : m->enabled ? bm_mill_free_volume(m) : NAN;
  return BM_OK;
}

double bm_sim_agitator_speed_at(const bm_sim *s, double t) {
  return s->agitator_hold ? 0.0 : bm_mill_agitator_speed(&s->def.mill, t);
}

void bm_sim_update_walls(bm_sim *s) {
  for (int w = 0; w < s->n_walls; ++w)
    if (s->walls[w].swept) bm_wall_state(&s->walls[w], &s->frame, s->agitator_angle, s->wall_axis[w]);
}

static bm_error_code setup_beads(bm_sim *s, const bm_sim_def *def, bm_error *err) {
  for (int i = 0; i < def->n_beads; ++i) {
    const bm_bead_def *bd = &def->beads[i];
    char what[64];
    snprintf(what, sizeof what, "beads.list.%d.material", i);
    int m = material_index(s, bd->material, what, err);
    if (m < 0) return BM_ERR_CASE;
    if (bm_beads_add(&s->beads, bd->position_m, bd->velocity_m_s, bd->angular_velocity_rad_s,
                     0.5 * bd->diameter_m, s->mat.def[m].density_kg_m3, m) < 0)
      return bm_error_set(err, BM_ERR_MEMORY, "out of memory adding beads");
  }
  if (bm_fill_count(&def->fill) > 0) {
    int m = material_index(s, def->fill.material, "beads.material", err);
    if (m < 0) return BM_ERR_CASE;
    double cd[BM_MAX_SIZES];
    int cc[BM_MAX_SIZES];
    const int n_classes = bm_fill_classes(&def->fill, cd, cc); /* sizes > 0: bm_sim_def_check */
    bm_rng rng;
    bm_rng_seed(&rng, def->seed);
    bm_error_code rc;
    if (def->fill.region == BM_FILL_MILL) {
      rc = bm_fill_mill(&s->beads, &def->fill, m, s->mat.def[m].density_kg_m3, s->walls, s->n_walls,
                        &s->frame, &def->mill, s->gravity, &rng, err);
    } else {
      /* random sequential addition, largest beads first */
      int order[BM_MAX_SIZES];
      for (int k = 0; k < n_classes; ++k) order[k] = k;
      for (int k = 1; k < n_classes; ++k)
        for (int j = k; j > 0 && cd[order[j]] > cd[order[j - 1]]; --j) {
          int t = order[j]; order[j] = order[j - 1]; order[j - 1] = t;
        }
      rc = BM_OK;
      for (int k = 0; k < n_classes && !rc; ++k) {
        bm_fill_def box = def->fill;
        box.diameter_m = cd[order[k]];
        box.count = cc[order[k]];
        rc = bm_fill_box(&s->beads, &box, m, s->mat.def[m].density_kg_m3, s->walls, s->n_walls, &rng, err);
      }
    }
    if (rc) return rc;
  }
  return BM_OK;
}

/* The contact pass's split of the beads, for the passes over beads. */
static bm_bead_split bead_split(const bm_sim *s) { return (bm_bead_split){s->pairs.part, s->pairs.n_parts}; }

/* Sort beads into cell order, so that neighbours in space are neighbours in
 * memory (cache) and the two halves of the bead range, one per thread, share
 * few pairs. The contact state moves with the beads. Deterministic: the order
 * depends on positions only. */
static int sort_beads(bm_sim *s, const bm_contact_set **old_b, const bm_contact_set **old_w) {
  bm_beads *b = &s->beads;
  const int n = b->n;
  if (n <= 0) return 0;
  const double rmax = bm_beads_largest_radius(b, s->threads);
  if (bm_cells_build(b, 2.0 * rmax + s->skin, &s->cells, s->threads)) return -1;
  memcpy(s->order, s->cells.cell_beads, sizeof(int32_t) * (size_t)n);
  int32_t *restrict order = s->order, *restrict inverse = s->inverse;
#pragma omp parallel for schedule(static) num_threads(s->threads)
  for (int k = 0; k < n; ++k) inverse[order[k]] = k;
  if (bm_contact_set_remap(*old_b, s->inverse, 1, &s->remap[0], s->threads) ||
      bm_contact_set_remap(*old_w, s->inverse, 0, &s->remap[1], s->threads) ||
      bm_beads_permute(b, s->order, s->threads) || bm_events_permute_beads(&s->events, s->order, s->threads))
    return -1;
  *old_b = &s->remap[0];
  *old_w = &s->remap[1];
  int32_t *restrict index_of_id = s->index_of_id;
#pragma omp parallel for schedule(static) num_threads(s->threads)
  for (int k = 0; k < n; ++k) index_of_id[b->id[k]] = k;
  return 0;
}

/* Whether bead i, at a finite position, has left the run where no wall
 * finds it: farther than BM_FAR_DIAMETERS largest bead diameters (dmax) from
 * the origin on any axis, or outside the box of a vessel mesh (walls.meshes
 * with inside: true; not turning) by more than its radius (a bead that
 * jumped the mesh's surface in one step). A bead behind an analytic wall is
 * found by the wall pass (it is a candidate of that wall). what: why, for a
 * message (may be NULL). */
static int bead_far(const bm_sim *s, int i, double dmax, char *what, size_t size) {
  const double *x = &s->beads.x[3 * i], far = BM_FAR_DIAMETERS * dmax;
  if (fabs(x[0]) > far || fabs(x[1]) > far || fabs(x[2]) > far) {
    if (what)
      snprintf(what, size, "is beyond %.3g m from the origin (%g bead diameters): it has left the run",
               far, BM_FAR_DIAMETERS);
    return 1;
  }
  for (int w = 0; w < s->n_walls; ++w) {
    const bm_wall *wall = &s->walls[w];
    if (wall->kind != BM_WALL_MESH || wall->rotating || wall->surface != 0 || !wall->mesh->beads_inside)
      continue;
    const double *lo = wall->mesh->lo, *hi = wall->mesh->hi, r = s->beads.radius[i];
    int out = 0;
    for (int k = 0; k < 3; ++k) out |= x[k] < lo[k] - r || x[k] > hi[k] + r;
    if (out) {
      if (what)
        snprintf(what, size, "is outside vessel mesh %s (walls.meshes.%d): it crossed its wall",
                 s->def.meshes[wall->mesh_index].name, wall->mesh_index);
      return 1;
    }
  }
  return 0;
}

/* bead_far, or a position that is not finite. In a step the latter is left
 * to the integrator's check (the cells take it), which names the first bead
 * whose position or velocity is not finite. */
static int bead_lost(const bm_sim *s, int i, double dmax, char *what, size_t size) {
  const double *x = &s->beads.x[3 * i];
  if (!isfinite(x[0] + x[1] + x[2])) {
    if (what) snprintf(what, size, "has a non-finite position");
    return 1;
  }
  return bead_far(s, i, dmax, what, size);
}

/* The lowest-index bead that has left the run (bead_lost; in_step: finite
 * positions only, bead_far), or -1. */
static int find_lost_bead(const bm_sim *s, int in_step, char *what, size_t size) {
  const double dmax = 2.0 * bm_beads_largest_radius(&s->beads, s->threads);
  const int n = s->beads.n;
  int first = INT_MAX;
  /* on every thread (it comes with every rebuild), then the message */
#pragma omp parallel for schedule(static) num_threads(s->threads) reduction(min : first)
  for (int i = 0; i < n; ++i) {
    const double *x = &s->beads.x[3 * i];
    if (i < first && (in_step ? isfinite(x[0] + x[1] + x[2]) && bead_far(s, i, dmax, NULL, 0)
                              : bead_lost(s, i, dmax, NULL, 0)))
      first = i;
  }
  if (first == INT_MAX) return -1;
  if (what) (void)(in_step ? bead_far(s, first, dmax, what, size) : bead_lost(s, first, dmax, what, size));
  return first;
}

int bm_sim_rebuild(bm_sim *s) {
  const double t0 = omp_get_wtime();
  /* The contacts to carry go to small sets first (touching pairs only,
   * renumbered when the beads are sorted), so the new lists can be built in
   * place of the old: one full list in memory, not two. */
  if (bm_pairlist_compact(&s->pairs, &s->carry[0], s->threads) ||
      bm_pairlist_compact(&s->wpairs, &s->carry[1], s->threads))
    return -1;
  const bm_contact_set *old_b = &s->carry[0], *old_w = &s->carry[1];
  if (s->sort_every > 0 && !s->no_sort && s->profile.rebuilds % s->sort_every == 0 &&
      sort_beads(s, &old_b, &old_w))
    return -1;
  if (bm_neighbor_build_beads(&s->beads, s->skin, &s->cells, old_b, &s->pairs, s->records,
                              s->threads) ||
      bm_walls_build_candidates(s->walls, s->n_walls, &s->frame, (const double(*)[3])s->wall_axis,
                                &s->beads, s->skin, s->wall_sweep, NULL, old_w, &s->wpairs,
                                s->records, s->threads) ||
      (s->n_meshes && bm_walls_memo_layout(s->walls, &s->wpairs, &s->mesh_memos)))
    return -1;
  s->wall_list_angle = s->agitator_angle;
  if (!s->no_sort) {
    if (s->beads.n > 0) memcpy(s->beads.x_build, s->beads.x, sizeof(double) * 3 * (size_t)s->beads.n);
    s->profile.rebuilds++;
  }
  s->profile.neighbor_s += omp_get_wtime() - t0;
  return 0;
}

/* Whether the pins turned so far since the wall list was built that it
 * must be rebuilt (bm_wall_candidate). */
static int walls_moved(const bm_sim *s) {
  return s->wall_sweep_radius * fabs(s->agitator_angle - s->wall_list_angle) > s->wall_sweep;
}

/* The wall list anew for the pins only (the beads' lists and their skin
 * stay): results do not change, as every wall contact is in either list.
 * A bead moved at most half the skin since the bead list was built and half
 * since, so up to the skin since this list: the pins' reach covers that and
 * their own sweep. 0, or -1 when out of memory. */
static int rebuild_walls(bm_sim *s) {
  const double t0 = omp_get_wtime();
  const bm_pairlist *l = &s->wpairs;
  if (bm_pairlist_reserve(&s->wkeep, l->n_owner, l->n)) return -1;
  memcpy(s->wkeep.start, l->start, sizeof(int32_t) * ((size_t)l->n_owner + 1));
  memcpy(s->wkeep.other, l->other, sizeof(int32_t) * (size_t)l->n);
  s->wkeep.n = l->n;
  if (bm_pairlist_compact(&s->wpairs, &s->carry[1], s->threads) ||
      bm_walls_build_candidates(s->walls, s->n_walls, &s->frame, (const double(*)[3])s->wall_axis,
                                &s->beads, s->skin, s->wall_sweep, &s->wkeep, &s->carry[1],
                                &s->wpairs, s->records, s->threads) ||
      (s->n_meshes && bm_walls_memo_layout(s->walls, &s->wpairs, &s->mesh_memos)))
    return -1;
  s->wall_list_angle = s->agitator_angle;
  s->profile.wall_rebuilds++;
  s->profile.neighbor_s += omp_get_wtime() - t0;
  return 0;
}

/* The wear map's parts: the analytic agitator's shaft, pins and discs (a
 * turning mesh has none). */
static int setup_wear(bm_sim *s) {
  const bm_mill_def *m = &s->def.mill;
  const double sign = m->enabled && m->speed_rpm < 0.0 ? -1.0 : 1.0;
  if (bm_wear_init(&s->wear, s->threads_made, s->frame.origin, s->frame.axis, s->frame.e1, s->frame.e2, sign))
    return -1;
  for (int k = 0; k < s->n_walls; ++k) {
    const bm_wall *w = &s->walls[k];
    if (!w->rotating || w->kind != BM_WALL_SOLID_CYLINDER) continue;
    bm_wear_part p = {.wall = k, .radius = w->radius, .t0 = w->t0, .t1 = w->t1,
                      .r_in = 0.5 * m->shaft_diameter_m};
    snprintf(p.name, sizeof p.name, "%s", w->name);
    for (int a = 0; a < 3; ++a) p.point[a] = w->point[a];
    if (w->part == BM_PART_PIN) {
      p.kind = BM_WEAR_PIN;
      p.t0 = 0.5 * m->shaft_diameter_m; /* its root: the shaft's surface */
    } else {
      p.kind = w->part == BM_PART_DISC ? BM_WEAR_DISC : BM_WEAR_SHAFT;
    }
    if (bm_wear_add_part(&s->wear, &p)) return -1;
  }
  return 0;
}

/* The inputs of a contact pass over list l (the bead pairs or the wall
 * candidates). */
static bm_contact_pass contact_pass(bm_sim *s, bm_pairlist *l) {
  return (bm_contact_pass){.beads = &s->beads, .pairs = l, .mat = &s->mat, .law = &s->law,
                           .events = &s->events, .time = s->time, .dt = s->dt,
                           .max_overlap_fraction = s->def.max_overlap_fraction,
                           .threads = s->threads, .stats = s->stats_on, .records = s->records,
                           .overlap_bead = &s->overlap_bead, .overlap_other = &s->overlap_other,
                           .overlap_value = &s->overlap_value};
}

void bm_sim_compute_forces(bm_sim *s) {
  double tb = omp_get_wtime();
  const bm_bodyforce_pass body = {
      .gravity = {s->gravity[0], s->gravity[1], s->gravity[2]},
      .settle_damping = s->settle_damping,
      .dt = s->dt,
      .agitator_omega = s->agitator_omega,
      .slurry = &s->slurry,
      .wet = s->slurry.enabled && !s->agitator_hold, /* settling is dry */
      .drag_work = s->drag_work,
      .threads = s->threads,
      .split = bead_split(s)};
  bm_body_forces(&s->beads, &body);
  double t0 = omp_get_wtime();
  s->profile.body_s += t0 - tb;
  const bm_contact_pass beads = contact_pass(s, &s->pairs);
  bm_contact_beads(&beads, s->batch);
  double t1 = omp_get_wtime();
  const bm_contact_pass walls = contact_pass(s, &s->wpairs);
  /* wear counts where the spectra do: in the window, or every block (auto) */
  const int wear = s->stats_on && s->wear.n_parts > 0 && s->wear.window &&
                   (s->events.stats.auto_window || s->step > s->events.stats.window_step);
  if (wear) s->wear.cos_a = cos(s->agitator_angle), s->wear.sin_a = sin(s->agitator_angle);
  const bm_wall_pass wp = {.walls = s->walls, .axis = &s->wall_axis[0][0], .frame = &s->frame,
                           .mesh_memos = s->n_meshes && s->mesh_memos.slot ? &s->mesh_memos : NULL,
                           .wear = wear ? &s->wear : NULL,
                           .omega = s->agitator_omega, .blocks = s->wall_blocks,
                           .agitator_torque = &s->agitator_torque,
                           .chamber_force = s->chamber_force, .escaped_bead = &s->escaped_bead,
                           .escaped_wall = &s->escaped_wall};
  bm_walls_forces(&walls, &wp);
  double t2 = omp_get_wtime();
  s->profile.contact_s += t1 - t0;
  s->profile.wall_s += t2 - t1;
}

/* Initial overlaps beyond the limit mean a broken set-up, not a run to start. */
static bm_error_code check_initial_overlaps(bm_sim *s, bm_error *err) {
  if (s->overlap_bead < 0) return BM_OK;
  const bm_beads *b = &s->beads;
  if (s->overlap_other >= 0)
    return bm_error_set(err, BM_ERR_SETUP,
                        "beads: beads %d and %d overlap by %.3g m at the start (limit %g of the "
                        "radius, contact.max_overlap_fraction)",
                        b->id[s->overlap_bead], b->id[s->overlap_other], s->overlap_value,
                        s->def.max_overlap_fraction);
  return bm_error_set(err, BM_ERR_SETUP,
                      "beads: bead %d overlaps wall %s by %.3g m at the start (limit %g of the "
                      "radius, contact.max_overlap_fraction)",
                      b->id[s->overlap_bead], s->walls[-1 - s->overlap_other].name,
                      s->overlap_value, s->def.max_overlap_fraction);
}

/* Listed beads (beads.list) must not overlap each other, a filled bead or a
 * wall: a case that places one 0.1 mm into a wall launches it at tens of
 * m/s. The tolerance, BM_LIST_OVERLAP_TOL of the smaller radius, is far
 * above the round-off of decimal positions (a double's 1e-16 of the
 * coordinate) and far below any overlap that matters (a Hertz force at
 * 1e-9 of the radius is 3e-14 of the force at 1e-3). The first listed bead
 * (lowest id) with an overlap, and its largest, are named. */
static bm_error_code check_listed_overlaps(const bm_sim *s, bm_error *err) {
  const bm_beads *b = &s->beads;
  const int n_list = s->def.n_beads;
  int who = INT_MAX, other = -1, wall = -1;
  double worst = 0.0;
  for (int i = 0; i < b->n && n_list > 0; ++i) {
    for (int32_t p = s->pairs.start[i]; p < s->pairs.start[i + 1]; ++p) {
      const int j = s->pairs.other[p];
      if (b->id[i] >= n_list && b->id[j] >= n_list) continue;
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += (b->x[3 * j + k] - b->x[3 * i + k]) * (b->x[3 * j + k] - b->x[3 * i + k]);
      const double overlap = b->radius[i] + b->radius[j] - sqrt(d2);
      if (!(overlap > BM_LIST_OVERLAP_TOL * fmin(b->radius[i], b->radius[j]))) continue;
      /* named by the listed one of lower id */
      int a = b->id[i], c = b->id[j];
      if (a >= n_list || (c < n_list && c < a)) { const int t = a; a = c; c = t; }
      if (a < who || (a == who && overlap > worst)) who = a, other = c, wall = -1, worst = overlap;
    }
    if (b->id[i] >= n_list) continue;
    for (int32_t p = s->wpairs.start[i]; p < s->wpairs.start[i + 1]; ++p) {
      const int w = s->wpairs.other[p];
      double nrm[3];
      const double overlap = b->radius[i] - bm_wall_distance_at(&s->walls[w], s->wall_axis[w], &b->x[3 * i], nrm);
      if (!(overlap > BM_LIST_OVERLAP_TOL * b->radius[i])) continue;
      if (b->id[i] < who || (b->id[i] == who && overlap > worst)) who = b->id[i], other = -1, wall = w, worst = overlap;
    }
  }
  if (who == INT_MAX) return BM_OK;
  const double r = b->radius[s->index_of_id[who]];
  if (wall >= 0)
    return bm_error_set(err, BM_ERR_CASE,
                        "beads.list.%d: the bead overlaps wall %s by %.3g m (%.3g of its radius): "
                        "listed beads must not overlap a wall", who, s->walls[wall].name, worst, worst / r);
  if (other < n_list)
    return bm_error_set(err, BM_ERR_CASE,
                        "beads.list.%d: the bead overlaps beads.list.%d by %.3g m (%.3g of the smaller "
                        "radius): listed beads must not overlap", who, other, worst,
                        worst / fmin(r, b->radius[s->index_of_id[other]]));
  return bm_error_set(err, BM_ERR_CASE,
                      "beads.list.%d: the bead overlaps filled bead %d by %.3g m: listed beads must "
                      "not overlap", who, other, worst);
}

/* The agitator's fastest surface: pin tips, disc rims or the shaft, m/s. */
static double tip_speed(const bm_mill_def *m) {
  if (!m->enabled) return 0.0;
  double r = 0.5 * m->shaft_diameter_m;
  if (m->n_pin_rows > 0 && m->pin_reach_m > r) r = m->pin_reach_m;
  for (int k = 0; k < m->n_discs; ++k)
    if (0.5 * m->discs[k].diameter_m > r) r = 0.5 * m->discs[k].diameter_m;
  return fabs(m->speed_rpm) * 2.0 * BM_PI / 60.0 * r;
}

int bm_auto_steps_per_contact(bm_contact_model model, double e) {
  /* measured: tests/test_timestep.c; an e between two rows takes the lower's */
  static const double at[] = {0.95, 0.9, 0.8, 0.7, 0.5, 0.3};
  static const int hertz[] = {8, 10, 12, 12, 25, 30, 40}, linear[] = {10, 20, 20, 30, 50, 70, 80};
  const int *n = model == BM_CONTACT_LINEAR ? linear : hertz;
  int k = 0;
  while (k < 6 && !(e >= at[k])) ++k;
  return n[k];
}

/* The smallest restitution of the case's interactions. */
static double smallest_restitution(const bm_sim_def *d) {
  double e = d->default_interaction.restitution;
  for (int i = 0; i < d->n_interactions; ++i)
    if (d->interactions[i].restitution < e) e = d->interactions[i].restitution;
  return e;
}

double bm_sim_def_auto_dt(const bm_sim_def *d, double *impact_speed_m_s, bm_error *err) {
  bm_sim_def e = *d;
  e.dt_s = 1e-9; /* any step: the empty simulation only holds materials, walls and law */
  bm_sim *s = bm_sim_new_empty(&e, err);
  if (!s) return NAN;
  double v = d->impact_speed_m_s;
  const double tip = tip_speed(&d->mill);
  if (!(v > 0.0)) {
    for (int i = 0; i < d->n_beads; ++i) {
      const double w = 2.0 * bead_speed(d->beads[i].velocity_m_s);
      if (w > v) v = w;
    }
    if (2.0 * d->fill.speed_m_s > v) v = 2.0 * d->fill.speed_m_s;
    const double fall = sqrt(2.0 * bead_speed(d->gravity_m_s2) *
                             (d->mill.enabled ? d->mill.chamber_diameter_m : 0.0));
    if (fall > v) v = fall;
    if (v < 0.1) v = 0.1;
  }
  if (tip > v) v = tip;
  /* the beads' sizes and materials: the fill's and the listed ones */
  double tc = INFINITY;
  const int filled = d->fill.count > 0 || d->fill.bulk_volume_m3 > 0.0;
  const int n_fill = filled ? (d->fill.n_sizes > 0 ? d->fill.n_sizes : 1) : 0;
  for (int i = 0; i < n_fill + d->n_beads; ++i) {
    const char *mat = i < n_fill ? d->fill.material : d->beads[i - n_fill].material;
    double diam = i < n_fill ? (d->fill.n_sizes > 0 ? d->fill.sizes[i].diameter_m : d->fill.diameter_m)
                             : d->beads[i - n_fill].diameter_m;
    if (i >= n_fill && !(diam > 0.0)) diam = d->fill.diameter_m;
    if (i >= n_fill && !mat[0]) mat = d->fill.material;
    const int m = mat[0] ? bm_materials_find(&s->mat, mat) : 0;
    if (m < 0 || !(diam > 0.0)) continue;
    const double r = 0.5 * diam, mass = s->mat.def[m].density_kg_m3 * 4.0 / 3.0 * BM_PI * r * r * r;
    double t = bm_contact_duration(&s->law, &s->mat.pair[m][m], 0.5 * r, 0.5 * mass, v);
    if (t < tc) tc = t;
    for (int w = 0; w < s->n_walls; ++w) {
      t = bm_contact_duration(&s->law, &s->mat.pair[m][s->walls[w].material], r, mass, v);
      if (t < tc) tc = t;
    }
  }
  bm_sim_free(s);
  if (impact_speed_m_s) *impact_speed_m_s = v;
  const int steps = bm_auto_steps_per_contact(d->contact_model, smallest_restitution(d));
  if (!isfinite(tc)) tc = 1.1e-6 * steps; /* no beads: the seed's step */
  const double dt = tc / steps;
  const double scale = pow(10.0, floor(log10(dt)) - 1.0); /* two significant digits, down */
  return floor(dt / scale * (1.0 + 1e-12)) * scale;
}

/* The parts of a simulation that come from the definition alone: materials,
 * walls, law; no beads yet. */
bm_sim *bm_sim_new_empty(const bm_sim_def *def, bm_error *err) {
  if (err) { err->code = BM_OK; err->message[0] = '\0'; }
  if (bm_sim_def_check(def, err)) return NULL;
  bm_sim *s = calloc(1, sizeof *s);
  if (!s) {
    bm_error_set(err, BM_ERR_MEMORY, "out of memory creating the simulation");
    return NULL;
  }
  s->def = *def;
  s->def.beads = NULL;
  s->mesh_reach = mesh_reach(def);
  if (def->dt_s == BM_AUTO) {
    s->def.dt_s = bm_sim_def_auto_dt(def, &s->auto_impact_speed, err);
    if (!(s->def.dt_s > 0.0) && err && err->code == BM_OK) /* no set-up error: no step */
      bm_error_set(err, BM_ERR_TIMESTEP, "run.dt_s: auto finds no step > 0 at the fastest "
                   "expected impact, %g m/s: check the beads' velocities and "
                   "contact.impact_speed_m_s", s->auto_impact_speed);
    if (!(s->def.dt_s > 0.0) || bm_sim_def_check_steps(def, s->def.dt_s, err)) {
      free(s);
      return NULL;
    }
    def = &s->def;
  }
  s->dt = def->dt_s;
  s->threads = def->threads > 0 ? def->threads : omp_get_max_threads();
  s->threads_made = s->threads;
  s->records = def->record_contacts ? 1 : 0;
  s->stats_on = 1;
  s->escaped_bead = s->overlap_bead = -1;
  s->sort_every = 16;
  for (int k = 0; k < 3; ++k) s->gravity[k] = def->gravity_m_s2[k];
  s->law.model = def->contact_model;
  s->law.linear_kn = def->linear_stiffness_n_m;
  s->law.linear_kt_ratio = def->linear_tangential_ratio;
  s->law.dt = def->dt_s;
  bm_error_code rc = bm_materials_init(&s->mat, def, err);
  if (!rc) rc = setup_walls(s, err);
  if (!rc) rc = bm_slurry_init(&s->slurry, def, &s->frame, err);
  if (!rc && (bm_events_init(&s->events, s->threads_made) || setup_wear(s)))
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  /* the drift a steady window may show: the error the run aims at, or 3 % */
  s->events.drift_tolerance = def->stats.target_rel_error > 0.0 ? def->stats.target_rel_error : 0.03;
  if (rc) {
    bm_sim_free(s);
    return NULL;
  }
  return s;
}

/* With the beads in place: skin, time-step check, first lists. */
bm_error_code bm_sim_finish_setup(bm_sim *s, bm_error *err) {
  double dmin = INFINITY;
  for (int i = 0; i < s->beads.n; ++i)
    if (2.0 * s->beads.radius[i] < dmin) dmin = 2.0 * s->beads.radius[i];
  s->skin = skin_of(s->def.skin_m, dmin);
  /* the pins may move as far as the beads between rebuilds of the wall list */
  s->wall_sweep = s->skin;
  s->wall_sweep_radius = 0.0;
  for (int w = 0; w < s->n_walls; ++w)
    s->wall_sweep_radius = fmax(s->wall_sweep_radius, bm_wall_sweep_radius(&s->walls[w], &s->frame));
  bm_error_code rc = check_timestep(s, err);
  const double rmax = bm_beads_largest_radius(&s->beads, s->threads);
  if (!rc && s->n_meshes > 0 && rmax + s->skin > s->mesh_reach * (1.0 + 1e-12))
    rc = bm_error_set(err, BM_ERR_SETUP, "walls.meshes: beads of radius %g m with a skin of %g m reach "
                      "beyond the %g m the meshes were binned for", rmax, s->skin, s->mesh_reach);
  const size_t n = (size_t)(s->beads.n > 0 ? s->beads.n : 1);
  if (s->slurry.enabled && !(s->drag_work = calloc(n, sizeof(double))))
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  s->order = malloc(sizeof(int32_t) * n);
  s->inverse = malloc(sizeof(int32_t) * n);
  s->index_of_id = malloc(sizeof(int32_t) * n);
  s->wall_blocks = malloc(sizeof(bm_wall_sums) * (n / BM_WALL_BLOCK + 1));
  if (!s->batch) s->batch = calloc((size_t)s->threads_made, sizeof *s->batch);
  if (!rc && (!s->order || !s->inverse || !s->index_of_id || !s->wall_blocks || !s->batch))
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  if (!rc && bm_events_alloc_beads(&s->events, s->beads.n))
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  if (!rc) bm_sim_start_stats(s);
  if (!rc)
    for (int i = 0; i < s->beads.n; ++i) s->index_of_id[s->beads.id[i]] = i;
  char what[160];
  const int lost = rc ? -1 : find_lost_bead(s, 0, what, sizeof what);
  if (lost >= 0) {
    const double *x = &s->beads.x[3 * lost];
    rc = bm_error_set(err, BM_ERR_SETUP, "bead %d at (%.6g, %.6g, %.6g) m %s", s->beads.id[lost],
                      x[0], x[1], x[2], what);
  }
  if (!rc && bm_sim_rebuild(s)) rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory");
  return rc;
}

bm_sim *bm_sim_create(const bm_sim_def *def, bm_error *err) {
  bm_sim *s = bm_sim_new_empty(def, err);
  if (!s) return NULL;
  bm_error_code rc = setup_beads(s, def, err);
  s->agitator_omega = bm_sim_agitator_speed_at(s, 0.0);
  if (!rc) rc = bm_sim_finish_setup(s, err);
  if (!rc && def->refuse_list_overlaps) rc = check_listed_overlaps(s, err);
  if (!rc) {
    s->stats_on = 0; /* contacts present at the start are not collisions */
    bm_sim_compute_forces(s);
    s->stats_on = 1;
    bm_sim_clear_drag_work(s);
    rc = check_initial_overlaps(s, err);
    if (!rc && s->escaped_bead >= 0)
      rc = bm_error_set(err, BM_ERR_SETUP, "beads: bead %d at (%.6g, %.6g, %.6g) m starts behind wall %s",
                        s->beads.id[s->escaped_bead], s->beads.x[3 * s->escaped_bead],
                        s->beads.x[3 * s->escaped_bead + 1], s->beads.x[3 * s->escaped_bead + 2],
                        s->walls[s->escaped_wall].name);
  }
  if (rc) {
    bm_sim_free(s);
    return NULL;
  }
  return s;
}

void bm_sim_free(bm_sim *s) {
  if (!s) return;
  bm_beads_free(&s->beads);
  bm_pairlist_free(&s->pairs);
  bm_pairlist_free(&s->wpairs);
  bm_pairlist_free(&s->wkeep);
  for (int k = 0; k < 2; ++k) {
    bm_contact_set_free(&s->carry[k]);
    bm_contact_set_free(&s->remap[k]);
  }
  bm_cells_free(&s->cells);
  bm_events_free(&s->events);
  bm_wear_free(&s->wear);
  free(s->order);
  free(s->drag_work);
  if (s->batch)
    for (int t = 0; t < s->threads_made; ++t) {
      free(s->batch[t].job);
      free(s->batch[t].col);
    }
  free(s->batch);
  free(s->wall_blocks);
  free(s->inverse);
  free(s->index_of_id);
  for (int k = 0; k < s->n_meshes; ++k) bm_mesh_wall_free(&s->meshes[k]);
  bm_mesh_memos_free(&s->mesh_memos);
  free(s);
}

/* Translational and rotational kinetic energy of the beads, J. */
static double kinetic_energy(const bm_sim *s) {
  const bm_beads *b = &s->beads;
  double e = 0.0;
  for (int i = 0; i < b->n; ++i) {
    const double *v = &b->v[3 * i], *w = &b->w[3 * i];
    e += 0.5 * (bm_dot(v, v) / b->inv_mass[i] + bm_dot(w, w) / b->inv_inertia[i]);
  }
  return e;
}

/* W: given, or the powder in the slurry that fills the free volume. */
static double sample_mass(const bm_sim *s) {
  const bm_slurry_def *sd = &s->def.slurry;
  if (sd->sample_mass_kg > 0.0) return sd->sample_mass_kg;
  if (!s->def.mill.enabled || !(sd->solids_mass_fraction > 0.0)) return 0.0;
  double beads = 0.0;
  for (int i = 0; i < s->beads.n; ++i) beads += 4.0 / 3.0 * BM_PI * pow(s->beads.radius[i], 3.0);
  const double v = bm_sim_free_volume(s, NULL) - beads;
  return v > 0.0 ? sd->solids_mass_fraction * sd->density_kg_m3 * v : 0.0;
}

void bm_sim_start_stats(bm_sim *s) {
  const double interval = bm_stats_def_sample_interval_s(&s->def);
  int64_t per_row = bm_steps_bounded(round(interval / s->dt));
  if (per_row < 1) per_row = 1;
  const double warmup = bm_stats_def_warmup_s(&s->def);
  const int auto_window = isnan(warmup);
  int64_t rows = auto_window ? 0 : bm_steps_bounded(ceil(warmup / s->dt / (double)per_row - 1e-9));
  if (rows < 0) rows = 0;
  bm_events_reset(&s->events, per_row, s->step + rows * per_row, s->dt, sample_mass(s), auto_window,
                  s->def.stats.min_impact_energy_j);
  s->events.stats.window_time = s->time + (double)(rows * per_row) * s->dt;
  bm_wear_reset(&s->wear, auto_window, s->def.stats.min_impact_energy_j);
  s->events.stats.drag_work_start = bm_sim_drag_work(s);
  s->events.stats.last_torque = s->agitator_torque;
  s->events.stats.last_power = s->agitator_torque * s->agitator_omega;
  for (int k = 0; k < 3; ++k) s->events.stats.last_force[k] = s->chamber_force[k];
  /* contacts under way count their work from now */
  for (int k = 0; k < 2; ++k) {
    bm_pairlist *l = k ? &s->wpairs : &s->pairs;
    for (int part = 0; part < l->n_parts; ++part)
      for (int32_t q = 0; q < l->cur[part].n; ++q) l->cur[part].cs[q].work = 0.0;
  }
}

static void check_stops(bm_sim *s, int bad) {
  const bm_beads *b = &s->beads;
  if (bad >= 0) {
    s->status = BM_STATUS_NON_FINITE;
    snprintf(s->detail, sizeof s->detail, "bead %d has a non-finite position or velocity at t = %.9g s",
             b->id[bad], s->time);
  } else if (s->escaped_bead >= 0) {
    int i = s->escaped_bead;
    s->status = BM_STATUS_BEAD_ESCAPED;
    snprintf(s->detail, sizeof s->detail, "bead %d at (%.6g, %.6g, %.6g) m crossed wall %s at t = %.9g s",
             b->id[i], b->x[3 * i], b->x[3 * i + 1], b->x[3 * i + 2], s->walls[s->escaped_wall].name,
             s->time);
  } else if (s->overlap_bead >= 0) {
    int i = s->overlap_bead;
    s->status = BM_STATUS_OVERLAP_TOO_LARGE;
    if (s->overlap_other >= 0)
      snprintf(s->detail, sizeof s->detail,
               "beads %d and %d overlap by %.3g m at t = %.9g s (limit %g of the radius): "
               "lower run.dt_s or check the set-up", b->id[i], b->id[s->overlap_other],
               s->overlap_value, s->time, s->def.max_overlap_fraction);
    else
      snprintf(s->detail, sizeof s->detail,
               "bead %d overlaps wall %s by %.3g m at t = %.9g s (limit %g of the radius): "
               "lower run.dt_s or check the set-up", b->id[i], s->walls[-1 - s->overlap_other].name,
               s->overlap_value, s->time, s->def.max_overlap_fraction);
  }
}

/* Stop the run when a bead has left it (find_lost_bead): 1 then. */
static int stop_lost(bm_sim *s) {
  char what[160];
  const int i = find_lost_bead(s, 1, what, sizeof what);
  if (i < 0) return 0;
  const double *x = &s->beads.x[3 * i];
  s->status = BM_STATUS_BEAD_ESCAPED;
  snprintf(s->detail, sizeof s->detail, "bead %d at (%.6g, %.6g, %.6g) m %s, in the step from t = %.9g s",
           s->beads.id[i], x[0], x[1], x[2], what, s->time);
  return 1;
}

bm_status bm_sim_step(bm_sim *s, int64_t n) {
  const double half_skin2 = 0.25 * s->skin * s->skin;
  /* ahead: this step's first half was done with the last step's second
   * (bm_integrate_between), with over_ahead its result */
  int ahead = 0, over_ahead = 0;
  for (int64_t k = 0; k < n && s->status == BM_STATUS_RUNNING; ++k) {
    if (s->interrupt && !ahead) { /* a step begun goes to its end */
      s->status = BM_STATUS_INTERRUPTED;
      snprintf(s->detail, sizeof s->detail, "interrupted at t = %.9g s", s->time);
      break;
    }
    double t0 = omp_get_wtime();
    /* a bead moved more than half the skin: the lists anew */
    const int moved = ahead ? over_ahead : bm_integrate_first_half(&s->beads, s->dt, half_skin2, s->threads, bead_split(s));
    ahead = 0;
    s->profile.integrate_s += omp_get_wtime() - t0;
    if (moved && stop_lost(s)) break; /* before its cells are built */
    if (moved && bm_sim_rebuild(s)) {
      s->status = BM_STATUS_NO_MEMORY; /* cannot go on without lists */
      snprintf(s->detail, sizeof s->detail, "out of memory rebuilding the neighbour list");
      s->lists_lost = 1; /* the list was being rebuilt in place: no checkpoint from it */
      break;
    }
    /* the agitator turns with the speed of mid-step, then stands at the new
     * time's speed for the forces */
    const double t_old = s->time;
    s->step++;
    s->time = s->time_base + (double)(s->step - s->step_base) * s->dt;
    if (s->def.mill.enabled) {
      s->agitator_angle += s->dt * bm_sim_agitator_speed_at(s, 0.5 * (t_old + s->time));
      s->agitator_omega = bm_sim_agitator_speed_at(s, s->time);
      bm_sim_update_walls(s);
      if (walls_moved(s) && rebuild_walls(s)) {
        s->status = BM_STATUS_NO_MEMORY;
        snprintf(s->detail, sizeof s->detail, "out of memory rebuilding the wall list");
        s->lists_lost = 1;
        break;
      }
    }
    bm_sim_compute_forces(s);
    if (s->pairs.state_lost || s->wpairs.state_lost) {
      s->status = BM_STATUS_NO_MEMORY; /* a contact could not keep its state */
      snprintf(s->detail, sizeof s->detail, "out of memory for the contact state at t = %.9g s", s->time);
      s->lists_lost = 1;
      break;
    }
    t0 = omp_get_wtime();
    /* The next step's first half with this one's second, in one pass over
     * the beads, where nothing reads the state between them: not on the
     * call's last step (the caller reads it), nor where this step stops the
     * run (a bead escaped or overlapping too far, an interrupt) or closes a
     * statistics row (the kinetic energy), nor where a checkpoint may follow. */
    const int fuse = !bm_integrate_kicks_split() && k + 1 < n && !s->interrupt && s->escaped_bead < 0 &&
                     s->overlap_bead < 0 && !(s->stats_on && bm_events_row_due(&s->events, s->step));
    /* bead_split(s) now: a rebuild may have split anew */
    const int bad = fuse ? bm_integrate_between(&s->beads, s->dt, half_skin2, s->threads, bead_split(s), &over_ahead)
                         : bm_integrate_second_half(&s->beads, s->dt, s->threads, bead_split(s));
    ahead = fuse && bad < 0;
    if (fuse && bad >= 0) s->lists_lost = 1; /* some beads half a step on: no checkpoint from it */
    double t1 = omp_get_wtime();
    s->profile.integrate_s += t1 - t0;
    if (s->stats_on) {
      bm_events_step(&s->events, s->step, s->dt, s->agitator_torque,
                     s->agitator_torque * s->agitator_omega, s->chamber_force, s->threads);
      if (bm_events_row_due(&s->events, s->step)) {
        /* the row's wear into its block: sums are exact, so when is free */
        bm_wear_flush(&s->wear, s->events.n_rows / BM_MSER_BATCH);
        bm_events_close_row(&s->events, s->time, kinetic_energy(s), bm_sim_drag_work(s));
      }
    }
    s->profile.statistics_s += omp_get_wtime() - t1;
    check_stops(s, bad);
  }
  return s->status;
}

void bm_sim_interrupt(bm_sim *s) { s->interrupt = 1; }
bm_status bm_sim_status(const bm_sim *s) { return s->status; }
const bm_sim_def *bm_sim_definition(const bm_sim *s) { return &s->def; }
const char *bm_sim_status_detail(const bm_sim *s) { return s->detail; }
double bm_sim_time(const bm_sim *s) { return s->time; }
int64_t bm_sim_steps(const bm_sim *s) { return s->step; }
double bm_sim_dt(const bm_sim *s) { return s->dt; }
int bm_sim_threads(const bm_sim *s) { return s->threads; }

bm_error_code bm_sim_set_threads(bm_sim *s, int threads, bm_error *err) {
  if (err) { err->code = BM_OK; err->message[0] = '\0'; }
  if (threads < 1 || threads > s->threads_made)
    return bm_error_set(err, BM_ERR_CASE, "threads: %d is not from 1 to %d (the count the run was made with)",
                        threads, s->threads_made);
  s->threads = threads;
  /* one part per thread, as a rebuild makes them */
  if (bm_pairlist_resplit(&s->pairs, threads, 1) || bm_pairlist_resplit(&s->wpairs, threads, BM_WALL_BLOCK)) {
    s->status = BM_STATUS_NO_MEMORY;
    snprintf(s->detail, sizeof s->detail, "out of memory moving the contact states to %d threads", threads);
    s->lists_lost = 1;
    return bm_error_set(err, BM_ERR_MEMORY, "%s", s->detail);
  }
  return BM_OK;
}
bm_timestep_report bm_sim_timestep(const bm_sim *s) { return s->timestep; }
int bm_sim_bead_count(const bm_sim *s) { return s->beads.n; }
const double *bm_sim_positions(const bm_sim *s) { return s->beads.x; }
const double *bm_sim_velocities(const bm_sim *s) { return s->beads.v; }
const double *bm_sim_angular_velocities(const bm_sim *s) { return s->beads.w; }
const double *bm_sim_radii(const bm_sim *s) { return s->beads.radius; }
const int32_t *bm_sim_ids(const bm_sim *s) { return s->beads.id; }
double bm_sim_bead_mass(const bm_sim *s, int i) { return 1.0 / s->beads.inv_mass[i]; }
int bm_sim_bead_index(const bm_sim *s, int32_t id) {
  return id >= 0 && id < s->beads.n ? s->index_of_id[id] : -1;
}
const double *bm_sim_forces(const bm_sim *s) { return s->beads.f; }
const uint8_t *bm_sim_materials(const bm_sim *s) { return s->beads.material; }

void bm_sim_coordination(const bm_sim *s, int32_t *out) {
  const bm_pairlist *l = &s->pairs, *wl = &s->wpairs;
  const int n = s->beads.n;
  for (int i = 0; i < n; ++i) out[i] = 0;
  /* the lists' owners are the bead indices of now (rebuilt after every sort) */
  for (int i = 0; i < n && i < l->n_owner; ++i)
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p)
      if (l->touching[p]) {
        out[i]++;
        out[l->other[p]]++;
      }
  for (int i = 0; i < n && i < wl->n_owner; ++i)
    for (int32_t p = wl->start[i]; p < wl->start[i + 1]; ++p) out[i] += wl->touching[p];
}
bm_profile bm_sim_profile(const bm_sim *s) { return s->profile; }
int bm_sim_wall_count(const bm_sim *s) { return s->n_walls; }
const char *bm_sim_wall_name(const bm_sim *s, int w) {
  return w >= 0 && w < s->n_walls ? s->walls[w].name : "?";
}

int bm_sim_mesh_count(const bm_sim *s) { return s->n_meshes; }

bm_error_code bm_sim_mesh_info(const bm_sim *s, int k, bm_mesh_info *info, bm_error *err) {
  if (k < 0 || k >= s->n_meshes)
    return bm_error_set(err, BM_ERR_ARGUMENT, "mesh %d: the case has %d", k, s->n_meshes);
  const bm_mesh_wall *w = &s->meshes[k];
  const bm_mesh_def *d = &s->def.meshes[k];
  memset(info, 0, sizeof *info);
  snprintf(info->name, sizeof info->name, "%s", d->name);
  info->file = d->file;
  info->triangles = w->n_tri;
  info->degenerate = w->degenerate;
  info->surfaces = w->n_surface;
  info->pieces = w->n_piece;
  info->turned_pieces = w->turned_pieces;
  info->first_turned_triangle = w->turned_first;
  for (int p = 0; p < w->n_piece; ++p)
    if (w->piece_closed[p]) info->closed_pieces++, info->solid_volume_m3 += w->piece_volume[p];
  bm_mesh_wall_edges(w, &info->open_edges, &info->nonmanifold_edges, &info->flipped_edges,
                     &info->first_bad_triangle);
  memcpy(info->lo_m, w->lo, sizeof info->lo_m);
  memcpy(info->hi_m, w->hi, sizeof info->hi_m);
  info->turning = d->turning;
  info->inside = d->inside;
  return BM_OK;
}

double bm_sim_free_volume(const bm_sim *s, double *overlap_m3) {
  if (overlap_m3) *overlap_m3 = s->free_overlap_m3;
  return s->free_volume_m3;
}

double bm_sim_def_free_volume(const bm_sim_def *def, double *overlap_m3, bm_error *err) {
  bm_sim *s = bm_sim_new_empty(def, err);
  if (!s) return NAN;
  const double v = bm_sim_free_volume(s, overlap_m3);
  bm_sim_free(s);
  return v;
}

bm_energy bm_sim_energy(const bm_sim *s) {
  bm_energy e = {0, 0, 0, 0};
  const bm_beads *b = &s->beads;
  for (int i = 0; i < b->n; ++i) {
    double m = 1.0 / b->inv_mass[i], inertia = 1.0 / b->inv_inertia[i];
    const double *v = &b->v[3 * i], *w = &b->w[3 * i], *x = &b->x[3 * i];
    e.kinetic_translational += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    e.kinetic_rotational += 0.5 * inertia * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    e.gravitational -= m * (s->gravity[0] * x[0] + s->gravity[1] * x[1] + s->gravity[2] * x[2]);
  }
  const bm_pairlist *l = &s->pairs;
  for (int i = 0; i < b->n; ++i)
    for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) {
      int j = l->other[p];
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        double d = b->x[3 * j + k] - b->x[3 * i + k];
        d2 += d * d;
      }
      double rsum = b->radius[i] + b->radius[j], delta = rsum - sqrt(d2);
      if (delta <= 0.0) continue;
      e.elastic += bm_contact_elastic_energy(&s->law, &s->mat.pair[b->material[i]][b->material[j]],
                                             b->radius[i] * b->radius[j] / rsum,
                                             1.0 / (b->inv_mass[i] + b->inv_mass[j]), delta);
    }
  const bm_pairlist *wl = &s->wpairs;
  for (int i = 0; i < b->n; ++i)
    for (int32_t p = wl->start[i]; p < wl->start[i + 1]; ++p) {
      double nrm[3];
      const bm_wall *w = &s->walls[wl->other[p]];
      double delta = b->radius[i] - bm_wall_distance_at(w, s->wall_axis[wl->other[p]], &b->x[3 * i], nrm);
      if (delta <= 0.0) continue;
      e.elastic += bm_contact_elastic_energy(&s->law, &s->mat.pair[b->material[i]][w->material],
                                             b->radius[i], 1.0 / b->inv_mass[i], delta);
    }
  return e;
}

int bm_sim_lost_beads(const bm_sim *s) {
  int lost = 0;
  const double dmax = 2.0 * bm_beads_largest_radius(&s->beads, s->threads);
  for (int i = 0; i < s->beads.n; ++i) {
    if (bead_lost(s, i, dmax, NULL, 0)) {
      ++lost;
      continue;
    }
    for (int w = 0; w < s->n_walls; ++w) {
      double nrm[3];
      if (bm_wall_distance_at(&s->walls[w], s->wall_axis[w], &s->beads.x[3 * i], nrm) < 0.0) {
        ++lost;
        break;
      }
    }
  }
  return lost;
}

void bm_sim_contact_counts(const bm_sim *s, int64_t *bead_bead, int64_t *bead_wall) {
  int64_t bb = 0, bw = 0;
  const bm_pairlist *l = &s->pairs, *wl = &s->wpairs;
  for (int32_t p = 0; p < l->n; ++p) bb += l->touching[p];
  for (int32_t p = 0; p < wl->n; ++p) bw += wl->touching[p];
  if (bead_bead) *bead_bead = bb;
  if (bead_wall) *bead_wall = bw;
}

void bm_sim_pair_counts(const bm_sim *s, int64_t *bead_pairs, int64_t *wall_pairs) {
  if (bead_pairs) *bead_pairs = s->pairs.n;
  if (wall_pairs) *wall_pairs = s->wpairs.n;
}

const bm_contact_record *bm_sim_take_contact_records(bm_sim *s, size_t *count) {
  /* The buffer is reused from the next step on: hand it out, then empty it. */
  *count = s->events.done.n;
  s->events.done.n = 0;
  return s->events.done.r;
}

double bm_sim_agitator_angle(const bm_sim *s) { return s->agitator_angle; }

void bm_sim_clear_drag_work(bm_sim *s) {
  if (s->drag_work) memset(s->drag_work, 0, sizeof(double) * (size_t)s->beads.n);
}

double bm_sim_drag_work(const bm_sim *s) {
  double w = 0.0;
  if (s->drag_work)
    for (int i = 0; i < s->beads.n; ++i) w += s->drag_work[i];
  return w;
}
double bm_sim_agitator_omega(const bm_sim *s) { return s->agitator_omega; }
double bm_sim_agitator_torque(const bm_sim *s) { return s->agitator_torque; }
double bm_sim_sample_mass(const bm_sim *s) { return s->events.stats.sample_mass; }
void bm_sim_collision_summary(const bm_sim *s, bm_collision_summary *out) {
  bm_events_summary(&s->events, out);
}
const bm_stats_row *bm_sim_stats_rows(const bm_sim *s, int *count) {
  *count = s->events.n_rows;
  return s->events.rows;
}
int bm_sim_stats_partial_row(const bm_sim *s, bm_stats_row *row) {
  return bm_events_partial_row(&s->events, s->time, kinetic_energy(s), bm_sim_drag_work(s), row);
}
void bm_sim_bead_impacts(const bm_sim *s, const double **events, const double **energy) {
  *events = s->events.bead_events;
  *energy = s->events.bead_energy;
}
const int64_t *bm_sim_spectra(const bm_sim *s) {
  /* the auto window's are summed from its blocks into scratch of the events */
  return bm_events_spectra((bm_events *)&s->events);
}

static void bead_speeds(const bm_sim *s, double *vmax, double *vmean) {
  double mx = 0.0, sum = 0.0;
  for (int i = 0; i < s->beads.n; ++i) {
    double v = bead_speed(&s->beads.v[3 * i]);
    sum += v;
    if (v > mx) mx = v;
  }
  *vmax = mx;
  *vmean = s->beads.n ? sum / s->beads.n : 0.0;
}

/* A step change keeps the clock: the time runs on from now. */
static void set_dt(bm_sim *s, double dt) {
  s->time_base = s->time;
  s->step_base = s->step;
  s->dt = s->law.dt = dt;
}

/* The stiff pair table with moduli times f, and the longest accurate step
 * for it: 15 steps per contact at 0.3 m/s (the speeds of settling), between
 * one and max_steps run steps. The restitution is kept. */
static void soften_contacts(bm_sim *s, const bm_materials *stiff, double f, double dt_run,
                            double max_steps) {
  s->mat = *stiff;
  for (int i = 0; i < s->mat.n; ++i)
    for (int j = 0; j <= s->mat.n; ++j) { /* the last: against a rigid wall */
      bm_pair_props *pp = &s->mat.pair[i][j < s->mat.n ? j : BM_RIGID];
      pp->y_star *= f;
      pp->g_star *= f;
      pp->gn_scale *= sqrt(f);
      pp->gt_scale *= sqrt(f);
    }
  double dt = max_steps * dt_run;
  for (int m = 0; m < s->mat.n; ++m) {
    double rmin = INFINITY, mass = 0.0;
    for (int i = 0; i < s->beads.n; ++i)
      if (s->beads.material[i] == m && s->beads.radius[i] < rmin) {
        rmin = s->beads.radius[i];
        mass = 1.0 / s->beads.inv_mass[i];
      }
    if (!isfinite(rmin)) continue;
    double tc = bm_contact_duration(&s->law, &s->mat.pair[m][m], 0.5 * rmin, 0.5 * mass, 0.3);
    for (int w = 0; w < s->n_walls; ++w) {
      double tw = bm_contact_duration(&s->law, &s->mat.pair[m][s->walls[w].material], rmin, mass, 0.3);
      if (tw < tc) tc = tw;
    }
    if (tc / 15.0 < dt) dt = tc / 15.0;
  }
  set_dt(s, dt < dt_run ? dt_run : dt);
}

/* The settling's moduli factor: 0.01, and for beads finer than
 * BM_SETTLE_FINE_DIAMETER_M (1.5 mm, the finest of the seed's) (d / 1.5 mm)^2.5
 * of that. A contact lasts as d f^-0.4, so the finer beds keep the settling
 * step of the 1.5 mm bed. Why: the settling's simulated time hardly shrinks
 * with the bead size (the charge creeps down round the shaft for some 50 ms
 * at 1 and 0.5 mm, 80 at 2 mm), so at a fixed softening a finer bed needs as
 * many steps as a coarse one, each (1.5 mm / d)^3 dearer. The overlaps under
 * the bed's weight grow as f^-2/3: 0.4 % of a diameter at the bottom of a
 * 0.5 mm bed, against 0.06 % at 0.01. d is the finest bead's diameter; 1.5 mm
 * and coarser beds settle as they did before there was a fine rule. */
static double settle_softening(const bm_sim *s, double *d_min) {
  double rmin = INFINITY;
  for (int i = 0; i < s->beads.n; ++i) rmin = fmin(rmin, s->beads.radius[i]);
  *d_min = 2.0 * rmin;
  if (!(*d_min < BM_SETTLE_FINE_DIAMETER_M)) return 0.01;
  return 0.01 * pow(*d_min / BM_SETTLE_FINE_DIAMETER_M, 2.5);
}

bm_error_code bm_sim_settle(bm_sim *s, double max_time_s, double still_speed_m_s,
                            bm_settle_report *rep, bm_error *err) {
  return bm_sim_settle_reporting(s, max_time_s, still_speed_m_s, NULL, NULL, rep, err);
}

bm_error_code bm_sim_settle_reporting(bm_sim *s, double max_time_s, double still_speed_m_s,
                                      bm_settle_progress progress, void *user,
                                      bm_settle_report *rep, bm_error *err) {
  const int64_t chunk = 500;
  const double dt_run = s->dt;
  /* Settle soft: the moduli divided by 100 make contacts last 100^0.4 = 6.3
   * times longer, so the step can be that much longer (15 steps per contact
   * at 0.3 m/s, the speeds of settling, at most 10 run steps); the
   * restitution is kept. Overlaps are 100^(2/3) = 22 times the stiff ones,
   * still below 0.1% of a diameter under a bed's weight; the moduli then come
   * back in steps (below). A viscous drag of rate 100/s takes the energy out.
   * Beads finer than 1.5 mm settle softer still (settle_softening), and their
   * step may be as many more run steps as their contact is longer. */
  const bm_materials stiff = s->mat;
  double d_min;
  const double soft = settle_softening(s, &d_min);
  const double max_steps = soft < 0.01 ? 10.0 * BM_SETTLE_FINE_DIAMETER_M / d_min : 10.0;
  soften_contacts(s, &stiff, soft, dt_run, max_steps);
  const double settle_dt = s->dt;
  s->agitator_hold = 1;
  s->agitator_omega = 0.0;
  s->settle_damping = 100.0;
  s->stats_on = 0;
  /* the forces of the first half kick, without the agitator and the slurry
   * the set-up computed them with: the bed is then the same whatever speed
   * the case that settles it runs at */
  bm_sim_compute_forces(s);
  /* Still: the mean bead speed below still_speed at every check of the last
   * 5 ms, after at least 10 ms (a bed that has to compact is faster than
   * that within half a millisecond of free fall). */
  const double t_min = 10e-3, hold_s = 5e-3;
  double vmax = 0.0, vmean = 0.0, still_since = -1.0;
  int still = 0;
  while (!still && s->time < max_time_s && s->status == BM_STATUS_RUNNING) {
    bm_sim_step(s, chunk);
    bead_speeds(s, &vmax, &vmean);
    if (progress) {
      const bm_settle_report now = {s->time, s->step, vmax, vmean, settle_dt};
      progress(&now, user);
    }
    if (vmean >= still_speed_m_s) still_since = -1.0;
    else if (still_since < 0.0) still_since = s->time;
    still = still_since >= 0.0 && s->time - still_since >= hold_s && s->time >= t_min;
  }
  /* back to the true moduli by steps of sqrt(10), so the overlaps shrink
   * gently and the drag takes what they release: the powers 10^(-k/2) above
   * the settling's factor (four from 0.01; seven from a 0.5 mm bed's) */
  double stages[24];
  int n_stages = 0;
  for (int k = 20; k > 4; --k) {
    const double f = pow(10.0, -0.5 * k);
    if (f > soft * (1.0 + 1e-9)) stages[n_stages++] = f;
  }
  if (soft < 0.01) stages[n_stages++] = 0.01;
  const double top[4] = {0.0316227766, 0.1, 0.316227766, 1.0};
  for (int k = 0; k < 4; ++k) stages[n_stages++] = top[k];
  for (int k = 0; k < n_stages && s->status == BM_STATUS_RUNNING; ++k) {
    soften_contacts(s, &stiff, stages[k], dt_run, max_steps);
    bm_sim_step(s, chunk);
  }
  s->mat = stiff;
  set_dt(s, dt_run);
  bead_speeds(s, &vmax, &vmean);
  if (rep) *rep = (bm_settle_report){s->time, s->step, vmax, vmean, settle_dt};
  s->agitator_hold = 0;
  s->settle_damping = 0.0;
  s->stats_on = 1;
  if (s->status != BM_STATUS_RUNNING)
    return bm_error_set(err, s->status == BM_STATUS_NO_MEMORY ? BM_ERR_MEMORY : BM_ERR_SETUP,
                        "settling the beads stopped: %s: %s",
                        bm_status_name(s->status), s->detail);
  if (!still)
    return bm_error_set(err, BM_ERR_SETUP,
                        "the beads did not settle in %g s: their mean speed is still %.3g m/s "
                        "(the fastest %.3g m/s; still means a mean below %g m/s)",
                        max_time_s, vmean, vmax, still_speed_m_s);
  /* a fresh start from the settled bed */
  s->time = s->time_base = 0.0;
  s->step = s->step_base = 0;
  s->agitator_omega = bm_sim_agitator_speed_at(s, 0.0);
  s->stats_on = 1;
  bm_sim_start_stats(s);
  /* the profile describes the run; the rebuild count stays (it times the sorts) */
  const int64_t rebuilds = s->profile.rebuilds;
  memset(&s->profile, 0, sizeof s->profile);
  s->profile.rebuilds = rebuilds;
  return BM_OK;
}

int bm_threads_available(void) {
#ifdef _OPENMP
  return 1;
#else
  return 0;
#endif
}

/* The window's wear sums, the pending ones flushed into the block under way. */
static const int64_t *wear_window(bm_sim *s, double *duration_s) {
  bm_collision_summary cs;
  bm_events_summary(&s->events, &cs);
  *duration_s = cs.measured_s;
  if (bm_wear_flush(&s->wear, s->events.n_rows / BM_MSER_BATCH)) return NULL;
  return bm_wear_window(&s->wear, bm_events_window_block(&s->events));
}

int bm_sim_wear_parts(const bm_sim *sim, bm_wear_part_summary *out, int max) {
  bm_sim *s = (bm_sim *)sim; /* the flush changes no figure */
  if (s->wear.n_parts == 0 || max < s->wear.n_parts) return s->wear.n_parts;
  double t;
  const int64_t *sums = wear_window(s, &t);
  if (!sums) return 0;
  bm_wear_parts_summary(&s->wear, sums, t, out);
  return s->wear.n_parts;
}

bm_error_code bm_sim_write_wear(const bm_sim *sim, const char *dir, bm_error *err) {
  bm_sim *s = (bm_sim *)sim;
  if (s->wear.n_parts == 0) return BM_OK;
  double t;
  const int64_t *sums = wear_window(s, &t);
  if (!sums) return bm_error_set(err, BM_ERR_MEMORY, "wear: out of memory");
  char a[4096], b[4096], c[4096];
  snprintf(a, sizeof a, "%s/wear.csv", dir);
  snprintf(b, sizeof b, "%s/wear_parts.csv", dir);
  snprintf(c, sizeof c, "%s/spectra_parts.csv", dir);
  return bm_wear_write(&s->wear, sums, t, a, b, c, err) ? err->code : BM_OK;
}
