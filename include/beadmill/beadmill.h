/* beadmill: Discrete Element simulation of the grinding beads in a wet bead mill.
 *
 * The public API. Units are SI everywhere (m, s, kg, N, Pa, rad) unless a name
 * says otherwise. The simulation is an opaque handle built from a definition
 * struct that starts from bm_sim_def_default(); bead data is read through const
 * accessors. The library never prints and never exits: errors come back as codes
 * with a message in a bm_error. */
#ifndef BEADMILL_BEADMILL_H
#define BEADMILL_BEADMILL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- errors */

/* Errors a user can cause. The message names the file, line and key where
 * there is one ("case.yaml:12: run.dt_s: must be > 0"). */
typedef enum bm_error_code {
  BM_OK = 0,
  BM_ERR_CASE,        /* bad case file: syntax, unknown key, missing value, range */
  BM_ERR_IO,          /* a file could not be read or written */
  BM_ERR_MEMORY,      /* allocation failed */
  BM_ERR_TIMESTEP,    /* the time step would make the run unstable */
  BM_ERR_SETUP,       /* impossible set-up: beads overlapping, fill does not fit */
  BM_ERR_ARGUMENT,    /* bad command-line argument or API argument */
  BM_ERR_DATA         /* bad data file: size data, fits, model, a run folder's files */
} bm_error_code;

#define BM_MESSAGE_MAX 1024

typedef struct bm_error {
  bm_error_code code;
  char message[BM_MESSAGE_MAX];
} bm_error;

/* Short stable name of a code, e.g. "case" for BM_ERR_CASE. */
const char *bm_error_name(bm_error_code code);

/* Version and the git hash the library was built from ("unknown" outside git). */
const char *bm_version(void);
const char *bm_git_hash(void);

/* ------------------------------------------------------------ definition */

#define BM_NAME_MAX 32
#define BM_MAX_MATERIALS 8
#define BM_MAX_INTERACTIONS 36 /* one per unordered pair of 8 materials */
#define BM_MAX_PLANES 32
#define BM_MAX_PIN_ROWS 16
#define BM_MAX_DISCS 16
#define BM_MAX_SIZES 8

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

/* A horizontal stirred media mill (MODEL.md section 1), all walls analytic.
 * The chamber axis runs from origin_m (centre of the front lid) along axis;
 * angles around it go from e1 towards e2 = axis x e1, where e1 is +y made
 * perpendicular to the axis (+z when the axis is along y). With the default
 * axis +x: e1 = +y, e2 = +z, gravity -z across the axis. The agitator turns
 * right-handed about the axis. Defaults: the seed's NETZSCH MiniZeta, with
 * the pin layout of MODEL.md (3 rows x 3 pins). */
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

/* The slurry (MODEL.md section 4): drag and buoyancy on every bead. */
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

/* Collision statistics (MODEL.md section 5). The run is cut into sample
 * intervals (one time-series row each); the measured window is the whole
 * intervals after the warm-up. */
typedef struct bm_stats_def {
  double warmup_s;          /* excluded from the window; < 0 (default) = a quarter of
                               duration_s, rounded up to whole intervals */
  double sample_interval_s; /* time-series row length; 0 (default) = duration_s / 100 */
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

typedef struct bm_sim_def {
  double dt_s;         /* time step; default 1.1e-6 (seed Table 1) */
  double duration_s;   /* simulated time of bm_sim_run; default 0.01 */
  uint64_t seed;       /* random seed (fills, random velocities); default 1 */
  int threads;         /* OpenMP threads; 0 = the OpenMP default */

  bm_contact_model contact_model;  /* default hertz-mindlin */
  double linear_stiffness_n_m;     /* linear model k_n; 0 = derived per contact so
                                      that the peak overlap at impact_speed_m_s
                                      matches Hertz */
  double linear_tangential_ratio;  /* linear model k_t / k_n; default 2/7 */
  double impact_speed_m_s;         /* fastest expected impact speed, for the
                                      time-step check; 0 = estimated */
  double skin_m;                   /* Verlet skin; 0 = 0.15 x smallest diameter */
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

  int n_beads;               /* explicit beads (not owned: the caller keeps them) */
  const bm_bead_def *beads;
  bm_fill_def fill;
  bm_mill_def mill;
  bm_slurry_def slurry;
  bm_stats_def stats;
  bm_probes_def probes;

  int record_contacts;       /* keep a bm_contact_record per finished contact */
} bm_sim_def;

/* The slurry's velocity (m/s, 3 per point) at n points x (m, 3 per point) at
 * simulated time t (the agitator's speed with its ramp), as the simulation of
 * def sees it; for `beadmill flow`. BM_OK or an error naming the key. */
bm_error_code bm_slurry_field(const bm_sim_def *def, double t, int n, const double *x, double *u,
                              bm_error *err);

/* The defaults listed above, with one material "zirconia" and no walls or beads. */
bm_sim_def bm_sim_def_default(void);

/* The statistics' defaults, resolved in one place: the warm-up (s) is
 * stats.warmup_s, or a quarter of duration_s when that is < 0; the sample
 * interval (s) is stats.sample_interval_s, or duration_s / 100 when that is 0. */
double bm_stats_def_warmup_s(const bm_sim_def *d);
double bm_stats_def_sample_interval_s(const bm_sim_def *d);

/* The one consistency check of a definition (bm_sim_create makes it; the case
 * reader too, putting the key's file and line in front): BM_OK, or an error
 * whose message starts with the case key it is about
 * ("agitator.pin_rows.0.count: ..."): time step, overlap limit, plane
 * normals, the mill's geometry (bm_mill_check), the slurry, bead sizes. */
bm_error_code bm_sim_def_check(const bm_sim_def *d, bm_error *err);

/* ------------------------------------------------------------ simulation */

typedef struct bm_sim bm_sim;

typedef enum bm_status {
  BM_STATUS_RUNNING = 0,
  BM_STATUS_FINISHED,
  BM_STATUS_INTERRUPTED,      /* bm_sim_interrupt() was called */
  BM_STATUS_BEAD_ESCAPED,     /* a bead crossed a wall */
  BM_STATUS_OVERLAP_TOO_LARGE,
  BM_STATUS_NON_FINITE        /* a position or velocity is NaN or infinite */
} bm_status;

const char *bm_status_name(bm_status status); /* "finished", "bead_escaped", ... */

/* Time-step check made at creation. */
typedef struct bm_timestep_report {
  double impact_speed_m_s;     /* speed used for the check */
  double contact_time_s;       /* shortest contact duration at that speed */
  double steps_per_contact;    /* contact_time_s / dt_s */
  double rayleigh_time_s;      /* Rayleigh wave time of the smallest bead */
  int warning;                 /* 1 when steps_per_contact < 10 */
} bm_timestep_report;

/* Build a simulation. On failure returns NULL and fills err. Refuses a time
 * step with fewer than 5 steps per contact (BM_ERR_TIMESTEP). */
bm_sim *bm_sim_create(const bm_sim_def *def, bm_error *err);
void bm_sim_free(bm_sim *sim);

/* Advance by n steps, or fewer if the run stops; returns the status. */
bm_status bm_sim_step(bm_sim *sim, int64_t n);
/* Ask a running bm_sim_step to stop after the current step (signal-safe). */
void bm_sim_interrupt(bm_sim *sim);

bm_status bm_sim_status(const bm_sim *sim);
/* The definition the simulation was made from (its beads pointer is NULL). */
const bm_sim_def *bm_sim_definition(const bm_sim *sim);
/* Human-readable detail of a stop ("bead 12 at (0.1, 0, 0) behind wall floor"). */
const char *bm_sim_status_detail(const bm_sim *sim);

double bm_sim_time(const bm_sim *sim);      /* simulated time, s */
int64_t bm_sim_steps(const bm_sim *sim);    /* steps taken */
double bm_sim_dt(const bm_sim *sim);
int bm_sim_threads(const bm_sim *sim);      /* threads actually used */
/* Run on another number of threads, from 1 to the number it was made with
 * (the results do not change; `beadmill bench --threads 1,2` measures the
 * scaling this way). BM_OK; BM_ERR_CASE for a count out of range;
 * BM_ERR_MEMORY, and the run stops, when the contact states could not be
 * moved. */
bm_error_code bm_sim_set_threads(bm_sim *sim, int threads, bm_error *err);
bm_timestep_report bm_sim_timestep(const bm_sim *sim);

/* Bead state: arrays of bm_sim_bead_count() entries, xyz interleaved for the
 * vectors (3 per bead). Valid until the next step. The order is the engine's
 * (beads are sorted by space now and then, the same way for any thread
 * count); bm_sim_ids gives each entry's stable id, bm_sim_bead_index the
 * entry of an id. */
int bm_sim_bead_count(const bm_sim *sim);
const double *bm_sim_positions(const bm_sim *sim);         /* m */
const double *bm_sim_velocities(const bm_sim *sim);        /* m/s */
const double *bm_sim_angular_velocities(const bm_sim *sim);/* rad/s */
const double *bm_sim_radii(const bm_sim *sim);             /* m */
const int32_t *bm_sim_ids(const bm_sim *sim);              /* stable bead ids */
double bm_sim_bead_mass(const bm_sim *sim, int index);     /* kg */
int bm_sim_bead_index(const bm_sim *sim, int32_t id);      /* -1 if no such id */

/* Energies, J. The elastic term is the normal spring energy stored in the
 * contacts that are active now. */
typedef struct bm_energy {
  double kinetic_translational;
  double kinetic_rotational;
  double elastic;
  double gravitational; /* -m g.x summed, relative to the origin */
} bm_energy;
bm_energy bm_sim_energy(const bm_sim *sim);

/* Beads whose centre is behind a wall plane (lost from the domain). */
int bm_sim_lost_beads(const bm_sim *sim);

/* Number of contacts touching now: bead-bead and bead-wall. */
void bm_sim_contact_counts(const bm_sim *sim, int64_t *bead_bead, int64_t *bead_wall);
/* Pairs in the neighbour lists now (touching or within the skin): bead-bead
 * pairs and bead-wall candidates. */
void bm_sim_pair_counts(const bm_sim *sim, int64_t *bead_pairs, int64_t *wall_pairs);

/* Let the beads settle with the agitator held at rest, under gravity and a
 * viscous drag of rate 100/s (settling only), with the moduli divided by 100
 * and a step up to 10 times the run's (15 steps per contact at 0.3 m/s),
 * until they are still: the mean bead speed below still_speed_m_s at every
 * check (each 500 steps) over the last 5 ms, after at least 10 ms; or until
 * max_time_s has passed. Then the moduli come back in four steps of sqrt(10),
 * 500 steps each, so the overlaps shrink gently, and the clock starts again at
 * t = 0 with the agitator at its speed at t = 0; records made while settling
 * are dropped. Returns BM_OK, or BM_ERR_SETUP when a bead escapes or the
 * beads are not still by max_time_s (the message says how fast they were). */
typedef struct bm_settle_report {
  double settle_time_s;    /* simulated */
  int64_t steps;
  double max_speed_m_s;    /* at the end */
  double mean_speed_m_s;
  double dt_s;             /* the step used */
} bm_settle_report;
bm_error_code bm_sim_settle(bm_sim *sim, double max_time_s, double still_speed_m_s,
                            bm_settle_report *report, bm_error *err);

/* Work the slurry's drag has done on the beads since the start (or the
 * restart), J: positive when the slurry drives them, negative when it brakes. */
double bm_sim_drag_work(const bm_sim *sim);

/* Agitator state: angle (rad, right-handed about the axis) and speed (rad/s). */
double bm_sim_agitator_angle(const bm_sim *sim);
double bm_sim_agitator_omega(const bm_sim *sim);

/* -------------------------------------------------------- contact records */

/* What a bead touches in a collision event. */
typedef enum bm_event_kind {
  BM_EVENT_BEAD = 0, /* another bead */
  BM_EVENT_CHAMBER,  /* the chamber's cylindrical wall */
  BM_EVENT_LID,      /* the front or the back lid */
  BM_EVENT_SHAFT,
  BM_EVENT_PIN,
  BM_EVENT_DISC,
  BM_EVENT_PLANE,    /* a plane wall of the scene */
  BM_N_EVENT_KINDS
} bm_event_kind;

/* "bead", "chamber", "lid", "shaft", "pin", "disc", "plane". */
const char *bm_event_kind_name(bm_event_kind kind);

/* One finished contact (kept when bm_sim_def.record_contacts is set): a
 * collision event from its onset (the first step with an overlap) to its end.
 * Speeds are of bead a relative to b (or to the wall's moving surface): the
 * normal part at the contact point (positive approaching), the tangential
 * slip at the contact point, and the whole relative velocity of the centres
 * (v_begin, for the impact energy). */
typedef struct bm_contact_record {
  int32_t a;            /* bead id */
  int32_t b;            /* bead id, or -1 - wall index for a wall */
  int32_t kind;         /* bm_event_kind */
  double t_begin_s, t_end_s;
  double x_begin_m[3];  /* contact point at onset */
  double mass_a_kg, mass_b_kg;  /* mass_b 0 for a wall */
  double max_overlap_m;
  double max_normal_force_n;
  double vn_begin_m_s, vt_begin_m_s, v_begin_m_s;
  double vn_end_m_s, vt_end_m_s;
  double dissipated_j;  /* mechanical energy the contact took out of the beads */
} bm_contact_record;

/* Records finished since the last call, in a deterministic order; the pointer
 * is valid until the next step or call. */
const bm_contact_record *bm_sim_take_contact_records(bm_sim *sim, size_t *count);

/* ------------------------------------------------- collision statistics */

/* Kept in every run (not while settling), whether or not records are. An
 * event is a new contact; its impact energy is E = 1/2 m v^2 (seed Eq. 9) with
 * v the relative speed of the centres at onset (or its normal part, for the
 * "normal" variant) and m the bead's mass against a wall, 2 m1 m2 / (m1 + m2)
 * against a bead (the bead's mass for equal beads). The stress energy of
 * Kwade's model is SE = d^3 rho v^2 = (6 / pi) m v^2. The dissipated energy
 * of a contact is the work its forces did on the relative motion, counted
 * when it ends. */

#define BM_SPECTRUM_BINS 80        /* 5 log bins per decade, */
#define BM_SPECTRUM_MIN_J 1e-16    /* from 1e-16 J to 1 J; the end bins take
                                      everything beyond */
#define BM_SPECTRUM_PER_DECADE 5

typedef enum bm_spectrum_quantity {
  BM_SPECTRUM_IMPACT = 0,   /* 1/2 m v^2, J */
  BM_SPECTRUM_IMPACT_NORMAL,/* 1/2 m vn^2, J */
  BM_SPECTRUM_STRESS,       /* SE = (6 / pi) m v^2, J */
  BM_SPECTRUM_DISSIPATED,   /* per finished contact, J */
  BM_N_SPECTRA
} bm_spectrum_quantity;

/* Lower edge of spectrum bin k (bin k holds [edge(k), edge(k + 1))), J. */
double bm_spectrum_edge(int k);
/* The bin of energy e (the end bins for e beyond the range or <= 0). */
int bm_spectrum_bin(double e);

/* One sample interval of the run. Sums are over the events of the interval;
 * means are over its steps. */
typedef struct bm_stats_row {
  double t_end_s, duration_s;
  double kinetic_j;                          /* translational + rotational, at t_end */
  int64_t events[BM_N_EVENT_KINDS];          /* onsets */
  double impact_j[BM_N_EVENT_KINDS];         /* sum of 1/2 m v^2 */
  double impact_normal_j[BM_N_EVENT_KINDS];  /* sum of 1/2 m vn^2 */
  double dissipated_j[BM_N_EVENT_KINDS];     /* contacts that ended */
  double torque_nm;      /* mean torque the agitator needs (against the beads) */
  double power_w;        /* mean of torque x omega */
  double drag_power_w;   /* mean power of the slurry's drag on the beads */
} bm_stats_row;

/* The measured window and what was measured in it. */
typedef struct bm_collision_summary {
  double warmup_s;        /* the window starts here */
  double measured_s;      /* its length t_s (0: the run ended in the warm-up) */
  int rows;               /* sample intervals in it */
  double sample_mass_kg;  /* W */
  int64_t events[BM_N_EVENT_KINDS];
  double impact_j[BM_N_EVENT_KINDS], impact_normal_j[BM_N_EVENT_KINDS];
  double dissipated_j[BM_N_EVENT_KINDS];
  /* E_w = sum E / (W t_s), J/(kg s), with the standard error of batch means;
   * NaN without a window or with W = 0 */
  double e_w, e_w_stderr, e_w_normal, e_w_normal_stderr;
  double e_w_kind[BM_N_EVENT_KINDS];
  /* E_w over the first and the second half of the window's full intervals:
   * in a steady run their difference has a standard deviation of about
   * 2 e_w_stderr; a larger drift says the run is not steady yet */
  double e_w_first_half, e_w_second_half;
  double impact_power_w;  /* sum E / t_s, the same without W */
  double torque_nm, torque_stderr_nm;
  double power_w, power_stderr_w;
  double drag_power_w;
  double chamber_force_n[3]; /* mean force of the beads on the chamber wall and lids */
  int batches;               /* batches of the error estimates */
} bm_collision_summary;

/* The window's statistics so far. */
void bm_sim_collision_summary(const bm_sim *sim, bm_collision_summary *out);
/* Time-series rows so far (every finished interval, warm-up included). */
const bm_stats_row *bm_sim_stats_rows(const bm_sim *sim, int *count);
/* The interval under way (means so far, t_end_s = now): 1, or 0 when none. */
int bm_sim_stats_partial_row(const bm_sim *sim, bm_stats_row *row);
/* Per bead, in the order of bm_sim_positions (entry i is bead
 * bm_sim_ids()[i]), over the window so far: collision events (a bead-bead
 * event counts half to each of its beads) and impact energy (J, shared the
 * same way). Arrays of bm_sim_bead_count() entries. */
void bm_sim_bead_impacts(const bm_sim *sim, const double **events, const double **energy);
/* Histogram counts of the window: [kind][quantity][bin]. */
const int64_t *bm_sim_spectra(const bm_sim *sim);
/* Torque the agitator needs now (N m, positive against the beads' drag on it
 * when it turns forward) and the sample mass W. */
double bm_sim_agitator_torque(const bm_sim *sim);
double bm_sim_sample_mass(const bm_sim *sim);

/* Mean of x[0..n) and its standard error by batch means: the series is cut
 * into `batches` equal consecutive batches (the first n % batches values are
 * left out), and the error is the standard deviation of the batch means over
 * sqrt(batches). Needs batches >= 2 and n >= batches; else the error is NaN.
 * Returns the batches used. */
int bm_batch_means(const double *x, int n, int batches, double *mean, double *stderr_out);

/* Name of wall index w ("floor"). */
const char *bm_sim_wall_name(const bm_sim *sim, int w);
int bm_sim_wall_count(const bm_sim *sim);

/* ----------------------------------------------------------- checkpoints */

/* Write the complete state (beads, forces, contact springs and onset data,
 * time) to path, through path.tmp renamed into place. Native byte order. */
int bm_sim_write_checkpoint(const bm_sim *sim, const char *path, bm_error *err);

/* A simulation from a definition (materials, walls, law, dt) and the beads
 * and contact state of a checkpoint; the definition's own beads and fill are
 * ignored. With the same definition the run continues bit for bit as if it
 * had never stopped. */
bm_sim *bm_sim_create_from_checkpoint(const bm_sim_def *def, const char *path, bm_error *err);

/* -------------------------------------------------------------- profile */

/* Wall-clock seconds spent in each phase of the step since creation. */
typedef struct bm_profile {
  double body_s;       /* gravity, slurry (drag, buoyancy, pressure gradient), settling damping */
  double neighbor_s;
  double contact_s;
  double wall_s;
  double integrate_s;
  double statistics_s;
  int64_t rebuilds;
} bm_profile;
bm_profile bm_sim_profile(const bm_sim *sim);

#ifdef __cplusplus
}
#endif
#endif
