/* Bead-wall candidates and forces. */
#include "walls.h"

#include <limits.h>
#include <omp.h>

#include "sim.h"

int bm_walls_build_candidates(const bm_wall *walls, int n_walls, const bm_beads *b,
                              double skin, const bm_pairlist *old, bm_pairlist *out,
                              int track, int threads) {
  const int n = b->n;
  if (bm_pairlist_reserve(out, n, 0, 0, track)) return -1;
  int32_t *start = out->start;
  start[0] = 0;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    int32_t c = 0;
    double nrm[3];
    for (int w = 0; w < n_walls; ++w)
      if (bm_wall_distance(&walls[w], &b->x[3 * i], nrm) < b->radius[i] + skin) ++c;
    start[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) start[i + 1] += start[i];
  if (bm_pairlist_reserve(out, n, start[n], 0, track)) return -1;
  out->n = start[n];
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    int32_t q = start[i];
    double nrm[3];
    for (int w = 0; w < n_walls; ++w)
      if (bm_wall_distance(&walls[w], &b->x[3 * i], nrm) < b->radius[i] + skin)
        out->other[q++] = w;
  }
  bm_pairlist_carry(old, out, threads);
  return 0;
}

void bm_walls_forces(bm_sim *s) {
  bm_beads *b = &s->beads;
  bm_pairlist *l = &s->wpairs[s->cur];
  const int n = b->n, track = s->track;
  const double frac = s->def.max_overlap_fraction;
  int escaped = INT_MAX, worst = INT_MAX;
#pragma omp parallel num_threads(s->threads)
  {
    const int thread = omp_get_thread_num();
#pragma omp for schedule(static) reduction(min : escaped, worst)
    for (int i = 0; i < n; ++i) {
      const double ri = b->radius[i];
      double *fi = &b->f[3 * i], *ti = &b->t[3 * i];
      const double *vi = &b->v[3 * i], *wi = &b->w[3 * i];
      for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) {
        const bm_wall *wall = &s->walls[l->other[p]];
        double nw[3];
        const double dist = bm_wall_distance(wall, &b->x[3 * i], nw);
        if (dist < 0.0 && i < escaped) escaped = i;
        /* contact normal from the bead to the wall */
        const double nn[3] = {-nw[0], -nw[1], -nw[2]};
        const double delta = ri - dist;
        const double lever = ri - delta > 0.0 ? ri - delta : 0.0;
        double wxn[3], vrel[3];
        bm_cross(wi, nn, wxn);
        if (delta <= 0.0) {
          if (l->touching[p]) {
            l->touching[p] = 0;
            l->shear[3 * p] = l->shear[3 * p + 1] = l->shear[3 * p + 2] = 0.0;
            if (track) {
              for (int k = 0; k < 3; ++k) vrel[k] = vi[k] + ri * wxn[k];
              bm_contact_record r =
                  bm_track_record(&l->track[p], b->id[i], -1 - l->other[p], s->time, vrel, nn);
              bm_events_push(&s->events, thread, &r);
            }
          }
          continue;
        }
        for (int k = 0; k < 3; ++k) vrel[k] = vi[k] + lever * wxn[k]; /* static wall */
        const bm_pair_props *pp = &s->mat.pair[b->material[i]][wall->material];
        bm_contact_out out;
        bm_contact_eval(&s->law, pp, ri, 1.0 / b->inv_mass[i], delta, nn, vrel, wi,
                        &l->shear[3 * p], &out);
        double nxft[3];
        bm_cross(nn, out.ft, nxft);
        for (int k = 0; k < 3; ++k) {
          fi[k] += out.f[k];
          ti[k] += lever * nxft[k] + out.mr[k];
        }
        if (track) bm_track_touch(&l->track[p], l->touching[p], s->time, delta, &out);
        l->touching[p] = 1;
        if (delta > frac * ri && i < worst) worst = i;
      }
    }
  }
  if (escaped != INT_MAX && s->escaped_bead < 0) {
    s->escaped_bead = escaped;
    for (int32_t p = l->start[escaped]; p < l->start[escaped + 1]; ++p) {
      double nw[3];
      if (bm_wall_distance(&s->walls[l->other[p]], &b->x[3 * escaped], nw) < 0.0) {
        s->escaped_wall = l->other[p];
        break;
      }
    }
  }
  if (worst != INT_MAX && s->overlap_bead < 0) {
    double nw[3], dmax = 0.0;
    int other = -1;
    for (int32_t p = l->start[worst]; p < l->start[worst + 1]; ++p) {
      double delta = b->radius[worst] - bm_wall_distance(&s->walls[l->other[p]], &b->x[3 * worst], nw);
      if (delta > dmax) { dmax = delta; other = -1 - l->other[p]; }
    }
    s->overlap_bead = worst;
    s->overlap_other = other;
    s->overlap_value = dmax;
  }
}
