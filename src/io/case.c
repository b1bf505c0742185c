/* Case files: YAML -> tree -> --set overrides -> validated bm_sim_def.
 *
 * The YAML is first copied out of libyaml's document (an array of nodes
 * addressed by id, awkward to edit) into a small tree of our own, so that
 * overrides can be spliced in before validation and keep their own origin
 * ("--set" instead of a line). One descriptor table (top_fields) lists every
 * key with type, unit, default, doc and where it is stored; the sections that
 * hold named maps or lists (materials, interactions, walls.planes,
 * agitator.pin_rows, agitator.discs, beads.sizes, beads.list) have small item
 * tables of the same shape. The same tables drive reading, `beadmill help
 * case` and the effective configuration, so they cannot drift apart. Checks
 * across keys (the mill's geometry) come from a small table of relations,
 * pass 3. */
#include "beadmill/case.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "core/error.h"
#include "core/wholefile.h"

/* ================================================================ tree */

/* Where a key or value came from. Overrides point src at SET_SRC and have no
 * line; messages then read "--set KEY: ...". */
typedef struct loc {
  const char *src;
  int line; /* 1-based; 0 = none */
} loc;

static const char SET_SRC[] = "--set";

typedef enum node_kind { N_NULL, N_SCALAR, N_MAP, N_SEQ } node_kind;

typedef struct node node;

/* A mapping pair or a sequence item. `at` is the key (mapping) or the item
 * (sequence): errors about a value name the line of its key. */
typedef struct entry {
  char *key; /* NULL in a sequence */
  loc at;
  node *val; /* NULL reads as null */
} entry;

struct node {
  node_kind kind;
  loc at;
  char *text;    /* N_SCALAR */
  entry *items;  /* N_MAP, N_SEQ */
  int n, cap;
};

struct bm_case {
  bm_sim_def sim;
  bm_output_def out;
  bm_bead_def *beads; /* sim.beads points here */
  char *source;
  char **overrides; /* as given, for the effective configuration */
  int n_overrides;
};

/* ================================================================ descriptors */

typedef enum field_type {
  F_NUMBER,   /* double */
  F_INT,      /* int */
  F_SEED,     /* uint64_t */
  F_BOOL,     /* int 0/1 */
  F_VEC3,     /* double[3] */
  F_ENUM,     /* an int-sized enum, by the names in field.names */
  F_NAME,     /* char[BM_NAME_MAX], free text */
  F_MATERIAL, /* char[BM_NAME_MAX], must name a material */
  /* sections with an item table of their own */
  F_MATERIALS,
  F_INTERACTIONS,
  F_LIST,     /* a list of items in a fixed array of bm_sim_def (field.count_offset..) */
  F_BEADS
} field_type;

/* F_ENUM stores through an int. */
_Static_assert(sizeof(bm_contact_model) == sizeof(int) && sizeof(bm_fill_region) == sizeof(int) &&
                   sizeof(bm_flow_field) == sizeof(int) && sizeof(bm_drag_law) == sizeof(int),
               "enums read as int");

typedef enum target { T_SIM, T_OUT, T_ITEM } target;
typedef enum bound_kind { B_NONE, B_INCL, B_EXCL } bound_kind;
enum { REQUIRED = 1, NONZERO = 2 };

typedef struct ctx ctx;

typedef struct field {
  const char *key;      /* full dotted path (top table) or item key */
  field_type type;
  const char *unit;     /* "-" for none */
  const char *def_text; /* NULL: the default is whatever bm_sim_def_default() holds */
  const char *doc;
  target tgt;
  size_t offset;
  bound_kind lo_kind, hi_kind;
  double lo, hi;
  double div; /* stored = value in the file / div (mm -> m); 0 = as is */
  unsigned flags;
  const char *const *names; /* F_ENUM: the name of each value, by value */
  int n_names;
  const struct field *items; /* F_MATERIALS .. F_BEADS */
  int n_items;
  const char *noun; /* item name in messages ("plane") */
  /* F_LIST: where the item count lives, the item size, the most items, the
   * values an item starts from (NULL: zeros; F_MATERIAL keys start from the
   * first material), and a check of the whole list once read (or NULL). */
  size_t count_offset, item_size;
  int max_items;
  const void *proto;
  int (*check)(ctx *x, const struct field *f, const struct entry *e);
} field;

#define AT_SIM(m) .tgt = T_SIM, .offset = offsetof(bm_sim_def, m)
#define AT_OUT(m) .tgt = T_OUT, .offset = offsetof(bm_output_def, m)
#define AT_ITEM(type, m) .tgt = T_ITEM, .offset = offsetof(type, m)
#define GT(v) .lo_kind = B_EXCL, .lo = (v)
#define GE(v) .lo_kind = B_INCL, .lo = (v)
#define LT(v) .hi_kind = B_EXCL, .hi = (v)
#define LE(v) .hi_kind = B_INCL, .hi = (v)
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define CHOICES(a) .names = (a), .n_names = COUNT(a)
#define AT_LIST(array, count, type, max)                                                 \
  .tgt = T_SIM, .offset = offsetof(bm_sim_def, array),                                  \
  .count_offset = offsetof(bm_sim_def, count), .item_size = sizeof(type), .max_items = (max)
#define MM .div = 1000 /* a length given in mm, stored in m */

/* The one table of names of each enum of the definition, by value: the case
 * file's words, and those of the effective configuration and summary.json. */
static const char *const model_names[] = {"hertz-mindlin", "linear"}; /* by bm_contact_model */
static const char *const region_names[] = {"box", "mill"};           /* by bm_fill_region */
static const char *const flow_field_names[] = {"couette", "still", "solid-body"}; /* bm_flow_field */
static const char *const drag_law_names[] = {"seed", "schiller-naumann"};          /* bm_drag_law */

static const char *enum_name(const char *const *names, int n, int v) {
  return v >= 0 && v < n ? names[v] : "?";
}
const char *bm_contact_model_name(bm_contact_model m) {
  return enum_name(model_names, COUNT(model_names), (int)m);
}
const char *bm_fill_region_name(bm_fill_region r) {
  return enum_name(region_names, COUNT(region_names), (int)r);
}
const char *bm_flow_field_name(bm_flow_field f) {
  return enum_name(flow_field_names, COUNT(flow_field_names), (int)f);
}
const char *bm_drag_law_name(bm_drag_law l) {
  return enum_name(drag_law_names, COUNT(drag_law_names), (int)l);
}

static const field material_items[] = {
    {.key = "density_kg_m3", .type = F_NUMBER, .unit = "kg/m3", .doc = "density",
     AT_ITEM(bm_material_def, density_kg_m3), GT(0)},
    {.key = "youngs_modulus_pa", .type = F_NUMBER, .unit = "Pa", .doc = "Young's modulus E",
     AT_ITEM(bm_material_def, youngs_modulus_pa), GT(0)},
    {.key = "poisson_ratio", .type = F_NUMBER, .unit = "-", .doc = "Poisson ratio",
     AT_ITEM(bm_material_def, poisson_ratio), GT(-1), LT(0.5)},
};

static const field interaction_items[] = {
    {.key = "restitution", .type = F_NUMBER, .unit = "-", .doc = "coefficient of restitution e",
     AT_ITEM(bm_interaction_def, restitution), GT(0), LE(1)},
    {.key = "friction", .type = F_NUMBER, .unit = "-", .doc = "Coulomb sliding friction mu",
     AT_ITEM(bm_interaction_def, friction), GE(0)},
    {.key = "rolling_friction", .type = F_NUMBER, .unit = "-",
     .doc = "rolling resistance mu_r (torque mu_r R* F_n); 0 = off",
     AT_ITEM(bm_interaction_def, rolling_friction), GE(0)},
};

static const field plane_items[] = {
    {.key = "name", .type = F_NAME, .unit = "-", .def_text = "required",
     .doc = "wall name, unique; used in messages and outputs", AT_ITEM(bm_plane_def, name),
     .flags = REQUIRED},
    {.key = "point_m", .type = F_VEC3, .unit = "m", .def_text = "required",
     .doc = "a point on the plane", AT_ITEM(bm_plane_def, point_m), .flags = REQUIRED},
    {.key = "normal", .type = F_VEC3, .unit = "-", .def_text = "required",
     .doc = "normal, any length > 0; beads live on the side it points to",
     AT_ITEM(bm_plane_def, normal), .flags = REQUIRED | NONZERO},
    {.key = "material", .type = F_MATERIAL, .unit = "-", .def_text = "the first material",
     .doc = "wall material", AT_ITEM(bm_plane_def, material)},
};

static const field pin_row_items[] = {
    {.key = "axial_mm", .type = F_NUMBER, .unit = "mm", .def_text = "required",
     .doc = "distance of the pins' axes from the front lid, within the shaft",
     AT_ITEM(bm_pin_row_def, axial_m), GE(0), MM, .flags = REQUIRED},
    {.key = "count", .type = F_INT, .unit = "-", .doc = "pins in the row, equally spaced around",
     AT_ITEM(bm_pin_row_def, count), GE(1), LE(1000)},
    {.key = "angle_deg", .type = F_NUMBER, .unit = "deg",
     .doc = "angle of the first pin around the axis, from e1 towards e2 (bm_mill_def)",
     AT_ITEM(bm_pin_row_def, angle_deg), GE(-360), LE(360)},
};
static const bm_pin_row_def pin_row_proto = {.count = 3};

static const field disc_items[] = {
    {.key = "axial_mm", .type = F_NUMBER, .unit = "mm", .def_text = "required",
     .doc = "mid-plane of the disc, from the front lid, within the shaft",
     AT_ITEM(bm_disc_def, axial_m), GE(0), MM, .flags = REQUIRED},
    {.key = "diameter_mm", .type = F_NUMBER, .unit = "mm", .def_text = "required",
     .doc = "disc diameter, below the chamber's", AT_ITEM(bm_disc_def, diameter_m), GT(0), MM,
     .flags = REQUIRED},
    {.key = "thickness_mm", .type = F_NUMBER, .unit = "mm", .def_text = "required",
     .doc = "disc thickness", AT_ITEM(bm_disc_def, thickness_m), GT(0), MM, .flags = REQUIRED},
};

static const field size_items[] = {
    {.key = "diameter_mm", .type = F_NUMBER, .unit = "mm", .def_text = "required",
     .doc = "bead diameter of this size", AT_ITEM(bm_size_def, diameter_m), GT(0), LE(1000), MM,
     .flags = REQUIRED},
    {.key = "fraction", .type = F_NUMBER, .unit = "-",
     .doc = "share of the bead volume (the shares are normalised to sum 1)",
     AT_ITEM(bm_size_def, fraction), GT(0)},
};
static const bm_size_def size_proto = {.fraction = 1};

static const field probe_line_items[] = {
    {.key = "name", .type = F_NAME, .unit = "-", .def_text = "\"\"", .doc = "the line's name in probe_lines.csv",
     AT_ITEM(bm_probe_line_def, name)},
    {.key = "a_m", .type = F_VEC3, .unit = "m", .def_text = "required", .doc = "start of the line",
     AT_ITEM(bm_probe_line_def, a_m), .flags = REQUIRED},
    {.key = "b_m", .type = F_VEC3, .unit = "m", .def_text = "required", .doc = "end of the line",
     AT_ITEM(bm_probe_line_def, b_m), .flags = REQUIRED},
    {.key = "width_mm", .type = F_NUMBER, .unit = "mm", .def_text = "0 (= one bead diameter)",
     .doc = "beads whose centre is within this distance of the line count", AT_ITEM(bm_probe_line_def, width_m),
     GE(0), MM},
    {.key = "bins", .type = F_INT, .unit = "-", .def_text = "0 (= 20)", .doc = "bins along the line",
     AT_ITEM(bm_probe_line_def, bins), GE(0)},
};

static const field probe_box_items[] = {
    {.key = "name", .type = F_NAME, .unit = "-", .def_text = "\"\"", .doc = "the box's name in probe_boxes.csv",
     AT_ITEM(bm_probe_box_def, name)},
    {.key = "min_m", .type = F_VEC3, .unit = "m", .def_text = "required", .doc = "low corner",
     AT_ITEM(bm_probe_box_def, min_m), .flags = REQUIRED},
    {.key = "max_m", .type = F_VEC3, .unit = "m", .def_text = "required", .doc = "high corner",
     AT_ITEM(bm_probe_box_def, max_m), .flags = REQUIRED},
};

static const field bead_items[] = {
    {.key = "position_m", .type = F_VEC3, .unit = "m", .def_text = "required",
     .doc = "centre position", AT_ITEM(bm_bead_def, position_m), .flags = REQUIRED},
    {.key = "velocity_m_s", .type = F_VEC3, .unit = "m/s", .def_text = "[0, 0, 0]",
     .doc = "initial velocity", AT_ITEM(bm_bead_def, velocity_m_s)},
    {.key = "angular_velocity_rad_s", .type = F_VEC3, .unit = "rad/s", .def_text = "[0, 0, 0]",
     .doc = "initial angular velocity", AT_ITEM(bm_bead_def, angular_velocity_rad_s)},
    {.key = "diameter_mm", .type = F_NUMBER, .unit = "mm", .def_text = "beads.diameter_mm",
     .doc = "diameter", AT_ITEM(bm_bead_def, diameter_m), GT(0), LE(1000), MM},
    {.key = "material", .type = F_MATERIAL, .unit = "-", .def_text = "beads.material",
     .doc = "bead material", AT_ITEM(bm_bead_def, material)},
};

static int check_plane_names(ctx *x, const field *f, const entry *e);

/* Every key of a case file, in the order of help and the effective file.
 * Materials come before the keys that name them, run before output (whose
 * intervals default from run.duration_s), beads.diameter_mm and
 * beads.material before beads.list (whose items default to them). The
 * chamber and agitator sections make the mill; chamber.enabled comes first so
 * that the effective file says outright whether there is one, and so does
 * slurry.enabled for the slurry. */
static const field top_fields[] = {
    {.key = "run.duration_s", .type = F_NUMBER, .unit = "s", .doc = "simulated time",
     AT_SIM(duration_s), GT(0), LE(1e6)},
    {.key = "run.dt_s", .type = F_NUMBER, .unit = "s", .doc = "time step (seed Table 1)",
     AT_SIM(dt_s), GT(0), LE(1e-2)},
    {.key = "run.seed", .type = F_SEED, .unit = "-",
     .doc = "random seed for fills and velocities", AT_SIM(seed)},
    {.key = "run.threads", .type = F_INT, .unit = "-",
     .doc = "OpenMP threads, 0 = OpenMP default", AT_SIM(threads), GE(0), LE(1024)},
    {.key = "run.gravity_m_s2", .type = F_VEC3, .unit = "m/s2", .doc = "gravity vector",
     AT_SIM(gravity_m_s2)},

    {.key = "contact.model", .type = F_ENUM, .unit = "-",
     .doc = "normal/tangential contact law", AT_SIM(contact_model), CHOICES(model_names)},
    {.key = "contact.linear_stiffness_n_m", .type = F_NUMBER, .unit = "N/m",
     .doc = "linear model k_n; 0 = derived per contact from Hertz at "
            "contact.impact_speed_m_s",
     AT_SIM(linear_stiffness_n_m), GE(0)},
    {.key = "contact.linear_tangential_ratio", .type = F_NUMBER, .unit = "-",
     .doc = "k_t/k_n of the linear model", AT_SIM(linear_tangential_ratio), GT(0), LE(10)},
    {.key = "contact.impact_speed_m_s", .type = F_NUMBER, .unit = "m/s",
     .doc = "fastest expected impact speed for the time-step check; 0 = estimated",
     AT_SIM(impact_speed_m_s), GE(0)},
    {.key = "contact.max_overlap_fraction", .type = F_NUMBER, .unit = "-",
     .doc = "stop the run when an overlap exceeds this fraction of the smaller radius",
     AT_SIM(max_overlap_fraction), GT(0), LE(1)},

    {.key = "neighbor.skin_m", .type = F_NUMBER, .unit = "m",
     .doc = "Verlet skin; 0 = 0.15 x smallest bead diameter", AT_SIM(skin_m), GE(0)},

    {.key = "materials", .type = F_MATERIALS, .unit = "-",
     .def_text = "one material \"zirconia\" with the defaults below",
     .doc = "a mapping NAME -> properties (NAME: letters, digits, _); replaces the "
            "default list; each property is optional",
     .items = material_items, .n_items = COUNT(material_items), .noun = "material"},
    {.key = "interactions", .type = F_INTERACTIONS, .unit = "-",
     .def_text = "only \"default\"",
     .doc = "\"default\" -> the pair not listed; \"A-B\" (two material names, A-A "
            "allowed) -> that pair, its properties defaulting to those of \"default\"",
     .items = interaction_items, .n_items = COUNT(interaction_items),
     .noun = "interaction"},

    {.key = "walls.planes", .type = F_LIST, .unit = "-", .def_text = "[] (no walls)",
     .doc = "a list of plane walls", .items = plane_items, .n_items = COUNT(plane_items),
     .noun = "plane", AT_LIST(planes, n_planes, bm_plane_def, BM_MAX_PLANES),
     .check = check_plane_names},

    {.key = "chamber.enabled", .type = F_BOOL, .unit = "-",
     .def_text = "true when the case has a chamber or an agitator section, else false",
     .doc = "simulate the mill: a horizontal cylinder chamber with two lids, and the agitator "
            "(shaft, pins, discs) turning inside it",
     AT_SIM(mill.enabled)},
    {.key = "chamber.diameter_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "inner diameter (seed: NETZSCH MiniZeta)", AT_SIM(mill.chamber_diameter_m), GT(0),
     MM},
    {.key = "chamber.length_mm", .type = F_NUMBER, .unit = "mm", .doc = "length, lid to lid",
     AT_SIM(mill.chamber_length_m), GT(0), MM},
    {.key = "chamber.origin_m", .type = F_VEC3, .unit = "m", .doc = "centre of the front lid",
     AT_SIM(mill.origin_m)},
    {.key = "chamber.axis", .type = F_VEC3, .unit = "-",
     .doc = "axis direction, front lid to back lid, any length > 0; angles go from e1 (+y made "
            "perpendicular to it, +z when it is along y) towards e2 = axis x e1",
     AT_SIM(mill.axis), .flags = NONZERO},
    {.key = "chamber.material", .type = F_MATERIAL, .unit = "-", .def_text = "the first material",
     .doc = "material of the chamber wall and lids", AT_SIM(mill.chamber_material)},

    {.key = "agitator.speed_rpm", .type = F_NUMBER, .unit = "rpm",
     .doc = "agitator speed, right-handed about chamber.axis", AT_SIM(mill.speed_rpm), GE(0),
     LE(100000)},
    {.key = "agitator.ramp_s", .type = F_NUMBER, .unit = "s",
     .doc = "linear ramp-up from rest to agitator.speed_rpm; 0 = full speed at once",
     AT_SIM(mill.ramp_s), GE(0)},
    {.key = "agitator.material", .type = F_MATERIAL, .unit = "-",
     .def_text = "the first material", .doc = "material of the shaft, pins and discs",
     AT_SIM(mill.agitator_material)},
    {.key = "agitator.shaft_diameter_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "shaft diameter, below chamber.diameter_mm", AT_SIM(mill.shaft_diameter_m), GT(0),
     MM},
    {.key = "agitator.shaft_start_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "front face of the shaft, from the front lid (the front gap)",
     AT_SIM(mill.shaft_start_m), GE(0), MM},
    {.key = "agitator.shaft_end_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "back end of the shaft, from the front lid; at most chamber.length_mm",
     AT_SIM(mill.shaft_end_m), MM},
    {.key = "agitator.pin_diameter_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "diameter of the cylindrical pins", AT_SIM(mill.pin_diameter_m), GE(0), MM},
    {.key = "agitator.pin_reach_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "radius of the pins' flat tips: above the shaft radius, below the chamber radius",
     AT_SIM(mill.pin_reach_m), MM},
    {.key = "agitator.pin_rows", .type = F_LIST, .unit = "-",
     .def_text = "3 rows at 30, 50, 70 mm, 3 pins each, at 0, 60, 120 deg ([] = no pins)",
     .doc = "rows of radial pins on the shaft", .items = pin_row_items,
     .n_items = COUNT(pin_row_items), .noun = "pin row",
     AT_LIST(mill.pin_rows, mill.n_pin_rows, bm_pin_row_def, BM_MAX_PIN_ROWS),
     .proto = &pin_row_proto},
    {.key = "agitator.discs", .type = F_LIST, .unit = "-", .def_text = "[] (none)",
     .doc = "solid coaxial discs on the shaft", .items = disc_items, .n_items = COUNT(disc_items),
     .noun = "disc", AT_LIST(mill.discs, mill.n_discs, bm_disc_def, BM_MAX_DISCS)},

    {.key = "slurry.enabled", .type = F_BOOL, .unit = "-",
     .def_text = "true when the case has a slurry section, else false",
     .doc = "simulate the slurry around the beads: drag and buoyancy on every bead",
     AT_SIM(slurry.enabled)},
    {.key = "slurry.density_kg_m3", .type = F_NUMBER, .unit = "kg/m3",
     .doc = "slurry density rho_s (seed Table 1)", AT_SIM(slurry.density_kg_m3), GT(0)},
    {.key = "slurry.viscosity_pa_s", .type = F_NUMBER, .unit = "Pa s",
     .doc = "dynamic viscosity of the slurry (seed Table 1)", AT_SIM(slurry.viscosity_pa_s),
     GT(0)},
    {.key = "slurry.field", .type = F_ENUM, .unit = "-",
     .doc = "circular flow of the slurry: Couette between shaft and wall (seed Eq. 6), at rest, "
            "or turning with the agitator",
     AT_SIM(slurry.field), CHOICES(flow_field_names)},
    {.key = "slurry.lid_layer_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "the circular flow falls linearly to zero at each lid over this length (an "
            "assumption)",
     AT_SIM(slurry.lid_layer_m), GE(0), MM},
    {.key = "slurry.flow_rate_l_min", .type = F_NUMBER, .unit = "l/min",
     .doc = "axial through-flow of the recirculation, added as a uniform axial velocity Q / free "
            "cross-section",
     AT_SIM(slurry.flow_rate_m3_s), GE(0), .div = 60000},
    {.key = "slurry.drag_law", .type = F_ENUM, .unit = "-",
     .doc = "seed: C_d = 23.5/Re + 4.6/sqrt(Re) + 0.3 (Eq. 4); schiller-naumann: 24/Re (1 + 0.15 "
            "Re^0.687)",
     AT_SIM(slurry.drag_law), CHOICES(drag_law_names)},
    {.key = "slurry.buoyancy", .type = F_BOOL, .unit = "-",
     .doc = "buoyancy -rho_s V g (seed Eq. 7)", AT_SIM(slurry.buoyancy)},
    {.key = "slurry.pressure_gradient", .type = F_BOOL, .unit = "-",
     .doc = "the force V rho_s (u.grad)u of the rotating slurry, which pushes beads inward "
            "(beyond the seed)",
     AT_SIM(slurry.pressure_gradient)},
    {.key = "slurry.solids_mass_fraction", .type = F_NUMBER, .unit = "-",
     .doc = "mass fraction of powder in the slurry (seed: 5.0 wt.%); with the slurry volume "
            "(free volume less the beads' own) it gives the sample mass W of E_w",
     AT_SIM(slurry.solids_mass_fraction), GE(0), LT(1)},
    {.key = "slurry.sample_mass_g", .type = F_NUMBER, .unit = "g",
     .def_text = "0 (= from slurry.solids_mass_fraction)",
     .doc = "the powder sample's mass W in the mill, given directly", AT_SIM(slurry.sample_mass_kg),
     GE(0), .div = 1000},

    {.key = "probes.wall_bins", .type = F_INT, .unit = "-", .def_text = "0 (= 40)",
     .doc = "bins of the bottom line along the chamber wall and of the front lid's radial line",
     AT_SIM(probes.wall_bins), GE(0)},
    {.key = "probes.lines", .type = F_LIST, .unit = "-", .def_text = "[] (none)",
     .doc = "probe lines: mean bead velocities binned along each (probe_lines.csv)",
     .items = probe_line_items, .n_items = COUNT(probe_line_items), .noun = "line",
     AT_LIST(probes.lines, probes.n_lines, bm_probe_line_def, BM_MAX_PROBE_LINES)},
    {.key = "probes.boxes", .type = F_LIST, .unit = "-", .def_text = "[] (none)",
     .doc = "probe boxes: mean bead velocities inside each (probe_boxes.csv)",
     .items = probe_box_items, .n_items = COUNT(probe_box_items), .noun = "box",
     AT_LIST(probes.boxes, probes.n_boxes, bm_probe_box_def, BM_MAX_PROBE_BOXES)},

    {.key = "statistics.warmup_s", .type = F_NUMBER, .unit = "s",
     .def_text = "run.duration_s / 4",
     .doc = "simulated time left out of the measured window of E_w, torque and spectra; rounded "
            "up to whole output.interval_s",
     AT_SIM(stats.warmup_s), GE(0)},

    {.key = "beads.material", .type = F_MATERIAL, .unit = "-", .def_text = "the first material",
     .doc = "material of filled beads, and the default for listed beads",
     AT_SIM(fill.material)},
    {.key = "beads.diameter_mm", .type = F_NUMBER, .unit = "mm",
     .doc = "diameter of filled beads, and the default for listed beads",
     AT_SIM(fill.diameter_m), GT(0), LE(1000), MM},
    {.key = "beads.sizes", .type = F_LIST, .unit = "-",
     .def_text = "[] (one size, beads.diameter_mm)",
     .doc = "a mixture of bead sizes by volume; when given, beads.diameter_mm is not used for the "
            "fill (listed beads still default to it)",
     .items = size_items, .n_items = COUNT(size_items), .noun = "size",
     AT_LIST(fill.sizes, fill.n_sizes, bm_size_def, BM_MAX_SIZES), .proto = &size_proto},
    {.key = "beads.count", .type = F_INT, .unit = "-",
     .doc = "beads to fill into beads.region, clear of each other and of every wall; "
            "0 = from beads.bulk_volume_cm3",
     AT_SIM(fill.count), GE(0)},
    {.key = "beads.bulk_volume_cm3", .type = F_NUMBER, .unit = "cm3",
     .doc = "bulk volume of the fill when beads.count is 0: round(V phi / V_bead) beads, phi = "
            "beads.packing_fraction; 0 = no fill",
     AT_SIM(fill.bulk_volume_m3), GE(0), .div = 1e6},
    {.key = "beads.packing_fraction", .type = F_NUMBER, .unit = "-",
     .doc = "packing fraction phi of beads.bulk_volume_cm3", AT_SIM(fill.packing_fraction),
     GT(0), LE(0.74)},
    {.key = "beads.region", .type = F_ENUM, .unit = "-",
     .def_text = "mill when the mill is enabled, else box",
     .doc = "where the fill goes: box = at random in the box below; mill = the lowest sites of "
            "a jittered lattice in the mill's free volume",
     AT_SIM(fill.region), CHOICES(region_names)},
    {.key = "beads.box_min_m", .type = F_VEC3, .unit = "m",
     .doc = "fill box, low corner (beads.region: box)", AT_SIM(fill.box_min_m)},
    {.key = "beads.box_max_m", .type = F_VEC3, .unit = "m",
     .doc = "fill box, high corner (beads.region: box)", AT_SIM(fill.box_max_m)},
    {.key = "beads.speed_m_s", .type = F_NUMBER, .unit = "m/s",
     .doc = "initial speed of filled beads, random directions", AT_SIM(fill.speed_m_s), GE(0)},
    {.key = "beads.list", .type = F_BEADS, .unit = "-", .def_text = "[] (none)",
     .doc = "explicitly placed beads", .items = bead_items, .n_items = COUNT(bead_items),
     .noun = "bead"},

    {.key = "output.interval_s", .type = F_NUMBER, .unit = "s",
     .def_text = "0 (= run.duration_s / 100)",
     .doc = "progress interval and sample interval of the statistics (one timeseries.csv row "
            "each)",
     AT_OUT(interval_s), GE(0)},
    {.key = "output.trajectory", .type = F_BOOL, .unit = "-", .def_text = "false",
     .doc = "write trajectory.csv", AT_OUT(trajectory)},
    {.key = "output.trajectory_interval_s", .type = F_NUMBER, .unit = "s",
     .def_text = "0 (= output.interval_s)", .doc = "trajectory frame interval",
     AT_OUT(trajectory_interval_s), GE(0)},
    {.key = "output.contacts", .type = F_BOOL, .unit = "-", .def_text = "false",
     .doc = "write contacts.csv: one row per collision event (contact), written when it ends",
     AT_OUT(contacts)},
    {.key = "output.checkpoint_interval_s", .type = F_NUMBER, .unit = "s",
     .def_text = "0 (= only at the end)",
     .doc = "write checkpoint.bin this often (and always when the run stops), for --restart",
     AT_OUT(checkpoint_interval_s), GE(0)},
    {.key = "output.pictures", .type = F_BOOL, .unit = "-", .def_text = "true",
     .doc = "write the PNG pictures when the run ends: front and bottom views coloured by speed, "
            "probe profiles, E_w and power, spectra (beadmill plot DIR remakes them)",
     AT_OUT(pictures)},
    {.key = "output.vtk", .type = F_BOOL, .unit = "-", .def_text = "true",
     .doc = "write ParaView frames: vtk/beads_NNNN.vtp and vtk/agitator_NNNN.vtp, listed in "
            "beads.pvd, and vtk/chamber.vtp",
     AT_OUT(vtk)},
    {.key = "output.vtk_interval_s", .type = F_NUMBER, .unit = "s",
     .def_text = "0 (= run.duration_s / 10)", .doc = "ParaView frame interval",
     AT_OUT(vtk_interval_s), GE(0)},
    {.key = "output.probes", .type = F_BOOL, .unit = "-", .def_text = "true",
     .doc = "sample the probes ten times per output.interval_s in the measured window: "
            "probe_bottom.csv, probe_front.csv (the seed's camera lines), field.csv and field.vts",
     AT_OUT(probes)},
};

enum { N_TOP = COUNT(top_fields) };

/* ================================================================ errors */

struct ctx {
  bm_error *err;
  const char *name; /* the file in messages */
  bm_sim_def *sim;
  bm_output_def *out;
  bm_case *c;
  bm_sim_def defaults;
  const entry *found[N_TOP];   /* the entry of each top key; NULL = absent */
  const entry *section[N_TOP]; /* the entry of each section, at its first key's index */
};

/* "FILE:LINE: PATH: msg", or "--set PATH: msg" for an override. */
static int vfail(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                 va_list ap) {
  char *m = x->err->message;
  size_t size = sizeof x->err->message;
  int k;
  if (at.src == SET_SRC)
    k = snprintf(m, size, "--set %s: ", path ? path : "");
  else if (at.line > 0)
    k = snprintf(m, size, "%s:%d: ", at.src ? at.src : x->name, at.line);
  else
    k = snprintf(m, size, "%s: ", at.src ? at.src : x->name);
  if (k < 0) k = 0;
  if ((size_t)k < size && at.src != SET_SRC && path && path[0]) {
    int j = snprintf(m + k, size - (size_t)k, "%s: ", path);
    if (j > 0) k += j;
  }
  if ((size_t)k < size) vsnprintf(m + k, size - (size_t)k, fmt, ap);
  x->err->code = code;
  return -1;
}

static int fail(ctx *x, loc at, const char *path, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(x, BM_ERR_CASE, at, path, fmt, ap);
  va_end(ap);
  return -1;
}

static int fail_code(ctx *x, bm_error_code code, loc at, const char *path, const char *fmt,
                     ...) {
  va_list ap;
  va_start(ap, fmt);
  vfail(x, code, at, path, fmt, ap);
  va_end(ap);
  return -1;
}

static int fail_memory(ctx *x) {
  x->err->code = BM_ERR_MEMORY;
  snprintf(x->err->message, sizeof x->err->message, "%s: out of memory", x->name);
  return -1;
}

/* "line 7" or "--set", to point at the other half of a conflict. */
static const char *describe_loc(loc at, char *buf, size_t size) {
  if (at.src == SET_SRC)
    snprintf(buf, size, "--set");
  else
    snprintf(buf, size, "line %d", at.line);
  return buf;
}

/* ================================================================ small helpers */

static char *dup_n(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = '\0';
  }
  return d;
}

static char *dup_s(const char *s) { return dup_n(s, strlen(s)); }

static int lower(int ch) { return tolower((unsigned char)ch); }

static int same_ci(const char *a, const char *b) {
  for (; *a && lower(*a) == lower(*b); ++a, ++b) {
  }
  return *a == '\0' && *b == '\0';
}

/* Optimal string alignment distance, case-insensitive (a swapped pair of
 * letters is one typo, as is a wrong case). */
static int edit_distance(const char *a, const char *b) {
  enum { MAXL = 48 };
  size_t la = strlen(a), lb = strlen(b);
  if (la >= MAXL || lb >= MAXL) return INT_MAX;
  int d[MAXL][MAXL];
  for (size_t i = 0; i <= la; ++i) d[i][0] = (int)i;
  for (size_t j = 0; j <= lb; ++j) d[0][j] = (int)j;
  for (size_t i = 1; i <= la; ++i)
    for (size_t j = 1; j <= lb; ++j) {
      int cost = lower(a[i - 1]) != lower(b[j - 1]);
      int v = d[i - 1][j] + 1;
      if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
      if (d[i - 1][j - 1] + cost < v) v = d[i - 1][j - 1] + cost;
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]) && d[i - 2][j - 2] + 1 < v)
        v = d[i - 2][j - 2] + 1;
      d[i][j] = v;
    }
  return d[la][lb];
}

/* " (did you mean 'dt_s'?)" when a candidate is the word plus a suffix, or
 * within 3 edits (and not simply replaced wholesale), else " (known: a, b)". */
static void suggest(const char *word, const char *const *cands, int n, char *out, size_t size) {
  int best = INT_MAX, bi = -1;
  size_t lw0 = strlen(word);
  for (int i = 0; i < n && lw0; ++i)
    if (strncmp(cands[i], word, lw0) == 0 && cands[i][lw0] == '_') {
      /* The key without its unit suffix: "density" for "density_kg_m3". */
      snprintf(out, size, " (did you mean '%s'?)", cands[i]);
      return;
    }
  for (int i = 0; i < n; ++i) {
    int d = edit_distance(word, cands[i]);
    size_t lw = strlen(word), lc = strlen(cands[i]);
    if (d < best && (size_t)d < (lw > lc ? lw : lc)) best = d, bi = i;
  }
  if (bi >= 0 && best <= 3) {
    snprintf(out, size, " (did you mean '%s'?)", cands[bi]);
    return;
  }
  size_t k = 0;
  out[0] = '\0';
  for (int i = 0; i < n && k + 1 < size; ++i) {
    int j = snprintf(out + k, size - k, "%s%s", i ? ", " : " (known: ", cands[i]);
    if (j < 0) break;
    k += (size_t)j;
  }
  if (n > 0 && k + 1 < size) snprintf(out + k, size - k, ")");
}

/* Text that reads back as the same double: the fewest significant digits
 * that do, or %.15g..%.17g where that is no longer ("6000", not "6e+03";
 * "2.1e+10", not "21000000000"). */
static void fmt_double(char *buf, size_t size, double v) {
  char a[40], b[40];
  int prec = 1;
  for (; prec < 17; ++prec) {
    snprintf(a, sizeof a, "%.*g", prec, v);
    if (strtod(a, NULL) == v) break;
  }
  snprintf(a, sizeof a, "%.*g", prec, v);
  for (prec = 15; prec < 17; ++prec) {
    snprintf(b, sizeof b, "%.*g", prec, v);
    if (strtod(b, NULL) == v) break;
  }
  snprintf(b, sizeof b, "%.*g", prec, v);
  snprintf(buf, size, "%s", strlen(a) < strlen(b) ? a : b);
}

/* A file value whose division by div gives stored exactly: the product
 * stored * div can be an ulp off, and stored came from such a division, so a
 * neighbour of the product always works. */
static double undivide(double stored, double div) {
  double v = stored * div;
  if (v / div == stored) return v;
  double up = v, dn = v;
  for (int i = 0; i < 8; ++i) {
    up = nextafter(up, INFINITY);
    dn = nextafter(dn, -INFINITY);
    if (up / div == stored) return up;
    if (dn / div == stored) return dn;
  }
  return v;
}

static void fmt_bound(char *buf, size_t size, const field *f) {
  char lo[40], hi[40];
  fmt_double(lo, sizeof lo, f->lo);
  fmt_double(hi, sizeof hi, f->hi);
  if (f->lo_kind && f->hi_kind)
    snprintf(buf, size, "%s%s, %s%s", f->lo_kind == B_EXCL ? "(" : "[", lo, hi,
             f->hi_kind == B_EXCL ? ")" : "]");
  else if (f->lo_kind)
    snprintf(buf, size, "%s %s", f->lo_kind == B_EXCL ? ">" : ">=", lo);
  else if (f->hi_kind)
    snprintf(buf, size, "%s %s", f->hi_kind == B_EXCL ? "<" : "<=", hi);
  else
    buf[0] = '\0';
}

static int valid_material_name(const char *s) {
  if (!*s) return 0;
  for (; *s; ++s)
    if (!isalnum((unsigned char)*s) && *s != '_') return 0;
  return 1;
}

/* Length of the first component of a dotted path. */
static size_t head_len(const char *path) {
  const char *dot = strchr(path, '.');
  return dot ? (size_t)(dot - path) : strlen(path);
}

static int is_section_field(const field *f) { return f->type >= F_MATERIALS; }

static int is_list_field(const field *f) { return f->type == F_LIST || f->type == F_BEADS; }

/* The names of an F_ENUM joined by sep ("box|mill"). */
static void join_names(char *buf, size_t size, const field *f, const char *sep) {
  size_t k = 0;
  buf[0] = '\0';
  for (int i = 0; i < f->n_names && k < size; ++i) {
    int j = snprintf(buf + k, size - k, "%s%s", i ? sep : "", f->names[i]);
    if (j < 0) break;
    k += (size_t)j;
  }
}

/* ================================================================ tree building */

static void node_free(node *n) {
  if (!n) return;
  for (int i = 0; i < n->n; ++i) {
    free(n->items[i].key);
    node_free(n->items[i].val);
  }
  free(n->items);
  free(n->text);
  free(n);
}

static node *node_new(ctx *x, node_kind kind, loc at) {
  node *n = calloc(1, sizeof *n);
  if (!n) {
    fail_memory(x);
    return NULL;
  }
  n->kind = kind;
  n->at = at;
  return n;
}

/* Append an entry, taking ownership of key and val (freed on failure). */
static entry *node_add(ctx *x, node *n, char *key, loc at, node *val) {
  if (n->n == n->cap) {
    int cap = n->cap ? 2 * n->cap : 4;
    entry *items = realloc(n->items, (size_t)cap * sizeof *items);
    if (!items) {
      free(key);
      node_free(val);
      fail_memory(x);
      return NULL;
    }
    n->items = items;
    n->cap = cap;
  }
  entry *e = &n->items[n->n++];
  e->key = key;
  e->at = at;
  e->val = val;
  return e;
}

static const entry *map_find(const node *n, const char *key) {
  for (int i = 0; i < n->n; ++i)
    if (strcmp(n->items[i].key, key) == 0) return &n->items[i];
  return NULL;
}

typedef struct loader {
  ctx *x;
  yaml_document_t *doc;
  const char *src;
  int is_set;
  unsigned char *seen;  /* per libyaml node: already copied once */
  long alias_budget;    /* copies allowed for nodes seen again (alias bombs) */
} loader;

enum { MAX_DEPTH = 64, PATH_MAX_LEN = 256 };

static loc yaml_loc(const loader *L, const yaml_node_t *yn) {
  loc at = {L->is_set ? SET_SRC : L->src, L->is_set ? 0 : (int)yn->start_mark.line + 1};
  return at;
}

static void path_push(char *path, size_t plen, const char *part) {
  snprintf(path + plen, PATH_MAX_LEN - plen, "%s%s", plen ? "." : "", part);
}

static int null_text(const char *s) {
  return !*s || strcmp(s, "~") == 0 || strcmp(s, "null") == 0 || strcmp(s, "Null") == 0 ||
         strcmp(s, "NULL") == 0;
}

static node *convert(loader *L, yaml_node_t *yn, int depth, char *path) {
  ctx *x = L->x;
  loc at = yaml_loc(L, yn);
  size_t plen = strlen(path);
  if (depth > MAX_DEPTH) {
    fail(x, at, path, "nesting deeper than %d levels", MAX_DEPTH);
    return NULL;
  }
  size_t id = (size_t)(yn - L->doc->nodes.start);
  if (L->seen[id] && --L->alias_budget < 0) {
    fail(x, at, path, "too many alias expansions");
    return NULL;
  }
  L->seen[id] = 1;

  if (yn->type == YAML_SCALAR_NODE) {
    const char *s = (const char *)yn->data.scalar.value;
    size_t len = yn->data.scalar.length;
    if (memchr(s, '\0', len)) {
      fail(x, at, path, "value contains a NUL character");
      return NULL;
    }
    int is_null = yn->data.scalar.style == YAML_PLAIN_SCALAR_STYLE && null_text(s);
    node *n = node_new(x, is_null ? N_NULL : N_SCALAR, at);
    if (n && !is_null && !(n->text = dup_n(s, len))) {
      node_free(n);
      fail_memory(x);
      return NULL;
    }
    return n;
  }

  if (yn->type == YAML_SEQUENCE_NODE) {
    node *n = node_new(x, N_SEQ, at);
    if (!n) return NULL;
    int i = 0;
    for (yaml_node_item_t *it = yn->data.sequence.items.start;
         it < yn->data.sequence.items.top; ++it, ++i) {
      yaml_node_t *child = yaml_document_get_node(L->doc, *it);
      char idx[24];
      snprintf(idx, sizeof idx, "%d", i);
      path_push(path, plen, idx);
      node *v = child ? convert(L, child, depth + 1, path) : NULL;
      path[plen] = '\0';
      if (!v || !node_add(x, n, NULL, v->at, v)) {
        if (!child) fail(x, at, path, "dangling sequence item");
        node_free(n);
        return NULL;
      }
    }
    return n;
  }

  node *n = node_new(x, N_MAP, at);
  if (!n) return NULL;
  for (yaml_node_pair_t *p = yn->data.mapping.pairs.start; p < yn->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = yaml_document_get_node(L->doc, p->key);
    yaml_node_t *v = yaml_document_get_node(L->doc, p->value);
    if (!k || !v || k->type != YAML_SCALAR_NODE) {
      fail(x, k ? yaml_loc(L, k) : at, path, "mapping keys must be plain names");
      node_free(n);
      return NULL;
    }
    const char *key = (const char *)k->data.scalar.value;
    loc kat = yaml_loc(L, k);
    path_push(path, plen, key);
    const entry *dup = map_find(n, key);
    if (dup) {
      char where[32];
      fail(x, kat, path, "duplicate key '%s' (first at %s)", key,
           describe_loc(dup->at, where, sizeof where));
      node_free(n);
      return NULL;
    }
    char *kd = dup_s(key);
    node *val = kd ? convert(L, v, depth + 1, path) : NULL;
    path[plen] = '\0';
    if (!kd) fail_memory(x);
    if (!val || !node_add(x, n, kd, kat, val)) {
      if (!val) free(kd);
      node_free(n);
      return NULL;
    }
  }
  return n;
}

static int syntax_error(ctx *x, yaml_parser_t *p, const char *src, int is_set,
                        const char *path) {
  if (p->error == YAML_MEMORY_ERROR) return fail_memory(x);
  const char *problem = p->problem ? p->problem : "malformed YAML";
  char ctxt[160] = "";
  if (p->context)
    snprintf(ctxt, sizeof ctxt, " (%s at line %d)", p->context, (int)p->context_mark.line + 1);
  if (is_set) {
    loc at = {SET_SRC, 0};
    return fail(x, at, path, "syntax error in value: %s%s", problem, ctxt);
  }
  loc at = {src, (int)p->problem_mark.line + 1};
  return fail(x, at, NULL, "syntax error: %s%s", problem, ctxt);
}

/* Parse YAML text into *out (NULL for an empty document). Override values
 * (is_set) get --set locations and path as their key path. */
static int parse_yaml(ctx *x, const char *text, size_t len, const char *src, int is_set,
                      const char *path0, node **out) {
  yaml_parser_t p;
  yaml_document_t doc;
  int rc = 0;
  *out = NULL;
  if (!yaml_parser_initialize(&p)) return fail_memory(x);
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  if (!yaml_parser_load(&p, &doc)) {
    rc = syntax_error(x, &p, src, is_set, path0);
    yaml_parser_delete(&p);
    return rc;
  }
  yaml_node_t *root = yaml_document_get_root_node(&doc);
  if (root) {
    size_t n_nodes = (size_t)(doc.nodes.top - doc.nodes.start);
    loader L = {x, &doc, src, is_set, calloc(n_nodes ? n_nodes : 1, 1), 100000};
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s", path0 ? path0 : "");
    if (!L.seen)
      rc = fail_memory(x);
    else if (!(*out = convert(&L, root, 0, path)))
      rc = -1;
    free(L.seen);
  }
  yaml_document_delete(&doc);
  if (rc == 0 && root) {
    /* A second document would be silently ignored; say so instead. */
    if (!yaml_parser_load(&p, &doc)) {
      rc = syntax_error(x, &p, src, is_set, path0);
    } else {
      yaml_node_t *second = yaml_document_get_root_node(&doc);
      if (second) {
        loc at = {is_set ? SET_SRC : src, is_set ? 0 : (int)second->start_mark.line + 1};
        rc = fail(x, at, path0, "only one YAML document is allowed");
      }
      yaml_document_delete(&doc);
    }
    if (rc) {
      node_free(*out);
      *out = NULL;
    }
  }
  yaml_parser_delete(&p);
  return rc;
}

/* ================================================================ overrides */

static const field *top_find_path(const char *path) {
  for (int i = 0; i < N_TOP; ++i)
    if (strcmp(top_fields[i].key, path) == 0) return &top_fields[i];
  return NULL;
}

static void trim(char *s) {
  size_t n = strlen(s), b = 0;
  while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  while (isspace((unsigned char)s[b])) ++b;
  memmove(s, s + b, n - b + 1);
}

/* Splice "a.b.c=value" into the tree: missing mappings are created, list
 * items are addressed by index and index == length appends. */
static int apply_override(ctx *x, node **root, const char *arg) {
  loc set = {SET_SRC, 0};
  const char *eq = strchr(arg, '=');
  if (!eq)
    return fail_code(x, BM_ERR_ARGUMENT, set, arg,
                     "expected KEY=VALUE, e.g. --set run.dt_s=2e-6");
  char *key = dup_n(arg, (size_t)(eq - arg));
  if (!key) return fail_memory(x);
  trim(key);
  size_t klen = strlen(key);
  if (!klen || key[0] == '.' || key[klen - 1] == '.' || strstr(key, "..")) {
    fail_code(x, BM_ERR_ARGUMENT, set, arg, "empty key in '%s'", key);
    free(key);
    return -1;
  }
  if (strlen(key) >= PATH_MAX_LEN) {
    fail_code(x, BM_ERR_ARGUMENT, set, key, "key too long");
    free(key);
    return -1;
  }

  node *val = NULL;
  if (parse_yaml(x, eq + 1, strlen(eq + 1), SET_SRC, 1, key, &val)) {
    free(key);
    return -1;
  }

  int rc = 0;
  node **slot = root;
  const char *comp = key;
  for (;;) {
    const char *dot = strchr(comp, '.');
    size_t clen = dot ? (size_t)(dot - comp) : strlen(comp);
    char part[PATH_MAX_LEN], prefix[PATH_MAX_LEN]; /* both shorter than key */
    size_t plen = comp > key ? (size_t)(comp - key) - 1 : 0;
    memcpy(part, comp, clen);
    part[clen] = '\0';
    memcpy(prefix, key, plen);
    prefix[plen] = '\0';
    const field *lf = top_find_path(prefix);

    node *cur = *slot;
    if (!cur || cur->kind == N_NULL) {
      /* What is missing is made as the schema has it: a list for the item
       * lists, a mapping otherwise. */
      int list = lf && is_list_field(lf);
      node_free(cur);
      *slot = cur = node_new(x, list ? N_SEQ : N_MAP, set);
      if (!cur) {
        rc = -1;
        break;
      }
    }
    entry *e = NULL;
    if (cur->kind == N_SCALAR) {
      rc = fail(x, set, key, "'%s' holds a value, not keys", plen ? prefix : "the case");
      break;
    } else if (cur->kind == N_MAP) {
      for (int i = 0; i < cur->n && !e; ++i)
        if (strcmp(cur->items[i].key, part) == 0) e = &cur->items[i];
      if (!e) {
        char *kd = dup_s(part);
        if (!kd) {
          rc = fail_memory(x);
          break;
        }
        if (!(e = node_add(x, cur, kd, set, NULL))) {
          rc = -1;
          break;
        }
      }
    } else {
      char *end;
      long idx = -1;
      if (clen > 0 && clen < 10 && strspn(part, "0123456789") == clen)
        idx = strtol(part, &end, 10);
      const char *noun = lf && lf->noun ? lf->noun : "item";
      if (idx < 0) {
        rc = fail(x, set, key, "'%s' is a list: expected an item index, got '%s'", prefix, part);
        break;
      }
      if (idx > cur->n) {
        rc = fail(x, set, key, "index %ld out of range (%d %s%s)", idx, cur->n, noun,
                  cur->n == 1 ? "" : "s");
        break;
      }
      if (idx == cur->n) {
        if (!(e = node_add(x, cur, NULL, set, NULL))) {
          rc = -1;
          break;
        }
      } else {
        e = &cur->items[idx];
      }
    }
    slot = &e->val;
    if (!dot) {
      e->at = set; /* the value is the override's now, and so are its errors */
      node_free(*slot);
      *slot = val;
      val = NULL;
      break;
    }
    comp = dot + 1;
  }
  node_free(val);
  free(key);
  return rc;
}

/* ================================================================ reading fields */

static const node empty_map = {N_MAP, {NULL, 0}, NULL, NULL, 0, 0};

static void *field_base(ctx *x, const field *f, void *item) {
  return f->tgt == T_SIM ? (void *)x->sim : f->tgt == T_OUT ? (void *)x->out : item;
}

static const char *kind_name(const node *v) {
  return v->kind == N_MAP ? "a mapping" : v->kind == N_SEQ ? "a list" : "a value";
}

/* Strict: the whole text is the number, and it is finite. */
static int parse_double(const char *s, double *out) {
  char *end;
  if (!*s || isspace((unsigned char)*s)) return -1;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

static int check_range(ctx *x, const field *f, double v, const char *text, loc at,
                       const char *path) {
  double lo = f->lo, hi = f->hi;
  int bad_lo = (f->lo_kind == B_INCL && !(v >= lo)) || (f->lo_kind == B_EXCL && !(v > lo));
  int bad_hi = (f->hi_kind == B_INCL && !(v <= hi)) || (f->hi_kind == B_EXCL && !(v < hi));
  if (!bad_lo && !bad_hi) return 0;
  char b[40], range[96] = "";
  if (f->lo_kind && f->hi_kind) {
    char r[80];
    fmt_bound(r, sizeof r, f);
    snprintf(range, sizeof range, ", range %s", r);
  }
  if (bad_lo) {
    fmt_double(b, sizeof b, lo);
    return fail(x, at, path, "must be %s %s (got %s)%s", f->lo_kind == B_EXCL ? ">" : ">=", b,
                text, range);
  }
  fmt_double(b, sizeof b, hi);
  return fail(x, at, path, "must be %s %s (got %s)%s", f->hi_kind == B_EXCL ? "<" : "<=", b,
              text, range);
}

static int read_vec3(ctx *x, const node *v, loc at, const char *path, double out[3]) {
  if (v->kind != N_SEQ || v->n != 3) {
    if (v->kind == N_SEQ)
      return fail(x, at, path, "expected a list of 3 numbers (got %d item%s)", v->n,
                  v->n == 1 ? "" : "s");
    if (v->kind == N_SCALAR)
      return fail(x, at, path, "expected a list of 3 numbers (got '%s')", v->text);
    return fail(x, at, path, "expected a list of 3 numbers (got %s)", kind_name(v));
  }
  for (int i = 0; i < 3; ++i) {
    const node *it = v->items[i].val;
    if (it && it->kind == N_SCALAR && parse_double(it->text, &out[i]) == 0) continue;
    char what[PATH_MAX_LEN];
    if (it && it->kind == N_SCALAR)
      snprintf(what, sizeof what, "'%s'", it->text);
    else
      snprintf(what, sizeof what, "%s", !it || it->kind == N_NULL ? "empty" : kind_name(it));
    return fail(x, at, path, "expected a list of 3 numbers (item %d is %s)", i, what);
  }
  return 0;
}

static int find_material(const bm_sim_def *s, const char *name) {
  for (int i = 0; i < s->n_materials; ++i)
    if (strcmp(s->materials[i].name, name) == 0) return i;
  return -1;
}

static int unknown_material(ctx *x, loc at, const char *path, const char *name) {
  const char *cands[BM_MAX_MATERIALS];
  char hint[BM_MESSAGE_MAX / 2];
  for (int i = 0; i < x->sim->n_materials; ++i) cands[i] = x->sim->materials[i].name;
  suggest(name, cands, x->sim->n_materials, hint, sizeof hint);
  return fail(x, at, path, "unknown material '%s'%s", name, hint);
}

static int read_special(ctx *x, const field *f, const entry *e);
static void fmt_value(char *buf, size_t size, const field *f, const void *base);

/* The one reader: the value of entry e, checked against field f, stored
 * where f says (item is the struct of a map or list item). */
static int read_field(ctx *x, const field *f, const entry *e, const char *path, void *item) {
  if (is_section_field(f)) return read_special(x, f, e);
  const node *v = e->val;
  loc at = e->at;
  if (!v || v->kind == N_NULL) return fail(x, at, path, "missing value");
  void *p = (char *)field_base(x, f, item) + f->offset;
  const char *s = v->kind == N_SCALAR ? v->text : NULL;

  switch (f->type) {
  case F_NUMBER: {
    double d;
    if (!s) return fail(x, at, path, "expected a number (got %s)", kind_name(v));
    if (parse_double(s, &d)) return fail(x, at, path, "expected a number (got '%s')", s);
    if (check_range(x, f, d, s, at, path)) return -1;
    *(double *)p = f->div > 0 ? d / f->div : d;
    return 0;
  }
  case F_INT: {
    char *end;
    if (!s) return fail(x, at, path, "expected an integer (got %s)", kind_name(v));
    errno = 0;
    long long k = strtoll(s, &end, 10);
    if (!*s || isspace((unsigned char)*s) || end == s || *end)
      return fail(x, at, path, "expected an integer (got '%s')", s);
    if (errno == ERANGE || k > INT_MAX || k < INT_MIN)
      return fail(x, at, path, "must be between %d and %d (got %s)", INT_MIN, INT_MAX, s);
    if (check_range(x, f, (double)k, s, at, path)) return -1;
    *(int *)p = (int)k;
    return 0;
  }
  case F_SEED: {
    char *end;
    if (!s) return fail(x, at, path, "expected an integer (got %s)", kind_name(v));
    errno = 0;
    unsigned long long k = strtoull(s, &end, 10);
    if (!isdigit((unsigned char)s[0]) && s[0] != '+')
      return s[0] == '-' ? fail(x, at, path, "must be >= 0 (got %s)", s)
                         : fail(x, at, path, "expected an integer (got '%s')", s);
    if (end == s || *end) return fail(x, at, path, "expected an integer (got '%s')", s);
#if ULLONG_MAX > UINT64_MAX
    if (k > UINT64_MAX) errno = ERANGE;
#endif
    if (errno == ERANGE)
      return fail(x, at, path, "must be <= %" PRIu64 " (got %s)", UINT64_MAX, s);
    *(uint64_t *)p = (uint64_t)k;
    return 0;
  }
  case F_BOOL: {
    static const char *const yes[] = {"true", "yes", "on"}, *const no[] = {"false", "no", "off"};
    for (int i = 0; s && i < 3; ++i) {
      if (same_ci(s, yes[i]) || same_ci(s, no[i])) {
        *(int *)p = same_ci(s, yes[i]);
        return 0;
      }
    }
    if (!s) return fail(x, at, path, "expected true or false (got %s)", kind_name(v));
    return fail(x, at, path, "expected true or false (got '%s')", s);
  }
  case F_VEC3: {
    double w[3];
    if (read_vec3(x, v, at, path, w)) return -1;
    if ((f->flags & NONZERO) && w[0] == 0 && w[1] == 0 && w[2] == 0)
      return fail(x, at, path, "must not be zero (got [0, 0, 0])");
    memcpy(p, w, sizeof w);
    return 0;
  }
  case F_ENUM: {
    for (int i = 0; s && i < f->n_names; ++i)
      if (strcmp(s, f->names[i]) == 0) {
        *(int *)p = i;
        return 0;
      }
    char names[160];
    join_names(names, sizeof names, f, ", ");
    return fail(x, at, path, "expected one of: %s (got %s%s%s)", names, s ? "'" : "",
                s ? s : kind_name(v), s ? "'" : "");
  }
  case F_NAME:
  case F_MATERIAL:
    if (!s) return fail(x, at, path, "expected a name (got %s)", kind_name(v));
    if (f->type == F_MATERIAL && find_material(x->sim, s) < 0)
      return unknown_material(x, at, path, s);
    if (strlen(s) >= BM_NAME_MAX)
      return fail(x, at, path, "too long (at most %d characters)", BM_NAME_MAX - 1);
    for (const char *c = s; *c; ++c)
      if ((unsigned char)*c < 0x20 || *c == 0x7f)
        return fail(x, at, path, "must not contain control characters");
    snprintf((char *)p, BM_NAME_MAX, "%s", s);
    return 0;
  default:
    return fail(x, at, path, "internal: unhandled field type");
  }
}

/* A map or list item: keys from the item table, unknown keys refused,
 * required keys checked. A null item reads as an empty one. */
static int read_item(ctx *x, const field *tab, int n_tab, const entry *e, const char *path,
                     void *base) {
  const node *v = e->val && e->val->kind != N_NULL ? e->val : &empty_map;
  const char *cands[16];
  for (int i = 0; i < n_tab; ++i) cands[i] = tab[i].key;
  if (v->kind != N_MAP) {
    char hint[BM_MESSAGE_MAX / 2];
    suggest("", cands, n_tab, hint, sizeof hint);
    return fail(x, e->at, path, "expected a mapping of keys%s (got %s)", hint, kind_name(v));
  }
  unsigned seen = 0;
  for (int k = 0; k < v->n; ++k) {
    const entry *ke = &v->items[k];
    char sub[PATH_MAX_LEN];
    snprintf(sub, sizeof sub, "%s.%s", path, ke->key);
    int i = 0;
    while (i < n_tab && strcmp(tab[i].key, ke->key) != 0) ++i;
    if (i == n_tab) {
      char hint[BM_MESSAGE_MAX / 2];
      suggest(ke->key, cands, n_tab, hint, sizeof hint);
      return fail(x, ke->at, sub, "unknown key '%s'%s", ke->key, hint);
    }
    if (read_field(x, &tab[i], ke, sub, base)) return -1;
    seen |= 1u << i;
  }
  for (int i = 0; i < n_tab; ++i)
    if ((tab[i].flags & REQUIRED) && !(seen & (1u << i)))
      return fail(x, e->at, path, "missing required key '%s'", tab[i].key);
  return 0;
}

/* A section that may be left empty: absent or null reads as empty. */
static const node *container(const entry *e) {
  return !e || !e->val || e->val->kind == N_NULL ? NULL : e->val;
}

static int read_materials(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (e) {
    if (v && v->kind != N_MAP)
      return fail(x, e->at, f->key, "expected a mapping of material names to properties");
    int n = v ? v->n : 0;
    if (n == 0) return fail(x, e->at, f->key, "at least one material is required");
    if (n > BM_MAX_MATERIALS)
      return fail(x, v->items[BM_MAX_MATERIALS].at, f->key, "too many materials (%d, at most %d)",
                  n, BM_MAX_MATERIALS);
    for (int i = 0; i < n; ++i) {
      const entry *me = &v->items[i];
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s", f->key, me->key);
      if (!valid_material_name(me->key))
        return fail(x, me->at, path, "material names may contain only letters, digits and '_'");
      if (strlen(me->key) >= BM_NAME_MAX)
        return fail(x, me->at, path, "material name too long (at most %d characters)",
                    BM_NAME_MAX - 1);
      bm_material_def m = x->defaults.materials[0];
      snprintf(m.name, sizeof m.name, "%s", me->key);
      if (read_item(x, f->items, f->n_items, me, path, &m)) return -1;
      s->materials[i] = m;
    }
    s->n_materials = n;
  }
  if (s->n_materials < 1) {
    loc none = {NULL, 0};
    return fail(x, none, f->key, "at least one material is required");
  }
  /* "The first material" is the default of the keys that name one. */
  for (int i = 0; i < N_TOP; ++i)
    if (top_fields[i].type == F_MATERIAL)
      snprintf((char *)field_base(x, &top_fields[i], NULL) + top_fields[i].offset, BM_NAME_MAX,
               "%s", s->materials[0].name);
  return 0;
}

static int read_interactions(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (!v) return 0;
  if (v->kind != N_MAP)
    return fail(x, e->at, f->key, "expected a mapping: default or A-B -> properties");
  char path[PATH_MAX_LEN];
  const entry *def = map_find(v, "default");
  if (def) {
    snprintf(path, sizeof path, "%s.default", f->key);
    if (read_item(x, f->items, f->n_items, def, path, &s->default_interaction)) return -1;
  }
  loc where[BM_MAX_INTERACTIONS];
  const char *keys[BM_MAX_INTERACTIONS];
  int n = 0;
  for (int i = 0; i < v->n; ++i) {
    const entry *ie = &v->items[i];
    if (ie == def) continue;
    snprintf(path, sizeof path, "%s.%s", f->key, ie->key);
    const char *dash = strchr(ie->key, '-');
    if (!dash || dash == ie->key || !dash[1] || strchr(dash + 1, '-'))
      return fail(x, ie->at, path,
                  "expected 'default' or two material names joined by '-' (e.g. zirconia-steel)");
    char a[PATH_MAX_LEN], b[PATH_MAX_LEN];
    snprintf(a, sizeof a, "%.*s", (int)(dash - ie->key), ie->key);
    snprintf(b, sizeof b, "%s", dash + 1);
    int ia = find_material(s, a), ib = find_material(s, b);
    if (ia < 0) return unknown_material(x, ie->at, path, a);
    if (ib < 0) return unknown_material(x, ie->at, path, b);
    for (int k = 0; k < n; ++k) {
      const bm_interaction_def *o = &s->interactions[k];
      if ((strcmp(o->a, a) == 0 && strcmp(o->b, b) == 0) ||
          (strcmp(o->a, b) == 0 && strcmp(o->b, a) == 0)) {
        char w[32];
        return fail(x, ie->at, path, "same pair as '%s' (%s)", keys[k],
                    describe_loc(where[k], w, sizeof w));
      }
    }
    if (n == BM_MAX_INTERACTIONS)
      return fail(x, ie->at, path, "too many interactions (at most %d)", BM_MAX_INTERACTIONS);
    bm_interaction_def d = s->default_interaction;
    memcpy(d.a, s->materials[ia].name, sizeof d.a);
    memcpy(d.b, s->materials[ib].name, sizeof d.b);
    if (read_item(x, f->items, f->n_items, ie, path, &d)) return -1;
    where[n] = ie->at;
    keys[n] = ie->key;
    s->interactions[n++] = d;
  }
  s->n_interactions = n;
  return 0;
}

/* An F_LIST section: absent keeps the default items, empty or null means
 * none; each item starts from f->proto and the first material. */
static int read_list(ctx *x, const field *f, const entry *e) {
  if (!e) return 0;
  const node *v = container(e);
  char *array = (char *)x->sim + f->offset;
  int *count = (int *)((char *)x->sim + f->count_offset);
  if (v && v->kind != N_SEQ) return fail(x, e->at, f->key, "expected a list of %ss", f->noun);
  int n = v ? v->n : 0;
  if (n > f->max_items)
    return fail(x, v->items[f->max_items].at, f->key, "too many %ss (%d, at most %d)", f->noun,
                n, f->max_items);
  for (int i = 0; i < n; ++i) {
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s.%d", f->key, i);
    void *item = array + (size_t)i * f->item_size;
    if (f->proto)
      memcpy(item, f->proto, f->item_size);
    else
      memset(item, 0, f->item_size);
    for (int k = 0; k < f->n_items; ++k)
      if (f->items[k].type == F_MATERIAL)
        snprintf((char *)item + f->items[k].offset, BM_NAME_MAX, "%s", x->sim->materials[0].name);
    if (read_item(x, f->items, f->n_items, &v->items[i], path, item)) return -1;
  }
  *count = n;
  return f->check ? f->check(x, f, e) : 0;
}

static int check_plane_names(ctx *x, const field *f, const entry *e) {
  const bm_sim_def *s = x->sim;
  for (int i = 0; i < s->n_planes; ++i)
    for (int k = 0; k < i; ++k)
      if (strcmp(s->planes[k].name, s->planes[i].name) == 0) {
        char sub[PATH_MAX_LEN], w[32];
        snprintf(sub, sizeof sub, "%s.%d.name", f->key, i);
        return fail(x, e->val->items[i].at, sub, "duplicate plane name '%s' (first at %s)",
                    s->planes[i].name, describe_loc(e->val->items[k].at, w, sizeof w));
      }
  return 0;
}

static int read_beads(ctx *x, const field *f, const entry *e) {
  const node *v = container(e);
  bm_sim_def *s = x->sim;
  if (!v) return 0;
  if (v->kind != N_SEQ) return fail(x, e->at, f->key, "expected a list of beads");
  if (v->n == 0) return 0;
  bm_bead_def *beads = calloc((size_t)v->n, sizeof *beads);
  if (!beads) return fail_memory(x);
  free(x->c->beads);
  x->c->beads = beads;
  for (int i = 0; i < v->n; ++i) {
    char path[PATH_MAX_LEN];
    snprintf(path, sizeof path, "%s.%d", f->key, i);
    bm_bead_def *b = &beads[i];
    b->diameter_m = s->fill.diameter_m;
    snprintf(b->material, sizeof b->material, "%s", s->fill.material);
    if (read_item(x, f->items, f->n_items, &v->items[i], path, b)) return -1;
  }
  s->beads = beads;
  s->n_beads = v->n;
  return 0;
}

static int read_special(ctx *x, const field *f, const entry *e) {
  switch (f->type) {
  case F_MATERIALS: return read_materials(x, f, e);
  case F_INTERACTIONS: return read_interactions(x, f, e);
  case F_LIST: return read_list(x, f, e);
  case F_BEADS: return read_beads(x, f, e);
  default: return fail(x, e->at, f->key, "internal: not a section");
  }
}

/* ================================================================ validation */

static int top_index(const char *key) {
  const field *f = top_find_path(key);
  return f ? (int)(f - top_fields) : -1;
}

/* One side of a check across keys: a top key ("chamber.diameter_mm") or the
 * key of list item i ("agitator.pin_rows.N.axial_mm"), with its stored value
 * (numbers), its text in the file's units, and where the case gives it. */
typedef struct operand {
  double v;
  char text[64];
  char path[PATH_MAX_LEN + 48];
  loc at;
  int given; /* 0: a default, at no line */
} operand;

static void operand_get(const ctx *x, const char *key, int item, operand *o) {
  const char *n = strstr(key, ".N.");
  const field *f;
  const void *base;
  memset(o, 0, sizeof *o);
  if (!n) {
    int i = top_index(key);
    assert(i >= 0);
    f = &top_fields[i];
    base = f->tgt == T_OUT ? (const void *)x->out : (const void *)x->sim;
    snprintf(o->path, sizeof o->path, "%s", key);
    if (x->found[i]) o->at = x->found[i]->at, o->given = 1;
  } else {
    char list[PATH_MAX_LEN];
    snprintf(list, sizeof list, "%.*s", (int)(n - key), key);
    int li = top_index(list);
    assert(li >= 0 && top_fields[li].type == F_LIST);
    const field *lf = &top_fields[li];
    int k = 0;
    while (k < lf->n_items && strcmp(lf->items[k].key, n + 3) != 0) ++k;
    assert(k < lf->n_items);
    f = &lf->items[k];
    base = (const char *)x->sim + lf->offset + (size_t)item * lf->item_size;
    snprintf(o->path, sizeof o->path, "%s.%d.%s", list, item, f->key);
    const node *v = container(x->found[li]);
    if (v && v->kind == N_SEQ && item < v->n) {
      const node *it = v->items[item].val;
      const entry *ke = it && it->kind == N_MAP ? map_find(it, f->key) : NULL;
      o->at = ke ? ke->at : v->items[item].at;
      o->given = 1;
    }
  }
  o->v = f->type == F_NUMBER ? *(const double *)((const char *)base + f->offset) : 0;
  fmt_value(o->text, sizeof o->text, f, base);
}

/* A failed check across keys: the message goes to the first of the n
 * operands that the case gives, else to the first one (with no line). */
static int blame(ctx *x, const operand *o, int n, const char *fmt, ...) {
  const operand *b = &o[0];
  for (int i = n - 1; i >= 0; --i)
    if (o[i].given) b = &o[i];
  va_list ap;
  va_start(ap, fmt);
  vfail(x, BM_ERR_CASE, b->at, b->path, fmt, ap);
  va_end(ap);
  return -1;
}

/* The entry of a section ("chamber") in the case, or NULL. */
static const entry *section_entry(const ctx *x, const char *name) {
  size_t n = strlen(name);
  for (int i = 0; i < N_TOP; ++i)
    if (strncmp(top_fields[i].key, name, n) == 0 && top_fields[i].key[n] == '.')
      return x->section[i];
  return NULL;
}

typedef enum relation { R_LT, R_LE, R_GT, R_GE } relation;
static const char *const rel_ops[] = {"<", "<=", ">", ">="};
static const char *const rel_fails[] = {">=", ">", "<=", "<"};

/* a OP b (or OP b / 2), a key or every item's key of a list ("L.N.k"). */
typedef struct relation_check {
  const char *a;
  relation op;
  const char *b;
  int halve;   /* compare with b / 2: a radius with a diameter */
  int if_pins; /* only when there are pins */
} relation_check;

/* The mill's geometry, checked when the mill is enabled. Physics is left to
 * the set-up. */
static const relation_check mill_checks[] = {
    {"agitator.shaft_diameter_mm", R_LT, "chamber.diameter_mm", 0, 0},
    {"agitator.shaft_start_mm", R_LT, "agitator.shaft_end_mm", 0, 0},
    {"agitator.shaft_end_mm", R_LE, "chamber.length_mm", 0, 0},
    {"agitator.pin_reach_mm", R_GT, "agitator.shaft_diameter_mm", 1, 1},
    {"agitator.pin_reach_mm", R_LT, "chamber.diameter_mm", 1, 1},
    {"agitator.pin_rows.N.axial_mm", R_GE, "agitator.shaft_start_mm", 0, 0},
    {"agitator.pin_rows.N.axial_mm", R_LE, "agitator.shaft_end_mm", 0, 0},
    {"agitator.discs.N.axial_mm", R_GE, "agitator.shaft_start_mm", 0, 0},
    {"agitator.discs.N.axial_mm", R_LE, "agitator.shaft_end_mm", 0, 0},
    {"agitator.discs.N.diameter_mm", R_LT, "chamber.diameter_mm", 0, 0},
};

static int check_mill(ctx *x) {
  for (int c = 0; c < COUNT(mill_checks); ++c) {
    const relation_check *r = &mill_checks[c];
    if (r->if_pins && x->sim->mill.n_pin_rows == 0) continue;
    int n_items = 1;
    const char *n = strstr(r->a, ".N.");
    if (n) {
      char list[PATH_MAX_LEN];
      snprintf(list, sizeof list, "%.*s", (int)(n - r->a), r->a);
      const field *lf = &top_fields[top_index(list)];
      n_items = *(const int *)((const char *)x->sim + lf->count_offset);
    }
    for (int i = 0; i < n_items; ++i) {
      operand o[2];
      operand_get(x, r->a, i, &o[0]);
      operand_get(x, r->b, 0, &o[1]);
      double a = o[0].v, b = r->halve ? o[1].v / 2 : o[1].v;
      int ok = r->op == R_LT ? a < b : r->op == R_LE ? a <= b : r->op == R_GT ? a > b : a >= b;
      if (ok) continue;
      const char *half = r->halve ? " / 2" : "";
      return blame(x, o, 2, "%s must be %s %s%s%s (%s %s %s%s)", o[0].path, rel_ops[r->op], r->b,
                   half, r->if_pins ? " when there are pins" : "", o[0].text, rel_fails[r->op],
                   o[1].text, half);
    }
  }
  return 0;
}

static int check_across(ctx *x);

static int validate(ctx *x, const node *root) {
  if (!root || root->kind == N_NULL) root = &empty_map;
  char secs[N_TOP][BM_NAME_MAX];
  const char *sec_names[N_TOP];
  int n_secs = 0;
  for (int i = 0; i < N_TOP; ++i) {
    size_t sl = head_len(top_fields[i].key);
    if (n_secs && strncmp(secs[n_secs - 1], top_fields[i].key, sl) == 0 &&
        secs[n_secs - 1][sl] == '\0')
      continue;
    snprintf(secs[n_secs], BM_NAME_MAX, "%.*s", (int)sl, top_fields[i].key);
    sec_names[n_secs] = secs[n_secs];
    ++n_secs;
  }
  if (root->kind != N_MAP) {
    char hint[BM_MESSAGE_MAX / 2];
    suggest("", sec_names, n_secs, hint, sizeof hint);
    return fail(x, root->at, NULL, "expected a mapping of sections%s", hint);
  }

  /* Pass 1: every key is known; remember where each one is. */
  for (int r = 0; r < root->n; ++r) {
    const entry *se = &root->items[r];
    int si = 0;
    while (si < n_secs && strcmp(sec_names[si], se->key) != 0) ++si;
    if (si == n_secs) {
      char hint[BM_MESSAGE_MAX / 2];
      suggest(se->key, sec_names, n_secs, hint, sizeof hint);
      return fail(x, se->at, se->key, "unknown key '%s'%s", se->key, hint);
    }
    int whole = top_index(se->key);
    if (whole >= 0) {
      x->found[whole] = se;
      continue;
    }
    const node *sec = container(se);
    const char *cands[N_TOP];
    int first = -1, nc = 0;
    size_t sl = strlen(se->key);
    for (int i = 0; i < N_TOP; ++i)
      if (strncmp(top_fields[i].key, se->key, sl) == 0 && top_fields[i].key[sl] == '.') {
        if (first < 0) first = i;
        cands[nc++] = top_fields[i].key + sl + 1;
      }
    x->section[first] = se;
    if (!sec) continue;
    if (sec->kind != N_MAP) {
      char hint[BM_MESSAGE_MAX / 2];
      suggest("", cands, nc, hint, sizeof hint);
      return fail(x, se->at, se->key, "expected a mapping of keys%s (got %s)", hint,
                  kind_name(sec));
    }
    for (int k = 0; k < sec->n; ++k) {
      const entry *ke = &sec->items[k];
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s", se->key, ke->key);
      int i = top_index(path);
      if (i < 0) {
        char hint[BM_MESSAGE_MAX / 2];
        suggest(ke->key, cands, nc, hint, sizeof hint);
        return fail(x, ke->at, path, "unknown key '%s'%s", ke->key, hint);
      }
      x->found[i] = ke;
    }
  }

  /* Pass 2: read in table order (dependencies come first). */
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &top_fields[i];
    if (is_section_field(f)) {
      if (read_special(x, f, x->found[i])) return -1;
    } else if (x->found[i]) {
      if (read_field(x, f, x->found[i], f->key, NULL)) return -1;
    }
  }

  /* Pass 3: defaults that depend on other keys, and checks across keys. */
  return check_across(x);
}

static int check_across(ctx *x) {
  bm_sim_def *s = x->sim;
  const entry *chamber = section_entry(x, "chamber"), *agitator = section_entry(x, "agitator");
  if (!x->found[top_index("chamber.enabled")]) s->mill.enabled = chamber || agitator;
  const entry *slurry = section_entry(x, "slurry");
  if (!x->found[top_index("slurry.enabled")]) s->slurry.enabled = slurry != NULL;
  if (!x->found[top_index("beads.region")])
    s->fill.region = s->mill.enabled ? BM_FILL_MILL : BM_FILL_BOX;

  operand o[4];
  char w[32], w2[32];
  if (s->fill.region == BM_FILL_MILL && !s->mill.enabled) {
    operand_get(x, "beads.region", 0, &o[0]);
    operand_get(x, "chamber.enabled", 0, &o[1]);
    if (o[1].given)
      return blame(x, o, 1, "mill needs the mill, but chamber.enabled is false (%s)",
                   describe_loc(o[1].at, w, sizeof w));
    return blame(x, o, 1,
                 "mill needs the mill: a chamber or agitator section, or chamber.enabled: true");
  }
  if (s->slurry.enabled && s->slurry.field != BM_FLOW_STILL && !s->mill.enabled) {
    /* Named as slurry.field, at its line, else at slurry.enabled's or the section's. */
    operand_get(x, "slurry.field", 0, &o[0]);
    operand_get(x, "slurry.enabled", 0, &o[1]);
    operand_get(x, "chamber.enabled", 0, &o[2]);
    loc at = o[0].given ? o[0].at : o[1].given ? o[1].at : slurry ? slurry->at : o[0].at;
    if (o[2].given)
      return fail(x, at, o[0].path,
                  "%s needs a mill, but chamber.enabled is false (%s); use field: still",
                  o[0].text, describe_loc(o[2].at, w, sizeof w));
    return fail(x, at, o[0].path, "%s needs a mill (chamber section); use field: still",
                o[0].text);
  }
  if (s->fill.count > 0 && s->fill.bulk_volume_m3 > 0) {
    operand_get(x, "beads.bulk_volume_cm3", 0, &o[0]);
    operand_get(x, "beads.count", 0, &o[1]);
    return blame(x, o, 2,
                 "give one of beads.count and beads.bulk_volume_cm3, not both (beads.count: %s "
                 "at %s, beads.bulk_volume_cm3: %s at %s)",
                 o[1].text, describe_loc(o[1].at, w, sizeof w), o[0].text,
                 describe_loc(o[0].at, w2, sizeof w2));
  }
  if (s->mill.enabled && check_mill(x)) return -1;
  if ((s->fill.count > 0 || s->fill.bulk_volume_m3 > 0) && s->fill.region == BM_FILL_BOX) {
    static const char axis[] = "xyz";
    for (int k = 0; k < 3; ++k) {
      if (s->fill.box_min_m[k] < s->fill.box_max_m[k]) continue;
      operand_get(x, "beads.box_max_m", 0, &o[0]);
      operand_get(x, "beads.box_min_m", 0, &o[1]);
      operand_get(x, "beads.count", 0, &o[2]);
      operand_get(x, "beads.bulk_volume_cm3", 0, &o[3]);
      char lo[40], hi[40];
      fmt_double(lo, sizeof lo, s->fill.box_min_m[k]);
      fmt_double(hi, sizeof hi, s->fill.box_max_m[k]);
      return blame(x, o, 4,
                   "beads.box_min_m must be < beads.box_max_m in every coordinate when beads "
                   "fill the box (%c: %s >= %s)",
                   axis[k], lo, hi);
    }
  }
  bm_output_def *out = x->out;
  /* output.interval_s is the statistics' sample interval: one default for both */
  s->stats.sample_interval_s = out->interval_s;
  out->interval_s = s->stats.sample_interval_s = bm_stats_def_sample_interval_s(s);
  if (out->trajectory_interval_s == 0) out->trajectory_interval_s = out->interval_s;
  if (out->vtk_interval_s == 0) out->vtk_interval_s = s->duration_s / 10;
  s->record_contacts = out->contacts ? 1 : 0;
  s->stats.warmup_s = bm_stats_def_warmup_s(s);
  return 0;
}

/* ================================================================ loading */

void bm_case_free(bm_case *c) {
  if (!c) return;
  for (int i = 0; i < c->n_overrides; ++i) free(c->overrides[i]);
  free(c->overrides);
  free(c->beads);
  free(c->source);
  free(c);
}

static bm_case *load_text(const char *text, size_t len, const char *name, const char *source,
                          const char *const *overrides, int n_overrides, bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  err->code = BM_OK;
  err->message[0] = '\0';
  ctx x;
  memset(&x, 0, sizeof x);
  x.err = err;
  x.name = name;
  loc set = {SET_SRC, 0};
  if (n_overrides < 0 || (n_overrides > 0 && !overrides)) {
    fail_code(&x, BM_ERR_ARGUMENT, set, "", "bad override list");
    return NULL;
  }
  for (int i = 0; i < n_overrides; ++i)
    if (!overrides[i]) {
      fail_code(&x, BM_ERR_ARGUMENT, set, "", "override %d is NULL", i);
      return NULL;
    }

  bm_case *c = calloc(1, sizeof *c);
  if (!c || !(c->source = dup_s(source)) ||
      !(c->overrides = calloc(n_overrides > 0 ? (size_t)n_overrides : 1, sizeof(char *)))) {
    bm_case_free(c);
    fail_memory(&x);
    return NULL;
  }
  for (int i = 0; i < n_overrides; ++i) {
    if (!(c->overrides[i] = dup_s(overrides[i]))) {
      bm_case_free(c);
      fail_memory(&x);
      return NULL;
    }
    c->n_overrides = i + 1;
  }
  x.c = c;
  x.sim = &c->sim;
  x.out = &c->out;
  x.defaults = bm_sim_def_default();
  c->sim = x.defaults;
  c->out.pictures = c->out.vtk = c->out.probes = 1;

  node *root = NULL;
  int rc = parse_yaml(&x, text, len, name, 0, NULL, &root);
  for (int i = 0; rc == 0 && i < n_overrides; ++i) rc = apply_override(&x, &root, overrides[i]);
  if (rc == 0) rc = validate(&x, root);
  node_free(root);
  if (rc) {
    bm_case_free(c);
    return NULL;
  }
  c->sim.beads = c->beads;
  return c;
}

bm_case *bm_case_load_string(const char *text, const char *name, const char *const *overrides,
                             int n_overrides, bm_error *err) {
  if (!text) text = "";
  return load_text(text, strlen(text), name ? name : "-", "-", overrides, n_overrides, err);
}

bm_case *bm_case_load(const char *path, const char *const *overrides, int n_overrides,
                      bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  if (!path) return load_text("", 0, "(defaults)", "(defaults)", overrides, n_overrides, err);
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    err->code = BM_ERR_IO;
    snprintf(err->message, sizeof err->message, "cannot read '%s': %s", path, strerror(errno));
    return NULL;
  }
  size_t len = 0, cap = 4096;
  char *buf = malloc(cap);
  while (buf) {
    if (len == cap) {
      char *nb = realloc(buf, cap *= 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
    }
    size_t got = fread(buf + len, 1, cap - len, fp);
    len += got;
    if (got == 0) break;
  }
  int bad = !buf || ferror(fp);
  int saved = errno;
  fclose(fp);
  if (bad) {
    free(buf);
    err->code = buf ? BM_ERR_IO : BM_ERR_MEMORY;
    snprintf(err->message, sizeof err->message, "cannot read '%s': %s", path,
             buf ? strerror(saved) : "out of memory");
    return NULL;
  }
  bm_case *c = load_text(buf, len, path, path, overrides, n_overrides, err);
  free(buf);
  return c;
}

const bm_sim_def *bm_case_sim_def(const bm_case *c) { return c ? &c->sim : NULL; }
const bm_output_def *bm_case_output(const bm_case *c) { return c ? &c->out : NULL; }
const char *bm_case_source(const bm_case *c) { return c ? c->source : NULL; }

/* ================================================================ writing */

/* A YAML double-quoted string (names may be anything printable). */
static void fmt_quoted(char *buf, size_t size, const char *s) {
  size_t k = 0;
  if (size < 3) return;
  buf[k++] = '"';
  for (; *s && k + 3 < size; ++s) {
    if (*s == '"' || *s == '\\') buf[k++] = '\\';
    buf[k++] = *s;
  }
  buf[k++] = '"';
  buf[k] = '\0';
}

/* The value of f stored in base, as YAML that reads back identically. */
static void fmt_value(char *buf, size_t size, const field *f, const void *base) {
  const char *p = (const char *)base + f->offset;
  switch (f->type) {
  case F_NUMBER: {
    double d = *(const double *)p;
    fmt_double(buf, size, f->div > 0 ? undivide(d, f->div) : d);
    break;
  }
  case F_INT: snprintf(buf, size, "%d", *(const int *)p); break;
  case F_SEED: snprintf(buf, size, "%" PRIu64, *(const uint64_t *)p); break;
  case F_BOOL: snprintf(buf, size, "%s", *(const int *)p ? "true" : "false"); break;
  case F_VEC3: {
    const double *v = (const double *)p;
    char a[40], b[40], c[40];
    fmt_double(a, sizeof a, v[0]);
    fmt_double(b, sizeof b, v[1]);
    fmt_double(c, sizeof c, v[2]);
    snprintf(buf, size, "[%s, %s, %s]", a, b, c);
    break;
  }
  case F_ENUM: {
    int m = *(const int *)p;
    snprintf(buf, size, "%s", m >= 0 && m < f->n_names ? f->names[m] : "?");
    break;
  }
  case F_NAME:
  case F_MATERIAL: fmt_quoted(buf, size, p); break;
  default: snprintf(buf, size, "?"); break;
  }
}

enum { COMMENT_COL = 40 };

static void write_comment(FILE *fp, int col, const field *f) {
  for (; col < COMMENT_COL; ++col) fputc(' ', fp);
  if (strcmp(f->unit, "-") != 0)
    fprintf(fp, "   # %s; %s\n", f->unit, f->doc);
  else
    fprintf(fp, "   # %s\n", f->doc);
}

static void write_kv(FILE *fp, int indent, const char *lead, const char *key, const field *f,
                     const void *base) {
  char val[256];
  fmt_value(val, sizeof val, f, base);
  int col = fprintf(fp, "%*s%s%s: %s", indent, "", lead, key, val);
  write_comment(fp, col, f);
}

static void write_items_block(FILE *fp, int indent, const char *first_lead, const field *items,
                              int n, const void *base) {
  size_t ll = strlen(first_lead);
  for (int i = 0; i < n; ++i)
    write_kv(fp, i ? indent + (int)ll : indent, i ? "" : first_lead, items[i].key, &items[i], base);
}

static void write_special(FILE *fp, const field *f, const bm_case *c) {
  const bm_sim_def *s = &c->sim;
  switch (f->type) {
  case F_MATERIALS:
    fprintf(fp, "materials:   # %s\n", f->doc);
    for (int i = 0; i < s->n_materials; ++i) {
      fprintf(fp, "  %s:\n", s->materials[i].name);
      write_items_block(fp, 4, "", f->items, f->n_items, &s->materials[i]);
    }
    break;
  case F_INTERACTIONS:
    fprintf(fp, "interactions:   # %s\n  default:\n", f->doc);
    write_items_block(fp, 4, "", f->items, f->n_items, &s->default_interaction);
    for (int i = 0; i < s->n_interactions; ++i) {
      fprintf(fp, "  %s-%s:\n", s->interactions[i].a, s->interactions[i].b);
      write_items_block(fp, 4, "", f->items, f->n_items, &s->interactions[i]);
    }
    break;
  case F_LIST: {
    int n = *(const int *)((const char *)s + f->count_offset);
    const char *array = (const char *)s + f->offset;
    fprintf(fp, "  %s:%s   # %s\n", f->key + head_len(f->key) + 1, n ? "" : " []", f->doc);
    for (int i = 0; i < n; ++i)
      write_items_block(fp, 4, "- ", f->items, f->n_items, array + (size_t)i * f->item_size);
    break;
  }
  case F_BEADS:
    /* One flow mapping per bead: a list can hold many thousands. */
    fprintf(fp, "  list:%s   # %s; keys:", s->n_beads ? "" : " []", f->doc);
    for (int k = 0; k < f->n_items; ++k)
      fprintf(fp, "%s %s%s%s%s", k ? "," : "", f->items[k].key,
              strcmp(f->items[k].unit, "-") ? " (" : "",
              strcmp(f->items[k].unit, "-") ? f->items[k].unit : "",
              strcmp(f->items[k].unit, "-") ? ")" : "");
    fputc('\n', fp);
    for (int i = 0; i < s->n_beads; ++i) {
      fprintf(fp, "    - {");
      for (int k = 0; k < f->n_items; ++k) {
        char val[256];
        fmt_value(val, sizeof val, &f->items[k], &s->beads[i]);
        fprintf(fp, "%s%s: %s", k ? ", " : "", f->items[k].key, val);
      }
      fprintf(fp, "}\n");
    }
    break;
  default: break;
  }
}

/* Header text on one line: control characters would end the comment. */
static void write_clean(FILE *fp, const char *s) {
  for (; *s; ++s) fputc((unsigned char)*s < 0x20 ? '?' : *s, fp);
}

static void write_config(FILE *fp, const bm_case *c) {
  fprintf(fp, "# beadmill effective configuration\n# version: %s  git: %s\n# source: ",
          bm_version(), bm_git_hash());
  write_clean(fp, c->source);
  fputc('\n', fp);
  if (c->n_overrides == 0) fprintf(fp, "# overrides: none\n");
  for (int i = 0; i < c->n_overrides; ++i) {
    fprintf(fp, "# --set ");
    write_clean(fp, c->overrides[i]);
    fputc('\n', fp);
  }
  const char *prev = "";
  size_t prev_len = 0;
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &top_fields[i];
    size_t sl = head_len(f->key);
    int whole = f->key[sl] == '\0';
    if (!whole && (sl != prev_len || strncmp(prev, f->key, sl) != 0))
      fprintf(fp, "%.*s:\n", (int)sl, f->key);
    prev = f->key;
    prev_len = whole ? 0 : sl;
    if (is_section_field(f))
      write_special(fp, f, c);
    else
      write_kv(fp, 2, "", f->key + sl + 1, f, f->tgt == T_SIM ? (const void *)&c->sim
                                                              : (const void *)&c->out);
  }
}

bm_error_code bm_case_write_effective(const bm_case *c, const char *path, bm_error *err) {
  bm_error scratch;
  if (!err) err = &scratch;
  if (!c || !path)
    return bm_error_set(err, BM_ERR_ARGUMENT, "bm_case_write_effective: NULL argument");
  bm_whole_file wf;
  FILE *fp = bm_whole_open(&wf, path, "w", err);
  if (!fp) return err->code;
  write_config(fp, c);
  if (bm_whole_close(&wf, 0, err)) return err->code;
  err->code = BM_OK;
  err->message[0] = '\0';
  return BM_OK;
}

/* ================================================================ help */

static const char help_intro[] =
    "beadmill case files\n"
    "\n"
    "A case file is YAML: sections of keys. Every key is optional unless marked\n"
    "required; an absent key takes its default. A section or list may be left\n"
    "empty; a number, name or flag may not. Unknown keys are errors.\n"
    "\n"
    "Example (case.yaml):\n"
    "\n"
    "  run:\n"
    "    duration_s: 0.05\n"
    "    dt_s: 1e-6\n"
    "  materials:\n"
    "    zirconia: {density_kg_m3: 6000}\n"
    "    steel: {density_kg_m3: 7800, youngs_modulus_pa: 200e9, poisson_ratio: 0.29}\n"
    "  interactions:\n"
    "    default: {restitution: 0.8, friction: 0.2}\n"
    "    zirconia-steel: {restitution: 0.7}\n"
    "  walls:\n"
    "    planes:\n"
    "      - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1], material: steel}\n"
    "  beads:\n"
    "    diameter_mm: 2\n"
    "    count: 200\n"
    "    box_min_m: [-0.01, -0.01, 0.001]\n"
    "    box_max_m: [0.01, 0.01, 0.03]\n"
    "    list:\n"
    "      - {position_m: [0, 0, 0.04], velocity_m_s: [0, 0, -1]}\n"
    "\n"
    "Any key can be set from the command line, the value in YAML syntax; list\n"
    "items go by index, and the index equal to the length appends an item:\n"
    "\n"
    "  --set run.dt_s=2e-6   --set contact.model=linear   --set run.gravity_m_s2=[0,0,0]\n"
    "  --set walls.planes.0.normal=[0,0,1]   --set beads.list.1.velocity_m_s=[1,0,0]\n"
    "  --set agitator.speed_rpm=1800   --set beads.diameter_mm=1.5   --set agitator.pin_rows=[]\n"
    "\n"
    "The mill (a chamber with an agitator of shaft, pins and discs) is there when\n"
    "the case has a chamber or an agitator section, or chamber.enabled: true; its\n"
    "defaults are the seed's NETZSCH MiniZeta. Its beads fill it by bulk volume:\n"
    "beads.bulk_volume_cm3 with beads.packing_fraction. See examples/minizeta.yaml.\n"
    "\n"
    "The slurry (drag and buoyancy on the beads) is there when the case has a\n"
    "slurry section, or slurry.enabled: true; its circular flow (couette or\n"
    "solid-body) needs the mill, slurry.field: still does not.\n"
    "\n"
    "Every run writes config.yaml: the effective configuration, every key with\n"
    "its value, which loads back to the same run.\n";

static const char *type_name(const field *f, char *buf, size_t size) {
  switch (f->type) {
  case F_NUMBER: return "number";
  case F_INT:
  case F_SEED: return "integer";
  case F_BOOL: return "true/false";
  case F_VEC3: return "3 numbers";
  case F_ENUM: join_names(buf, size, f, "|"); return buf;
  case F_NAME: return "text";
  case F_MATERIAL: return "material name";
  case F_MATERIALS:
  case F_INTERACTIONS: return "mapping";
  default: return "list";
  }
}

static void help_key(FILE *out, const char *path, const field *f, const void *defaults) {
  char def[256], range[96], type[160];
  if (f->def_text)
    snprintf(def, sizeof def, "%s", f->def_text);
  else if (defaults)
    fmt_value(def, sizeof def, f, defaults);
  else
    def[0] = '\0';
  fmt_bound(range, sizeof range, f);
  if (f->type == F_INT && f->lo_kind && f->hi_kind)
    snprintf(range, sizeof range, "%g..%g", f->lo, f->hi);
  fprintf(out, "  %s  (%s%s%s)", path, type_name(f, type, sizeof type), strcmp(f->unit, "-") ? ", " : "",
          strcmp(f->unit, "-") ? f->unit : "");
  if (def[0]) fprintf(out, "  %s%s", strcmp(def, "required") ? "default " : "", def);
  if (range[0]) fprintf(out, "  range %s", range);
  fprintf(out, "\n      %s\n", f->doc);
}

void bm_case_print_help(FILE *out) {
  bm_sim_def d = bm_sim_def_default();
  fputs(help_intro, out);
  const char *prev = "";
  size_t prev_len = 0;
  for (int i = 0; i < N_TOP; ++i) {
    const field *f = &top_fields[i];
    size_t sl = head_len(f->key);
    if (sl != prev_len || strncmp(prev, f->key, sl) != 0) fprintf(out, "\n%.*s:\n", (int)sl, f->key);
    prev = f->key;
    prev_len = sl;
    if (!is_section_field(f)) {
      help_key(out, f->key, f, &d);
      continue;
    }
    help_key(out, f->key, f, NULL);
    const void *item_defaults = NULL;
    const char *item = "N";
    if (f->type == F_MATERIALS) item_defaults = &d.materials[0], item = "NAME";
    if (f->type == F_INTERACTIONS) item_defaults = &d.default_interaction, item = "default|A-B";
    if (f->type == F_LIST) item_defaults = f->proto;
    for (int k = 0; k < f->n_items; ++k) {
      char path[PATH_MAX_LEN];
      snprintf(path, sizeof path, "%s.%s.%s", f->key, item, f->items[k].key);
      help_key(out, path, &f->items[k], item_defaults);
    }
  }
}
