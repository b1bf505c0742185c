/* Internal: one contact's life, the steps every kind of contact shares: bead
 * pairs (src/engine/contact.c), the analytic walls (src/mill/walls.c) and any
 * wall kind to come. A contact lives while its overlap is > 0:
 *   onset      a collision event (the approach speed), the track begun;
 *   continuing the work summed by the trapezoid rule, the track's maxima;
 *   end        the last half-step of work, an end event (the dissipated
 *              energy), a bm_contact_record when records are kept.
 * Its state (spring, last forces, work) is read from the part's current
 * stream and written to the next, both in pair order (src/engine/neighbor.h);
 * the caller keeps the cursors and the sums, so that the order of every sum
 * stays the caller's (results repeat at any thread count). */
#ifndef BM_CONTACT_LIFE_H
#define BM_CONTACT_LIFE_H

#include <stdint.h>
#include <string.h>

#include "core/vec.h"
#include "engine/contact_law.h"
#include "engine/neighbor.h"
#include "stats/events.h"

/* What the steps of a life need from the pass: where its events go, and the
 * step. One per thread of a pass. */
typedef struct bm_contact_life {
  bm_events *events;
  int thread;       /* the thread's event buffer */
  int stats;        /* push onset and end events */
  int records;      /* push a bm_contact_record when a contact ends */
  double time;      /* s, this step's */
  double h;         /* s, the step */
} bm_contact_life;

/* Onset data of a contact touching for the first time: time, contact point
 * xc, the centres' relative speed v. */
static inline void bm_track_begin(bm_contact_track *tr, double time, const double xc[3], double v,
                                  double delta, const bm_contact_out *out) {
  tr->t_begin = time;
  for (int k = 0; k < 3; ++k) tr->x_begin[k] = (float)xc[k];
  tr->vn_begin = (float)out->vn;
  tr->vt_begin = (float)sqrt(out->vt2);
  tr->v_begin = (float)v;
  tr->max_overlap = (float)delta;
  tr->max_fn = (float)out->fn;
}

static inline void bm_track_continue(bm_contact_track *tr, double delta, const bm_contact_out *out) {
  if (delta > tr->max_overlap) tr->max_overlap = (float)delta;
  if (out->fn > tr->max_fn) tr->max_fn = (float)out->fn;
}

/* The power of a contact's forces on the relative motion, W, from what the
 * pair list keeps of them (src/engine/neighbor.h): -fj.(v_a - v_b) + ti.w_a +
 * tj.w_b - pw, with vb, wb, tj NULL for a wall (pw: the power of the
 * wall's own motion, F.v_wall + M.omega). A contact's work over a step is
 * the trapezoid (h/2) (P_old + P_new), both at the half-step velocities and
 * each with the forces, lever arms and wall motion of its own step: that is
 * velocity Verlet's own energy balance, exact for an isolated pair.
 * bm_contact_power_dv: a bead pair's, from the centres' relative velocity
 * dv = v_a - v_b (the same arithmetic). */
static inline __attribute__((always_inline)) double
bm_contact_power_dv(const double fj[3], const double ti[3], const double tj[3], double pw,
                    const double dv[3], const double wa[3], const double wb[3]) {
  double p = ti[0] * wa[0] + ti[1] * wa[1] + ti[2] * wa[2] - pw;
  p -= fj[0] * dv[0] + fj[1] * dv[1] + fj[2] * dv[2];
  p += tj[0] * wb[0] + tj[1] * wb[1] + tj[2] * wb[2];
  return p;
}

static inline double bm_contact_power(const double fj[3], const double ti[3], const double *tj,
                                      double pw, const double va[3], const double *vb,
                                      const double wa[3], const double *wb) {
  if (vb) {
    const double dv[3] = {va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]};
    return bm_contact_power_dv(fj, ti, tj, pw, dv, wa, wb);
  }
  double p = ti[0] * wa[0] + ti[1] * wa[1] + ti[2] * wa[2] - pw;
  p -= fj[0] * va[0] + fj[1] * va[1] + fj[2] * va[2];
  return p;
}

/* The record of a contact that ended at t_end; vrel and n as at the end. */
static inline bm_contact_record bm_track_record(const bm_contact_track *tr, int32_t a, int32_t b,
                                                int32_t kind, double mass_a, double mass_b,
                                                double t_end, const double vrel[3],
                                                const double n[3], double work) {
  const double vn = bm_dot(vrel, n);
  const double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
  bm_contact_record r;
  memset(&r, 0, sizeof r); /* padding too: records compare and are written whole */
  r.a = a;
  r.b = b;
  r.kind = kind;
  r.t_begin_s = tr->t_begin;
  r.t_end_s = t_end;
  for (int k = 0; k < 3; ++k) r.x_begin_m[k] = tr->x_begin[k];
  r.mass_a_kg = mass_a;
  r.mass_b_kg = mass_b;
  r.max_overlap_m = tr->max_overlap;
  r.max_normal_force_n = tr->max_fn;
  r.vn_begin_m_s = tr->vn_begin;
  r.vt_begin_m_s = tr->vt_begin;
  r.v_begin_m_s = tr->v_begin;
  r.vn_end_m_s = vn;
  r.vt_end_m_s = bm_norm(vt);
  r.dissipated_j = -work;
  return r;
}

/* The state read of a listed pair: its index in the current stream if it
 * touched last step (was), else -1; the stream cursor r moves past it. */
static inline int32_t bm_contact_life_read(int was, int32_t *r) {
  const int32_t old = was ? *r : -1;
  *r += was;
  return old;
}

/* A touching contact's work since onset after this step, J: the old work and
 * the old step's power p_old (not read for a new contact, was = 0), and this
 * step's p_new, by the trapezoid rule over h. */
static inline __attribute__((always_inline)) double
bm_contact_life_work(int was, double work_old, double p_old, double p_new, double h) {
  return (was ? work_old : 0.0) + 0.5 * h * ((was ? p_old : 0.0) + p_new);
}

/* Onset: a collision event between a (bead index) and b (bead index, or -1 -
 * wall) of kind (bm_event_kind) with mass (2 m* for beads, m for a wall), the
 * centres' relative speed v and the contact's first evaluation out; and, when
 * tracking (tr not NULL), the track begun at the contact point x + lever n. */
static inline void bm_contact_life_begin(const bm_contact_life *life, int32_t a, int32_t b,
                                         int32_t kind, double mass, double v,
                                         const bm_contact_out *out, double delta,
                                         const double x[3], double lever, const double n[3],
                                         bm_contact_track *tr) {
  if (life->stats) {
    const bm_event_item it = {.a = a, .b = b, .kind = kind, .end = 0, .mass = mass, .v = v,
                              .vn = out->vn};
    bm_events_push(life->events, life->thread, &it);
  }
  if (tr) {
    const double xc[3] = {x[0] + lever * n[0], x[1] + lever * n[1], x[2] + lever * n[2]};
    bm_track_begin(tr, life->time, xc, v, delta, out);
  }
}

/* A continuing contact: when tracking, the old track carried with this
 * step's overlap and force. */
static inline void bm_contact_life_continue(bm_contact_track *tr, const bm_contact_track *old,
                                            double delta, const bm_contact_out *out) {
  if (tr) {
    *tr = *old;
    bm_track_continue(tr, delta, out);
  }
}

/* End: the contact (state c, the last step's) came apart. Adds the last half
 * of its last step's work (p_last: bm_contact_power of c at this step's
 * velocities), pushes the end event, returns the work since onset, J. The
 * caller then adds the record when life->records (bm_contact_life_record:
 * its inputs cost, so they are made only then). */
static inline double bm_contact_life_end(const bm_contact_life *life, int32_t a, int32_t b,
                                         int32_t kind, const bm_contact_state *c, double p_last) {
  const double work = c->work + 0.5 * life->h * p_last;
  if (life->stats) {
    const bm_event_item it = {.a = a, .b = b, .kind = kind, .end = 1, .dissipated = -work};
    bm_events_push(life->events, life->thread, &it);
  }
  return work;
}

/* The record of an ended contact: track tr, beads' ids id_a and id_b (or -1 -
 * wall), masses (0 for a wall), kg, vrel and n at the end, work since onset. */
static inline void bm_contact_life_record(const bm_contact_life *life, const bm_contact_track *tr,
                                          int32_t id_a, int32_t id_b, int32_t kind, double mass_a,
                                          double mass_b, const double vrel[3], const double n[3],
                                          double work) {
  bm_contact_record rec = bm_track_record(tr, id_a, id_b, kind, mass_a, mass_b, life->time, vrel,
                                          n, work);
  bm_events_push_record(life->events, life->thread, &rec);
}

/* Overlap check: owner i (bead index) with overlap delta beyond frac of
 * r_min (the smaller radius) lowers worst to i (the lowest index wins, so
 * that the report is the same at any thread count). */
static inline void bm_contact_life_check_overlap(double delta, double frac, double r_min, int i,
                                                 int *worst) {
  if (delta > frac * r_min && i < *worst) *worst = i;
}

#endif
