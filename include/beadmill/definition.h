/* beadmill simulation definition: what a run is made from. A bm_sim_def
 * starts from bm_sim_def_default() and is filled in by the caller (or by a
 * case file, case.h); bm_sim_create (sim.h) checks it and builds the
 * simulation. Units are SI everywhere (m, s, kg, N, Pa, rad) unless a name
 * says otherwise; each field says its default. */
#ifndef BEADMILL_DEFINITION_H
#define BEADMILL_DEFINITION_H

#include "beadmill/export.h"

#include <stdint.h>

#include "beadmill/errors.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

#define BM_NAME_MAX 32
#define BM_MAX_MATERIALS 8
#define BM_MAX_INTERACTIONS 36 /* one per unordered pair of 8 materials */
#define BM_MAX_PLANES 32
#define BM_MAX_PIN_ROWS 16
#define BM_MAX_DISCS 16
#define BM_MAX_SIZES 8
#define BM_MAX_MESHES 16
#define BM_MESH_PATH_MAX 512

typedef enum bm_contact_model {
  BM_CONTACT_HERTZ_MINDLIN = 0, /* Hertz normal, Mindlin tangential stiffness */
  BM_CONTACT_LINEAR = 1         /* constant normal and tangential stiffness */
} bm_contact_model;

/* Elastic and inertial properties of one material. */
typedef struct bm_material_def {
  char name[BM_NAME_MAX];
  double density_kg_m3;     /* default 6000 (yttria-stabilised zirconia) */
  double youngs_modulus_pa; /* default 21e9 (seed Table 1) */
  double poisson_ratio;     /* default 0.30 (seed Table 1) */
} bm_material_def;

/* Contact properties of a pair of materials. A pair that is not listed takes
 * the default interaction (bm_sim_def.default_interaction). */
typedef struct bm_interaction_def {
  char a[BM_NAME_MAX], b[BM_NAME_MAX]; /* material names, order does not matter */
  double restitution;      /* coefficient of restitution e, (0, 1]; default 0.8 */
  double friction;         /* Coulomb sliding friction mu, >= 0; default 0.2 */
  double rolling_friction; /* rolling resistance mu_r, >= 0 (constant directional
                              torque mu_r R* F_n); default 0 = off */
} bm_interaction_def;

/* A plane wall: beads live on the side its normal points to. */
typedef struct bm_plane_def {
  char name[BM_NAME_MAX];
  double point_m[3];
  double normal[3]; /* any length > 0; normalised at set-up */
  char material[BM_NAME_MAX];
} bm_plane_def;

/* What a mesh wall's contacts count as in the collision statistics. */
typedef enum bm_mesh_part {
  BM_MESH_PART_AUTO = 0, /* disc when it turns, else chamber */
  BM_MESH_PART_CHAMBER,
  BM_MESH_PART_LID,
  BM_MESH_PART_SHAFT,
  BM_MESH_PART_PIN,
  BM_MESH_PART_DISC,
  BM_MESH_PART_PLANE
} bm_mesh_part;

typedef enum bm_mesh_unit { BM_MESH_MM = 0, BM_MESH_M = 1 } bm_mesh_unit;

/* A wall made of the triangles of an STL file (ASCII or binary). Placed by
 * turning the file's coordinates (times the unit) about x, then y, then z by
 * rotation_deg and then moving them by offset_m. Closed pieces bound
 * solids: the beads are outside them (side 0) or inside (side 1, a vessel);
 * an open piece has its beads on the side its triangles' normals (their
 * counter-clockwise vertex order) point to. */
typedef struct bm_mesh_def {
  char file[BM_MESH_PATH_MAX]; /* required; a case file's relative path is from its folder */
  char name[BM_NAME_MAX];      /* required, unique among walls; in messages and outputs */
  char material[BM_NAME_MAX];  /* default: the first material */
  bm_mesh_unit unit;           /* the file's unit of length; default mm */
  double rotation_deg[3];      /* default 0 */
  double offset_m[3];          /* default 0 */
  int turning;                 /* 1: turns with the agitator about the mill's axis (needs a
                                  mill); default 0 */
  int inside;                  /* 1: the beads are inside its closed pieces; default 0 */
  bm_mesh_part part;           /* default auto */
  double feature_angle_deg;    /* faces meeting at more are separate surfaces; default 30 */
} bm_mesh_def;

/* One explicitly placed bead. */
typedef struct bm_bead_def {
  double position_m[3];
  double velocity_m_s[3];
  double angular_velocity_rad_s[3];
  double diameter_m;
  char material[BM_NAME_MAX];
} bm_bead_def;

typedef enum bm_fill_region {
  BM_FILL_BOX = 0, /* random sequential addition in an axis-aligned box */
  BM_FILL_MILL = 1 /* the lowest sites of a jittered lattice in the mill's free volume */
} bm_fill_region;

/* One size class of a mixed fill. */
typedef struct bm_size_def {
  double diameter_m;
  double fraction; /* share of the bead volume (fractions are normalised to sum 1) */
} bm_size_def;

/* A non-overlapping fill, clear of every wall. */
typedef struct bm_fill_def {
  int count;                   /* beads to place; 0 = from bulk_volume_m3, or no fill */
  int n_sizes;                 /* 0: one diameter, diameter_m; else a mixture of sizes[] by
                                  volume (count, if given, is split the same way) */
  bm_size_def sizes[BM_MAX_SIZES];
  double bulk_volume_m3;       /* bulk bead volume; with packing_fraction gives the
                                  count round(V_bulk phi / V_bead) when count is 0 */
  double packing_fraction;     /* phi of the bulk volume; default 0.6 */
  double diameter_m;           /* default 2e-3 */
  char material[BM_NAME_MAX];  /* default: the first material */
  bm_fill_region region;       /* default BM_FILL_BOX; BM_FILL_MILL needs a mill */
  double box_min_m[3], box_max_m[3];
  double speed_m_s;            /* initial speed, random directions; default 0 */
} bm_fill_def;

/* One row of pins on the agitator shaft: count pins, equally spaced around,
 * their axes radial. */
typedef struct bm_pin_row_def {
  double axial_m;   /* distance of the pins' axes from the front lid */
  int count;        /* pins in the row */
  double angle_deg; /* angle of the first pin, from e1 towards e2 (see bm_mill_def) */
} bm_pin_row_def;

/* A disc on the agitator shaft (a solid coaxial cylinder). */
typedef struct bm_disc_def {
  double axial_m;     /* mid-plane, from the front lid */
  double diameter_m;
  double thickness_m;
} bm_disc_def;

/* A horizontal stirred media mill (docs/model.md, "The mill"), all walls analytic.
 * The chamber axis runs from origin_m (centre of the front lid) along axis;
 * angles around it go from e1 towards e2 = axis x e1, where e1 is +y made
 * perpendicular to the axis (+z when the axis is along y). With the default
 * axis +x: e1 = +y, e2 = +z, gravity -z across the axis. The agitator turns
 * right-handed about the axis. Defaults: the seed's NETZSCH MiniZeta, with
 * the assumed pin layout of docs/model.md (3 rows x 3 pins). */
typedef struct bm_mill_def {
  int enabled;                        /* default 0: no mill */
  double origin_m[3];                 /* default (0, 0, 0) */
  double axis[3];                     /* default (1, 0, 0); any length > 0 */
  double chamber_diameter_m;          /* inner diameter, default 85e-3 */
  double chamber_length_m;            /* lid to lid, default 80e-3 */
  char chamber_material[BM_NAME_MAX]; /* chamber wall and lids; default first material */
  double shaft_diameter_m;            /* default 50e-3 */
  double shaft_start_m;               /* front face, from the front lid; default 13e-3 */
  double shaft_end_m;                 /* default 80e-3 (the back lid) */
  double pin_diameter_m;              /* default 6e-3 */
  double pin_reach_m;                 /* radius of the flat pin tips; default 37e-3 */
  int n_pin_rows;                     /* default 3: 30, 50, 70 mm; 3 pins; 0, 60, 120 deg */
  bm_pin_row_def pin_rows[BM_MAX_PIN_ROWS];
  int n_discs;                        /* default 0 */
  bm_disc_def discs[BM_MAX_DISCS];
  char agitator_material[BM_NAME_MAX];/* default first material */
  int chamber_meshed;                 /* 1: the chamber wall and lids are not analytic walls
                                         (meshes bound the beads); default 0 */
  int agitator_meshed;                /* 1: the shaft, pins and discs are not analytic walls;
                                         default 0 */
  double speed_rpm;                   /* agitator speed; default 1200 */
  double ramp_s;                      /* linear ramp-up from rest; default 0 (full speed at once) */
} bm_mill_def;

typedef enum bm_flow_field {
  BM_FLOW_COUETTE = 0, /* the seed's Eq. 6 between shaft and wall, reduced at the lids */
  BM_FLOW_STILL,       /* slurry at rest */
  BM_FLOW_SOLID_BODY   /* rotating with the agitator as a rigid body */
} bm_flow_field;

typedef enum bm_drag_law {
  BM_DRAG_SEED = 0,        /* C_d = 23.5/Re + 4.6/sqrt(Re) + 0.3 (seed Eq. 4) */
  BM_DRAG_SCHILLER_NAUMANN /* C_d = 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000 */
} bm_drag_law;

/* The slurry (docs/model.md, "Slurry"): drag and buoyancy on every bead. */
typedef struct bm_slurry_def {
  int enabled;             /* default 0 (dry) */
  double density_kg_m3;    /* default 1029 (seed Table 1) */
  double viscosity_pa_s;   /* dynamic viscosity; default 1.1e-3 (seed Table 1) */
  bm_flow_field field;     /* default couette (needs the mill; without it: still) */
  double lid_layer_m;      /* the circular flow falls linearly to 0 at each lid over this
                              length; default 5e-3 (an assumption; the seed gives none) */
  double flow_rate_m3_s;   /* axial through-flow Q, added as Q / free cross-section; default 0 */
  bm_drag_law drag_law;    /* default seed */
  int buoyancy;            /* default 1: -rho_s V g */
  int pressure_gradient;   /* default 0: the force V rho_s (u.grad)u of the rotating slurry */
  /* The powder in it, for the specific impact energy E_w (seed Eq. 9). Used
   * wet or dry: a dry run still reports E_w per kg of the same sample. */
  double solids_mass_fraction; /* powder / slurry mass; default 0.05 (seed: 5.0 wt.%) */
  double sample_mass_kg;   /* W given directly; 0 = solids_mass_fraction x density x the
                              slurry volume (free volume less the beads' own volume) */
} bm_slurry_def;

/* Collision statistics (docs/model.md, "Collision statistics"). The run is cut into sample
 * intervals (one time-series row each); the measured window is the whole
 * intervals after the warm-up. */
typedef struct bm_stats_def {
  double warmup_s;          /* excluded from the window, rounded up to whole intervals;
                               BM_AUTO (default): found from the run's E_w series (MSER-5) */
  double sample_interval_s; /* time-series row length; 0 (default) = duration_s / 100 */
  double target_rel_error;  /* > 0: a run goes on past duration_s until E_w is steady with
                               this relative standard error, up to max_duration_s; 0 (default):
                               it stops at duration_s */
  double min_impact_energy_j; /* onsets with a smaller 1/2 m v^2 are not counted in E_w, the
                               event counts and the rates (the spectra keep them); default 0 */
} bm_stats_def;

/* ---------------------------------------------------------------- probes */
/* What the probes of probes.h sample (they are made from this part of the
 * definition; the simulation itself does not use it). */
#define BM_MAX_PROBE_LINES 8
#define BM_MAX_PROBE_BOXES 8

/* A probe line from a to b: beads whose centre lies within width of the
 * segment, binned along it. */
typedef struct bm_probe_line_def {
  char name[BM_NAME_MAX];
  double a_m[3], b_m[3];
  double width_m; /* 0 = one bead diameter */
  int bins;       /* 0 = 20 */
} bm_probe_line_def;

/* An axis-aligned box: the mean over the beads whose centre is inside. */
typedef struct bm_probe_box_def {
  char name[BM_NAME_MAX];
  double min_m[3], max_m[3];
} bm_probe_box_def;

typedef struct bm_probes_def {
  int wall_bins;          /* bins of the bottom line (axial) and the lid line (radial); 0 = 40 */
  double band_m;          /* half-width of the band around those lines; 0 = one bead diameter */
  double front_angle_deg; /* direction of the lid's radial line from e1; NaN = the bottom */
  int field_bins[3];      /* cylindrical field bins in r, theta, z; 0 = 8, 24, 16 */
  int n_lines;
  bm_probe_line_def lines[BM_MAX_PROBE_LINES];
  int n_boxes;
  bm_probe_box_def boxes[BM_MAX_PROBE_BOXES];
} bm_probes_def;

/* "auto" for the keys that take it (statistics.warmup_s, run.dt_s). */
#define BM_AUTO (-1.0)

/* The default Verlet skin, in smallest bead diameters. The lists are
 * rebuilt when a bead has moved half the skin; a larger skin means more
 * listed pairs but fewer rebuilds. In the running MiniZeta 0.3 was the
 * fastest (2 mm beads, dry: 11 % faster than 0.15, wet 1 to 7 %; 3 mm: 6 %;
 * bench/RESULTS.md, "Speed II, fifth session"). */
#define BM_SKIN_DIAMETERS 0.3

typedef struct bm_sim_def {
  double dt_s;         /* time step; default 1.1e-6 (seed Table 1); the case reader turns
                          run.dt_s: auto into a number (bm_sim_def_auto_dt) */
  double duration_s;   /* simulated time of bm_sim_run; default 0.01; with
                          stats.target_rel_error, the least a run goes */
  double max_duration_s; /* with stats.target_rel_error: the most a run goes; 0 (default)
                          = 10 x the least (bm_sim_def_least_duration_s) */
  double min_revolutions; /* the least a run goes in agitator revolutions after its ramp,
                          when longer than duration_s; default 0 */
  uint64_t seed;       /* random seed (fills, random velocities); default 1 */
  int threads;         /* OpenMP threads; 0 = the OpenMP default */

  bm_contact_model contact_model;  /* default hertz-mindlin */
  double linear_stiffness_n_m;     /* linear model k_n; 0 = derived per contact so
                                      that the peak overlap at impact_speed_m_s
                                      matches Hertz */
  double linear_tangential_ratio;  /* linear model k_t / k_n; default 2/7 */
  double impact_speed_m_s;         /* fastest expected impact speed, for the
                                      time-step check; 0 = estimated */
  double skin_m;                   /* Verlet skin; 0 = BM_SKIN_DIAMETERS x smallest
                                      diameter */
  double max_overlap_fraction;     /* stop when an overlap exceeds this fraction
                                      of the smaller radius; default 0.2 */

  double gravity_m_s2[3];          /* default (0, 0, -9.81) */

  int n_materials;
  bm_material_def materials[BM_MAX_MATERIALS];
  bm_interaction_def default_interaction;
  int n_interactions;
  bm_interaction_def interactions[BM_MAX_INTERACTIONS];

  int n_planes;
  bm_plane_def planes[BM_MAX_PLANES];
  int n_meshes;
  bm_mesh_def meshes[BM_MAX_MESHES];

  int n_beads;               /* explicit beads (not owned: the caller keeps them) */
  const bm_bead_def *beads;
  int refuse_list_overlaps;  /* 1: bm_sim_create refuses explicit beads that overlap each
                                other, a filled bead or a wall (BM_ERR_CASE naming
                                beads.list.K and by how much); a case file's definition has
                                it (a listed bead 0.1 mm into a wall is launched at tens of
                                m/s); default 0: code may start beads in contact */
  bm_fill_def fill;
  bm_mill_def mill;
  bm_slurry_def slurry;
  bm_stats_def stats;
  bm_probes_def probes;

  int record_contacts;       /* keep a bm_contact_record per finished contact */
} bm_sim_def;

/* The defaults listed above, with one material "zirconia" and no walls or beads. */
bm_sim_def bm_sim_def_default(void);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
