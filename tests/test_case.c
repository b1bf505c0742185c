/* Case files: parsing, defaults, every error kind with its file:line:key,
 * --set overrides, the effective configuration round trip, and help. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/case.h"
#include "check.h"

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
    "    - {name: lid, point_m: [0, 0, 0.05], normal: [0, 0, -2]}\n"            /* 31 */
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
  cmp_d("fill.diameter_m", a->fill.diameter_m, b->fill.diameter_m);
  cmp_s("fill.material", a->fill.material, b->fill.material);
  cmp_v("fill.box_min_m", a->fill.box_min_m, b->fill.box_min_m);
  cmp_v("fill.box_max_m", a->fill.box_max_m, b->fill.box_max_m);
  cmp_d("fill.speed_m_s", a->fill.speed_m_s, b->fill.speed_m_s);
  cmp_i("record_contacts", a->record_contacts, b->record_contacts);
  printf("  compared every bm_sim_def field (%d materials, %d interactions, %d planes, "
         "%d beads): %d differences\n",
         a->n_materials, a->n_interactions, a->n_planes, a->n_beads, n_diffs);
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
  check_str("planes[1].material (first material)", d->planes[1].material, "zirconia");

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
  check_str("fill.material", d->fill.material, "zirconia");
  check_int("fill.speed_m_s == 0", d->fill.speed_m_s == 0, 1);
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
               "t.yaml:3: run.qqqqqqqq: ", "(known: duration_s, dt_s");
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
      "walls.planes.2={name: side, point_m: [0.01, 0, 0], normal: [-1, 0, 0]}",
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
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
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
    CHECK(strstr(text, "# s; time step (seed Table 1)") != NULL);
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
    snprintf(big + k, sizeof big - k,
             "walls:\n  planes:\n    - {name: 'a \"quoted\" \\\\ name: #1', point_m: [0, 0, 0],"
             " normal: [1e-300, 0, 0], material: 'null'}\n");
    round_trip(big, NULL, 0, path);
  }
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
      "  run.dt_s  (number, s)  default 1.1e-06  range (0, 0.01]\n      time step (seed Table 1)\n",
      "  run.threads  (integer)  default 0  range 0..1024\n",
      "  contact.model  (hertz-mindlin|linear)  default hertz-mindlin\n",
      "  materials.NAME.density_kg_m3  (number, kg/m3)  default 6000  range > 0\n",
      "  materials.NAME.poisson_ratio  (number)  default 0.3  range (-1, 0.5)\n",
      "  interactions.default|A-B.restitution  (number)  default 0.8  range (0, 1]\n",
      "  walls.planes.N.normal  (3 numbers)  required\n",
      "  beads.list.N.diameter_mm  (number, mm)  default beads.diameter_mm  range (0, 1000]\n",
      "  beads.diameter_mm  (number, mm)  default 2  range (0, 1000]\n",
      "  output.interval_s  (number, s)  default 0 (= run.duration_s / 100)  range >= 0\n",
      "--set run.dt_s=2e-6",
      "\noutput:\n",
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

int main(void) {
  test_full_case();
  test_defaults();
  test_errors();
  test_null_material();
  test_overrides();
  test_effective();
  test_files();
  test_help();
  return check_summary("test_case");
}
