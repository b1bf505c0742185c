/* The bead-bead pair loop. Each pair is evaluated once, by the thread of the
 * part that owns its lower-index bead; that bead's sum is made in list order,
 * the partner's share is stored in the contact's state and added to the
 * partner's sum in a second pass, in ascending pair order. So every bead's force is summed
 * in the same order whatever the number of threads, and results repeat bit
 * for bit. A touching contact's state is read from its part's current stream
 * and written to the next, both in pair order (src/neighbor.h). */
#include "engine/contact.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "engine/contact_batch.h"
#include "core/threads.h"

/* Relative velocity of i's contact point to j's, lever arms la and lb. */
static inline void relative_velocity(const bm_beads *b, int i, int j, const double n[3],
                                     double la, double lb, double vrel[3]) {
  bm_relative_velocity(&b->v[3 * i], &b->v[3 * j], &b->w[3 * i], &b->w[3 * j], n, la, lb, vrel);
}

/* Room for n jobs in a thread's batch. 0 or -1. */
static int batch_reserve(bm_contact_batch *bt, int32_t n) {
  if (n <= bt->cap) return 0;
  int32_t cap = n + n / 2 + 64;
  bm_contact_job *j = realloc(bt->job, sizeof *j * (size_t)cap);
  if (!j) return -1;
  bt->job = j;
  double *c = realloc(bt->col, sizeof *c * (size_t)cap * BM_BC_COLUMNS);
  if (!c) return -1;
  bt->col = c;
  bt->cap = cap;
  return 0;
}

static int any_radius = 0; /* bm_contact_any_radius */

void bm_contact_any_radius(int any) { any_radius = any; }

/* How many hits ahead the pair loop asks for the partner's motion: the
 * partner is a neighbour in space, not in memory, and in a bed too large for
 * the caches its velocity and spin are a miss the hardware cannot foresee.
 * 0: no prefetch (bm_contact_no_prefetch). */
enum { PREFETCH_HITS = 8 };
static int prefetch_hits = PREFETCH_HITS;

void bm_contact_no_prefetch(int none) { prefetch_hits = none ? 0 : PREFETCH_HITS; }

/* The pairs p0..p1-1 that touch now or did last step, without a branch:
 * their owner and pair index, in pair order, into jobs; how many. One loop
 * over the pairs, not one per owner: a bead has about ten, and the end of
 * each short loop would be a mispredicted branch. one (a constant at each
 * call): every bead has radius r_all, and no partner's radius is read. */
static inline __attribute__((always_inline)) int32_t
scan_hits(int one, double r_all, const double *restrict X, const double *restrict radius,
          const int32_t *restrict owner, const int32_t *restrict other, const uint8_t *restrict touching,
          int32_t p0, int32_t p1, bm_contact_job *restrict jobs) {
  const double rsum_all = r_all + r_all, rsum2_all = rsum_all * rsum_all;
  int32_t n_hits = 0;
  for (int32_t p = p0; p < p1; ++p) {
    const int i = owner[p], j = other[p];
    const double *xi = &X[3 * i], *xj = &X[3 * j];
    const double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    const double rsum = one ? rsum_all : radius[i] + radius[j];
    jobs[n_hits].i = i;
    jobs[n_hits].p = p;
    n_hits += (bm_dot(d, d) < (one ? rsum2_all : rsum * rsum)) | touching[p];
  }
  return n_hits;
}

/* Each part runs in chunks of owners: a branch-free scan lists the pairs
 * that touch now or touched last step (about one listed pair in ten), a pass
 * over those fills the batch with the touching ones and ends the contacts
 * that came apart, the kernel computes the batch, and a sequential pass sums
 * it per owner in pair order and records onsets. The scan in two passes
 * keeps the branch on "touching" out of the loop over every pair: its
 * outcome follows no pattern the predictor could learn. */
void bm_contact_beads(const bm_contact_pass *pass, bm_contact_batch *batch) {
  bm_beads *b = pass->beads;
  bm_pairlist *l = pass->pairs;
  const int track = l->track;
  const double frac = pass->max_overlap_fraction;
  /* one listed material: every bead's (the kernel then has its props once) */
  const bm_pair_props *uniform = pass->mat->n == 1 ? &pass->mat->pair[0][0] : NULL;
  /* and every bead of one radius and mass: the kernel has those once too */
  const double same_kind[2] = {l->radius_all, l->inv_mass_all};
  const int one_radius = l->radius_all > 0.0 && !any_radius;
  const double rsum_all = l->radius_all + l->radius_all; /* with one_radius: every pair's */
  const double *same = uniform && one_radius && l->inv_mass_all > 0.0 ? same_kind : NULL;
  int worst = INT_MAX, lost = 0;
#pragma omp parallel num_threads(pass->threads) reduction(min : worst) reduction(| : lost)
  {
    const int thread = omp_get_thread_num(), nt = omp_get_num_threads();
    const bm_contact_life life = bm_contact_pass_life(pass, thread);
    bm_contact_batch *bt = &batch[thread];
    const bm_pair_props(*const pair)[BM_MAX_MATERIALS + 1] = pass->mat->pair; /* once, not per contact */
    for (int part = thread; part < l->n_parts; part += nt) {
      const bm_state_stream *rd = &l->cur[part];
      bm_state_stream *wr = &l->next[part];
      const double t_part = omp_get_wtime();
      int32_t r = 0, w = 0, beyond = -1;
      const int part_end = l->part[part + 1];
      if (bm_stream_reserve(wr, rd->n + rd->n / 16 + 16, track)) lost = 1;
      for (int ia = l->part[part]; ia < l->part[part + 1] && !lost; ia += BM_CONTACT_CHUNK) {
        const int ib = ia + BM_CONTACT_CHUNK < l->part[part + 1] ? ia + BM_CONTACT_CHUNK : l->part[part + 1];
        if (batch_reserve(bt, l->start[ib] - l->start[ia]) ||
            bm_stream_reserve(wr, w + l->start[ib] - l->start[ia], track)) {
          lost = 1; /* no memory: broken physics */
          break;
        }
        int n_jobs = 0;
        /* restrict: the batch's stores do not touch what the scan reads, so
         * the compiler need not load it again after each */
        const double *restrict X = b->x, *restrict V = b->v, *restrict W = b->w;
        const double *restrict radius = b->radius, *restrict inv_mass = b->inv_mass;
        const int32_t *restrict start = l->start, *restrict other = l->other;
        uint8_t *restrict touching = l->touching;
        bm_contact_job *restrict jobs = bt->job;
        double *restrict col = bt->col;
        const size_t cap = (size_t)bt->cap;
        /* First the pairs that touch now or did last step (scan_hits) */
        const int32_t n_hits =
            one_radius ? scan_hits(1, l->radius_all, X, radius, l->owner, other, touching, start[ia], start[ib], jobs)
                       : scan_hits(0, 0.0, X, radius, l->owner, other, touching, start[ia], start[ib], jobs);
        /* Then those, in the same order: the touching ones become the batch's
         * jobs (in place: job k <= hit h), the others end. */
        const int32_t ahead = prefetch_hits;
        for (int32_t h = 0; h < n_hits; ++h) {
          if (ahead && h + ahead < n_hits) {
            const int jp = other[jobs[h + ahead].p];
            __builtin_prefetch(&V[3 * jp]);
            __builtin_prefetch(&W[3 * jp]);
          }
          const int i = jobs[h].i;
          const int32_t p = jobs[h].p;
          const int j = other[p];
          const double xi[3] = {X[3 * i], X[3 * i + 1], X[3 * i + 2]};
          const double ri = radius[i];
          const double *xj = &X[3 * j];
          const double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
          const double rsum = one_radius ? rsum_all : ri + radius[j];
          const double dist2 = bm_dot(d, d);
          const int was = touching[p];
          const int32_t old = bm_contact_life_read(was, &r);
          if (dist2 < rsum * rsum) {
            const int k = n_jobs++;
            jobs[k] = (bm_contact_job){.i = i, .j = j, .p = p, .old = old};
            for (int m = 0; m < 3; ++m) {
              col[(BM_BC_D0 + m) * cap + k] = d[m];
              col[(BM_BC_DV0 + m) * cap + k] = V[3 * i + m] - V[3 * j + m];
              col[(BM_BC_WI0 + m) * cap + k] = W[3 * i + m];
              col[(BM_BC_WJ0 + m) * cap + k] = W[3 * j + m];
            }
            if (!same) {
              col[BM_BC_RI * cap + k] = ri;
              col[BM_BC_RJ * cap + k] = radius[j];
              col[BM_BC_IMI * cap + k] = inv_mass[i];
              col[BM_BC_IMJ * cap + k] = inv_mass[j];
            }
            col[BM_BC_WAS * cap + k] = was;
            const bm_contact_state *c = was ? &rd->cs[old] : NULL;
            for (int m = 0; m < 3; ++m) {
              col[(BM_BC_S0 + m) * cap + k] = c ? c->shear[m] : 0.0;
              col[(BM_BC_FJ0 + m) * cap + k] = c ? c->fj[m] : 0.0;
              col[(BM_BC_TI0 + m) * cap + k] = c ? c->ti[m] : 0.0;
              col[(BM_BC_TJ0 + m) * cap + k] = c ? c->tj[m] : 0.0;
            }
            col[BM_BC_WORK * cap + k] = c ? c->work : 0.0;
            if (uniform) continue;
            const bm_pair_props *pp = &pair[b->material[i]][b->material[j]];
            col[BM_BC_YSTAR * cap + k] = pp->y_star;
            col[BM_BC_GSTAR * cap + k] = pp->g_star;
            col[BM_BC_GN * cap + k] = pp->gn_scale;
            col[BM_BC_GT * cap + k] = pp->gt_scale;
            col[BM_BC_DAMP * cap + k] = pp->damping;
            col[BM_BC_MU * cap + k] = pp->friction;
            col[BM_BC_MUR * cap + k] = pp->rolling_friction;
            continue;
          }
          /* a hit that does not touch touched last step: it ends, with the last half
           * of its last step's work */
          touching[p] = 0;
          const bm_contact_state *c = &rd->cs[old];
          const double work = bm_contact_life_end(&life, i, j, BM_EVENT_BEAD, c,
                                                  bm_contact_power(c->fj, c->ti, c->tj, 0.0,
                                                                   &b->v[3 * i], &b->v[3 * j],
                                                                   &b->w[3 * i], &b->w[3 * j]));
          if (life.records) {
            double dist = sqrt(dist2), nn[3] = {d[0] / dist, d[1] / dist, d[2] / dist}, vr[3];
            relative_velocity(b, i, j, nn, ri, b->radius[j], vr);
            bm_contact_life_record(&life, &rd->track[old], b->id[i], b->id[j], BM_EVENT_BEAD,
                                   1.0 / b->inv_mass[i], 1.0 / b->inv_mass[j], vr, nn, work);
          }
        }
        bm_contact_batch_eval(pass->law, uniform, same, n_jobs, bt->cap, col);
        /* in pair order: the states, the owners' sums (on top of the body
         * forces), onsets */
        int cur = -1;
        double fi[3] = {0.0, 0.0, 0.0}, ti[3] = {0.0, 0.0, 0.0};
        double *restrict F = b->f, *restrict T = b->t;
        bm_contact_state *restrict CS = wr->cs;
        int32_t *restrict partner = wr->other;
        for (int k = 0; k < n_jobs; ++k) {
          const bm_contact_job *jb = &jobs[k];
          bm_contact_state *c = &CS[w];
          for (int m = 0; m < 3; ++m) {
            c->shear[m] = col[(BM_BC_S0 + m) * cap + k];
            c->fj[m] = col[(BM_BC_FJ0 + m) * cap + k];
            c->ti[m] = col[(BM_BC_TI0 + m) * cap + k];
            c->tj[m] = col[(BM_BC_TJ0 + m) * cap + k];
          }
          c->work = col[BM_BC_WORK * cap + k];
          const double delta = col[BM_BC_DELTA * cap + k];
          const bm_contact_out out = {.fn = col[BM_BC_FN * cap + k], .vn = col[BM_BC_VN * cap + k],
                                      .vt2 = col[BM_BC_VT2 * cap + k]};
          const int i = jb->i, j = jb->j;
          partner[w] = j;
          if (j >= part_end && beyond < 0) beyond = w;
          if (i != cur) {
            if (cur >= 0)
              for (int m = 0; m < 3; ++m) {
                F[3 * cur + m] = fi[m];
                T[3 * cur + m] = ti[m];
              }
            cur = i;
            for (int m = 0; m < 3; ++m) {
              fi[m] = F[3 * i + m];
              ti[m] = T[3 * i + m];
            }
          }
          for (int m = 0; m < 3; ++m) {
            fi[m] += -c->fj[m];
            ti[m] += c->ti[m];
          }
          bm_contact_track *tr = track ? &wr->track[w] : NULL;
          if (jb->old < 0) { /* onset: a collision event */
            const double *vi = &V[3 * i], *vj = &V[3 * j];
            const double dv[3] = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
            const double v = bm_norm(dv);
            const double nn[3] = {col[BM_BC_NN0 * cap + k], col[BM_BC_NN1 * cap + k],
                                  col[BM_BC_NN2 * cap + k]};
            bm_contact_life_begin(&life, i, j, BM_EVENT_BEAD, 2.0 * col[BM_BC_MSTAR * cap + k], v, &out,
                                  delta, &X[3 * i], col[BM_BC_LA * cap + k], nn, tr);
          } else {
            bm_contact_life_continue(tr, tr ? &rd->track[jb->old] : NULL, delta, &out);
          }
          ++w;
          touching[jb->p] = 1;
          const double rmin = one_radius ? l->radius_all : radius[i] < radius[j] ? radius[i] : radius[j];
          bm_contact_life_check_overlap(delta, frac, rmin, i, &worst);
        }
        if (cur >= 0)
          for (int m = 0; m < 3; ++m) {
            F[3 * cur + m] = fi[m];
            T[3 * cur + m] = ti[m];
          }
      }
      wr->n = w;
      wr->beyond = beyond < 0 ? w : beyond;
      l->part_time[part] += omp_get_wtime() - t_part;
    }
#pragma omp barrier
    /* The partners' shares, each bead's in ascending pair order: the thread
     * of a part sums its beads' shares from its own stream and the streams
     * before it, in part order (which is pair order); of those, only the
     * states past 'beyond' can have a partner in this part. */
    for (int part = thread; part < l->n_parts; part += nt) {
      const int j0 = l->part[part], j1 = l->part[part + 1];
      double *restrict F = b->f, *restrict T = b->t;
      for (int q = 0; q <= part; ++q) {
        const bm_state_stream *st = &l->next[q];
        const bm_contact_state *restrict CS = st->cs;
        const int32_t *restrict partner = st->other;
        const int32_t n_st = st->n;
        for (int32_t k = q < part ? st->beyond : 0; k < n_st; ++k) {
          const int j = partner[k];
          if (j < j0 || j >= j1) continue;
          const bm_contact_state *c = &CS[k];
          for (int m = 0; m < 3; ++m) {
            F[3 * j + m] += c->fj[m];
            T[3 * j + m] += c->tj[m];
          }
        }
      }
    }
  }
  bm_pairlist_swap_streams(l);
  if (lost) l->state_lost = 1;
  if (worst != INT_MAX && *pass->overlap_bead < 0) {
    /* the largest overlap of that bead, for the message */
    double dmax = 0.0;
    int other = -1;
    for (int32_t p = l->start[worst]; p < l->start[worst + 1]; ++p) {
      int j = l->other[p];
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        double d = b->x[3 * j + k] - b->x[3 * worst + k];
        d2 += d * d;
      }
      double delta = b->radius[worst] + b->radius[j] - sqrt(d2);
      if (delta > dmax) { dmax = delta; other = j; }
    }
    *pass->overlap_bead = worst;
    *pass->overlap_other = other;
    *pass->overlap_value = dmax;
  }
}
