/* The case file's key table: every key with type, unit, default, range, doc
 * and where it is stored; the one table of enum names; a key's value as the
 * text that reads back to it. */
#include "io/case_table.h"

#include "engine/contact_law.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define AT_SIM(m) .tgt = T_SIM, .offset = offsetof(bm_sim_def, m)
#define AT_OUT(m) .tgt = T_OUT, .offset = offsetof(bm_output_def, m)
#define AT_ITEM(type, m) .tgt = T_ITEM, .offset = offsetof(type, m)
#define GT(v) .lo_kind = B_EXCL, .lo = (v)
#define GE(v) .lo_kind = B_INCL, .lo = (v)
#define LT(v) .hi_kind = B_EXCL, .hi = (v)
#define LE(v) .hi_kind = B_INCL, .hi = (v)
#define CHOICES(a) .names = (a), .n_names = COUNT(a)
#define AT_LIST(array, count, type, max)                                                 \
  .tgt = T_SIM, .offset = offsetof(bm_sim_def, array),                                  \
  .count_offset = offsetof(bm_sim_def, count), .item_size = sizeof(type), .max_items = (max)
#define MM .div = 1000 /* a length given in mm, stored in m */
/* a constant's text for a key's doc: the doc then cannot differ from the code */
#define TEXT_OF(c) TEXT_OF_(c)
#define TEXT_OF_(c) #c

/* The one table of names of each enum of the definition, by value: the case
 * file's words, and those of the effective configuration and summary.json.
 * The contact models' names are the engine's table of models
 * (bm_contact_model_names, src/engine/contact_law.h). */
static const char *const region_names[] = {"box", "mill"};           /* by bm_fill_region */
static const char *const flow_field_names[] = {"couette", "still", "solid-body"}; /* bm_flow_field */
static const char *const drag_law_names[] = {"seed", "schiller-naumann"};          /* bm_drag_law */
static const char *const mesh_unit_names[] = {"mm", "m"};                          /* bm_mesh_unit */
static const char *const mesh_side_names[] = {"outside", "inside"};                /* bm_mesh_def.inside */
static const char *const mesh_part_names[] = {"auto", "chamber", "lid", "shaft", "pin", "disc", "plane"};
static const char *const part_walls_names[] = {"analytic", "none"}; /* mill.chamber_meshed, agitator_meshed */
static const char *const picture_format_names[] = {"png", "svg", "pdf"}; /* BM_PLOT_PNG, _SVG, _PDF bits */

static const char *enum_name(const char *const *names, int n, int v) {
  return v >= 0 && v < n ? names[v] : "?";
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
    {.key = "material", .type = F_MATERIAL, .unit = "-", .def_text = "the only material (required when several are listed)",
     .doc = "wall material: a listed one, or rigid (infinitely stiff: the bead's stiffness alone)",
     AT_ITEM(bm_plane_def, material), .flags = WALL},
};

static const field mesh_items[] = {
    {.key = "file", .type = F_PATH, .unit = "-", .def_text = "required",
     .doc = "an STL file (ASCII or binary); a relative path is from the case file's folder",
     AT_ITEM(bm_mesh_def, file), .flags = REQUIRED},
    {.key = "name", .type = F_NAME, .unit = "-", .def_text = "required",
     .doc = "part name, unique among the walls; used in messages and outputs",
     AT_ITEM(bm_mesh_def, name), .flags = REQUIRED},
    {.key = "material", .type = F_MATERIAL, .unit = "-", .def_text = "the only material (required when several are listed)",
     .doc = "wall material: a listed one, or rigid (infinitely stiff: the bead's stiffness alone)",
     AT_ITEM(bm_mesh_def, material), .flags = WALL},
    {.key = "unit", .type = F_ENUM, .unit = "-", .doc = "the file's unit of length",
     AT_ITEM(bm_mesh_def, unit), CHOICES(mesh_unit_names)},
    {.key = "rotation_deg", .type = F_VEC3, .unit = "deg",
     .doc = "turns about x, then y, then z, before the offset", AT_ITEM(bm_mesh_def, rotation_deg)},
    {.key = "offset_m", .type = F_VEC3, .unit = "m", .doc = "moves the turned mesh by this",
     AT_ITEM(bm_mesh_def, offset_m)},
    {.key = "turning", .type = F_BOOL, .unit = "-",
     .doc = "turns with the agitator about chamber.axis, at its speed and ramp (needs the mill)",
     AT_ITEM(bm_mesh_def, turning)},
    {.key = "side", .type = F_ENUM, .unit = "-",
     .doc = "where the beads are: outside the solids its closed pieces bound (a part), or inside "
            "(a vessel); an open piece's beads are on the side of its normals (counter-clockwise "
            "vertex order)",
     AT_ITEM(bm_mesh_def, inside), CHOICES(mesh_side_names)},
    {.key = "part", .type = F_ENUM, .unit = "-",
     .doc = "what its contacts count as in the collision statistics; auto: disc when turning, "
            "else chamber",
     AT_ITEM(bm_mesh_def, part), CHOICES(mesh_part_names)},
    {.key = "feature_angle_deg", .type = F_NUMBER, .unit = "deg",
     .doc = "faces meeting at a larger angle are separate surfaces (one contact each); within a "
            "surface a bead has one contact, carried across its triangles",
     AT_ITEM(bm_mesh_def, feature_angle_deg), GT(0), LT(180)},
};
static const bm_mesh_def mesh_proto = {.feature_angle_deg = 30.0};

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

/* Every key of a case file, in the order of help and the effective file.
 * Materials come before the keys that name them, run before output (whose
 * intervals default from run.duration_s), beads.diameter_mm and
 * beads.material before beads.list (whose items default to them). The
 * chamber and agitator sections make the mill; chamber.enabled comes first so
 * that the effective file says outright whether there is one, and so does
 * slurry.enabled for the slurry. */
const field bm_case_keys[N_TOP] = {
    {.key = "run.duration_s", .type = F_NUMBER, .unit = "s",
     .doc = "simulated time; with statistics.target_rel_error, the least a run goes",
     AT_SIM(duration_s), GT(0), LE(1e6)},
    {.key = "run.max_duration_s", .type = F_NUMBER, .unit = "s",
     .def_text = "0 (= 10 x run.duration_s)",
     .doc = "with statistics.target_rel_error: the most a run goes on until E_w is steady and "
            "that precise",
     AT_SIM(max_duration_s), GE(0), LE(1e6)},
    {.key = "run.min_revolutions", .type = F_NUMBER, .unit = "rev",
     .doc = "the least a run goes in agitator revolutions (after agitator.ramp_s), when longer "
            "than run.duration_s: a mill's start-up lasts some revolutions at any speed",
     AT_SIM(min_revolutions), GE(0), LE(1e6)},
    {.key = "run.dt_s", .type = F_NUMBER, .unit = "s",
     .doc = "time step (seed Table 1: 1.1e-6); auto = the shortest contact at the fastest "
            "expected impact over the steps that keep e within 0.01 (docs/model.md)",
     AT_SIM(dt_s), GT(0), LE(1e-2), .flags = AUTO},
    {.key = "run.seed", .type = F_SEED, .unit = "-",
     .doc = "random seed for fills and velocities", AT_SIM(seed)},
    {.key = "run.threads", .type = F_INT, .unit = "-",
     .doc = "OpenMP threads, 0 = OpenMP default", AT_SIM(threads), GE(0), LE(1024)},
    {.key = "run.gravity_m_s2", .type = F_VEC3, .unit = "m/s2", .doc = "gravity vector",
     AT_SIM(gravity_m_s2)},

    {.key = "contact.model", .type = F_ENUM, .unit = "-",
     .doc = "normal/tangential contact law", AT_SIM(contact_model), CHOICES(bm_contact_model_names)},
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
     .doc = "Verlet skin; 0 = " TEXT_OF(BM_SKIN_DIAMETERS) " x smallest bead diameter", AT_SIM(skin_m), GE(0)},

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
     .check = bm_case_check_plane_names},
    {.key = "walls.meshes", .type = F_LIST, .unit = "-", .def_text = "[] (no meshes)",
     .doc = "a list of walls made of STL triangle meshes, still or turning with the agitator",
     .items = mesh_items, .n_items = COUNT(mesh_items), .noun = "mesh",
     AT_LIST(meshes, n_meshes, bm_mesh_def, BM_MAX_MESHES), .proto = &mesh_proto,
     .check = bm_case_check_mesh_names},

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
    {.key = "chamber.material", .type = F_MATERIAL, .unit = "-", .def_text = "the only material (required when several are listed)",
     .doc = "material of the chamber wall and lids: a listed one, or rigid",
     AT_SIM(mill.chamber_material), .flags = WALL},
    {.key = "chamber.walls", .type = F_ENUM, .unit = "-",
     .doc = "analytic: the cylinder wall and the two lids are walls; none: they are not (meshes "
            "bound the beads), while the chamber's sizes still set the frame, the slurry's flow "
            "and the fill",
     AT_SIM(mill.chamber_meshed), CHOICES(part_walls_names)},

    {.key = "agitator.speed_rpm", .type = F_NUMBER, .unit = "rpm",
     .doc = "agitator speed, right-handed about chamber.axis", AT_SIM(mill.speed_rpm), GE(0),
     LE(100000)},
    {.key = "agitator.ramp_s", .type = F_NUMBER, .unit = "s",
     .doc = "linear ramp-up from rest to agitator.speed_rpm; 0 = full speed at once",
     AT_SIM(mill.ramp_s), GE(0)},
    {.key = "agitator.material", .type = F_MATERIAL, .unit = "-", .def_text = "the only material (required when several are listed)",
     .doc = "material of the shaft, pins and discs: a listed one, or rigid",
     AT_SIM(mill.agitator_material), .flags = WALL},
    {.key = "agitator.walls", .type = F_ENUM, .unit = "-",
     .doc = "analytic: the shaft, pins and discs are walls; none: they are not (turning meshes "
            "stand in for them), while their sizes still set the slurry's flow",
     AT_SIM(mill.agitator_meshed), CHOICES(part_walls_names)},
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
     .def_text = "auto",
     .doc = "simulated time left out of E_w, torque and spectra (whole output.interval_s); "
            "auto = found from the run's E_w series (MSER-5, docs/model.md)",
     AT_SIM(stats.warmup_s), GE(0), .flags = AUTO},
    {.key = "statistics.target_rel_error", .type = F_NUMBER, .unit = "-",
     .def_text = "0 (stop at run.duration_s)",
     .doc = "go on past run.duration_s until E_w is steady with this relative standard error "
            "(e.g. 0.03), up to run.max_duration_s",
     AT_SIM(stats.target_rel_error), GE(0), LT(1)},
    {.key = "statistics.min_impact_energy_J", .type = F_NUMBER, .unit = "J",
     .def_text = "0 (count every collision)",
     .doc = "collisions with a smaller impact energy 1/2 m v^2 are not counted in E_w, the "
            "collision counts and rates (the stress-energy threshold; the spectra keep them)",
     AT_SIM(stats.min_impact_energy_j), GE(0)},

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
     .doc = "write the pictures when the run ends, in output.picture_formats: front and bottom "
            "views and side section coloured by speed, probe profiles, E_w and power, spectra, "
            "(axial, r) field maps (beadmill plot DIR remakes them)",
     AT_OUT(pictures)},
    {.key = "output.picture_formats", .type = F_FLAGS, .unit = "-", .def_text = "[png]",
     .doc = "the pictures' formats, one or more of png, svg, pdf (SVG and PDF are vector pictures; "
            "beadmill plot DIR --format overrides)",
     AT_OUT(picture_formats), CHOICES(picture_format_names)},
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

_Static_assert(sizeof bm_case_keys / sizeof bm_case_keys[0] == N_TOP, "N_TOP counts the keys");

/* Text that reads back as the same double: the fewest significant digits
 * that do, or %.15g..%.17g where that is no longer ("6000", not "6e+03";
 * "2.1e+10", not "21000000000"). */
void bm_case_fmt_double(char *buf, size_t size, double v) {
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

void bm_case_fmt_bound(char *buf, size_t size, const field *f) {
  char lo[40], hi[40];
  bm_case_fmt_double(lo, sizeof lo, f->lo);
  bm_case_fmt_double(hi, sizeof hi, f->hi);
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

/* Length of the first component of a dotted path. */
size_t bm_case_head_len(const char *path) {
  const char *dot = strchr(path, '.');
  return dot ? (size_t)(dot - path) : strlen(path);
}

int bm_case_is_section(const field *f) { return f->type >= F_MATERIALS; }

int bm_case_is_list(const field *f) { return f->type == F_LIST || f->type == F_BEADS; }

/* The names of an F_ENUM joined by sep ("box|mill"). */
void bm_case_join_names(char *buf, size_t size, const field *f, const char *sep) {
  size_t k = 0;
  buf[0] = '\0';
  for (int i = 0; i < f->n_names && k < size; ++i) {
    int j = snprintf(buf + k, size - k, "%s%s", i ? sep : "", f->names[i]);
    if (j < 0) break;
    k += (size_t)j;
  }
}

const field *bm_case_key_find(const char *path) {
  for (int i = 0; i < N_TOP; ++i)
    if (strcmp(bm_case_keys[i].key, path) == 0) return &bm_case_keys[i];
  return NULL;
}

int bm_case_key_index(const char *key) {
  const field *f = bm_case_key_find(key);
  return f ? (int)(f - bm_case_keys) : -1;
}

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
void bm_case_fmt_value(char *buf, size_t size, const field *f, const void *base) {
  const char *p = (const char *)base + f->offset;
  switch (f->type) {
  case F_NUMBER: {
    double d = *(const double *)p;
    if ((f->flags & AUTO) && d == BM_AUTO) {
      snprintf(buf, size, "auto");
      break;
    }
    bm_case_fmt_double(buf, size, f->div > 0 ? undivide(d, f->div) : d);
    break;
  }
  case F_INT: snprintf(buf, size, "%d", *(const int *)p); break;
  case F_SEED: snprintf(buf, size, "%" PRIu64, *(const uint64_t *)p); break;
  case F_BOOL: snprintf(buf, size, "%s", *(const int *)p ? "true" : "false"); break;
  case F_VEC3: {
    const double *v = (const double *)p;
    char a[40], b[40], c[40];
    bm_case_fmt_double(a, sizeof a, v[0]);
    bm_case_fmt_double(b, sizeof b, v[1]);
    bm_case_fmt_double(c, sizeof c, v[2]);
    snprintf(buf, size, "[%s, %s, %s]", a, b, c);
    break;
  }
  case F_ENUM: {
    int m = *(const int *)p;
    snprintf(buf, size, "%s", m >= 0 && m < f->n_names ? f->names[m] : "?");
    break;
  }
  case F_FLAGS: { /* [png, svg] */
    const int bits = *(const int *)p;
    size_t k = (size_t)snprintf(buf, size, "[");
    for (int i = 0, first = 1; i < f->n_names && k < size; ++i)
      if (bits & 1 << i) {
        k += (size_t)snprintf(buf + k, size - k, "%s%s", first ? "" : ", ", f->names[i]);
        first = 0;
      }
    if (k < size) snprintf(buf + k, size - k, "]");
    break;
  }
  case F_NAME:
  case F_MATERIAL:
  case F_PATH: fmt_quoted(buf, size, p); break;
  default: snprintf(buf, size, "?"); break;
  }
}
