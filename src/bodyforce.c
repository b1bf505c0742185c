/* Body forces: gravity, slurry, settling damping (see bodyforce.h). */
#include "bodyforce.h"

#include "sim.h"

void bm_body_forces(bm_sim *s) {
  bm_beads *b = &s->beads;
  const int n = b->n;
  const double gx = s->gravity[0], gy = s->gravity[1], gz = s->gravity[2];
  const double damp = s->settle_damping;
  const bm_slurry *sl = &s->slurry;
  const int wet = sl->enabled && !s->agitator_hold; /* settling is dry */
  const double omega = s->agitator_omega;
#pragma omp parallel for schedule(static) num_threads(s->threads)
  for (int i = 0; i < n; ++i) {
    const double *xi = &b->x[3 * i];
    const double ri = b->radius[i], mi = 1.0 / b->inv_mass[i];
    double fi[3] = {mi * gx, mi * gy, mi * gz}, ti[3] = {0.0, 0.0, 0.0};
    if (wet) { /* the slurry: drag, buoyancy, pressure gradient */
      double u[3], acc[3], ur[3], fd[3];
      bm_slurry_velocity(sl, xi, omega, u, acc);
      for (int k = 0; k < 3; ++k) ur[k] = u[k] - b->v[3 * i + k];
      bm_slurry_drag(sl, 2.0 * ri, ur, fd);
      const double vb = 4.0 / 3.0 * BM_PI * ri * ri * ri * sl->rho;
      for (int k = 0; k < 3; ++k)
        fi[k] += fd[k] - (sl->buoyancy ? vb * s->gravity[k] : 0.0) +
                 (sl->pressure_gradient ? vb * acc[k] : 0.0);
      s->drag_work[i] += bm_dot(fd, &b->v[3 * i]) * s->dt;
    }
    if (damp > 0.0) /* settling only: a viscous drag that takes the energy out quickly */
      for (int k = 0; k < 3; ++k) {
        fi[k] -= damp * mi * b->v[3 * i + k];
        ti[k] -= damp * b->w[3 * i + k] / b->inv_inertia[i];
      }
    for (int k = 0; k < 3; ++k) {
      b->f[3 * i + k] = fi[k];
      b->t[3 * i + k] = ti[k];
    }
  }
}
