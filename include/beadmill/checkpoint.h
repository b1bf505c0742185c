/* beadmill checkpoints: the complete state of a run in one file, so that it
 * can stop and go on bit for bit (same definition, same thread count). */
#ifndef BEADMILL_CHECKPOINT_H
#define BEADMILL_CHECKPOINT_H

#include "beadmill/export.h"

#include <stdint.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/sim.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* Write the complete state (beads, forces, contact springs and onset data,
 * time) to path, through path.tmp renamed into place. Native byte order.
 * BM_OK; BM_ERR_IO (path.tmp removed, an older file at path kept);
 * BM_ERR_MEMORY when the contact state was lost (nothing written). */
bm_error_code bm_sim_write_checkpoint(const bm_sim *sim, const char *path, bm_error *err);

/* The same for a settled bed, marked with setup_key (not 0: the low 32 bits
 * of the key of the set-up it belongs to, bm_bed_create_settled's), which
 * bm_checkpoint_setup_key reads back: a bed under another set-up's name is
 * told by it. */
bm_error_code bm_sim_write_bed(const bm_sim *sim, const char *path, uint32_t setup_key, bm_error *err);

/* The set-up key of the file at path (0: a checkpoint, or a bed of a beadmill
 * before the key). BM_OK, or BM_ERR_IO naming the file (unreadable, not a
 * checkpoint). Reads the header only: the whole file's check comes when it is
 * loaded. */
bm_error_code bm_checkpoint_setup_key(const char *path, uint32_t *setup_key, bm_error *err);

/* A simulation from a definition (materials, walls, law, dt) and the beads
 * and contact state of a checkpoint; the definition's own beads and fill are
 * ignored. With the same definition the run continues bit for bit as if it
 * had never stopped. */
bm_sim *bm_sim_create_from_checkpoint(const bm_sim_def *def, const char *path, bm_error *err);

/* A simulation from a definition and the beads of a settled bed (a
 * checkpoint at step 0) of another set-up with the same materials: the same
 * beads in other walls (a mesh against the analytic walls it stands for).
 * The bed's bead-bead contacts are kept, its wall contacts dropped: the
 * definition's walls start touching where the beads overlap them, as
 * bm_sim_create starts (not counted as collisions). */
bm_sim *bm_sim_create_from_bed(const bm_sim_def *def, const char *path, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
