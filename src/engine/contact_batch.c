/* The bead-bead contact kernel over a batch, in columns. This file is built
 * with -O3 (CMakeLists.txt) and, on x86-64, in an AVX-512 clone picked at
 * run time: the loop is then vectorised (GCC does it with masked lanes for
 * the kernel's branches; for AVX2 and SSE2 it stays scalar). */
#include "engine/contact_batch.h"

#include <math.h>
#include <stddef.h>

#define COL(c) (col + (size_t)(c) * (size_t)cap)

static inline __attribute__((always_inline)) void
batch_loop(bm_contact_model model, const bm_pair_props *uniform, const double *same,
           const bm_contact_law *law_in, int n, int32_t cap, double *restrict col) {
  const bm_contact_law law = *law_in;
  /* as a bead pair's props are read from columns (rigid is for walls only) */
  const bm_pair_props pu = uniform ? (bm_pair_props){.y_star = uniform->y_star, .g_star = uniform->g_star,
                                                     .damping = uniform->damping, .gn_scale = uniform->gn_scale,
                                                     .gt_scale = uniform->gt_scale, .friction = uniform->friction,
                                                     .rolling_friction = uniform->rolling_friction}
                                   : (bm_pair_props){0};
  /* columns never overlap: no dependence between contacts */
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    const double d[3] = {COL(BM_BC_D0)[k], COL(BM_BC_D1)[k], COL(BM_BC_D2)[k]};
    const double ri = same ? same[0] : COL(BM_BC_RI)[k], rj = same ? same[0] : COL(BM_BC_RJ)[k], rsum = ri + rj;
    const double dist2 = bm_dot(d, d);
    const double dist = sqrt(dist2), inv = 1.0 / dist;
    const double nn[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
    const double delta = rsum - dist;
    const double la = ri - 0.5 * delta, lb = rj - 0.5 * delta;
    const double dv[3] = {COL(BM_BC_DV0)[k], COL(BM_BC_DV1)[k], COL(BM_BC_DV2)[k]};
    const double wi[3] = {COL(BM_BC_WI0)[k], COL(BM_BC_WI1)[k], COL(BM_BC_WI2)[k]};
    const double wj[3] = {COL(BM_BC_WJ0)[k], COL(BM_BC_WJ1)[k], COL(BM_BC_WJ2)[k]};
    double vrel[3], wrel[3];
    bm_relative_velocity_dv(dv, wi, wj, nn, la, lb, vrel);
    for (int m = 0; m < 3; ++m) wrel[m] = wi[m] - wj[m];
    const double r_star = ri * rj / rsum;
    const double m_star = same ? 1.0 / (same[1] + same[1]) : 1.0 / (COL(BM_BC_IMI)[k] + COL(BM_BC_IMJ)[k]);
    const bm_pair_props pp = uniform ? pu
                                     : (bm_pair_props){.y_star = COL(BM_BC_YSTAR)[k], .g_star = COL(BM_BC_GSTAR)[k],
                                                       .damping = COL(BM_BC_DAMP)[k], .gn_scale = COL(BM_BC_GN)[k],
                                                       .gt_scale = COL(BM_BC_GT)[k], .friction = COL(BM_BC_MU)[k],
                                                       .rolling_friction = COL(BM_BC_MUR)[k]};
    const int was = COL(BM_BC_WAS)[k] != 0.0;
    double shear[3] = {COL(BM_BC_S0)[k], COL(BM_BC_S1)[k], COL(BM_BC_S2)[k]};
    const double fj_old[3] = {COL(BM_BC_FJ0)[k], COL(BM_BC_FJ1)[k], COL(BM_BC_FJ2)[k]};
    const double ti_old[3] = {COL(BM_BC_TI0)[k], COL(BM_BC_TI1)[k], COL(BM_BC_TI2)[k]};
    const double tj_old[3] = {COL(BM_BC_TJ0)[k], COL(BM_BC_TJ1)[k], COL(BM_BC_TJ2)[k]};
    const double work_old = COL(BM_BC_WORK)[k];
    bm_contact_out out;
    bm_contact_eval_as(model, &law, &pp, r_star, m_star, delta, nn, vrel, wrel, shear, &out);
    const double p_old = bm_contact_power_dv(fj_old, ti_old, tj_old, 0.0, dv, wi, wj);
    double nxft[3], ti[3], tj[3], fj[3];
    bm_cross(nn, out.ft, nxft);
    for (int m = 0; m < 3; ++m) {
      ti[m] = la * nxft[m] + out.mr[m];
      fj[m] = -out.f[m];
      tj[m] = lb * nxft[m] - out.mr[m];
    }
    const double p_new = bm_contact_power_dv(fj, ti, tj, 0.0, dv, wi, wj);
    COL(BM_BC_WORK)[k] = bm_contact_life_work(was, work_old, p_old, p_new, law.dt);
    for (int m = 0; m < 3; ++m) {
      COL(BM_BC_S0 + m)[k] = shear[m];
      COL(BM_BC_FJ0 + m)[k] = fj[m];
      COL(BM_BC_TI0 + m)[k] = ti[m];
      COL(BM_BC_TJ0 + m)[k] = tj[m];
      COL(BM_BC_NN0 + m)[k] = nn[m];
    }
    COL(BM_BC_FN)[k] = out.fn;
    COL(BM_BC_VN)[k] = out.vn;
    COL(BM_BC_VT2)[k] = out.vt2;
    COL(BM_BC_DELTA)[k] = delta;
    COL(BM_BC_LA)[k] = la;
    COL(BM_BC_MSTAR)[k] = m_star;
  }
}

BM_VECTOR_CLONES void bm_contact_batch_eval(const bm_contact_law *law, const bm_pair_props *uniform,
                                            const double same[2], int n, int32_t cap, double *col) {
  /* one copy of the loop per model and material case, each a constant */
  switch (law->model) {
    case BM_CONTACT_HERTZ_MINDLIN:
      if (uniform && same) batch_loop(BM_CONTACT_HERTZ_MINDLIN, uniform, same, law, n, cap, col);
      else if (uniform) batch_loop(BM_CONTACT_HERTZ_MINDLIN, uniform, NULL, law, n, cap, col);
      else batch_loop(BM_CONTACT_HERTZ_MINDLIN, NULL, NULL, law, n, cap, col);
      break;
    case BM_CONTACT_LINEAR:
    default:
      if (uniform && same) batch_loop(BM_CONTACT_LINEAR, uniform, same, law, n, cap, col);
      else if (uniform) batch_loop(BM_CONTACT_LINEAR, uniform, NULL, law, n, cap, col);
      else batch_loop(BM_CONTACT_LINEAR, NULL, NULL, law, n, cap, col);
      break;
  }
}
