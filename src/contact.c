/* The bead-bead pair loop. Each pair is evaluated once, by the thread of the
 * part that owns its lower-index bead; that bead's sum is made in list order,
 * the partner's share is stored in the contact's state and summed per partner
 * in a second pass in ascending pair order. So every bead's force is summed
 * in the same order whatever the number of threads, and results repeat bit
 * for bit. A touching contact's state is read from its part's current stream
 * and written to the next, both in pair order (src/neighbor.h). */
#include "contact.h"

#include <limits.h>
#include <omp.h>
#include <string.h>

#include "sim.h"

double bm_contact_elastic_energy(const bm_contact_law *law, const bm_pair_props *pp,
                                 double r_star, double m_star, double delta) {
  if (delta <= 0.0) return 0.0;
  if (law->model == BM_CONTACT_HERTZ_MINDLIN)
    return (8.0 / 15.0) * pp->y_star * sqrt(r_star) * pow(delta, 2.5);
  return 0.5 * bm_linear_kn(law, pp, r_star, m_star) * delta * delta;
}

double bm_contact_duration(const bm_contact_law *law, const bm_pair_props *pp,
                           double r_star, double m_star, double v) {
  if (law->model == BM_CONTACT_HERTZ_MINDLIN) {
    /* Hertz: t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) */
    return 2.86824 * pow(m_star * m_star / (r_star * pp->y_star * pp->y_star * v), 0.2);
  }
  return BM_PI * sqrt(m_star / bm_linear_kn(law, pp, r_star, m_star));
}

/* Relative velocity of i's contact point to j's, lever arms la and lb. */
static inline void relative_velocity(const bm_beads *b, int i, int j, const double n[3],
                                     double la, double lb, double vrel[3]) {
  double wn_i[3], wn_j[3];
  bm_cross(&b->w[3 * i], n, wn_i);
  bm_cross(&b->w[3 * j], n, wn_j);
  for (int k = 0; k < 3; ++k)
    vrel[k] = b->v[3 * i + k] - b->v[3 * j + k] + la * wn_i[k] + lb * wn_j[k];
}

void bm_contact_beads(bm_sim *s) {
  bm_beads *b = &s->beads;
  bm_pairlist *l = &s->pairs;
  const int records = s->records, stats = s->stats_on, track = l->track;
  const double h = s->dt;
  const double frac = s->def.max_overlap_fraction;
  int worst = INT_MAX, lost = 0;
#pragma omp parallel num_threads(s->threads) reduction(min : worst) reduction(| : lost)
  {
    const int thread = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int part = thread; part < l->n_parts; part += nt) {
      const bm_state_stream *rd = &l->cur[part];
      bm_state_stream *wr = &l->next[part];
      int32_t r = 0, w = 0;
      if (bm_stream_reserve(wr, rd->n + rd->n / 16 + 16, track)) lost = 1;
      for (int i = l->part[part]; i < l->part[part + 1]; ++i) {
        const double *xi = &b->x[3 * i];
        const double ri = b->radius[i], mi = 1.0 / b->inv_mass[i];
        /* on top of the body forces (bodyforce.c), in list order */
        double fi[3] = {b->f[3 * i], b->f[3 * i + 1], b->f[3 * i + 2]};
        double ti[3] = {b->t[3 * i], b->t[3 * i + 1], b->t[3 * i + 2]};
        for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) {
          const int j = l->other[p];
          const double *xj = &b->x[3 * j];
          double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
          const double rsum = ri + b->radius[j];
          const double dist2 = bm_dot(d, d);
          const int was = l->touching[p];
          const bm_contact_state *old = was ? &rd->cs[r] : NULL;
          const bm_contact_track *old_track = was && track ? &rd->track[r] : NULL;
          r += was;
          if (dist2 >= rsum * rsum) {
            if (was) { /* the contact ends: the last half of its last step's work */
              l->touching[p] = 0;
              const double work = old->work + 0.5 * h * bm_contact_power(old->fj, old->ti, old->tj, 0.0,
                                                                          &b->v[3 * i], &b->v[3 * j],
                                                                          &b->w[3 * i], &b->w[3 * j]);
              if (stats) {
                const bm_event_item it = {.a = i, .b = j, .kind = BM_EVENT_BEAD, .end = 1,
                                          .dissipated = -work};
                bm_events_push(&s->events, thread, &it);
              }
              if (records) {
                double dist = sqrt(dist2), nn[3] = {d[0] / dist, d[1] / dist, d[2] / dist}, vr[3];
                relative_velocity(b, i, j, nn, ri, b->radius[j], vr);
                bm_contact_record rec = bm_track_record(old_track, b->id[i], b->id[j], BM_EVENT_BEAD,
                                                        mi, 1.0 / b->inv_mass[j], s->time, vr, nn, work);
                bm_events_push_record(&s->events, thread, &rec);
              }
            }
            continue;
          }
          if (w == wr->cap && bm_stream_reserve(wr, w + 1, track)) { /* no memory: broken physics */
            lost = 1;
            l->touching[p] = 0;
            continue;
          }
          const double dist = sqrt(dist2), inv = 1.0 / dist;
          const double nn[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
          const double delta = rsum - dist;
          const double la = ri - 0.5 * delta, lb = b->radius[j] - 0.5 * delta;
          double vrel[3], wrel[3];
          relative_velocity(b, i, j, nn, la, lb, vrel);
          for (int k = 0; k < 3; ++k) wrel[k] = b->w[3 * i + k] - b->w[3 * j + k];
          const double r_star = ri * b->radius[j] / rsum;
          const double m_star = 1.0 / (b->inv_mass[i] + b->inv_mass[j]);
          const bm_pair_props *pp = &s->mat.pair[b->material[i]][b->material[j]];
          bm_contact_out out;
          bm_contact_state *c = &wr->cs[w];
          wr->other[w] = j;
          for (int k = 0; k < 3; ++k) c->shear[k] = was ? old->shear[k] : 0.0;
          bm_contact_eval(&s->law, pp, r_star, m_star, delta, nn, vrel, wrel, c->shear, &out);
          const double *vj = &b->v[3 * j], *wj = &b->w[3 * j];
          const double p_old = was ? bm_contact_power(old->fj, old->ti, old->tj, 0.0, &b->v[3 * i], vj,
                                                      &b->w[3 * i], wj) : 0.0;
          double nxft[3];
          bm_cross(nn, out.ft, nxft);
          for (int k = 0; k < 3; ++k) {
            fi[k] += out.f[k];
            c->ti[k] = la * nxft[k] + out.mr[k];
            ti[k] += c->ti[k];
            c->fj[k] = -out.f[k];
            c->tj[k] = lb * nxft[k] - out.mr[k];
          }
          const double p_new = bm_contact_power(c->fj, c->ti, c->tj, 0.0, &b->v[3 * i], vj, &b->w[3 * i], wj);
          c->work = (was ? old->work : 0.0) + 0.5 * h * (p_old + p_new);
          bm_contact_track *tr = track ? &wr->track[w] : NULL;
          if (!was) { /* onset: a collision event */
            const double dv[3] = {b->v[3 * i] - vj[0], b->v[3 * i + 1] - vj[1], b->v[3 * i + 2] - vj[2]};
            const double v = bm_norm(dv);
            if (stats) {
              const bm_event_item it = {.a = i, .b = j, .kind = BM_EVENT_BEAD, .end = 0,
                                        .mass = 2.0 * m_star, .v = v, .vn = out.vn};
              bm_events_push(&s->events, thread, &it);
            }
            if (tr) {
              const double xc[3] = {xi[0] + la * nn[0], xi[1] + la * nn[1], xi[2] + la * nn[2]};
              bm_track_begin(tr, s->time, xc, v, delta, &out);
            }
          } else if (tr) {
            *tr = *old_track;
            bm_track_continue(tr, delta, &out);
          }
          ++w;
          l->touching[p] = 1;
          const double rmin = ri < b->radius[j] ? ri : b->radius[j];
          if (delta > frac * rmin && i < worst) worst = i;
        }
        for (int k = 0; k < 3; ++k) {
          b->f[3 * i + k] = fi[k];
          b->t[3 * i + k] = ti[k];
        }
      }
      wr->n = w;
    }
#pragma omp barrier
    /* The partners' shares, each bead's in ascending pair order: the thread
     * of a part sums its beads' shares from its own stream and the streams
     * before it, in part order (which is pair order). */
    for (int part = thread; part < l->n_parts; part += nt) {
      const int j0 = l->part[part], j1 = l->part[part + 1];
      memset(s->partner_sum + 6 * (size_t)j0, 0, sizeof(double) * 6 * (size_t)(j1 - j0));
      for (int q = 0; q <= part; ++q) {
        const bm_state_stream *st = &l->next[q];
        for (int32_t k = 0; k < st->n; ++k) {
          const int j = st->other[k];
          if (j < j0 || j >= j1) continue;
          const bm_contact_state *c = &st->cs[k];
          double *sj = &s->partner_sum[6 * (size_t)j];
          for (int m = 0; m < 3; ++m) {
            sj[m] += c->fj[m];
            sj[3 + m] += c->tj[m];
          }
        }
      }
      for (int j = j0; j < j1; ++j)
        for (int k = 0; k < 3; ++k) {
          b->f[3 * j + k] += s->partner_sum[6 * (size_t)j + k];
          b->t[3 * j + k] += s->partner_sum[6 * (size_t)j + 3 + k];
        }
    }
  }
  bm_pairlist_swap_streams(l);
  if (lost) l->state_lost = 1;
  if (worst != INT_MAX && s->overlap_bead < 0) {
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
    s->overlap_bead = worst;
    s->overlap_other = other;
    s->overlap_value = dmax;
  }
}
