/* Internal: materials and the per-pair contact constants derived from them. */
#ifndef BM_MATERIAL_H
#define BM_MATERIAL_H

#include "beadmill/definition.h"
#include "beadmill/errors.h"

/* Constants of a contact between materials a and b, ready for the force kernel. */
typedef struct bm_pair_props {
  double y_star;      /* effective Young's modulus 1/((1-nu_a^2)/E_a + (1-nu_b^2)/E_b), Pa */
  double g_star;      /* effective shear modulus 1/(2(2-nu_a)(1+nu_a)/E_a + ...), Pa */
  double damping;     /* dimensionless damping A of the model's contact equation,
                         chosen so that a head-on impact returns restitution */
  double gn_scale;    /* Hertz: A sqrt(2/3) sqrt(2 Y*), so gamma_n = gn_scale sqrt(m*) (R* delta)^1/4 */
  double gt_scale;    /* Hertz: A sqrt(2/3) sqrt(8 G*) */
  double restitution;
  double friction;
  double rolling_friction;
  int rigid;          /* 1: b is BM_RIGID (bm_linear_kn doubles a given k_n) */
} bm_pair_props;

/* The material index of a rigid wall ("rigid" in a wall's material key):
 * infinite stiffness, so the bead's own stiffness alone is in series, and
 * its restitution and friction are the interaction "A-rigid"'s (or the
 * default's). The slot after the listed materials' room; never a bead's. */
#define BM_RIGID BM_MAX_MATERIALS
#define BM_RIGID_NAME "rigid"

typedef struct bm_materials {
  int n;              /* listed materials (0 .. n-1); BM_RIGID is there besides */
  bm_material_def def[BM_MAX_MATERIALS + 1];
  bm_pair_props pair[BM_MAX_MATERIALS + 1][BM_MAX_MATERIALS + 1];
} bm_materials;

/* Build the table from the definition; the contact model decides the damping
 * equation. Returns BM_OK or an error naming the material or pair. */
bm_error_code bm_materials_init(bm_materials *m, const bm_sim_def *def, bm_error *err);

/* Index of a listed material by name, or -1 (a bead's material). */
int bm_materials_find(const bm_materials *m, const char *name);
/* The same, or BM_RIGID for "rigid" (a wall's material). */
int bm_materials_find_wall(const bm_materials *m, const char *name);

/* The dimensionless damping A for which the contact equation
 *   x'' = -x^p - A x^q x',  x(0) = 0, x'(0) = 1,
 * with the force clamped at zero (no tension), rebounds with x' = -e. Hertz:
 * p = 3/2, q = 1/4; linear spring-dashpot: p = 1, q = 0. */
double bm_damping_for_restitution(double e, double p, double q);
/* The restitution that damping A gives (the forward problem, for tests). */
double bm_restitution_for_damping(double a, double p, double q);

#endif
