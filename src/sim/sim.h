/* Internal: the simulation object and its step pipeline. Tests may include
 * this to reach the parts. */
#ifndef BM_SIM_H
#define BM_SIM_H

#include <signal.h>

#include "beadmill/definition.h"
#include "beadmill/errors.h"
#include "beadmill/sim.h"
#include "beadmill/statistics.h"
#include "engine/beads.h"
#include "engine/contact.h"
#include "stats/events.h"
#include "stats/wear.h"
#include "engine/material.h"
#include "engine/neighbor.h"
#include "mill/slurry.h"
#include "mill/walls.h"

struct bm_sim {
  bm_sim_def def;        /* copy; def.beads is not kept */
  bm_beads beads;
  bm_materials mat;
  bm_contact_law law;
  bm_wall walls[BM_MAX_WALLS];
  int n_walls;
  bm_frame frame;              /* the mill's axis frame (when there is a mill) */
  double wall_axis[BM_MAX_WALLS][3]; /* each wall's motion now (bm_wall_state) */
  bm_mesh_wall meshes[BM_MAX_MESHES]; /* the walls.meshes; their surfaces are walls */
  int n_meshes;
  bm_mesh_memos mesh_memos; /* of wpairs: each bead's last grid cell of each mesh */
  double mesh_reach;           /* m: what their grids find (largest bead radius + skin) */
  double free_volume_m3, free_overlap_m3; /* bm_sim_free_volume, found at set-up */
  double agitator_angle;       /* rad, right-handed about frame.axis */
  double agitator_omega;       /* rad/s, now */
  int agitator_hold;           /* 1: held at rest (settling) */
  double settle_damping;       /* 1/s: a drag -m v rate on every bead while settling, else 0 */
  bm_slurry slurry;            /* off while settling */
  int lists_lost;              /* no checkpoint from this state: a rebuild failed half-way,
                                  or a contact found no room for its state (the contact
                                  state is gone), or a non-finite bead stopped a step whose
                                  kicks were joined (bm_integrate_between) */
  bm_contact_batch *batch;     /* per thread: the contact loop's scratch */
  double *drag_work;           /* per bead: work the slurry's drag did on it, J (wet runs) */

  bm_cells cells;
  bm_pairlist pairs;     /* bead-bead */
  bm_pairlist wpairs;    /* bead-wall candidates */
  /* The swept walls' (pins') candidates are those near the pin where it is,
   * not on the whole ring it sweeps: the candidates are found anew (walls
   * only) when the pins have turned so far that a point of them moved by
   * wall_sweep since the list was built (bm_wall_candidate). */
  double wall_sweep;        /* m: the pins' share of the wall list's skin */
  double wall_sweep_radius; /* m: the farthest of the swept walls' points from the axis (0: none) */
  double wall_list_angle;   /* rad: the agitator's angle when the wall list was built */
  bm_pairlist wkeep;        /* scratch: the wall list before a walls-only rebuild */
  bm_contact_set carry[2]; /* scratch: the touching contacts (bead-bead, bead-wall)
                              carried across a rebuild */
  bm_contact_set remap[2]; /* scratch: the same, renumbered when the beads are sorted */
  int32_t *order, *inverse, *index_of_id; /* bead sort scratch; id -> index */
  int sort_every;        /* sort beads by cell every this many rebuilds (0 = never) */
  int no_sort;           /* set while a checkpoint is read: keep its order */

  double gravity[3];
  double skin;
  double dt, time;
  int64_t step;
  double time_base;      /* time = time_base + (step - step_base) dt; a restart sets them */
  int64_t step_base;
  int threads;
  int threads_made;      /* what the per-thread buffers were made for: the most threads */
  int records;           /* keep a bm_contact_record per finished contact */
  bm_wear wear;          /* the agitator's wear map (stats/wear.h) */
  int stats_on;          /* count collision events (off while settling) */
  bm_wall_sums *wall_blocks; /* per block of beads, this step */
  double agitator_torque;    /* N m, given to the beads about the axis, this step */
  double chamber_force[3];   /* N, of the beads on the chamber and lids, this step */

  bm_status status;
  char detail[256];
  volatile sig_atomic_t interrupt;
  /* set by the force loops (lowest bead index wins, so it is deterministic) */
  int escaped_bead, escaped_wall;
  int overlap_bead, overlap_other;
  double overlap_value;

  bm_events events;
  bm_timestep_report timestep;
  double auto_impact_speed; /* run.dt_s: auto: the impact speed the step was chosen for; 0 */
  bm_profile profile;
};

/* A bead farther than this many largest bead diameters from the origin, on
 * any axis, has left the run: it stops (bead_escaped) before the cells are
 * built for it. There a double resolves a position to 2.2e-10 diameters
 * (1e6 x 2^-52), about 1e-6 of a typical overlap (1e-4 diameters), so a
 * contact is still computed to six digits; farther out it would not be,
 * and no mill is that large. */
#define BM_FAR_DIAMETERS 1e6

/* The most steps a run may take: the step counter is an int64_t, and the
 * step counts of a run (run.c) are computed in double, exact up to 2^53. */
#define BM_MAX_STEPS 9007199254740992.0

/* Whether the run's longest duration (bm_sim_def_max_duration_s) over dt
 * stays within BM_MAX_STEPS; the error names the key that sets the length
 * and run.dt_s. */
bm_error_code bm_sim_def_check_steps(const bm_sim_def *d, double dt, bm_error *err);

/* Listed beads (beads.list) may overlap each other or a wall by at most
 * this fraction of the smaller radius: round-off (bm_sim_create). */
#define BM_LIST_OVERLAP_TOL 1e-9

/* Set-up in two halves, for bm_sim_create and the checkpoint reader: the
 * definition's parts (no beads), then skin, time-step check and lists. */
bm_sim *bm_sim_new_empty(const bm_sim_def *def, bm_error *err);
bm_error_code bm_sim_finish_setup(bm_sim *s, bm_error *err);

/* Agitator speed at time t (ramp), and the pins' axes at the current angle. */
double bm_sim_agitator_speed_at(const bm_sim *s, double t);
void bm_sim_update_walls(bm_sim *s);

/* Start the collision statistics afresh at the current step. */
void bm_sim_start_stats(bm_sim *s);

/* Compute all forces for the current positions and velocities. */
void bm_sim_compute_forces(bm_sim *s);
/* The drag work back to 0: a set-up's force pass (at creation, on a settled
 * bed) is no step, so its F_d.v dt is no work done. */
void bm_sim_clear_drag_work(bm_sim *s);
/* Rebuild neighbour and wall lists now. 0 or -1 (no memory). */
int bm_sim_rebuild(bm_sim *s);

#endif
