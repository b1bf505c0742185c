/* Case files: parsing, defaults, every error kind with its file:line:key,
 * --set overrides, the effective configuration round trip, and help. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/case.h"
#include "beadmill/sim.h"
#include "check.h"
#include "core/wholefile.h"

/* Line numbers matter: the error tests below rely on them. */
static const char full_case[] =
    "run:\n"                                                                    /* 1 */
    "  duration_s: 0.5\n"                                                       /* 2 */
    "  dt_s: 2e-6\n"                                                            /* 3 */
    "  seed: 42\n"                                                              /* 4 */
    "  threads: 4\n"                                                            /* 5 */
    "  gravity_m_s2: [0, -9.81, 0]\n"                                           /* 6 */
    "contact:\n"                                                                /* 7 */
    "  model: linear\n"                                                         /* 8 */
    "  linear_stiffness_n_m: 1e5\n"                                             /* 9 */
    "  linear_tangential_ratio: 0.5\n"                                          /* 10 */
    "  impact_speed_m_s: 3\n"                                                   /* 11 */
    "  max_overlap_fraction: 0.1\n"                                             /* 12 */
    "neighbor:\n"                                                               /* 13 */
    "  skin_m: 1e-4\n"                                                          /* 14 */
    "materials:\n"                                                              /* 15 */
    "  zirconia: {density_kg_m3: 6100}\n"                                       /* 16 */
    "  steel:\n"                                                                /* 17 */
    "    density_kg_m3: 7800\n"                                                 /* 18 */
    "    youngs_modulus_pa: 2.0e11\n"                                           /* 19 */
    "    poisson_ratio: 0.29\n"                                                 /* 20 */
    "interactions:\n"                                                           /* 21 */
    "  steel-zirconia: {restitution: 0.7}\n"                                    /* 22 */
    "  default: {restitution: 0.9, friction: 0.3, rolling_friction: 0.01}\n"    /* 23 */
    "  steel-steel: {friction: 0.4}\n"                                          /* 24 */
    "walls:\n"                                                                  /* 25 */
    "  planes:\n"                                                               /* 26 */
    "    - name: floor\n"                                                       /* 27 */
    "      point_m: [0, 0, 0]\n"                                                /* 28 */
    "      normal: [0, 0, 1]\n"                                                 /* 29 */
    "      material: steel\n"                                                   /* 30 */
    "    - {name: lid, point_m: [0, 0, 0.05], normal: [0, 0, -2], material: zirconia}\n" /* 31 */
    "beads:\n"                                                                  /* 32 */
    "  material: zirconia\n"                                                    /* 33 */
    "  diameter_mm: 1.5\n"                                                      /* 34 */
    "  count: 100\n"                                                            /* 35 */
    "  box_min_m: [-0.01, -0.01, 0.001]\n"                                      /* 36 */
    "  box_max_m: [0.01, 0.01, 0.04]\n"                                         /* 37 */
    "  speed_m_s: 0.5\n"                                                        /* 38 */
    "  list:\n"                                                                 /* 39 */
    "    - position_m: [0, 0, 0.045]\n"                                         /* 40 */
    "      velocity_m_s: [0, 0, -1]\n"                                          /* 41 */
    "    - {position_m: [0.001, 0, 0.02], angular_velocity_rad_s: [0, 10, 0],"
    " diameter_mm: 3, material: steel}\n"                                       /* 42 */
    "output:\n"                                                                 /* 43 */
    "  interval_s: 0.001\n"                                                     /* 44 */
    "  trajectory: yes\n"                                                       /* 45 */
    "  contacts: on\n";                                                         /* 46 */

static void check_vec(const char *what, const double *got, double a, double b, double c) {
  printf("  %-40s got [%g, %g, %g] want [%g, %g, %g]\n", what, got[0], got[1], got[2], a, b, c);
  CHECK(got[0] == a && got[1] == b && got[2] == c);
}

static void check_str(const char *what, const char *got, const char *want) {
  printf("  %-40s got '%s' want '%s'\n", what, got, want);
  CHECK(strcmp(got, want) == 0);
}

static void check_int(const char *what, long long got, long long want) {
  printf("  %-40s got %lld want %lld\n", what, got, want);
  CHECK(got == want);
}

/* Exact (bitwise) equality: the effective file must load back identically. */
static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int n_diffs;

static void cmp_d(const char *what, double a, double b) {
  if (!same_double(a, b)) {
    ++n_diffs;
    fprintf(stderr, "    DIFF %s: %.17g vs %.17g\n", what, a, b);
  }
}

static void cmp_v(const char *what, const double *a, const double *b) {
  for (int k = 0; k < 3; ++k) cmp_d(what, a[k], b[k]);
}

static void cmp_i(const char *what, long long a, long long b) {
  if (a != b) {
    ++n_diffs;
    fprintf(stderr, "    DIFF %s: %lld vs %lld\n", what, a, b);
  }
}

static void cmp_s(const char *what, const char *a, const char *b) {
  if (strcmp(a, b) != 0) {
    ++n_diffs;
    fprintf(stderr, "    DIFF %s: '%s' vs '%s'\n", what, a, b);
  }
}

static void cmp_inter(const char *what, const bm_interaction_def *a, const bm_interaction_def *b) {
  cmp_s(what, a->a, b->a);
  cmp_s(what, a->b, b->b);
  cmp_d(what, a->restitution, b->restitution);
  cmp_d(what, a->friction, b->friction);
  cmp_d(what, a->rolling_friction, b->rolling_friction);
}

/* Every field of two mills, adding to n_diffs. */
static void cmp_mill(const bm_mill_def *a, const bm_mill_def *b) {
  cmp_i("mill.enabled", a->enabled, b->enabled);
  cmp_v("mill.origin_m", a->origin_m, b->origin_m);
  cmp_v("mill.axis", a->axis, b->axis);
  cmp_d("mill.chamber_diameter_m", a->chamber_diameter_m, b->chamber_diameter_m);
  cmp_d("mill.chamber_length_m", a->chamber_length_m, b->chamber_length_m);
  cmp_s("mill.chamber_material", a->chamber_material, b->chamber_material);
  cmp_d("mill.shaft_diameter_m", a->shaft_diameter_m, b->shaft_diameter_m);
  cmp_d("mill.shaft_start_m", a->shaft_start_m, b->shaft_start_m);
  cmp_d("mill.shaft_end_m", a->shaft_end_m, b->shaft_end_m);
  cmp_d("mill.pin_diameter_m", a->pin_diameter_m, b->pin_diameter_m);
  cmp_d("mill.pin_reach_m", a->pin_reach_m, b->pin_reach_m);
  cmp_i("mill.n_pin_rows", a->n_pin_rows, b->n_pin_rows);
  for (int i = 0; i < a->n_pin_rows && i < b->n_pin_rows; ++i) {
    cmp_d("mill.pin_rows.axial_m", a->pin_rows[i].axial_m, b->pin_rows[i].axial_m);
    cmp_i("mill.pin_rows.count", a->pin_rows[i].count, b->pin_rows[i].count);
    cmp_d("mill.pin_rows.angle_deg", a->pin_rows[i].angle_deg, b->pin_rows[i].angle_deg);
  }
  cmp_i("mill.n_discs", a->n_discs, b->n_discs);
  for (int i = 0; i < a->n_discs && i < b->n_discs; ++i) {
    cmp_d("mill.discs.axial_m", a->discs[i].axial_m, b->discs[i].axial_m);
    cmp_d("mill.discs.diameter_m", a->discs[i].diameter_m, b->discs[i].diameter_m);
    cmp_d("mill.discs.thickness_m", a->discs[i].thickness_m, b->discs[i].thickness_m);
  }
  cmp_s("mill.agitator_material", a->agitator_material, b->agitator_material);
  cmp_d("mill.speed_rpm", a->speed_rpm, b->speed_rpm);
  cmp_d("mill.ramp_s", a->ramp_s, b->ramp_s);
}

/* Every field of two slurries, adding to n_diffs. */
static void cmp_slurry(const bm_slurry_def *a, const bm_slurry_def *b) {
  cmp_i("slurry.enabled", a->enabled, b->enabled);
  cmp_d("slurry.density_kg_m3", a->density_kg_m3, b->density_kg_m3);
  cmp_d("slurry.viscosity_pa_s", a->viscosity_pa_s, b->viscosity_pa_s);
  cmp_i("slurry.field", a->field, b->field);
  cmp_d("slurry.lid_layer_m", a->lid_layer_m, b->lid_layer_m);
  cmp_d("slurry.flow_rate_m3_s", a->flow_rate_m3_s, b->flow_rate_m3_s);
  cmp_i("slurry.drag_law", a->drag_law, b->drag_law);
  cmp_i("slurry.buoyancy", a->buoyancy, b->buoyancy);
  cmp_i("slurry.pressure_gradient", a->pressure_gradient, b->pressure_gradient);
}

/* Every field of two definitions; returns the number of differences. */
static int compare_defs(const bm_sim_def *a, const bm_sim_def *b) {
  n_diffs = 0;
  cmp_d("dt_s", a->dt_s, b->dt_s);
  cmp_d("duration_s", a->duration_s, b->duration_s);
  cmp_i("seed", (long long)a->seed, (long long)b->seed);
  cmp_i("threads", a->threads, b->threads);
  cmp_i("contact_model", a->contact_model, b->contact_model);
  cmp_d("linear_stiffness_n_m", a->linear_stiffness_n_m, b->linear_stiffness_n_m);
  cmp_d("linear_tangential_ratio", a->linear_tangential_ratio, b->linear_tangential_ratio);
  cmp_d("impact_speed_m_s", a->impact_speed_m_s, b->impact_speed_m_s);
  cmp_d("skin_m", a->skin_m, b->skin_m);
  cmp_d("max_overlap_fraction", a->max_overlap_fraction, b->max_overlap_fraction);
  cmp_v("gravity_m_s2", a->gravity_m_s2, b->gravity_m_s2);
  cmp_i("n_materials", a->n_materials, b->n_materials);
  for (int i = 0; i < a->n_materials && i < b->n_materials; ++i) {
    cmp_s("material.name", a->materials[i].name, b->materials[i].name);
    cmp_d("material.density", a->materials[i].density_kg_m3, b->materials[i].density_kg_m3);
    cmp_d("material.E", a->materials[i].youngs_modulus_pa, b->materials[i].youngs_modulus_pa);
    cmp_d("material.nu", a->materials[i].poisson_ratio, b->materials[i].poisson_ratio);
  }
  cmp_inter("default_interaction", &a->default_interaction, &b->default_interaction);
  cmp_i("n_interactions", a->n_interactions, b->n_interactions);
  for (int i = 0; i < a->n_interactions && i < b->n_interactions; ++i)
    cmp_inter("interaction", &a->interactions[i], &b->interactions[i]);
  cmp_i("n_planes", a->n_planes, b->n_planes);
  for (int i = 0; i < a->n_planes && i < b->n_planes; ++i) {
    cmp_s("plane.name", a->planes[i].name, b->planes[i].name);
    cmp_v("plane.point_m", a->planes[i].point_m, b->planes[i].point_m);
    cmp_v("plane.normal", a->planes[i].normal, b->planes[i].normal);
    cmp_s("plane.material", a->planes[i].material, b->planes[i].material);
  }
  cmp_i("n_beads", a->n_beads, b->n_beads);
  for (int i = 0; i < a->n_beads && i < b->n_beads; ++i) {
    cmp_v("bead.position_m", a->beads[i].position_m, b->beads[i].position_m);
    cmp_v("bead.velocity_m_s", a->beads[i].velocity_m_s, b->beads[i].velocity_m_s);
    cmp_v("bead.angular_velocity", a->beads[i].angular_velocity_rad_s,
          b->beads[i].angular_velocity_rad_s);
    cmp_d("bead.diameter_m", a->beads[i].diameter_m, b->beads[i].diameter_m);
    cmp_s("bead.material", a->beads[i].material, b->beads[i].material);
  }
  cmp_i("fill.count", a->fill.count, b->fill.count);
  cmp_d("fill.bulk_volume_m3", a->fill.bulk_volume_m3, b->fill.bulk_volume_m3);
  cmp_d("fill.packing_fraction", a->fill.packing_fraction, b->fill.packing_fraction);
  cmp_i("fill.region", a->fill.region, b->fill.region);
  cmp_d("fill.diameter_m", a->fill.diameter_m, b->fill.diameter_m);
  cmp_i("fill.n_sizes", a->fill.n_sizes, b->fill.n_sizes);
  for (int i = 0; i < a->fill.n_sizes && i < b->fill.n_sizes; ++i) {
    cmp_d("fill.sizes.diameter_m", a->fill.sizes[i].diameter_m, b->fill.sizes[i].diameter_m);
    cmp_d("fill.sizes.fraction", a->fill.sizes[i].fraction, b->fill.sizes[i].fraction);
  }
  cmp_s("fill.material", a->fill.material, b->fill.material);
  cmp_v("fill.box_min_m", a->fill.box_min_m, b->fill.box_min_m);
  cmp_v("fill.box_max_m", a->fill.box_max_m, b->fill.box_max_m);
  cmp_d("fill.speed_m_s", a->fill.speed_m_s, b->fill.speed_m_s);
  cmp_i("record_contacts", a->record_contacts, b->record_contacts);
  cmp_mill(&a->mill, &b->mill);
  cmp_slurry(&a->slurry, &b->slurry);
  printf("  compared every bm_sim_def field (%d materials, %d interactions, %d planes, "
         "%d beads, mill %s with %d pin rows and %d discs, slurry %s): %d differences\n",
         a->n_materials, a->n_interactions, a->n_planes, a->n_beads, a->mill.enabled ? "on" : "off",
         a->mill.n_pin_rows, a->mill.n_discs, a->slurry.enabled ? "on" : "off", n_diffs);
  return n_diffs;
}

static int compare_outputs(const bm_output_def *a, const bm_output_def *b) {
  n_diffs = 0;
  cmp_d("interval_s", a->interval_s, b->interval_s);
  cmp_i("trajectory", a->trajectory, b->trajectory);
  cmp_d("trajectory_interval_s", a->trajectory_interval_s, b->trajectory_interval_s);
  cmp_i("contacts", a->contacts, b->contacts);
  printf("  compared every bm_output_def field: %d differences\n", n_diffs);
  return n_diffs;
}

static void test_full_case(void) {
  printf("full case\n");
  bm_error err;
  bm_case *c = bm_case_load_string(full_case, "full.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "  load failed: %s\n", err.message);
    return;
  }
  const bm_sim_def *d = bm_case_sim_def(c);
  const bm_output_def *o = bm_case_output(c);
  check_str("source", bm_case_source(c), "-");
  CHECK_REL(d->duration_s, 0.5, 0);
  CHECK_REL(d->dt_s, 2e-6, 0);
  check_int("seed", (long long)d->seed, 42);
  check_int("threads", d->threads, 4);
  check_vec("gravity_m_s2", d->gravity_m_s2, 0, -9.81, 0);
  check_int("contact_model", d->contact_model, BM_CONTACT_LINEAR);
  CHECK_REL(d->linear_stiffness_n_m, 1e5, 0);
  CHECK_REL(d->linear_tangential_ratio, 0.5, 0);
  CHECK_REL(d->impact_speed_m_s, 3, 0);
  CHECK_REL(d->max_overlap_fraction, 0.1, 0);
  CHECK_REL(d->skin_m, 1e-4, 0);

  check_int("n_materials", d->n_materials, 2);
  check_str("materials[0].name", d->materials[0].name, "zirconia");
  CHECK_REL(d->materials[0].density_kg_m3, 6100, 0);
  CHECK_REL(d->materials[0].youngs_modulus_pa, 21e9, 0); /* default kept */
  CHECK_REL(d->materials[0].poisson_ratio, 0.30, 0);
  check_str("materials[1].name", d->materials[1].name, "steel");
  CHECK_REL(d->materials[1].density_kg_m3, 7800, 0);
  CHECK_REL(d->materials[1].youngs_modulus_pa, 2.0e11, 0);
  CHECK_REL(d->materials[1].poisson_ratio, 0.29, 0);

  /* "default" comes after steel-zirconia in the file, yet is its default. */
  CHECK_REL(d->default_interaction.restitution, 0.9, 0);
  CHECK_REL(d->default_interaction.friction, 0.3, 0);
  CHECK_REL(d->default_interaction.rolling_friction, 0.01, 0);
  check_int("n_interactions", d->n_interactions, 2);
  check_str("interactions[0].a", d->interactions[0].a, "steel");
  check_str("interactions[0].b", d->interactions[0].b, "zirconia");
  CHECK_REL(d->interactions[0].restitution, 0.7, 0);
  CHECK_REL(d->interactions[0].friction, 0.3, 0);
  CHECK_REL(d->interactions[0].rolling_friction, 0.01, 0);
  check_str("interactions[1].a", d->interactions[1].a, "steel");
  check_str("interactions[1].b", d->interactions[1].b, "steel");
  CHECK_REL(d->interactions[1].restitution, 0.9, 0);
  CHECK_REL(d->interactions[1].friction, 0.4, 0);

  check_int("n_planes", d->n_planes, 2);
  check_str("planes[0].name", d->planes[0].name, "floor");
  check_vec("planes[0].normal", d->planes[0].normal, 0, 0, 1);
  check_str("planes[0].material", d->planes[0].material, "steel");
  check_str("planes[1].name", d->planes[1].name, "lid");
  check_vec("planes[1].point_m", d->planes[1].point_m, 0, 0, 0.05);
  check_vec("planes[1].normal", d->planes[1].normal, 0, 0, -2);
  check_str("planes[1].material (given: two materials)", d->planes[1].material, "zirconia");

  check_str("fill.material", d->fill.material, "zirconia");
  CHECK_REL(d->fill.diameter_m, 1.5e-3, 1e-15); /* mm -> m */
  check_int("fill.count", d->fill.count, 100);
  check_vec("fill.box_min_m", d->fill.box_min_m, -0.01, -0.01, 0.001);
  check_vec("fill.box_max_m", d->fill.box_max_m, 0.01, 0.01, 0.04);
  CHECK_REL(d->fill.speed_m_s, 0.5, 0);

  check_int("n_beads", d->n_beads, 2);
  CHECK(d->beads != NULL);
  if (d->beads && d->n_beads == 2) {
    check_vec("beads[0].position_m", d->beads[0].position_m, 0, 0, 0.045);
    check_vec("beads[0].velocity_m_s", d->beads[0].velocity_m_s, 0, 0, -1);
    check_vec("beads[0].angular_velocity", d->beads[0].angular_velocity_rad_s, 0, 0, 0);
    CHECK_REL(d->beads[0].diameter_m, 1.5e-3, 1e-15); /* beads.diameter_mm */
    check_str("beads[0].material", d->beads[0].material, "zirconia");
    check_vec("beads[1].angular_velocity", d->beads[1].angular_velocity_rad_s, 0, 10, 0);
    CHECK_REL(d->beads[1].diameter_m, 3e-3, 1e-15);
    check_str("beads[1].material", d->beads[1].material, "steel");
  }

  CHECK_REL(o->interval_s, 0.001, 0);
  check_int("output.trajectory", o->trajectory, 1);
  CHECK_REL(o->trajectory_interval_s, 0.001, 0); /* = interval_s */
  check_int("output.contacts", o->contacts, 1);
  check_int("record_contacts", d->record_contacts, 1);
  bm_case_free(c);
}

/* The mill of bm_sim_def_default() (MODEL.md section 1), its materials
 * filled in, enabled or not as it is. */
static void check_default_mill(const bm_mill_def *m, const char *material) {
  bm_mill_def want = bm_sim_def_default().mill;
  want.enabled = m->enabled;
  snprintf(want.chamber_material, sizeof want.chamber_material, "%s", material);
  snprintf(want.agitator_material, sizeof want.agitator_material, "%s", material);
  n_diffs = 0;
  cmp_mill(m, &want);
  printf("  mill defaults (%s): %d differences\n", material, n_diffs);
  CHECK(n_diffs == 0);
  CHECK_REL(m->chamber_diameter_m, 85e-3, 0);
  CHECK_REL(m->shaft_start_m, 13e-3, 0);
  CHECK_REL(m->speed_rpm, 1200, 0);
  check_int("mill.n_pin_rows", m->n_pin_rows, 3);
  CHECK_REL(m->pin_rows[2].axial_m, 70e-3, 1e-15);
  CHECK_REL(m->pin_rows[2].angle_deg, 120, 0);
  check_int("mill.pin_rows[2].count", m->pin_rows[2].count, 3);
  check_int("mill.n_discs", m->n_discs, 0);
}

/* Differences of s from the default slurry, enabled or not. */
static int compare_slurry_defaults(const bm_slurry_def *s, int enabled) {
  bm_slurry_def want = bm_sim_def_default().slurry;
  want.enabled = enabled;
  n_diffs = 0;
  cmp_slurry(s, &want);
  printf("  slurry vs bm_sim_def_default() (enabled %d): %d differences\n", enabled, n_diffs);
  return n_diffs;
}

static void check_defaults(const bm_case *c) {
  const bm_sim_def *d = bm_case_sim_def(c);
  const bm_output_def *o = bm_case_output(c);
  CHECK_REL(d->duration_s, 0.01, 0);
  CHECK_REL(d->dt_s, 1.1e-6, 0);
  check_int("seed", (long long)d->seed, 1);
  check_int("threads", d->threads, 0);
  check_vec("gravity_m_s2", d->gravity_m_s2, 0, 0, -9.81);
  check_int("contact_model", d->contact_model, BM_CONTACT_HERTZ_MINDLIN);
  check_int("linear_stiffness_n_m == 0", d->linear_stiffness_n_m == 0, 1);
  CHECK_REL(d->linear_tangential_ratio, 2.0 / 7.0, 1e-15);
  check_int("impact_speed_m_s == 0", d->impact_speed_m_s == 0, 1);
  CHECK_REL(d->max_overlap_fraction, 0.2, 0);
  check_int("skin_m == 0 (auto)", d->skin_m == 0, 1);
  check_int("n_materials", d->n_materials, 1);
  check_str("materials[0].name", d->materials[0].name, "zirconia");
  CHECK_REL(d->materials[0].density_kg_m3, 6000, 0);
  CHECK_REL(d->materials[0].youngs_modulus_pa, 21e9, 0);
  CHECK_REL(d->materials[0].poisson_ratio, 0.30, 0);
  CHECK_REL(d->default_interaction.restitution, 0.8, 0);
  CHECK_REL(d->default_interaction.friction, 0.2, 0);
  check_int("rolling_friction == 0", d->default_interaction.rolling_friction == 0, 1);
  check_int("n_interactions", d->n_interactions, 0);
  check_int("n_planes", d->n_planes, 0);
  check_int("n_beads", d->n_beads, 0);
  check_int("fill.count", d->fill.count, 0);
  CHECK_REL(d->fill.diameter_m, 2e-3, 0);
  check_int("fill.n_sizes (one size)", d->fill.n_sizes, 0);
  check_str("fill.material", d->fill.material, "zirconia");
  check_int("fill.speed_m_s == 0", d->fill.speed_m_s == 0, 1);
  check_int("fill.bulk_volume_m3 == 0", d->fill.bulk_volume_m3 == 0, 1);
  CHECK_REL(d->fill.packing_fraction, 0.6, 0);
  check_int("fill.region (no mill: box)", d->fill.region, BM_FILL_BOX);
  check_int("mill.enabled", d->mill.enabled, 0);
  check_default_mill(&d->mill, "zirconia");
  check_int("slurry.enabled", d->slurry.enabled, 0);
  CHECK(compare_slurry_defaults(&d->slurry, 0) == 0);
  CHECK_REL(o->interval_s, 0.01 / 100, 1e-15);
  CHECK_REL(o->trajectory_interval_s, 0.01 / 100, 1e-15);
  check_int("output.trajectory", o->trajectory, 0);
  check_int("output.contacts", o->contacts, 0);
  check_int("record_contacts", d->record_contacts, 0);
}

static void test_defaults(void) {
  bm_error err;
  printf("defaults: empty text\n");
  bm_case *c = bm_case_load_string("", "empty.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (c) check_defaults(c);
  bm_case_free(c);

  printf("defaults: empty sections and a comment\n");
  c = bm_case_load_string("# nothing set\nrun:\ncontact:\nwalls:\n  planes: []\nbeads:\n",
                          "sections.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (c) check_defaults(c);
  else fprintf(stderr, "  %s\n", err.message);
  bm_case_free(c);

  printf("defaults: NULL path\n");
  c = bm_case_load(NULL, NULL, 0, &err);
  CHECK(c != NULL);
  if (c) check_defaults(c);
  bm_case_free(c);

  printf("output intervals follow run.duration_s\n");
  c = bm_case_load_string("run: {duration_s: 2}\noutput: {trajectory_interval_s: 0.5}\n", "o.yaml",
                          NULL, 0, &err);
  CHECK(c != NULL);
  if (c) {
    CHECK_REL(bm_case_output(c)->interval_s, 0.02, 1e-15);
    CHECK_REL(bm_case_output(c)->trajectory_interval_s, 0.5, 0);
  }
  bm_case_free(c);
  bm_case_free(NULL); /* a no-op */
}

/* run.min_revolutions: the least a run goes is the ramp and that many
 * revolutions when longer than run.duration_s; the longest follows it. */
static void test_min_revolutions(void) {
  printf("run.min_revolutions\n");
  bm_error err;
  const char *base = "run: {duration_s: 0.05, min_revolutions: 3}\nchamber: {enabled: true}\n"
                     "agitator: {speed_rpm: %g, ramp_s: %g}\nstatistics: {target_rel_error: %g}\n";
  const struct { double rpm, ramp, target, least, longest; } k[] = {
      {600, 0, 0, 0.3, 0.3},        /* 3 x 0.1 s */
      {600, 0.1, 0, 0.4, 0.4},      /* after the ramp */
      {2400, 0, 0, 0.075, 0.075},   /* 3 x 0.025 s */
      {6000, 0, 0, 0.05, 0.05},     /* 0.03 s < run.duration_s */
      {600, 0, 0.03, 0.3, 3.0},     /* a target: up to 10 x the least */
  };
  for (size_t i = 0; i < sizeof k / sizeof k[0]; ++i) {
    char text[512];
    snprintf(text, sizeof text, base, k[i].rpm, k[i].ramp, k[i].target);
    bm_case *c = bm_case_load_string(text, "rev.yaml", NULL, 0, &err);
    CHECK(c != NULL);
    if (!c) {
      fprintf(stderr, "  %s\n", err.message);
      continue;
    }
    const bm_sim_def *d = bm_case_sim_def(c);
    printf("  %g rpm, ramp %g s, target %g: least %g s, longest %g s\n", k[i].rpm, k[i].ramp,
           k[i].target, bm_sim_def_least_duration_s(d), bm_sim_def_max_duration_s(d));
    CHECK_REL(bm_sim_def_least_duration_s(d), k[i].least, 1e-12);
    CHECK_REL(bm_sim_def_max_duration_s(d), k[i].longest, 1e-12);
    bm_case_free(c);
  }
  /* no mill: nothing turns, run.duration_s holds */
  bm_case *c = bm_case_load_string("run: {duration_s: 0.05, min_revolutions: 3}\n", "rev.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (c) CHECK_REL(bm_sim_def_least_duration_s(bm_case_sim_def(c)), 0.05, 0);
  bm_case_free(c);
}

/* Load must fail with code and a message that starts with prefix and
 * contains want (when given). */
static void expect_error(const char *text, const char *const *sets, int n_sets,
                         bm_error_code code, const char *prefix, const char *want) {
  bm_error err;
  memset(&err, 0, sizeof err);
  bm_case *c = bm_case_load_string(text, "t.yaml", sets, n_sets, &err);
  int ok = !c && err.code == code && strncmp(err.message, prefix, strlen(prefix)) == 0 &&
           (!want || strstr(err.message, want));
  printf("  %-4s got \"%s\" [%s]\n       want \"%s...%s\" [%s]\n", ok ? "ok" : "BAD", err.message,
         c ? "loaded" : bm_error_name(err.code), prefix, want ? want : "", bm_error_name(code));
  CHECK(c == NULL);
  CHECK(err.code == code);
  CHECK(strncmp(err.message, prefix, strlen(prefix)) == 0);
  if (want) CHECK(strstr(err.message, want) != NULL);
  bm_case_free(c);
}

#define PLANE_OK "    - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}\n"

static void test_errors(void) {
  printf("errors\n");
  /* unknown keys, with suggestions */
  expect_error("runn:\n  dt_s: 1e-6\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: runn: ",
               "unknown key 'runn' (did you mean 'run'?)");
  expect_error("run:\n  duration_s: 1\n  dt: 1e-6\n", NULL, 0, BM_ERR_CASE, "t.yaml:3: run.dt: ",
               "unknown key 'dt' (did you mean 'dt_s'?)");
  expect_error("run:\n  duration_s: 1\n  qqqqqqqq: 1e-6\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: run.qqqqqqqq: ", "(known: duration_s, max_duration_s, min_revolutions, dt_s");
  expect_error("walls:\n  planes:\n" PLANE_OK
               "    - name: lid\n      point_m: [0, 0, 1]\n      normal: [0, 0, -1]\n"
               "      nromal: [0, 0, 1]\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:7: walls.planes.1.nromal: ",
               "unknown key 'nromal' (did you mean 'normal'?)");
  expect_error("materials:\n  steel: {density: 7800}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: materials.steel.density: ", "(did you mean 'density_kg_m3'?)");
  expect_error("gravity: [0, 0, -9.81]\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: gravity: ",
               "unknown key");

  /* missing value */
  expect_error("run:\n  dt_s:\n  seed: 1\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.dt_s: ",
               "missing value");
  expect_error("beads:\n  list:\n    - position_m: ~\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: beads.list.0.position_m: ", "missing value");

  /* wrong types */
  expect_error("run:\n  dt_s: [1, 2]\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.dt_s: ",
               "expected a number");
  expect_error("run:\n  gravity_m_s2: [0, 0]\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: run.gravity_m_s2: ", "expected a list of 3 numbers");
  expect_error("run:\n  gravity_m_s2: [0, 0, g]\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: run.gravity_m_s2: ", "expected a list of 3 numbers (item 2 is 'g')");
  expect_error("run:\n  gravity_m_s2: -9.81\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: run.gravity_m_s2: ", "expected a list of 3 numbers");
  expect_error("output:\n  trajectory: maybe\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: output.trajectory: ", "expected true or false");
  expect_error("contact:\n  model: hertz\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: contact.model: ",
               "expected one of: hertz-mindlin, linear");
  expect_error("run: 5\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: run: ", "expected a mapping");
  expect_error("- 1\n- 2\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: ", "expected a mapping of sections");
  expect_error("walls:\n  planes: {name: floor}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: walls.planes: ", "expected a list");

  /* numbers: junk, integers, non-finite */
  expect_error("beads:\n  diameter_mm: 1.0x\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.diameter_mm: ", "expected a number (got '1.0x')");
  expect_error("beads:\n  count: 5.5\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: beads.count: ",
               "expected an integer (got '5.5')");
  expect_error("run:\n  duration_s: .inf\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.duration_s: ",
               "expected a number");
  expect_error("run:\n  duration_s: nan\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.duration_s: ",
               "expected a number");
  expect_error("run:\n  seed: -3\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.seed: ", "must be >= 0");

  /* out of range, low and high */
  expect_error("run:\n  dt_s: 1e-6\n# a\n# b\n# c\nbeads:\n  diameter_mm: -2\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:7: beads.diameter_mm: ", "must be > 0 (got -2)");
  expect_error("run:\n  dt_s: 0.5\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.dt_s: ",
               "must be <= 0.01 (got 0.5), range (0, 0.01]");
  expect_error("run:\n  threads: 5000\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: run.threads: ",
               "must be <= 1024 (got 5000)");
  expect_error("materials:\n  steel:\n    poisson_ratio: 0.5\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: materials.steel.poisson_ratio: ", "must be < 0.5 (got 0.5)");
  expect_error("interactions:\n  default: {restitution: 0}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: interactions.default.restitution: ", "must be > 0 (got 0)");

  /* materials */
  expect_error("beads:\n  material: steal\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: beads.material: ",
               "unknown material 'steal'");
  expect_error("materials:\n  zirconia: {}\n  steel: {}\nbeads:\n  material: steal\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:5: beads.material: ",
               "unknown material 'steal' (did you mean 'steel'?)");
  expect_error("interactions:\n  zirconia-glass: {friction: 0.1}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: interactions.zirconia-glass: ", "unknown material 'glass'");
  expect_error("interactions:\n  zirconia: {friction: 0.1}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: interactions.zirconia: ", "two material names joined by '-'");
  expect_error("materials:\n  a: {}\n  b: {}\ninteractions:\n  a-b: {}\n  b-a: {}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:6: interactions.b-a: ", "same pair as 'a-b' (line 5)");
  expect_error("walls:\n  planes:\n    - {name: f, point_m: [0, 0, 0], normal: [0, 0, 1], "
               "material: glass}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:3: walls.planes.0.material: ",
               "unknown material 'glass'");
  expect_error("beads:\n  list:\n    - {position_m: [0, 0, 0], material: glass}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:3: beads.list.0.material: ", "unknown material 'glass'");
  expect_error("materials: {}\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: materials: ",
               "at least one material");
  expect_error("materials:\n  bad-name: {}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: materials.bad-name: ", "only letters, digits and '_'");
  expect_error("materials:\n  m1: {}\n  m2: {}\n  m3: {}\n  m4: {}\n  m5: {}\n  m6: {}\n"
               "  m7: {}\n  m8: {}\n  m9: {}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:10: materials: ", "too many materials (9, at most 8)");

  /* duplicate key, syntax error, more than one document */
  expect_error("run:\n  dt_s: 1e-6\n  seed: 2\n  dt_s: 2e-6\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: run.dt_s: ", "duplicate key 'dt_s' (first at line 2)");
  expect_error("run:\n  dt_s: 1e-6\n  seed: [1, 2\n", NULL, 0, BM_ERR_CASE, "t.yaml:",
               "syntax error: ");
  expect_error("run:\n  dt_s: 1e-6\n seed: 1\n", NULL, 0, BM_ERR_CASE, "t.yaml:3: syntax error: ",
               NULL);
  expect_error("run:\n  dt_s: 'unterminated\n", NULL, 0, BM_ERR_CASE, "t.yaml:", "syntax error");
  expect_error("run: {dt_s: 1e-6}\n---\nrun: {dt_s: 2e-6}\n", NULL, 0, BM_ERR_CASE, "t.yaml:3: ",
               "only one YAML document");

  /* planes and beads */
  expect_error("walls:\n  planes:\n" PLANE_OK "    - name: lid\n      point_m: [0, 0, 1]\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:4: walls.planes.1: ",
               "missing required key 'normal'");
  expect_error("walls:\n  planes:\n    - {name: f, point_m: [0, 0, 0], normal: [0, 0, 0]}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:3: walls.planes.0.normal: ", "must not be zero");
  expect_error("walls:\n  planes:\n" PLANE_OK PLANE_OK, NULL, 0, BM_ERR_CASE,
               "t.yaml:4: walls.planes.1.name: ", "duplicate plane name 'floor' (first at line 3)");
  expect_error("beads:\n  list:\n    - {position_m: [0, 0, 0]}\n    - {velocity_m_s: [0, 0, 0]}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:4: beads.list.1: ",
               "missing required key 'position_m'");
  expect_error("beads:\n  list:\n    - 5\n", NULL, 0, BM_ERR_CASE, "t.yaml:3: beads.list.0: ",
               "expected a mapping");
  {
    /* 33 planes: one more than BM_MAX_PLANES */
    static char text[8192];
    size_t k = (size_t)snprintf(text, sizeof text, "walls:\n  planes:\n");
    for (int i = 0; i <= BM_MAX_PLANES; ++i)
      k += (size_t)snprintf(text + k, sizeof text - k,
                            "    - {name: p%d, point_m: [0, 0, 0], normal: [0, 0, 1]}\n", i);
    expect_error(text, NULL, 0, BM_ERR_CASE, "t.yaml:35: walls.planes: ",
                 "too many planes (33, at most 32)");
  }

  /* cross-field: the fill box */
  expect_error("beads:\n  count: 10\n  box_min_m: [0, 0, 0]\n  box_max_m: [1, 1, 0]\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: beads.box_max_m: ", "(z: 0 >= 0)");
  expect_error("beads:\n  count: 10\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: beads.count: ",
               "beads.box_min_m must be < beads.box_max_m");

  /* --set */
  {
    const char *s1[] = {"run.dt_s"};
    expect_error("", s1, 1, BM_ERR_ARGUMENT, "--set run.dt_s: ", "expected KEY=VALUE");
    const char *s2[] = {"run..dt_s=1"};
    expect_error("", s2, 1, BM_ERR_ARGUMENT, "--set run..dt_s=1: ", "empty key");
    const char *s3[] = {"=1"};
    expect_error("", s3, 1, BM_ERR_ARGUMENT, "--set =1: ", "empty key");
    const char *s4[] = {"walls.planes.7.normal=[0,0,1]"};
    expect_error("walls:\n  planes:\n" PLANE_OK "    - {name: b, point_m: [0, 0, 1], "
                 "normal: [0, 0, -1]}\n",
                 s4, 1, BM_ERR_CASE, "--set walls.planes.7.normal: ",
                 "index 7 out of range (2 planes)");
    const char *s5[] = {"walls.planes.x.normal=[0,0,1]"};
    expect_error("walls:\n  planes:\n" PLANE_OK, s5, 1, BM_ERR_CASE,
                 "--set walls.planes.x.normal: ", "expected an item index");
    const char *s6[] = {"run.gravity_m_s2=[0,0"};
    expect_error("", s6, 1, BM_ERR_CASE, "--set run.gravity_m_s2: ", "syntax error in value");
    const char *s7[] = {"run.dtt=1e-6"};
    expect_error("run:\n  dt_s: 1e-6\n", s7, 1, BM_ERR_CASE, "--set run.dtt: ",
                 "unknown key 'dtt' (did you mean 'dt_s'?)");
    const char *s8[] = {"run.dt_s=-1"};
    expect_error("run:\n  dt_s: 1e-6\n", s8, 1, BM_ERR_CASE, "--set run.dt_s: ",
                 "must be > 0 (got -1)");
    const char *s9[] = {"run.dt_s.x=1"};
    expect_error("run:\n  dt_s: 1e-6\n", s9, 1, BM_ERR_CASE, "--set run.dt_s.x: ",
                 "'run.dt_s' holds a value");
    const char *s10[] = {"beads.list.0.velocity_m_s=[1,0,0]"};
    expect_error("", s10, 1, BM_ERR_CASE, "--set beads.list.0: ",
                 "missing required key 'position_m'");
    const char *s11[] = {"contact.model=hertz"};
    expect_error("", s11, 1, BM_ERR_CASE, "--set contact.model: ", "expected one of");
    const char *s12[] = {"run.dt_s="};
    expect_error("", s12, 1, BM_ERR_CASE, "--set run.dt_s: ", "missing value");
    const char *s13[] = {"foo.bar=1"};
    expect_error("", s13, 1, BM_ERR_CASE, "--set foo: ", "unknown key 'foo'");
  }
}

static void test_null_material(void) {
  /* A material left empty takes every default (a mapping may be empty). */
  printf("empty material entry\n");
  bm_error err;
  bm_case *c = bm_case_load_string("materials:\n  zirconia:\n  glass: {density_kg_m3: 2500}\n",
                                   "m.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (c) {
    const bm_sim_def *d = bm_case_sim_def(c);
    check_int("n_materials", d->n_materials, 2);
    CHECK_REL(d->materials[0].density_kg_m3, 6000, 0);
    CHECK_REL(d->materials[1].density_kg_m3, 2500, 0);
    CHECK_REL(d->materials[1].youngs_modulus_pa, 21e9, 0);
  } else {
    fprintf(stderr, "  %s\n", err.message);
  }
  bm_case_free(c);
}

static void test_overrides(void) {
  printf("overrides change values\n");
  bm_error err;
  const char *sets[] = {
      "run.dt_s=1e-6",
      "contact.model=linear",
      "run.gravity_m_s2=[0,0,0]",
      "output.contacts=false",
      "walls.planes.0.normal=[0, 0, 3]",
      "beads.list.1.velocity_m_s=[1,0,0]",
      "beads.list.2={position_m: [0, 0, 0.01]}",
      "walls.planes.2={name: side, point_m: [0.01, 0, 0], normal: [-1, 0, 0], material: steel}",
      "run.seed=7",
      "run.seed=8", /* the later one wins */
      " beads.diameter_mm = 2.5",
  };
  int n = (int)(sizeof sets / sizeof sets[0]);
  bm_case *c = bm_case_load_string(full_case, "full.yaml", sets, n, &err);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "  %s\n", err.message);
    return;
  }
  const bm_sim_def *d = bm_case_sim_def(c);
  CHECK_REL(d->dt_s, 1e-6, 0);
  check_int("contact_model", d->contact_model, BM_CONTACT_LINEAR);
  check_vec("gravity_m_s2", d->gravity_m_s2, 0, 0, 0);
  check_int("record_contacts", d->record_contacts, 0);
  check_int("seed", (long long)d->seed, 8);
  check_int("n_planes", d->n_planes, 3);
  check_vec("planes[0].normal", d->planes[0].normal, 0, 0, 3);
  check_str("planes[0].name kept", d->planes[0].name, "floor");
  check_str("planes[2].name (appended)", d->planes[2].name, "side");
  check_vec("planes[2].normal", d->planes[2].normal, -1, 0, 0);
  check_int("n_beads", d->n_beads, 3);
  if (d->n_beads == 3) {
    check_vec("beads[1].velocity_m_s", d->beads[1].velocity_m_s, 1, 0, 0);
    check_vec("beads[1].position_m kept", d->beads[1].position_m, 0.001, 0, 0.02);
    check_vec("beads[2].position_m (appended)", d->beads[2].position_m, 0, 0, 0.01);
    CHECK_REL(d->beads[2].diameter_m, 2.5e-3, 1e-15); /* the overridden beads.diameter_mm */
    CHECK_REL(d->beads[1].diameter_m, 3e-3, 1e-15);
  }
  bm_case_free(c);

  printf("overrides create missing sections\n");
  const char *make[] = {"materials.steel.density_kg_m3=7900", "beads.count=3",
                        "beads.box_max_m=[1, 1, 1]", "output.trajectory=true",
                        "beads.list.0.position_m=[0,0,0.5]"};
  c = bm_case_load(NULL, make, 5, &err);
  CHECK(c != NULL);
  if (c) {
    d = bm_case_sim_def(c);
    check_str("source", bm_case_source(c), "(defaults)");
    check_int("n_materials (replaces the default list)", d->n_materials, 1);
    check_str("materials[0].name", d->materials[0].name, "steel");
    CHECK_REL(d->materials[0].density_kg_m3, 7900, 0);
    CHECK_REL(d->materials[0].poisson_ratio, 0.30, 0);
    check_str("fill.material (first material)", d->fill.material, "steel");
    check_int("fill.count", d->fill.count, 3);
    check_int("output.trajectory", bm_case_output(c)->trajectory, 1);
    check_int("n_beads", d->n_beads, 1);
    if (d->n_beads == 1) check_str("beads[0].material", d->beads[0].material, "steel");
  } else {
    fprintf(stderr, "  %s\n", err.message);
  }
  bm_case_free(c);

  printf("an override replaces a bad value before validation\n");
  const char *fix[] = {"run.dt_s=1e-6"};
  c = bm_case_load_string("run:\n  dt_s: -1\n", "bad.yaml", fix, 1, &err);
  CHECK(c != NULL);
  if (c) CHECK_REL(bm_case_sim_def(c)->dt_s, 1e-6, 0);
  bm_case_free(c);

  printf("an override of an element of a list\n");
  const char *elem[] = {"run.gravity_m_s2.0=1.5"};
  c = bm_case_load_string("run:\n  gravity_m_s2: [0, 0, -9.81]\n", "g.yaml", elem, 1, &err);
  CHECK(c != NULL);
  if (c) check_vec("gravity_m_s2", bm_case_sim_def(c)->gravity_m_s2, 1.5, 0, -9.81);
  bm_case_free(c);
}

static int file_exists(const char *path) {
  FILE *fp = fopen(path, "r");
  if (fp) fclose(fp);
  return fp != NULL;
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  char *buf = calloc(1, 1 << 20);
  if (buf) fread(buf, 1, (1 << 20) - 1, fp);
  fclose(fp);
  return buf;
}

static void round_trip(const char *text, const char *const *sets, int n_sets, const char *path) {
  bm_error err;
  bm_case *a = bm_case_load_string(text, "rt.yaml", sets, n_sets, &err);
  CHECK(a != NULL);
  if (!a) {
    fprintf(stderr, "  %s\n", err.message);
    return;
  }
  int rc = bm_case_write_effective(a, path, &err);
  check_int("bm_case_write_effective", rc, 0);
  if (rc) fprintf(stderr, "  %s\n", err.message);
  char tmp[512];
  bm_whole_tmp_path(path, tmp, sizeof tmp);
  check_int("temporary file left behind", file_exists(tmp), 0);
  bm_case *b = bm_case_load(path, NULL, 0, &err);
  CHECK(b != NULL);
  if (b) {
    check_str("source of the reload", bm_case_source(b), path);
    CHECK(compare_defs(bm_case_sim_def(a), bm_case_sim_def(b)) == 0);
    CHECK(compare_outputs(bm_case_output(a), bm_case_output(b)) == 0);
  } else {
    fprintf(stderr, "  reload failed: %s\n", err.message);
  }
  bm_case_free(a);
  bm_case_free(b);
}

static void test_effective(void) {
  const char *path = "test_case_effective.yaml";
  printf("effective configuration: full case with overrides\n");
  const char *sets[] = {"run.seed=7", "beads.list.2={position_m: [0.1, 0.2, 0.3]}"};
  round_trip(full_case, sets, 2, path);
  char *text = slurp(path);
  CHECK(text != NULL);
  if (text) {
    printf("----- %s (head)\n%.1200s\n-----\n", path, text);
    CHECK(strncmp(text, "# beadmill effective configuration\n# version: ", 46) == 0);
    CHECK(strstr(text, "  git: ") != NULL);
    CHECK(strstr(text, "# source: -\n") != NULL);
    CHECK(strstr(text, "# --set run.seed=7\n") != NULL);
    CHECK(strstr(text, "  dt_s: 2e-06") != NULL);
    CHECK(strstr(text, "# s; time step (seed Table 1: 1.1e-6); auto") != NULL);
    CHECK(strstr(text, "  diameter_mm: 1.5") != NULL);
    CHECK(strstr(text, "  steel-zirconia:\n") != NULL);
  }
  free(text);

  printf("effective configuration: defaults\n");
  round_trip("", NULL, 0, path);
  text = slurp(path);
  if (text) {
    CHECK(strstr(text, "  dt_s: 1.1e-06   ") != NULL);
    CHECK(strstr(text, "# overrides: none\n") != NULL);
    CHECK(strstr(text, "  planes: []") != NULL);
  }
  free(text);

  printf("effective configuration: awkward numbers and names\n");
  {
    /* 17-digit values, diameters whose mm -> m division does not invert
     * exactly by multiplication, a plane name that needs quoting. */
    static char big[1 << 16];
    size_t k = (size_t)snprintf(
        big, sizeof big,
        "run: {dt_s: 3.0000000000000001e-7, duration_s: 0.30000000000000004}\n"
        "materials:\n  null: {poisson_ratio: -0.99999999999999989}\n  true: {}\n"
        "beads:\n  material: 'true'\n  diameter_mm: 0.30000000000000004\n  list:\n");
    unsigned long long st = 12345;
    for (int i = 0; i < 300; ++i) {
      st = st * 6364136223846793005ULL + 1442695040888963407ULL;
      double mm = 0.01 + 20.0 * (double)(st >> 11) / 9007199254740992.0;
      k += (size_t)snprintf(big + k, sizeof big - k,
                            "    - {position_m: [%.17g, 0, 1e-300], diameter_mm: %.17g}\n",
                            mm / 7, mm);
    }
    /* the normal's length, not only its components, must be > 0 (bm_sim_def_check) */
    snprintf(big + k, sizeof big - k,
             "walls:\n  planes:\n    - {name: 'a \"quoted\" \\\\ name: #1', point_m: [0, 0, 0],"
             " normal: [1e-150, 0, 0], material: 'null'}\n");
    round_trip(big, NULL, 0, path);
  }

  printf("effective configuration: a mixture of two bead sizes\n");
  round_trip("beads:\n  diameter_mm: 1\n  sizes:\n"
             "    - {diameter_mm: 0.30000000000000004, fraction: 0.25}\n"
             "    - {diameter_mm: 1.7}\n",
             NULL, 0, path);
  text = slurp(path);
  CHECK(text != NULL);
  if (text) {
    CHECK(strstr(text, "  sizes:   # ") != NULL);
    CHECK(strstr(text, "    - diameter_mm: 0.30000000000000004 ") != NULL);
    CHECK(strstr(text, "      fraction: 0.25 ") != NULL);
    CHECK(strstr(text, "    - diameter_mm: 1.7 ") != NULL);
  }
  free(text);

  printf("effective configuration: no mixture\n");
  round_trip("beads: {sizes: []}\n", NULL, 0, path);
  text = slurp(path);
  if (text) CHECK(strstr(text, "  sizes: []   # ") != NULL);
  free(text);
  remove(path);

  printf("effective configuration: write errors\n");
  bm_error err;
  bm_case *c = bm_case_load_string("", "e.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (c) {
    int rc = bm_case_write_effective(c, "no_such_dir_for_test_case/config.yaml", &err);
    printf("  got %d [%s] \"%s\"\n", rc, bm_error_name(err.code), err.message);
    CHECK(rc != 0);
    CHECK(err.code == BM_ERR_IO);
    CHECK(strstr(err.message, "no_such_dir_for_test_case/config.yaml") != NULL);
  }
  bm_case_free(c);
}

static void test_files(void) {
  printf("files\n");
  bm_error err;
  bm_case *c = bm_case_load("no_such_case_file.yaml", NULL, 0, &err);
  printf("  got [%s] \"%s\"\n", bm_error_name(err.code), err.message);
  CHECK(c == NULL);
  CHECK(err.code == BM_ERR_IO);
  CHECK(strstr(err.message, "no_such_case_file.yaml") != NULL);

  const char *path = "test_case_bad.yaml";
  FILE *fp = fopen(path, "w");
  CHECK(fp != NULL);
  if (!fp) return;
  fputs("run:\n  dt_s: 1e-6\n\nbeads:\n  diameter_mm: 0\n", fp);
  fclose(fp);
  c = bm_case_load(path, NULL, 0, &err);
  printf("  got [%s] \"%s\"\n", bm_error_name(err.code), err.message);
  CHECK(c == NULL);
  CHECK(strncmp(err.message, "test_case_bad.yaml:5: beads.diameter_mm: must be > 0 (got 0)",
                60) == 0);
  bm_case_free(c);
  remove(path);
}

static void test_help(void) {
  printf("help\n");
  FILE *fp = tmpfile();
  CHECK(fp != NULL);
  if (!fp) return;
  bm_case_print_help(fp);
  long n = ftell(fp);
  rewind(fp);
  char *text = calloc(1, (size_t)n + 1);
  if (!text) {
    fclose(fp);
    return;
  }
  size_t got = fread(text, 1, (size_t)n, fp);
  text[got] = '\0';
  fclose(fp);
  printf("  help is %ld bytes\n", n);
  static const char *const want[] = {
      "  run.dt_s  (number or auto, s)  default 1.1e-06  range (0, 0.01]\n      time step (seed Table 1: 1.1e-6); auto",
      "  run.threads  (integer)  default 0  range 0..1024\n",
      "  contact.model  (hertz-mindlin|linear)  default hertz-mindlin\n",
      "  materials.NAME.density_kg_m3  (number, kg/m3)  default 6000  range > 0\n",
      "  materials.NAME.poisson_ratio  (number)  default 0.3  range (-1, 0.5)\n",
      "  interactions.default|A-B.restitution  (number)  default 0.8  range (0, 1]\n",
      "  walls.planes.N.normal  (3 numbers)  required\n",
      "  beads.list.N.diameter_mm  (number, mm)  default beads.diameter_mm  range (0, 1000]\n",
      "  beads.diameter_mm  (number, mm)  default 2  range (0, 1000]\n",
      "  beads.sizes  (list)  default [] (one size, beads.diameter_mm)\n",
      "  beads.sizes.N.diameter_mm  (number, mm)  required  range (0, 1000]\n",
      "  beads.sizes.N.fraction  (number)  default 1  range > 0\n",
      "  output.interval_s  (number, s)  default 0 (= run.duration_s / 100)  range >= 0\n",
      "--set run.dt_s=2e-6",
      "--set agitator.speed_rpm=1800",
      "\noutput:\n",
      ("\nchamber:\n  chamber.enabled  (true/false)  default true when the case has a chamber or "
       "an agitator section, else false\n"),
      "  chamber.diameter_mm  (number, mm)  default 85  range > 0\n",
      "  chamber.length_mm  (number, mm)  default 80  range > 0\n",
      "  chamber.origin_m  (3 numbers, m)  default [0, 0, 0]\n",
      "  chamber.axis  (3 numbers)  default [1, 0, 0]\n",
      "  chamber.material  (material name)  default the only material (required when several are listed)\n",
      "\nagitator:\n  agitator.speed_rpm  (number, rpm)  default 1200  range [0, 1e+05]\n",
      "  agitator.ramp_s  (number, s)  default 0  range >= 0\n",
      "  agitator.material  (material name)  default the only material (required when several are listed)\n",
      "  agitator.shaft_diameter_mm  (number, mm)  default 50  range > 0\n",
      "  agitator.shaft_start_mm  (number, mm)  default 13  range >= 0\n",
      "  agitator.shaft_end_mm  (number, mm)  default 80\n",
      "  agitator.pin_diameter_mm  (number, mm)  default 6  range >= 0\n",
      "  agitator.pin_reach_mm  (number, mm)  default 37\n",
      "  agitator.pin_rows  (list)  default 3 rows at 30, 50, 70 mm, 3 pins each, at 0, 60, 120 deg",
      "  agitator.pin_rows.N.axial_mm  (number, mm)  required  range >= 0\n",
      "  agitator.pin_rows.N.count  (integer)  default 3  range 1..1000\n",
      "  agitator.pin_rows.N.angle_deg  (number, deg)  default 0  range [-360, 360]\n",
      ("\nslurry:\n  slurry.enabled  (true/false)  default true when the case has a slurry "
       "section, else false\n"),
      "  slurry.density_kg_m3  (number, kg/m3)  default 1029  range > 0\n",
      "  slurry.viscosity_pa_s  (number, Pa s)  default 0.0011  range > 0\n",
      "  slurry.field  (couette|still|solid-body)  default couette\n",
      "  slurry.lid_layer_mm  (number, mm)  default 5  range >= 0\n",
      "  slurry.flow_rate_l_min  (number, l/min)  default 0  range >= 0\n",
      "  slurry.drag_law  (seed|schiller-naumann)  default seed\n",
      "  slurry.buoyancy  (true/false)  default true\n",
      "  slurry.pressure_gradient  (true/false)  default false\n",
      "  agitator.discs  (list)  default [] (none)\n",
      "  agitator.discs.N.axial_mm  (number, mm)  required  range >= 0\n",
      "  agitator.discs.N.diameter_mm  (number, mm)  required  range > 0\n",
      "  agitator.discs.N.thickness_mm  (number, mm)  required  range > 0\n",
      "  beads.bulk_volume_cm3  (number, cm3)  default 0  range >= 0\n",
      "  beads.packing_fraction  (number)  default 0.6  range (0, 0.74]\n",
      "  beads.region  (box|mill)  default mill when the mill is enabled, else box\n",
  };
  for (size_t i = 0; i < sizeof want / sizeof want[0]; ++i) {
    int ok = strstr(text, want[i]) != NULL;
    printf("  %-4s help contains \"%.60s\"\n", ok ? "ok" : "BAD", want[i]);
    CHECK(ok);
  }

  /* The example at the top must itself be a valid case. */
  char *ex = strstr(text, "Example (case.yaml):\n\n");
  CHECK(ex != NULL);
  if (ex) {
    ex += strlen("Example (case.yaml):\n\n");
    char *end = strstr(ex, "\n\n");
    char *yaml = calloc(1, (size_t)(end ? end - ex : 0) + 2);
    size_t k = 0;
    for (char *line = ex; line && line < end;) {
      char *nl = strchr(line, '\n');
      if (strncmp(line, "  ", 2) == 0) line += 2;
      size_t len = (size_t)(nl - line) + 1;
      memcpy(yaml + k, line, len);
      k += len;
      line = nl + 1;
    }
    bm_error err;
    bm_case *c = bm_case_load_string(yaml, "help-example", NULL, 0, &err);
    printf("  help example loads: %s\n", c ? "yes" : err.message);
    CHECK(c != NULL);
    if (c) {
      check_int("example n_materials", bm_case_sim_def(c)->n_materials, 2);
      check_int("example n_planes", bm_case_sim_def(c)->n_planes, 1);
      check_int("example n_beads", bm_case_sim_def(c)->n_beads, 1);
    }
    bm_case_free(c);
    free(yaml);
  }
  free(text);
}

/* ---------------------------------------------------------------- the mill */

/* Every mill key, and the fill by bulk volume. Line numbers matter. */
static const char mill_case[] =
    "materials:\n"                                                  /* 1 */
    "  zirconia: {}\n"                                              /* 2 */
    "  steel: {density_kg_m3: 7900}\n"                              /* 3 */
    "chamber:\n"                                                    /* 4 */
    "  diameter_mm: 90\n"                                           /* 5 */
    "  length_mm: 100\n"                                            /* 6 */
    "  origin_m: [0.1, 0.2, 0.3]\n"                                 /* 7 */
    "  axis: [0, 2, 0]\n"                                           /* 8 */
    "  material: steel\n"                                           /* 9 */
    "agitator:\n"                                                   /* 10 */
    "  speed_rpm: 1800\n"                                           /* 11 */
    "  ramp_s: 0.01\n"                                              /* 12 */
    "  material: zirconia\n"                                        /* 13 */
    "  shaft_diameter_mm: 40\n"                                     /* 14 */
    "  shaft_start_mm: 10\n"                                        /* 15 */
    "  shaft_end_mm: 95\n"                                          /* 16 */
    "  pin_diameter_mm: 5\n"                                        /* 17 */
    "  pin_reach_mm: 35\n"                                          /* 18 */
    "  pin_rows:\n"                                                 /* 19 */
    "    - {axial_mm: 20}\n"                                        /* 20 */
    "    - axial_mm: 40\n"                                          /* 21 */
    "      count: 4\n"                                              /* 22 */
    "      angle_deg: 45\n"                                         /* 23 */
    "  discs:\n"                                                    /* 24 */
    "    - {axial_mm: 60, diameter_mm: 70, thickness_mm: 5}\n"      /* 25 */
    "    - {axial_mm: 90, diameter_mm: 80, thickness_mm: 2.5}\n"    /* 26 */
    "beads:\n"                                                      /* 27 */
    "  diameter_mm: 1.5\n"                                          /* 28 */
    "  bulk_volume_cm3: 150\n"                                      /* 29 */
    "  packing_fraction: 0.55\n"                                    /* 30 */
    "  region: mill\n";                                             /* 31 */

static void test_mill_keys(void) {
  printf("mill: every key\n");
  bm_error err;
  bm_case *c = bm_case_load_string(mill_case, "mill.yaml", NULL, 0, &err);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "  load failed: %s\n", err.message);
    return;
  }
  const bm_sim_def *d = bm_case_sim_def(c);
  const bm_mill_def *m = &d->mill;
  check_int("mill.enabled (sections present)", m->enabled, 1);
  CHECK_REL(m->chamber_diameter_m, 90e-3, 0); /* mm -> m, exactly the nearest double */
  CHECK_REL(m->chamber_length_m, 100e-3, 0);
  check_vec("mill.origin_m", m->origin_m, 0.1, 0.2, 0.3);
  check_vec("mill.axis (as given)", m->axis, 0, 2, 0);
  check_str("mill.chamber_material", m->chamber_material, "steel");
  CHECK_REL(m->speed_rpm, 1800, 0); /* rpm stays rpm */
  CHECK_REL(m->ramp_s, 0.01, 0);
  check_str("mill.agitator_material", m->agitator_material, "zirconia");
  CHECK_REL(m->shaft_diameter_m, 40e-3, 0);
  CHECK_REL(m->shaft_start_m, 10e-3, 0);
  CHECK_REL(m->shaft_end_m, 95e-3, 0);
  CHECK_REL(m->pin_diameter_m, 5e-3, 0);
  CHECK_REL(m->pin_reach_m, 35e-3, 0);
  check_int("mill.n_pin_rows", m->n_pin_rows, 2);
  CHECK_REL(m->pin_rows[0].axial_m, 20e-3, 0);
  check_int("pin_rows[0].count (default)", m->pin_rows[0].count, 3);
  check_int("pin_rows[0].angle_deg == 0 (default)", m->pin_rows[0].angle_deg == 0, 1);
  CHECK_REL(m->pin_rows[1].axial_m, 40e-3, 0);
  check_int("pin_rows[1].count", m->pin_rows[1].count, 4);
  CHECK_REL(m->pin_rows[1].angle_deg, 45, 0); /* deg stays deg */
  check_int("mill.n_discs", m->n_discs, 2);
  CHECK_REL(m->discs[0].axial_m, 60e-3, 0);
  CHECK_REL(m->discs[0].diameter_m, 70e-3, 0);
  CHECK_REL(m->discs[0].thickness_m, 5e-3, 0);
  CHECK_REL(m->discs[1].axial_m, 90e-3, 0);
  CHECK_REL(m->discs[1].diameter_m, 80e-3, 0);
  CHECK_REL(m->discs[1].thickness_m, 2.5e-3, 0);
  CHECK_REL(d->fill.diameter_m, 1.5e-3, 0);
  check_int("fill.count", d->fill.count, 0);
  CHECK_REL(d->fill.bulk_volume_m3, 150e-6, 0); /* cm3 -> m3 */
  CHECK_REL(d->fill.packing_fraction, 0.55, 0);
  check_int("fill.region", d->fill.region, BM_FILL_MILL);
  bm_case_free(c);
}

/* Load text (with overrides) and return the case, or NULL after a failed check. */
static bm_case *load_ok(const char *what, const char *text, const char *const *sets, int n) {
  bm_error err;
  printf("%s\n", what);
  bm_case *c = bm_case_load_string(text, "t.yaml", sets, n, &err);
  CHECK(c != NULL);
  if (!c) fprintf(stderr, "  %s: load failed: %s\n", what, err.message);
  return c;
}

static void test_mill_defaults(void) {
  bm_case *c = load_ok("mill: an empty chamber section turns it on", "chamber:\n", NULL, 0);
  if (c) {
    const bm_sim_def *d = bm_case_sim_def(c);
    check_int("mill.enabled", d->mill.enabled, 1);
    check_default_mill(&d->mill, "zirconia");
    check_int("fill.region (mill by default)", d->fill.region, BM_FILL_MILL);
  }
  bm_case_free(c);

  c = load_ok("mill: an agitator section alone turns it on; the walls' material defaults to the only one",
              "materials:\n  steel: {}\nagitator: {speed_rpm: 600}\n", NULL, 0);
  if (c) {
    const bm_mill_def *m = &bm_case_sim_def(c)->mill;
    check_int("mill.enabled", m->enabled, 1);
    check_str("mill.chamber_material", m->chamber_material, "steel");
    check_str("mill.agitator_material", m->agitator_material, "steel");
    CHECK_REL(m->speed_rpm, 600, 0);
  }
  bm_case_free(c);

  c = load_ok("mill: chamber.enabled false wins over the sections, and skips the geometry checks",
              "chamber: {enabled: false, diameter_mm: 40}\nagitator: {shaft_start_mm: 79}\n",
              NULL, 0);
  if (c) {
    const bm_sim_def *d = bm_case_sim_def(c);
    check_int("mill.enabled", d->mill.enabled, 0);
    CHECK_REL(d->mill.chamber_diameter_m, 40e-3, 0);
    check_int("fill.region", d->fill.region, BM_FILL_BOX);
  }
  bm_case_free(c);

  c = load_ok("mill: chamber.enabled true alone gives the default mill",
              "run: {dt_s: 1e-6}\n", (const char *const[]){"chamber.enabled=true"}, 1);
  if (c) {
    check_int("mill.enabled", bm_case_sim_def(c)->mill.enabled, 1);
    check_default_mill(&bm_case_sim_def(c)->mill, "zirconia");
  }
  bm_case_free(c);

  c = load_ok("mill: an override that makes the agitator section turns the mill on", "",
              (const char *const[]){"agitator.speed_rpm=2400"}, 1);
  if (c) {
    check_int("mill.enabled", bm_case_sim_def(c)->mill.enabled, 1);
    CHECK_REL(bm_case_sim_def(c)->mill.speed_rpm, 2400, 0);
  }
  bm_case_free(c);

  c = load_ok("mill: pin_rows: [] means no pins (and no pin checks)",
              "agitator:\n  pin_rows: []\n  pin_reach_mm: 1\n", NULL, 0);
  if (c) check_int("mill.n_pin_rows", bm_case_sim_def(c)->mill.n_pin_rows, 0);
  bm_case_free(c);

  c = load_ok("mill: pin_rows left empty means no pins", "agitator:\n  pin_rows:\n", NULL, 0);
  if (c) check_int("mill.n_pin_rows", bm_case_sim_def(c)->mill.n_pin_rows, 0);
  bm_case_free(c);

  c = load_ok("mill: beads.region box with the mill; bulk volume fills the box",
              "chamber:\nbeads:\n  region: box\n  bulk_volume_cm3: 1\n"
              "  box_max_m: [0.01, 0.01, 0.01]\n",
              NULL, 0);
  if (c) {
    check_int("fill.region", bm_case_sim_def(c)->fill.region, BM_FILL_BOX);
    CHECK_REL(bm_case_sim_def(c)->fill.bulk_volume_m3, 1e-6, 0);
  }
  bm_case_free(c);

  const char *sets[] = {"agitator.pin_rows.2={axial_mm: 41}", "agitator.pin_rows.0.count=5",
                        "agitator.discs.2={axial_mm: 30, diameter_mm: 60, thickness_mm: 1}",
                        "chamber.axis=[0, 0, 1]", "beads.packing_fraction=0.74"};
  c = load_ok("mill: overrides of pin rows and discs", mill_case, sets, 5);
  if (c) {
    const bm_mill_def *m = &bm_case_sim_def(c)->mill;
    check_int("mill.n_pin_rows (appended)", m->n_pin_rows, 3);
    CHECK_REL(m->pin_rows[2].axial_m, 41e-3, 0);
    check_int("pin_rows[2].count (default)", m->pin_rows[2].count, 3);
    check_int("pin_rows[0].count", m->pin_rows[0].count, 5);
    CHECK_REL(m->pin_rows[0].axial_m, 20e-3, 0);
    check_int("mill.n_discs", m->n_discs, 3);
    CHECK_REL(m->discs[2].diameter_m, 60e-3, 0);
    check_vec("mill.axis", m->axis, 0, 0, 1);
    CHECK_REL(bm_case_sim_def(c)->fill.packing_fraction, 0.74, 0);
  }
  bm_case_free(c);
}

static void test_mill_errors(void) {
  printf("mill: errors\n");
  /* single keys */
  expect_error("chamber:\n  diameter_mm: 0\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.diameter_mm: ", "must be > 0 (got 0)");
  expect_error("chamber:\n  length_mm: -80\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.length_mm: ", "must be > 0");
  expect_error("chamber:\n  axis: [0, 0, 0]\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: chamber.axis: ",
               "must not be zero");
  expect_error("chamber:\n  origin_m: [0, 0]\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.origin_m: ", "expected a list of 3 numbers");
  expect_error("chamber:\n  enabled: perhaps\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.enabled: ", "expected true or false");
  expect_error("chamber:\n  material: steel\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.material: ", "unknown material 'steel'");
  expect_error("materials:\n  zirconia: {}\n  steel: {}\nagitator:\n  material: steal\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:5: agitator.material: ",
               "unknown material 'steal' (did you mean 'steel'?)");
  expect_error("agitator:\n  speed_rpm: 100001\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.speed_rpm: ", "must be <= 1e+05 (got 100001)");
  expect_error("agitator:\n  speed_rpm: -1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.speed_rpm: ", "must be >= 0 (got -1)");
  expect_error("agitator:\n  ramp_s: -0.1\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: agitator.ramp_s: ",
               "must be >= 0");
  expect_error("agitator:\n  shaft_start_mm: -1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_start_mm: ", "must be >= 0 (got -1)");
  expect_error("agitator:\n  pin_diameter_mm: -6\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.pin_diameter_mm: ", "must be >= 0");
  expect_error("agitator:\n  spead_rpm: 1200\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.spead_rpm: ", "(did you mean 'speed_rpm'?)");
  expect_error("agitator:\n  pin_rows:\n    - {count: 3}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: agitator.pin_rows.0: ", "missing required key 'axial_mm'");
  expect_error("agitator:\n  pin_rows:\n    - {axial_mm: 30, count: 0}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: agitator.pin_rows.0.count: ", "must be >= 1 (got 0)");
  expect_error("agitator:\n  pin_rows:\n    - {axial_mm: 30, angel_deg: 10}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:3: agitator.pin_rows.0.angel_deg: ",
               "(did you mean 'angle_deg'?)");
  expect_error("agitator:\n  pin_rows: {axial_mm: 30}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.pin_rows: ", "expected a list of pin rows");
  expect_error("agitator:\n  discs:\n    - {axial_mm: 30, diameter_mm: 60}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:3: agitator.discs.0: ", "missing required key 'thickness_mm'");
  expect_error("agitator:\n  discs:\n    - {axial_mm: 30, diameter_mm: 60, thickness_mm: 0}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:3: agitator.discs.0.thickness_mm: ", "must be > 0");
  {
    static char text[4096];
    size_t k = (size_t)snprintf(text, sizeof text, "agitator:\n  pin_rows:\n");
    for (int i = 0; i <= BM_MAX_PIN_ROWS; ++i)
      k += (size_t)snprintf(text + k, sizeof text - k, "    - {axial_mm: %d}\n", 14 + i);
    expect_error(text, NULL, 0, BM_ERR_CASE, "t.yaml:19: agitator.pin_rows: ",
                 "too many pin rows (17, at most 16)");
    k = (size_t)snprintf(text, sizeof text, "agitator:\n  discs:\n");
    for (int i = 0; i <= BM_MAX_DISCS; ++i)
      k += (size_t)snprintf(text + k, sizeof text - k,
                            "    - {axial_mm: %d, diameter_mm: 60, thickness_mm: 1}\n", 14 + i);
    expect_error(text, NULL, 0, BM_ERR_CASE, "t.yaml:19: agitator.discs: ",
                 "too many discs (17, at most 16)");
  }
  expect_error("beads:\n  bulk_volume_cm3: -1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.bulk_volume_cm3: ", "must be >= 0 (got -1)");
  expect_error("beads:\n  packing_fraction: 0.75\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.packing_fraction: ", "must be <= 0.74 (got 0.75), range (0, 0.74]");
  expect_error("beads:\n  packing_fraction: 0\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.packing_fraction: ", "must be > 0");
  expect_error("beads:\n  region: cube\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: beads.region: ",
               "expected one of: box, mill (got 'cube')");

  /* across keys: each names the key the case gives, and its line */
  expect_error("chamber:\n  diameter_mm: 85\nagitator:\n  shaft_diameter_mm: 85\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: agitator.shaft_diameter_mm: ",
               "85 mm must be below chamber.diameter_mm (85 mm) (chamber.diameter_mm at line 2)");
  expect_error("chamber:\n  diameter_mm: 45\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.diameter_mm: ",
               "agitator.shaft_diameter_mm: 50 mm must be below chamber.diameter_mm (45 mm)");
  expect_error("agitator:\n  pin_reach_mm: 25\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.pin_reach_mm: ",
               "25 mm must be above agitator.shaft_diameter_mm / 2 (25 mm) when there are pins");
  expect_error("agitator:\n  pin_reach_mm: 42.5\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.pin_reach_mm: ",
               "42.5 mm: the rims of the pin tips (42.6058 mm from the axis, with "
               "agitator.pin_diameter_mm 6 mm) must stay below chamber.diameter_mm / 2 (42.5 mm)");
  expect_error("chamber:\n  diameter_mm: 70\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.diameter_mm: ",
               "agitator.pin_reach_mm: 37 mm: the rims of the pin tips");
  expect_error("agitator:\n  shaft_diameter_mm: 80\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_diameter_mm: ",
               "agitator.pin_reach_mm: 37 mm must be above agitator.shaft_diameter_mm / 2 (40 mm)");
  expect_error("agitator:\n  shaft_start_mm: 80\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_start_mm: ",
               "80 mm must be below agitator.shaft_end_mm (80 mm)");
  expect_error("agitator:\n  shaft_end_mm: 10\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_end_mm: ",
               "agitator.shaft_start_mm: 13 mm must be below agitator.shaft_end_mm (10 mm)");
  expect_error("agitator:\n  shaft_end_mm: 81\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_end_mm: ",
               "81 mm must be at most chamber.length_mm (80 mm)");
  expect_error("chamber:\n  length_mm: 75\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: chamber.length_mm: ",
               "agitator.shaft_end_mm: 80 mm must be at most chamber.length_mm (75 mm)");
  expect_error("agitator:\n  pin_rows:\n    - {axial_mm: 30}\n    - {axial_mm: 12}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: agitator.pin_rows.1.axial_mm: ",
               "12 mm: the pins must sit on the shaft, from agitator.shaft_start_mm to "
               "agitator.shaft_end_mm (13 .. 80 mm), with their agitator.pin_diameter_mm (6 mm)");
  expect_error("agitator:\n  pin_rows:\n    - axial_mm: 30\n    - count: 2\n      axial_mm: 81\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:5: agitator.pin_rows.1.axial_mm: ",
               "81 mm: the pins must sit on the shaft, from agitator.shaft_start_mm to "
               "agitator.shaft_end_mm (13 .. 80 mm)");
  expect_error("agitator:\n  shaft_start_mm: 35\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: agitator.shaft_start_mm: ", /* the default rows are not the case's */
               "agitator.pin_rows.0.axial_mm: 30 mm: the pins must sit on the shaft, from "
               "agitator.shaft_start_mm to agitator.shaft_end_mm (35 .. 80 mm)");
  expect_error("agitator:\n  discs:\n    - {axial_mm: 5, diameter_mm: 60, thickness_mm: 1}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:3: agitator.discs.0.axial_mm: ",
               "the disc, 4.5 .. 5.5 mm, must lie on the shaft, from agitator.shaft_start_mm "
               "to agitator.shaft_end_mm (13 .. 80 mm)");
  expect_error("agitator:\n  discs:\n    - {axial_mm: 20, diameter_mm: 60, thickness_mm: 1}\n"
               "    - {axial_mm: 90, diameter_mm: 60, thickness_mm: 1}\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:4: agitator.discs.1.axial_mm: ",
               "the disc, 89.5 .. 90.5 mm, must lie on the shaft, from agitator.shaft_start_mm "
               "to agitator.shaft_end_mm (13 .. 80 mm)");
  expect_error("agitator:\n  discs:\n    - axial_mm: 20\n      diameter_mm: 85\n"
               "      thickness_mm: 1\n",
               NULL, 0, BM_ERR_CASE, "t.yaml:4: agitator.discs.0.diameter_mm: ",
               "85 mm must lie between agitator.shaft_diameter_mm (50 mm) and "
               "chamber.diameter_mm (85 mm)");
  expect_error("beads:\n  region: mill\n", NULL, 0, BM_ERR_CASE, "t.yaml:2: beads.region: ",
               "mill needs the mill, but chamber.enabled is false; give a chamber section or "
               "chamber.enabled: true, or use region: box");
  expect_error("chamber:\n  enabled: no\nbeads:\n  region: mill\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: beads.region: ", "or use region: box (chamber.enabled at line 2)");
  expect_error("chamber:\nbeads:\n  count: 100\n  bulk_volume_cm3: 200\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: beads.bulk_volume_cm3: ",
               "give one of beads.count and beads.bulk_volume_cm3, not both (beads.count: 100 at "
               "line 3, beads.bulk_volume_cm3: 200 at line 4)");
  expect_error("beads:\n  bulk_volume_cm3: 200\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.bulk_volume_cm3: ",
               "beads.box_min_m must be < beads.box_max_m in every coordinate");

  /* the same through --set */
  const char *s1[] = {"agitator.shaft_diameter_mm=90"};
  expect_error(mill_case, s1, 1, BM_ERR_CASE, "--set agitator.shaft_diameter_mm: ",
               "90 mm must be below chamber.diameter_mm (90 mm) (chamber.diameter_mm at line 5)");
  const char *s2[] = {"agitator.pin_rows.1.axial_mm=99"};
  expect_error(mill_case, s2, 1, BM_ERR_CASE, "--set agitator.pin_rows.1.axial_mm: ",
               "99 mm: the pins must sit on the shaft, from agitator.shaft_start_mm to "
               "agitator.shaft_end_mm (10 .. 95 mm), with their agitator.pin_diameter_mm (5 mm) "
               "(agitator.shaft_start_mm at line 15, agitator.shaft_end_mm at line 16, "
               "agitator.pin_diameter_mm at line 17)");
  const char *s3[] = {"beads.count=10"};
  expect_error(mill_case, s3, 1, BM_ERR_CASE, "t.yaml:29: beads.bulk_volume_cm3: ",
               "(beads.count: 10 at --set, beads.bulk_volume_cm3: 150 at line 29)");
  const char *s4[] = {"agitator.pin_rows.5={axial_mm: 30}"};
  expect_error(mill_case, s4, 1, BM_ERR_CASE, "--set agitator.pin_rows.5: ",
               "index 5 out of range (2 pin rows)");
}

static void test_mill_effective(void) {
  const char *path = "test_case_mill_effective.yaml";
  printf("effective configuration: the mill\n");
  const char *sets[] = {"agitator.pin_rows.2={axial_mm: 77.7, count: 7, angle_deg: -12.5}",
                        "agitator.speed_rpm=1234.5"};
  round_trip(mill_case, sets, 2, path);
  char *text = slurp(path);
  CHECK(text != NULL);
  if (text) {
    char *ch = strstr(text, "\nchamber:\n");
    if (ch) printf("----- %s (mill part)\n%.2400s\n-----\n", path, ch + 1);
    CHECK(strstr(text, "\nchamber:\n  enabled: true ") != NULL);
    CHECK(strstr(text, "  diameter_mm: 90 ") != NULL);
    CHECK(strstr(text, "  speed_rpm: 1234.5 ") != NULL);
    CHECK(strstr(text, "  pin_rows:   # ") != NULL);
    CHECK(strstr(text, "    - axial_mm: 77.7 ") != NULL);
    CHECK(strstr(text, "      angle_deg: -12.5 ") != NULL);
    CHECK(strstr(text, "    - axial_mm: 90 ") != NULL); /* the second disc */
    CHECK(strstr(text, "      thickness_mm: 2.5 ") != NULL);
    CHECK(strstr(text, "  bulk_volume_cm3: 150 ") != NULL);
    CHECK(strstr(text, "  region: mill ") != NULL);
  }
  free(text);

  printf("effective configuration: no mill, its keys still written and read back\n");
  round_trip("chamber: {enabled: false, diameter_mm: 70.3}\nagitator:\n  pin_rows: []\n"
             "  discs: [{axial_mm: 33.3, diameter_mm: 0.1, thickness_mm: 0.3}]\n",
             NULL, 0, path);
  text = slurp(path);
  if (text) {
    CHECK(strstr(text, "\nchamber:\n  enabled: false ") != NULL);
    CHECK(strstr(text, "  pin_rows: []   # ") != NULL);
    CHECK(strstr(text, "  region: box ") != NULL);
  }
  free(text);

  printf("effective configuration: the default mill, from chamber.enabled alone\n");
  const char *on[] = {"chamber.enabled=true"};
  round_trip("", on, 1, path);
  remove(path);
}

/* examples/minizeta.yaml, found from this file's own path. */
static void example_path(char *buf, size_t size, const char *name) {
  const char *file = __FILE__;
  const char *slash = strrchr(file, '/');
  if (slash)
    snprintf(buf, size, "%.*s/../examples/%s", (int)(slash - file), file, name);
  else
    snprintf(buf, size, "../examples/%s", name);
}

static void test_minizeta(void) {
  char path[1024];
  example_path(path, sizeof path, "minizeta.yaml");
  printf("examples/minizeta.yaml (%s)\n", path);
  bm_error err;
  bm_case *c = bm_case_load(path, NULL, 0, &err);
  CHECK(c != NULL);
  if (!c) {
    fprintf(stderr, "  load failed: %s\n", err.message);
    return;
  }
  const bm_sim_def *d = bm_case_sim_def(c);
  const bm_mill_def *m = &d->mill;
  check_int("mill.enabled", m->enabled, 1);
  check_int("fill.count", d->fill.count, 0);
  CHECK_REL(d->fill.bulk_volume_m3, 200e-6, 0);
  CHECK_REL(d->fill.packing_fraction, 0.6, 0);
  check_int("fill.region", d->fill.region, BM_FILL_MILL);
  CHECK_REL(d->fill.diameter_m, 2e-3, 0);
  check_str("fill.material", d->fill.material, "zirconia");
  CHECK_REL(m->speed_rpm, 1200, 0);
  check_int("ramp_s == 0", m->ramp_s == 0, 1);
  check_str("chamber_material", m->chamber_material, "steel");
  check_str("agitator_material", m->agitator_material, "steel");
  CHECK_REL(d->dt_s, 1.1e-6, 0);
  CHECK_REL(d->duration_s, 0.05, 0);
  CHECK_REL(d->impact_speed_m_s, 5, 0);
  check_vec("gravity (default)", d->gravity_m_s2, 0, 0, -9.81);
  check_int("n_planes", d->n_planes, 0);
  check_int("n_materials", d->n_materials, 2);
  CHECK_REL(d->materials[0].density_kg_m3, 6000, 0);
  CHECK_REL(d->materials[1].density_kg_m3, 7900, 0);
  CHECK_REL(d->materials[1].youngs_modulus_pa, 21e9, 0);
  CHECK_REL(d->materials[1].poisson_ratio, 0.30, 0);
  CHECK_REL(d->default_interaction.restitution, 0.8, 0);
  CHECK_REL(d->default_interaction.friction, 0.2, 0);
  check_int("n_interactions", d->n_interactions, 1);
  CHECK_REL(d->interactions[0].friction, 0.25, 0);
  CHECK_REL(d->interactions[0].restitution, 0.8, 0);
  /* the geometry is the default one (MODEL.md section 1), written out */
  bm_mill_def want = bm_sim_def_default().mill;
  want.enabled = 1;
  snprintf(want.chamber_material, sizeof want.chamber_material, "steel");
  snprintf(want.agitator_material, sizeof want.agitator_material, "steel");
  n_diffs = 0;
  cmp_mill(m, &want);
  printf("  mill geometry vs bm_sim_def_default(): %d differences\n", n_diffs);
  CHECK(n_diffs == 0);
  const bm_output_def *o = bm_case_output(c);
  CHECK_REL(o->interval_s, 0.0005, 0);
  CHECK(bm_case_sim_def(c)->stats.warmup_s == BM_AUTO);
  CHECK_REL(bm_case_sim_def(c)->stats.target_rel_error, 0.03, 0);
  CHECK_REL(bm_case_sim_def(c)->stats.sample_interval_s, 0.0005, 0);
  CHECK_REL(bm_case_sim_def(c)->slurry.solids_mass_fraction, 0.05, 0);
  check_int("output.trajectory", o->trajectory, 0);
  check_int("output.contacts", o->contacts, 0);
  bm_case_free(c);

  printf("examples/minizeta.yaml with the seed's other conditions\n");
  const char *sets[] = {"agitator.speed_rpm=2400", "beads.diameter_mm=3.0"};
  c = bm_case_load(path, sets, 2, &err);
  CHECK(c != NULL);
  if (c) {
    CHECK_REL(bm_case_sim_def(c)->mill.speed_rpm, 2400, 0);
    CHECK_REL(bm_case_sim_def(c)->fill.diameter_m, 3e-3, 0);
  } else {
    fprintf(stderr, "  %s\n", err.message);
  }
  bm_case_free(c);
}

/* ------------------------------------------------------ mixtures of bead sizes */

static void test_sizes(void) {
  bm_case *c = load_ok("sizes: a mixture of two bead sizes",
                       "beads:\n"                 /* 1 */
                       "  diameter_mm: 2\n"       /* 2 */
                       "  sizes:\n"               /* 3 */
                       "    - diameter_mm: 1.5\n" /* 4 */
                       "      fraction: 3\n"      /* 5 */
                       "    - {diameter_mm: 0.3}\n", /* 6 */
                       NULL, 0);
  if (c) {
    const bm_fill_def *f = &bm_case_sim_def(c)->fill;
    check_int("fill.n_sizes", f->n_sizes, 2);
    CHECK(f->sizes[0].diameter_m == 1.5 / 1000);
    CHECK(f->sizes[1].diameter_m == 0.3 / 1000);
    CHECK_REL(f->sizes[0].fraction, 3, 0); /* as given: the fill normalises */
    CHECK_REL(f->sizes[1].fraction, 1, 0); /* the default */
    CHECK_REL(f->diameter_m, 2e-3, 0);     /* kept, for listed beads */
  }
  bm_case_free(c);

  const char *sets[] = {"beads.sizes.1.fraction=0.5", "beads.sizes.2={diameter_mm: 4}"};
  c = load_ok("sizes: overrides", "beads:\n  sizes: [{diameter_mm: 1}, {diameter_mm: 2}]\n",
              sets, 2);
  if (c) {
    const bm_fill_def *f = &bm_case_sim_def(c)->fill;
    check_int("fill.n_sizes", f->n_sizes, 3);
    CHECK_REL(f->sizes[1].fraction, 0.5, 0);
    CHECK(f->sizes[2].diameter_m == 4.0 / 1000);
    CHECK_REL(f->sizes[2].fraction, 1, 0);
  }
  bm_case_free(c);

  c = load_ok("sizes: an empty list is one size", "beads:\n  sizes: []\n", NULL, 0);
  if (c) check_int("fill.n_sizes", bm_case_sim_def(c)->fill.n_sizes, 0);
  bm_case_free(c);

  printf("sizes: errors\n");
  expect_error("beads:\n  sizes:\n    - {diameter_mm: 1}\n    - {fraction: 0.5}\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: beads.sizes.1: ", "missing required key 'diameter_mm'");
  expect_error("beads:\n  sizes:\n    - diameter_mm: 1\n      fraction: -0.5\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: beads.sizes.0.fraction: ", "must be > 0 (got -0.5)");
  expect_error("beads:\n  sizes:\n    - {diameter_mm: 1, fraction: 0}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: beads.sizes.0.fraction: ", "must be > 0");
  expect_error("beads:\n  sizes:\n    - {diameter_mm: -1}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: beads.sizes.0.diameter_mm: ", "must be > 0");
  expect_error("beads:\n  sizes: {diameter_mm: 1}\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: beads.sizes: ", "expected a list of sizes");
  {
    static char text[1024];
    size_t k = (size_t)snprintf(text, sizeof text, "beads:\n  sizes:\n");
    for (int i = 0; i <= BM_MAX_SIZES; ++i)
      k += (size_t)snprintf(text + k, sizeof text - k, "    - {diameter_mm: %d}\n", 1 + i);
    expect_error(text, NULL, 0, BM_ERR_CASE, "t.yaml:11: beads.sizes: ",
                 "too many sizes (9, at most 8)");
  }
}

/* ------------------------------------------------------ the slurry */

static const char slurry_case[] =
    "chamber:\n"                                                    /* 1 */
    "  diameter_mm: 85\n"                                           /* 2 */
    "slurry:\n"                                                     /* 3 */
    "  density_kg_m3: 1100.5\n"                                     /* 4 */
    "  viscosity_pa_s: 2.5e-3\n"                                    /* 5 */
    "  field: solid-body\n"                                         /* 6 */
    "  lid_layer_mm: 7.3\n"                                         /* 7 */
    "  flow_rate_l_min: 2.3\n"                                      /* 8 */
    "  drag_law: schiller-naumann\n"                                /* 9 */
    "  buoyancy: false\n"                                           /* 10 */
    "  pressure_gradient: yes\n";                                   /* 11 */

static void test_slurry_keys(void) {
  bm_case *c = load_ok("slurry: every key", slurry_case, NULL, 0);
  if (c) {
    const bm_slurry_def *s = &bm_case_sim_def(c)->slurry;
    check_int("slurry.enabled (section present)", s->enabled, 1);
    CHECK_REL(s->density_kg_m3, 1100.5, 0);
    CHECK_REL(s->viscosity_pa_s, 2.5e-3, 0);
    check_int("slurry.field", s->field, BM_FLOW_SOLID_BODY);
    CHECK(s->lid_layer_m == 7.3 / 1000);         /* mm -> m, as the other mm keys */
    CHECK(s->flow_rate_m3_s == 2.3 / 60000);     /* l/min -> m3/s */
    check_int("slurry.drag_law", s->drag_law, BM_DRAG_SCHILLER_NAUMANN);
    check_int("slurry.buoyancy", s->buoyancy, 0);
    check_int("slurry.pressure_gradient", s->pressure_gradient, 1);
    check_int("mill.enabled", bm_case_sim_def(c)->mill.enabled, 1);
  }
  bm_case_free(c);

  c = load_ok("slurry: the other names", "chamber:\nslurry: {field: couette, drag_law: seed}\n",
              NULL, 0);
  if (c) {
    check_int("slurry.field", bm_case_sim_def(c)->slurry.field, BM_FLOW_COUETTE);
    check_int("slurry.drag_law", bm_case_sim_def(c)->slurry.drag_law, BM_DRAG_SEED);
  }
  bm_case_free(c);
}

static void test_slurry_defaults(void) {
  bm_case *c = load_ok("slurry: an empty section turns it on with the defaults", "chamber:\nslurry:\n",
                       NULL, 0);
  if (c) {
    const bm_slurry_def *s = &bm_case_sim_def(c)->slurry;
    check_int("slurry.enabled", s->enabled, 1);
    CHECK(compare_slurry_defaults(s, 1) == 0);
    CHECK_REL(s->density_kg_m3, 1029, 0);
    CHECK_REL(s->viscosity_pa_s, 1.1e-3, 0);
    check_int("slurry.field (couette)", s->field, BM_FLOW_COUETTE);
    CHECK_REL(s->lid_layer_m, 5e-3, 0);
    check_int("flow_rate_m3_s == 0", s->flow_rate_m3_s == 0, 1);
    check_int("slurry.drag_law (seed)", s->drag_law, BM_DRAG_SEED);
    check_int("slurry.buoyancy", s->buoyancy, 1);
    check_int("slurry.pressure_gradient", s->pressure_gradient, 0);
  }
  bm_case_free(c);

  c = load_ok("slurry: no section, no slurry (even with the mill)", "chamber:\n", NULL, 0);
  if (c) {
    check_int("slurry.enabled", bm_case_sim_def(c)->slurry.enabled, 0);
    CHECK(compare_slurry_defaults(&bm_case_sim_def(c)->slurry, 0) == 0);
  }
  bm_case_free(c);

  c = load_ok("slurry: still needs no mill", "slurry: {field: still}\n", NULL, 0);
  if (c) {
    check_int("slurry.enabled", bm_case_sim_def(c)->slurry.enabled, 1);
    check_int("slurry.field", bm_case_sim_def(c)->slurry.field, BM_FLOW_STILL);
    check_int("mill.enabled", bm_case_sim_def(c)->mill.enabled, 0);
  }
  bm_case_free(c);

  c = load_ok("slurry: enabled false wins over the section, and skips the mill check",
              "slurry: {enabled: false, field: couette, density_kg_m3: 1200}\n", NULL, 0);
  if (c) {
    check_int("slurry.enabled", bm_case_sim_def(c)->slurry.enabled, 0);
    CHECK_REL(bm_case_sim_def(c)->slurry.density_kg_m3, 1200, 0);
  }
  bm_case_free(c);

  c = load_ok("slurry: an override that makes the section turns it on", "chamber:\n",
              (const char *const[]){"slurry.flow_rate_l_min=1.5"}, 1);
  if (c) {
    check_int("slurry.enabled", bm_case_sim_def(c)->slurry.enabled, 1);
    CHECK(bm_case_sim_def(c)->slurry.flow_rate_m3_s == 1.5 / 60000);
  }
  bm_case_free(c);

  c = load_ok("slurry: slurry.enabled=true alone", "agitator: {speed_rpm: 600}\n",
              (const char *const[]){"slurry.enabled=true"}, 1);
  if (c) {
    check_int("slurry.enabled", bm_case_sim_def(c)->slurry.enabled, 1);
    CHECK(compare_slurry_defaults(&bm_case_sim_def(c)->slurry, 1) == 0);
  }
  bm_case_free(c);

  const char *sets[] = {"slurry.field=still", "slurry.drag_law=schiller-naumann",
                        "slurry.lid_layer_mm=0", "slurry.buoyancy=off"};
  c = load_ok("slurry: overrides of every kind", slurry_case, sets, 4);
  if (c) {
    const bm_slurry_def *s = &bm_case_sim_def(c)->slurry;
    check_int("slurry.field", s->field, BM_FLOW_STILL);
    check_int("slurry.drag_law", s->drag_law, BM_DRAG_SCHILLER_NAUMANN);
    check_int("lid_layer_m == 0", s->lid_layer_m == 0, 1);
    check_int("slurry.buoyancy", s->buoyancy, 0);
    CHECK_REL(s->density_kg_m3, 1100.5, 0);
  }
  bm_case_free(c);
}

static void test_slurry_errors(void) {
  printf("slurry: errors\n");
  /* enums */
  expect_error("chamber:\nslurry:\n  field: taylor\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.field: ",
               "expected one of: couette, still, solid-body (got 'taylor')");
  expect_error("chamber:\nslurry:\n  density_kg_m3: 1000\n  drag_law: stokes\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: slurry.drag_law: ",
               "expected one of: seed, schiller-naumann (got 'stokes')");
  expect_error("chamber:\nslurry:\n  drag_law: [seed]\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.drag_law: ", "expected one of: seed, schiller-naumann");
  const char *bad_enum[] = {"slurry.field=Couette"};
  expect_error("chamber:\n", bad_enum, 1, BM_ERR_CASE, "--set slurry.field: ",
               "expected one of: couette, still, solid-body (got 'Couette')");
  /* booleans, keys */
  expect_error("slurry:\n  field: still\n  buoyancy: 1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.buoyancy: ", "expected true or false (got '1')");
  expect_error("slurry:\n  field: still\n  density: 1000\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.density: ", "(did you mean 'density_kg_m3'?)");
  expect_error("slurry:\n  field: still\n  flow_rate_m3_s: 1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.flow_rate_m3_s: ", "unknown key 'flow_rate_m3_s'");
  expect_error("slurry: still\n", NULL, 0, BM_ERR_CASE, "t.yaml:1: slurry: ",
               "expected a mapping");
  /* ranges, with their lines */
  expect_error(slurry_case, (const char *const[]){"slurry.density_kg_m3=0"}, 1, BM_ERR_CASE,
               "--set slurry.density_kg_m3: ", "must be > 0 (got 0)");
  expect_error("chamber:\nslurry:\n  field: still\n  density_kg_m3: -5\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: slurry.density_kg_m3: ", "must be > 0 (got -5)");
  expect_error("chamber:\nslurry:\n  viscosity_pa_s: 0\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.viscosity_pa_s: ", "must be > 0 (got 0)");
  expect_error("chamber:\nslurry:\n\n  lid_layer_mm: -0.1\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: slurry.lid_layer_mm: ", "must be >= 0 (got -0.1)");
  expect_error("chamber:\nslurry:\n  flow_rate_l_min: -2\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.flow_rate_l_min: ", "must be >= 0 (got -2)");
  expect_error("chamber:\nslurry:\n  flow_rate_l_min: fast\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.flow_rate_l_min: ", "expected a number (got 'fast')");
  /* a circular flow needs the mill */
#define NEEDS_MILL "a circular flow (any field but still) needs the mill, but chamber.enabled is false; "
  expect_error("run: {dt_s: 1e-6}\nslurry:\n  density_kg_m3: 1000\n  field: couette\n", NULL, 0,
               BM_ERR_CASE, "t.yaml:4: slurry.field: ",
               NEEDS_MILL "use field: still (or chamber.enabled: true, or slurry.enabled: false)");
  expect_error("run: {dt_s: 1e-6}\nslurry:\n  field: solid-body\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.field: ", NEEDS_MILL "use field: still");
  /* the default field, at the section's line */
  expect_error("run: {dt_s: 1e-6}\nslurry:\n  density_kg_m3: 1000\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:2: slurry.field: ", NEEDS_MILL "use field: still");
  /* at the line of slurry.enabled, which the message names */
  expect_error("slurry:\n  density_kg_m3: 1000\n  enabled: true\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:3: slurry.enabled: slurry.field: ", NEEDS_MILL);
  expect_error("chamber:\n  enabled: false\nslurry:\n  field: couette\n", NULL, 0, BM_ERR_CASE,
               "t.yaml:4: slurry.field: ",
               NEEDS_MILL "use field: still (or chamber.enabled: true, or slurry.enabled: false) "
               "(chamber.enabled at line 2)");
  expect_error("", (const char *const[]){"slurry.enabled=true"}, 1, BM_ERR_CASE,
               "--set slurry.enabled: slurry.field: ", NEEDS_MILL);
  expect_error(slurry_case, (const char *const[]){"chamber.enabled=false"}, 1, BM_ERR_CASE,
               "t.yaml:6: slurry.field: ", NEEDS_MILL "use field: still (or chamber.enabled: true, "
               "or slurry.enabled: false) (chamber.enabled at --set)");
#undef NEEDS_MILL
}

static void test_slurry_effective(void) {
  const char *path = "test_case_slurry_effective.yaml";
  printf("effective configuration: the slurry\n");
  const char *sets[] = {"slurry.viscosity_pa_s=1.0000000000000002e-3",
                        "slurry.lid_layer_mm=0.30000000000000004"};
  round_trip(slurry_case, sets, 2, path);
  char *text = slurp(path);
  CHECK(text != NULL);
  if (text) {
    char *sl = strstr(text, "\nslurry:\n");
    if (sl) printf("----- %s (slurry part)\n%.1600s\n-----\n", path, sl + 1);
    CHECK(strstr(text, "\nslurry:\n  enabled: true ") != NULL);
    CHECK(strstr(text, "  density_kg_m3: 1100.5 ") != NULL);
    CHECK(strstr(text, "  field: solid-body ") != NULL);
    CHECK(strstr(text, "  lid_layer_mm: 0.30000000000000004 ") != NULL);
    CHECK(strstr(text, "  flow_rate_l_min: 2.3 ") != NULL);
    CHECK(strstr(text, "  drag_law: schiller-naumann ") != NULL);
    CHECK(strstr(text, "  buoyancy: false ") != NULL);
    CHECK(strstr(text, "  pressure_gradient: true ") != NULL);
    CHECK(strstr(text, "# l/min; axial through-flow") != NULL);
  }
  free(text);

  printf("effective configuration: awkward l/min and mm values\n");
  {
    static char buf[1 << 14];
    unsigned long long st = 987;
    for (int i = 0; i < 40; ++i) {
      st = st * 6364136223846793005ULL + 1442695040888963407ULL;
      double q = 100.0 * (double)(st >> 11) / 9007199254740992.0;
      double mm = 20.0 * (double)(st >> 13) / 2251799813685248.0;
      snprintf(buf, sizeof buf, "chamber:\nslurry: {flow_rate_l_min: %.17g, lid_layer_mm: %.17g}\n",
               q, mm);
      bm_error err;
      bm_case *a = bm_case_load_string(buf, "rt.yaml", NULL, 0, &err);
      bm_case *b = NULL;
      if (a && bm_case_write_effective(a, path, &err) == 0) b = bm_case_load(path, NULL, 0, &err);
      CHECK(a != NULL && b != NULL);
      if (a && b) {
        n_diffs = 0;
        cmp_slurry(&bm_case_sim_def(a)->slurry, &bm_case_sim_def(b)->slurry);
        if (n_diffs) fprintf(stderr, "  round trip of %s", buf);
        CHECK(n_diffs == 0);
      }
      bm_case_free(a);
      bm_case_free(b);
    }
    printf("  40 random slurry values written and read back\n");
  }

  printf("effective configuration: no slurry, its keys still written and read back\n");
  round_trip("slurry: {enabled: false, density_kg_m3: 998, field: still}\n", NULL, 0, path);
  text = slurp(path);
  if (text) {
    CHECK(strstr(text, "\nslurry:\n  enabled: false ") != NULL);
    CHECK(strstr(text, "  field: still ") != NULL);
  }
  free(text);

  printf("effective configuration: defaults write slurry.enabled: false\n");
  round_trip("", NULL, 0, path);
  text = slurp(path);
  if (text) CHECK(strstr(text, "\nslurry:\n  enabled: false ") != NULL);
  free(text);

  printf("effective configuration: the default slurry, from slurry.enabled alone\n");
  const char *on[] = {"slurry.enabled=true", "chamber.enabled=true"};
  round_trip("", on, 2, path);
  text = slurp(path);
  if (text) CHECK(strstr(text, "\nslurry:\n  enabled: true ") != NULL);
  free(text);
  remove(path);
}

/* One rule, stated once in bm_sim_def_check: a definition built in code
 * fails it naming the key, and the case reader reports the same rule with
 * the key's file and line in front. */
static void test_def_check(void) {
  printf("bm_sim_def_check: a definition built in code, and the same rule from a case\n");
  bm_sim_def d = bm_sim_def_default();
  bm_error err;
  memset(&err, 0, sizeof err);
  CHECK(bm_sim_def_check(&d, &err) == BM_OK);
  d.mill.enabled = 1;
  CHECK(bm_sim_def_check(&d, &err) == BM_OK);
  d.mill.n_pin_rows = 1;
  d.mill.pin_rows[0] = (bm_pin_row_def){.axial_m = 30e-3, .count = 30}; /* 6 mm pins touch */
  bm_error_code rc = bm_sim_def_check(&d, &err);
  printf("  in code: [%s] \"%s\"\n", bm_error_name(err.code), err.message);
  CHECK(rc == BM_ERR_SETUP && err.code == BM_ERR_SETUP);
  const char *key = "agitator.pin_rows.0.count: ";
  CHECK(strncmp(err.message, key, strlen(key)) == 0);
  bm_error made;
  memset(&made, 0, sizeof made);
  bm_sim *sim = bm_sim_create(&d, &made);
  CHECK(sim == NULL);
  CHECK(made.code == BM_ERR_SETUP && strcmp(made.message, err.message) == 0);
  bm_sim_free(sim);

  bm_error fromcase;
  memset(&fromcase, 0, sizeof fromcase);
  bm_case *c = bm_case_load_string("agitator:\n  pin_rows:\n    - {axial_mm: 30, count: 30}\n",
                                   "t.yaml", NULL, 0, &fromcase);
  printf("  from a case: [%s] \"%s\"\n", bm_error_name(fromcase.code), fromcase.message);
  CHECK(c == NULL);
  CHECK(fromcase.code == BM_ERR_CASE); /* the setup error of a definition read from a case */
  char want[2 * BM_MESSAGE_MAX];
  snprintf(want, sizeof want, "t.yaml:3: %s", err.message);
  CHECK(strcmp(fromcase.message, want) == 0);
  bm_case_free(c);

  /* another of the mill's rules, at the line of its key */
  c = bm_case_load_string("agitator:\n  pin_diameter_mm: 60\n", "t.yaml", NULL, 0, &fromcase);
  printf("  from a case: [%s] \"%s\"\n", bm_error_name(fromcase.code), fromcase.message);
  CHECK(c == NULL);
  CHECK(strncmp(fromcase.message, "t.yaml:2: agitator.pin_diameter_mm: ", 36) == 0);
  bm_case_free(c);

  /* the same rule through --set */
  const char *sets[] = {"agitator.pin_rows=[{axial_mm: 30, count: 30}]"};
  c = bm_case_load_string("", "t.yaml", sets, 1, &fromcase);
  printf("  from --set: [%s] \"%s\"\n", bm_error_name(fromcase.code), fromcase.message);
  CHECK(c == NULL);
  CHECK(strncmp(fromcase.message, "--set agitator.pin_rows.0.count: ", 33) == 0);
  bm_case_free(c);
}

int main(void) {
  test_full_case();
  test_def_check();
  test_defaults();
  test_min_revolutions();
  test_errors();
  test_null_material();
  test_overrides();
  test_effective();
  test_files();
  test_help();
  test_mill_keys();
  test_mill_defaults();
  test_mill_errors();
  test_mill_effective();
  test_minizeta();
  test_sizes();
  test_slurry_keys();
  test_slurry_defaults();
  test_slurry_errors();
  test_slurry_effective();
  return check_summary("test_case");
}
