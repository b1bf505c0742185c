/* Internal: the forces on each bead that do not come from contacts: gravity,
 * the slurry's drag, buoyancy and pressure gradient, and the settling
 * damping. They preset the force and torque sums that the contact loops add
 * to, in the order the sums always had, so results do not change. */
#ifndef BM_BODYFORCE_H
#define BM_BODYFORCE_H

#include "engine/beads.h"
#include "mill/slurry.h"

/* What the pass reads besides the beads, and where the drag's work goes. */
typedef struct bm_bodyforce_pass {
  double gravity[3];       /* m/s^2 */
  double settle_damping;   /* 1/s: a drag -m v (and -I w) rate while settling; 0: none */
  double dt;               /* s, the step (for the drag's work) */
  double agitator_omega;   /* rad/s, the agitator's speed now (the slurry's flow) */
  const bm_slurry *slurry; /* the flow and drag law (never NULL; the flow is used only when wet) */
  int wet;                 /* 1: the slurry acts (enabled, and the agitator not held for
                              settling); 0: dry */
  double *drag_work;       /* per bead, J: the drag's work of this step is added (wet only) */
  int threads;             /* OpenMP threads */
  bm_bead_split split;     /* the beads of each thread */
} bm_bodyforce_pass;

/* Set b->f and b->t of every bead to its body forces, and add the drag's
 * work of this step to p->drag_work. */
void bm_body_forces(bm_beads *b, const bm_bodyforce_pass *p);

#endif
