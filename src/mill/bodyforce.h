/* Internal: the forces on each bead that do not come from contacts: gravity,
 * the slurry's drag, buoyancy and pressure gradient, and the settling
 * damping. They preset the force and torque sums that the contact loops add
 * to, in the order the sums always had, so results do not change. */
#ifndef BM_BODYFORCE_H
#define BM_BODYFORCE_H

struct bm_sim;

/* Set b->f and b->t of every bead to its body forces, and add the drag's
 * work of this step to the per-bead drag work. */
void bm_body_forces(struct bm_sim *s);

#endif
