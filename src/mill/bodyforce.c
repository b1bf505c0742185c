/* Body forces: gravity, slurry, settling damping (see bodyforce.h). */
#include "mill/bodyforce.h"

#include "core/threads.h"

/* The beads i0..i1-1. Specialised by the constant flags, with the arrays'
 * pointers held in registers (this file is built with -O3 and, on x86-64,
 * with an AVX-512 clone; CMakeLists.txt): the dry loop vectorises; the wet
 * one, with the slurry's branches, does not, but runs faster so. */
static inline __attribute__((always_inline)) void
body_range(const bm_bodyforce_pass *p, bm_beads *b, int i0, int i1, int wet, bm_drag_law law,
           int settle, bm_flow_field field, int turning) {
  const double gx = p->gravity[0], gy = p->gravity[1], gz = p->gravity[2];
  const double damp = p->settle_damping, dt = p->dt, omega = p->agitator_omega;
  bm_slurry sl = *p->slurry;
  sl.drag_law = law;
  const double g[3] = {gx, gy, gz};
  /* 1 or 0: the forces' switches as factors, not branches (the loop vectorises) */
  const double buoyancy = sl.buoyancy ? 1.0 : 0.0, pressure_gradient = sl.pressure_gradient ? 1.0 : 0.0;
  const double *restrict x = b->x, *restrict v = b->v, *restrict w = b->w;
  const double *restrict radius = b->radius, *restrict inv_mass = b->inv_mass,
                         *restrict inv_inertia = b->inv_inertia;
  double *restrict f = b->f, *restrict t = b->t, *restrict drag_work = p->drag_work;
#pragma GCC ivdep
  for (int i = i0; i < i1; ++i) {
    const double *xi = &x[3 * i];
    const double ri = radius[i], mi = 1.0 / inv_mass[i];
    double fi[3] = {mi * gx, mi * gy, mi * gz}, ti[3] = {0.0, 0.0, 0.0};
    if (wet) { /* the slurry: drag, buoyancy, pressure gradient */
      double u[3], acc[3], ur[3], fd[3];
      bm_slurry_velocity_as(field, turning, &sl, xi, omega, u, acc);
      for (int k = 0; k < 3; ++k) ur[k] = u[k] - v[3 * i + k];
      bm_slurry_drag(&sl, 2.0 * ri, ur, fd);
      const double vb = 4.0 / 3.0 * BM_PI * ri * ri * ri * sl.rho;
      for (int k = 0; k < 3; ++k) fi[k] += fd[k] - vb * g[k] * buoyancy + vb * acc[k] * pressure_gradient;
      drag_work[i] += bm_dot(fd, &v[3 * i]) * dt;
    }
    if (settle) /* settling only: a viscous drag that takes the energy out quickly */
      for (int k = 0; k < 3; ++k) {
        fi[k] -= damp * mi * v[3 * i + k];
        ti[k] -= damp * w[3 * i + k] / inv_inertia[i];
      }
    for (int k = 0; k < 3; ++k) {
      f[3 * i + k] = fi[k];
      t[3 * i + k] = ti[k];
    }
  }
}

BM_VECTOR_CLONES static void body_forces_range(const bm_bodyforce_pass *p, bm_beads *b, int i0, int i1) {
  const int wet = p->wet;
  const int settle = p->settle_damping > 0.0;
  const bm_slurry *sl = p->slurry;
  if (wet && !settle && sl->drag_law == BM_DRAG_SEED && sl->field == BM_FLOW_COUETTE &&
      p->agitator_omega != 0.0) /* the seed's mill running */
    body_range(p, b, i0, i1, 1, BM_DRAG_SEED, 0, BM_FLOW_COUETTE, 1);
  else if (!wet && !settle)
    body_range(p, b, i0, i1, 0, sl->drag_law, 0, sl->field, 0);
  else
    body_range(p, b, i0, i1, wet, sl->drag_law, settle, sl->field, 0);
}

void bm_body_forces(bm_beads *b, const bm_bodyforce_pass *p) {
  const int chunk = 2048; /* beads per range without a split */
  const int n_ranges = bm_bead_split_count(b, p->split, chunk);
#pragma omp parallel num_threads(p->threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    for (int k = t; k < n_ranges; k += nt) {
      int i0, i1;
      bm_bead_split_range(b, p->split, chunk, k, &i0, &i1);
      body_forces_range(p, b, i0, i1);
    }
  }
}
