/* Probes: wall-adjacent bead velocities along the seed's two camera lines,
 * user lines and boxes, and cylindrical binned fields. Sums over samples;
 * means when written. */
#include "beadmill/probes.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/geometry.h"
#include "beadmill/vtk.h"
#include "core/error.h"
#include "core/gzfile.h"
#include "core/json.h"
#include "core/wholefile.h"
#include "core/vec.h"

/* Sums of one bin; m2: the sum of squared deviations of |v| from the mean,
 * updated as Welford does, so a narrow spread does not cancel to noise. */
typedef struct bin_sums {
  double n, speed, view, va, vr, vt, m2;
} bin_sums;

typedef struct profile {
  int bins;
  double length;     /* m, along the line */
  bin_sums *s;
} profile;

struct bm_probes {
  bm_probes_def def;
  int mill;                      /* the wall probes and the field need the mill */
  double origin[3], axis[3], e1[3], e2[3];
  double radius, length;         /* chamber, m */
  double theta_bottom, theta_front; /* rad */
  double band;                   /* m */
  profile prof[2 + BM_MAX_PROBE_LINES];
  int n_prof;
  bin_sums box[BM_MAX_PROBE_BOXES];
  int nf[3];                     /* field bins r, theta, z */
  double *f_volume, *f_events, *f_energy; /* per field bin: bead volume x samples, m3; events; J */
  bin_sums *f_v;                 /* per field bin: velocity sums */
  int samples;
  double time;                   /* s the samples stand for */
  int n_beads;
  double *last_events, *last_energy; /* per bead id at the last sample */
};

bm_probes_def bm_probes_def_default(void) { return bm_sim_def_default().probes; }

void bm_probes_free(bm_probes *p) {
  if (!p) return;
  for (int k = 0; k < p->n_prof; ++k) free(p->prof[k].s);
  free(p->f_volume);
  free(p->f_events);
  free(p->f_energy);
  free(p->f_v);
  free(p->last_events);
  free(p->last_energy);
  free(p);
}

static int profile_init(profile *pr, int bins, double length) {
  pr->bins = bins;
  pr->length = length;
  pr->s = calloc((size_t)bins, sizeof *pr->s);
  return pr->s ? 0 : -1;
}

bm_probes *bm_probes_create(const bm_probes_def *def, const bm_sim *sim, bm_error *err) {
  bm_probes *p = calloc(1, sizeof *p);
  if (!p) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (probes)"), NULL;
  p->def = *def;
  const bm_sim_def *sd = bm_sim_definition(sim);
  const bm_mill_def *m = &sd->mill;
  const int n = bm_sim_bead_count(sim);
  double dmax = 0.0;
  const double *rad = bm_sim_radii(sim);
  for (int i = 0; i < n; ++i)
    if (2.0 * rad[i] > dmax) dmax = 2.0 * rad[i];
  if (dmax == 0.0) dmax = sd->fill.diameter_m;
  p->band = def->band_m > 0.0 ? def->band_m : dmax;
  const int wall_bins = def->wall_bins > 0 ? def->wall_bins : 40;
  int bad = 0;
  p->mill = m->enabled;
  if (p->mill) {
    for (int k = 0; k < 3; ++k) p->origin[k] = m->origin_m[k];
    bm_mill_frame(m, p->axis, p->e1, p->e2);
    p->radius = 0.5 * m->chamber_diameter_m;
    p->length = m->chamber_length_m;
    /* the bottom: gravity across the axis */
    const double *g = sd->gravity_m_s2;
    const double ga = bm_dot(g, p->axis);
    const double gp[3] = {g[0] - ga * p->axis[0], g[1] - ga * p->axis[1], g[2] - ga * p->axis[2]};
    p->theta_bottom = bm_norm(gp) > 0.0 ? atan2(bm_dot(gp, p->e2), bm_dot(gp, p->e1)) : -0.5 * BM_PI;
    p->theta_front = isfinite(def->front_angle_deg) ? def->front_angle_deg * BM_PI / 180.0 : p->theta_bottom;
    bad |= profile_init(&p->prof[0], wall_bins, p->length);
    bad |= profile_init(&p->prof[1], wall_bins, p->radius);
    for (int k = 0; k < 3; ++k) p->nf[k] = def->field_bins[k] > 0 ? def->field_bins[k] : (int[]){8, 24, 16}[k];
    const size_t nb = (size_t)p->nf[0] * p->nf[1] * p->nf[2];
    p->f_volume = calloc(nb, sizeof(double));
    p->f_events = calloc(nb, sizeof(double));
    p->f_energy = calloc(nb, sizeof(double));
    p->f_v = calloc(nb, sizeof *p->f_v);
    bad |= !p->f_volume || !p->f_events || !p->f_energy || !p->f_v;
  }
  p->n_prof = 2;
  for (int l = 0; l < def->n_lines && !bad; ++l) {
    const bm_probe_line_def *ld = &def->lines[l];
    const double d[3] = {ld->b_m[0] - ld->a_m[0], ld->b_m[1] - ld->a_m[1], ld->b_m[2] - ld->a_m[2]};
    if (!(bm_norm(d) > 0.0)) {
      bm_probes_free(p);
      return bm_error_set(err, BM_ERR_CASE, "probes.lines.%d: a_m and b_m must differ", l), NULL;
    }
    bad |= profile_init(&p->prof[2 + l], ld->bins > 0 ? ld->bins : 20, bm_norm(d));
    p->n_prof = 3 + l;
  }
  p->n_beads = n;
  p->last_events = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
  p->last_energy = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
  bad |= !p->last_events || !p->last_energy;
  if (bad) {
    bm_probes_free(p);
    return bm_error_set(err, BM_ERR_MEMORY, "out of memory (probes)"), NULL;
  }
  /* events before the first sample are not the probes' */
  const double *ev, *en;
  bm_sim_bead_impacts(sim, &ev, &en);
  if (ev) {
    const int32_t *id = bm_sim_ids(sim);
    for (int i = 0; i < n; ++i) {
      p->last_events[id[i]] = ev[i];
      p->last_energy[id[i]] = en[i];
    }
  }
  return p;
}

static void add(bin_sums *b, double speed, double view, const double cyl[3]) {
  const double before = b->n > 0.0 ? speed - b->speed / b->n : 0.0;
  b->n += 1.0;
  b->speed += speed;
  b->m2 += before * (speed - b->speed / b->n);
  b->view += view;
  b->va += cyl[0];
  b->vr += cyl[1];
  b->vt += cyl[2];
}

/* Wrap an angle difference into (-pi, pi]. */
static double wrap(double a) {
  while (a > BM_PI) a -= 2.0 * BM_PI;
  while (a <= -BM_PI) a += 2.0 * BM_PI;
  return a;
}

void bm_probes_sample(bm_probes *p, const bm_sim *sim, double dt_s) {
  const int n = bm_sim_bead_count(sim);
  const double *x = bm_sim_positions(sim), *v = bm_sim_velocities(sim), *rad = bm_sim_radii(sim);
  const int32_t *id = bm_sim_ids(sim);
  const double *ev, *en;
  bm_sim_bead_impacts(sim, &ev, &en);
  const int nr = p->nf[0], nt = p->nf[1], nz = p->nf[2];
  for (int i = 0; i < n; ++i) {
    const double *xi = &x[3 * i], *vi = &v[3 * i], r = rad[i];
    const double speed = bm_norm(vi);
    /* cylindrical coordinates and components (without a mill: the lab's x, y, z) */
    const double q[3] = {xi[0] - p->origin[0], xi[1] - p->origin[1], xi[2] - p->origin[2]};
    const double t = bm_dot(q, p->axis), u1 = bm_dot(q, p->e1), u2 = bm_dot(q, p->e2);
    const double rho = sqrt(u1 * u1 + u2 * u2), theta = atan2(u2, u1);
    const double c = rho > 0.0 ? u1 / rho : 1.0, sn = rho > 0.0 ? u2 / rho : 0.0;
    const double va = bm_dot(vi, p->axis), v1 = bm_dot(vi, p->e1), v2 = bm_dot(vi, p->e2);
    double cyl[3] = {va, c * v1 + sn * v2, -sn * v1 + c * v2}; /* axial, radial, theta */
    if (!p->mill)
      for (int k = 0; k < 3; ++k) cyl[k] = vi[k];
    /* user lines and boxes, in the lab frame */
    for (int l = 0; l < p->def.n_lines; ++l) {
      const bm_probe_line_def *ld = &p->def.lines[l];
      const profile *pr = &p->prof[2 + l];
      const double d[3] = {ld->b_m[0] - ld->a_m[0], ld->b_m[1] - ld->a_m[1], ld->b_m[2] - ld->a_m[2]};
      const double qa[3] = {xi[0] - ld->a_m[0], xi[1] - ld->a_m[1], xi[2] - ld->a_m[2]};
      const double s = bm_dot(qa, d) / pr->length;
      if (s < 0.0 || s >= pr->length) continue;
      const double off[3] = {qa[0] - s * d[0] / pr->length, qa[1] - s * d[1] / pr->length,
                             qa[2] - s * d[2] / pr->length};
      const double w = ld->width_m > 0.0 ? ld->width_m : p->band;
      if (bm_norm(off) > w) continue;
      add(&pr->s[(int)(s / pr->length * pr->bins)], speed, speed, cyl);
    }
    for (int k = 0; k < p->def.n_boxes; ++k) {
      const bm_probe_box_def *bd = &p->def.boxes[k];
      if (xi[0] < bd->min_m[0] || xi[0] >= bd->max_m[0] || xi[1] < bd->min_m[1] ||
          xi[1] >= bd->max_m[1] || xi[2] < bd->min_m[2] || xi[2] >= bd->max_m[2])
        continue;
      add(&p->box[k], speed, speed, cyl);
    }
    if (!p->mill) continue;
    /* the bottom line: beads at the wall, within the band of the bottom */
    if (p->radius - (rho + r) < 0.5 * r && fabs(wrap(theta - p->theta_bottom)) * p->radius < p->band &&
        t >= 0.0 && t < p->length) {
      const double view = sqrt(cyl[0] * cyl[0] + cyl[2] * cyl[2]); /* along the wall surface */
      add(&p->prof[0].s[(int)(t / p->length * p->prof[0].bins)], speed, view, cyl);
    }
    /* the lid's radial line: beads at the front lid, within the band of the line */
    const double along = rho * cos(theta - p->theta_front), across = rho * sin(theta - p->theta_front);
    if (t - r < 0.5 * r && fabs(across) < p->band && along >= 0.0 && along < p->radius) {
      const double view = sqrt(cyl[1] * cyl[1] + cyl[2] * cyl[2]); /* in the lid's plane */
      add(&p->prof[1].s[(int)(along / p->radius * p->prof[1].bins)], speed, view, cyl);
    }
    /* the field */
    int ir = (int)(rho / p->radius * nr), it = (int)((theta + BM_PI) / (2.0 * BM_PI) * nt),
        iz = (int)(t / p->length * nz);
    if (ir >= nr) ir = nr - 1;
    if (it >= nt) it = nt - 1;
    if (iz < 0 || iz >= nz || ir < 0 || it < 0) continue;
    const size_t b = ((size_t)iz * nt + it) * nr + ir;
    p->f_volume[b] += 4.0 / 3.0 * BM_PI * r * r * r;
    add(&p->f_v[b], speed, speed, cyl);
    if (ev) {
      p->f_events[b] += ev[i] - p->last_events[id[i]];
      p->f_energy[b] += en[i] - p->last_energy[id[i]];
    }
  }
  if (ev)
    for (int i = 0; i < n; ++i) {
      p->last_events[id[i]] = ev[i];
      p->last_energy[id[i]] = en[i];
    }
  p->samples++;
  p->time += dt_s;
}

int bm_probes_samples(const bm_probes *p) { return p->samples; }

static bm_probe_bin mean_of(const bin_sums *s, double position) {
  bm_probe_bin b = {.position_m = position, .bead_samples = s->n};
  const double k = s->n > 0.0 ? 1.0 / s->n : NAN;
  b.speed_m_s = s->speed * k;
  b.view_speed_m_s = s->view * k;
  b.v_axial_m_s = s->va * k;
  b.v_radial_m_s = s->vr * k;
  b.v_theta_m_s = s->vt * k;
  b.speed_sd_m_s = sqrt(s->m2 * k);
  return b;
}

int bm_probes_profile(const bm_probes *p, int which, bm_probe_bin *out, int max) {
  if (which < 0 || which >= p->n_prof || !p->prof[which].s) return 0;
  const profile *pr = &p->prof[which];
  const int bins = pr->bins < max ? pr->bins : max;
  for (int k = 0; k < bins; ++k) out[k] = mean_of(&pr->s[k], (k + 0.5) * pr->length / pr->bins);
  return bins;
}

bm_probe_bin bm_probes_box(const bm_probes *p, int k) { return mean_of(&p->box[k], 0.0); }

/* Room for the largest profile. */
static int max_bins(const bm_probes *p) {
  int m = 1;
  for (int k = 0; k < p->n_prof; ++k)
    if (p->prof[k].bins > m) m = p->prof[k].bins;
  return m;
}

/* dir/name, opened as a whole file. */
static FILE *open_in(const char *dir, const char *name, bm_whole_file *wf, bm_error *err) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return bm_whole_open(wf, path, "w", err);
}

static void bin_row(FILE *f, const char *name, const bm_probe_bin *b) {
  fprintf(f, "%s%s%.6g,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", name, name[0] ? "," : "", b->position_m,
          b->bead_samples, b->speed_m_s, b->view_speed_m_s, b->v_axial_m_s, b->v_radial_m_s,
          b->v_theta_m_s, b->speed_sd_m_s);
}

static const char *bin_header = "position_m,bead_samples,speed_m_s,view_speed_m_s,v_axial_m_s,"
                                "v_radial_m_s,v_theta_m_s,speed_sd_m_s\n";

static bm_error_code write_profiles(const bm_probes *p, const char *dir, bm_probe_bin *b, int mb,
                                    bm_error *err);
static bm_error_code write_field(const bm_probes *p, const char *dir, bm_error *err);
static bm_error_code write_sidecar(const bm_probes *p, const char *dir, bm_error *err);

bm_error_code bm_probes_write(const bm_probes *p, const char *dir, bm_error *err) {
  const int mb = max_bins(p);
  bm_probe_bin *b = malloc(sizeof *b * (size_t)mb);
  if (!b) return bm_error_set(err, BM_ERR_MEMORY, "out of memory (probes)");
  bm_error_code rc = write_profiles(p, dir, b, mb, err);
  free(b);
  if (!rc && (p->mill || p->def.n_lines || p->def.n_boxes)) rc = write_sidecar(p, dir, err);
  if (rc || !p->mill) return rc;
  return write_field(p, dir, err);
}

static bm_error_code write_profiles(const bm_probes *p, const char *dir, bm_probe_bin *b, int mb,
                                    bm_error *err) {
  bm_whole_file wf;
  FILE *f;
  if (p->mill) {
    const char *names[2] = {"probe_bottom.csv", "probe_front.csv"};
    for (int w = 0; w < 2; ++w) {
      if (!(f = open_in(dir, names[w], &wf, err))) return BM_ERR_IO;
      fputs(bin_header, f);
      const int nb = bm_probes_profile(p, w, b, mb);
      for (int k = 0; k < nb; ++k) bin_row(f, "", &b[k]);
      if (bm_whole_close(&wf, 0, err)) return BM_ERR_IO;
    }
  }
  if (p->def.n_lines) {
    if (!(f = open_in(dir, "probe_lines.csv", &wf, err))) return BM_ERR_IO;
    fprintf(f, "line,%s", bin_header);
    for (int l = 0; l < p->def.n_lines; ++l) {
      const int nb = bm_probes_profile(p, 2 + l, b, mb);
      for (int k = 0; k < nb; ++k) bin_row(f, p->def.lines[l].name, &b[k]);
    }
    if (bm_whole_close(&wf, 0, err)) return BM_ERR_IO;
  }
  if (p->def.n_boxes) {
    if (!(f = open_in(dir, "probe_boxes.csv", &wf, err))) return BM_ERR_IO;
    fprintf(f, "box,%s", bin_header);
    for (int k = 0; k < p->def.n_boxes; ++k) {
      bm_probe_bin m = mean_of(&p->box[k], 0.0);
      bin_row(f, p->def.boxes[k].name, &m);
    }
    if (bm_whole_close(&wf, 0, err)) return BM_ERR_IO;
  }
  return BM_OK;
}

static void json_vec(FILE *f, const char *key, const double v[3]) {
  fprintf(f, "\"%s\": [", key);
  for (int k = 0; k < 3; ++k) {
    if (k) fputs(", ", f);
    bm_json_number(f, v[k], 17);
  }
  fputc(']', f);
}

/* probes.json: what the CSV files' header rows cannot say (they hold one
 * row of names and then data only, so every CSV reader takes them as they are). */
static bm_error_code write_sidecar(const bm_probes *p, const char *dir, bm_error *err) {
  bm_whole_file wf;
  FILE *f = open_in(dir, "probes.json", &wf, err);
  if (!f) return BM_ERR_IO;
  fprintf(f, "{\n  \"format\": \"beadmill probes 1\",\n  \"samples\": %d,\n  \"sampled_s\": ", p->samples);
  bm_json_number(f, p->time, 17);
  fputs(",\n  \"band_m\": ", f);
  bm_json_number(f, p->band, 17);
  fputs(",\n  \"speed_sd_m_s\": \"the standard deviation of |v| among the bin's bead samples (over n)\"", f);
  fputs(",\n  \"files\": {", f);
  const char *sep = "\n";
  if (p->mill) {
    fprintf(f, "%s    \"probe_bottom.csv\": {\"beads\": \"at the chamber wall, within band_m of its bottom "
            "line\", \"position_m\": \"axial distance from the front lid\", \"bins\": %d, "
            "\"line_theta_rad\": ", sep, p->prof[0].bins);
    bm_json_number(f, p->theta_bottom, 17);
    fprintf(f, "},\n    \"probe_front.csv\": {\"beads\": \"at the front lid, within band_m of its radial "
            "line\", \"position_m\": \"radius from the axis\", \"bins\": %d, \"line_theta_rad\": ",
            p->prof[1].bins);
    bm_json_number(f, p->theta_front, 17);
    fprintf(f, "},\n    \"field.csv\": {\"bins_r_theta_t\": [%d, %d, %d], \"r_m\": \"radius from the "
            "axis\", \"theta_rad\": \"angle about the axis from e1 towards e2, -pi to pi\", \"t_m\": "
            "\"axial distance from the front lid\"}", p->nf[0], p->nf[1], p->nf[2]);
    sep = ",\n";
  }
  if (p->def.n_lines) {
    fprintf(f, "%s    \"probe_lines.csv\": {\"position_m\": \"distance from the line's a_m\"}", sep);
    sep = ",\n";
  }
  if (p->def.n_boxes)
    fprintf(f, "%s    \"probe_boxes.csv\": {\"position_m\": \"0: a box is one bin\"}", sep);
  fputs("\n  }", f);
  if (p->mill) {
    fputs(",\n  \"frame\": {", f);
    json_vec(f, "origin_m", p->origin);
    fputs(", ", f);
    json_vec(f, "axis", p->axis);
    fputs(", ", f);
    json_vec(f, "e1", p->e1);
    fputs(", ", f);
    json_vec(f, "e2", p->e2);
    fputs("}", f);
  }
  fputs("\n}\n", f);
  return bm_whole_close(&wf, ferror(f), err) ? BM_ERR_IO : BM_OK;
}

/* The field: CSV and a structured grid for ParaView. */
static bm_error_code write_field(const bm_probes *p, const char *dir, bm_error *err) {
  char path[4200];
  bm_whole_file wf;
  FILE *f;
  const int nr = p->nf[0], nt = p->nf[1], nz = p->nf[2];
  const size_t nb = (size_t)nr * nt * nz;
  double *frac = malloc(sizeof(double) * nb), *vel = malloc(sizeof(double) * 3 * nb),
         *rate = malloc(sizeof(double) * nb), *power = malloc(sizeof(double) * nb),
         *pts = malloc(sizeof(double) * 3 * (size_t)(nr + 1) * (nt + 1) * (nz + 1));
  bm_error_code rc = BM_ERR_IO;
  if (!frac || !vel || !rate || !power || !pts) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (probes)");
    goto done;
  }
  if (!(f = open_in(dir, "field.csv", &wf, err))) goto done;
  fputs("r_m,theta_rad,t_m,solid_fraction,bead_samples,speed_m_s,v_axial_m_s,v_radial_m_s,"
        "v_theta_m_s,collisions_per_s_m3,impact_power_W_m3\n", f);
  const double dr = p->radius / nr, dth = 2.0 * BM_PI / nt, dz = p->length / nz;
  for (int iz = 0; iz < nz; ++iz)
    for (int it = 0; it < nt; ++it)
      for (int ir = 0; ir < nr; ++ir) {
        const size_t b = ((size_t)iz * nt + it) * nr + ir;
        const double vol = 0.5 * dth * dz * (dr * (ir + 1) * dr * (ir + 1) - dr * ir * dr * ir);
        bm_probe_bin m = mean_of(&p->f_v[b], 0.0);
        frac[b] = p->samples ? p->f_volume[b] / (p->samples * vol) : NAN;
        vel[3 * b] = m.v_radial_m_s;
        vel[3 * b + 1] = m.v_theta_m_s;
        vel[3 * b + 2] = m.v_axial_m_s;
        rate[b] = p->time > 0 ? p->f_events[b] / (p->time * vol) : NAN;
        power[b] = p->time > 0 ? p->f_energy[b] / (p->time * vol) : NAN;
        fprintf(f, "%.6g,%.6g,%.6g,%.6g,%.0f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", (ir + 0.5) * dr,
                -BM_PI + (it + 0.5) * dth, (iz + 0.5) * dz, frac[b], m.bead_samples, m.speed_m_s,
                m.v_axial_m_s, m.v_radial_m_s, m.v_theta_m_s, rate[b], power[b]);
      }
  if (bm_whole_close(&wf, 0, err)) goto done;
  size_t q = 0;
  for (int iz = 0; iz <= nz; ++iz)
    for (int it = 0; it <= nt; ++it)
      for (int ir = 0; ir <= nr; ++ir, ++q) {
        const double rr = ir * dr, th = -BM_PI + it * dth, tt = iz * dz;
        for (int k = 0; k < 3; ++k)
          pts[3 * q + k] = p->origin[k] + tt * p->axis[k] + rr * (cos(th) * p->e1[k] + sin(th) * p->e2[k]);
      }
  /* ParaView's arrows want Cartesian vectors: each bin's cylindrical mean
   * turned into x y z at the angle of the cell's centre */
  double *xyz = malloc(sizeof(double) * 3 * nb);
  if (!xyz) {
    rc = bm_error_set(err, BM_ERR_MEMORY, "out of memory (probes)");
    goto done;
  }
  for (size_t b = 0; b < nb; ++b) {
    const double th = -BM_PI + ((double)(b / nr % nt) + 0.5) * dth;
    const double *c = &vel[3 * b]; /* r, theta, axial */
    for (int k = 0; k < 3; ++k) {
      const double er = cos(th) * p->e1[k] + sin(th) * p->e2[k];
      const double et = -sin(th) * p->e1[k] + cos(th) * p->e2[k];
      xyz[3 * b + k] = c[0] * er + c[1] * et + c[2] * p->axis[k];
    }
  }
  const int dims[3] = {nr, nt, nz};
  const char *names[5] = {"solid_fraction", "velocity", "velocity_r_theta_axial",
                          "collisions_per_s_m3", "impact_power_W_m3"};
  const int comps[5] = {1, 3, 3, 1, 1};
  const double *data[5] = {frac, xyz, vel, rate, power};
  snprintf(path, sizeof path, "%s/field.vts", dir);
  rc = bm_vtk_write_grid(path, dims, pts, 5, names, comps, data, err);
  free(xyz);
done:
  free(frac);
  free(vel);
  free(rate);
  free(power);
  free(pts);
  return rc;
}

/* The arrays of the sums, in file order: (pointer, bytes). */
static int sums_layout(const bm_probes *p, void **ptr, size_t *bytes) {
  int k = 0;
  const size_t nb = (size_t)p->nf[0] * p->nf[1] * p->nf[2];
  for (int q = 0; q < p->n_prof; ++q) {
    ptr[k] = p->prof[q].s;
    bytes[k++] = sizeof(bin_sums) * (size_t)p->prof[q].bins;
  }
  ptr[k] = (void *)p->box;
  bytes[k++] = sizeof p->box;
  if (p->mill) {
    ptr[k] = p->f_volume; bytes[k++] = sizeof(double) * nb;
    ptr[k] = p->f_events; bytes[k++] = sizeof(double) * nb;
    ptr[k] = p->f_energy; bytes[k++] = sizeof(double) * nb;
    ptr[k] = p->f_v; bytes[k++] = sizeof(bin_sums) * nb;
  }
  ptr[k] = p->last_events; bytes[k++] = sizeof(double) * (size_t)p->n_beads;
  ptr[k] = p->last_energy; bytes[k++] = sizeof(double) * (size_t)p->n_beads;
  return k;
}

/* 02: the bins hold the spread of |v| too; 03: gzip (core/gzfile.h) */
static const char probes_magic[8] = {'B', 'M', 'P', 'R', 'O', 'B', '0', '3'};

bm_error_code bm_probes_save(const bm_probes *p, const char *path, bm_error *err) {
  void *ptr[2 + BM_MAX_PROBE_LINES + 8];
  size_t bytes[2 + BM_MAX_PROBE_LINES + 8], total = 0;
  const int n = sums_layout(p, ptr, bytes);
  for (int k = 0; k < n; ++k) total += bytes[k];
  bm_gz_writer wf;
  gzFile f = bm_gz_create(&wf, path, err);
  if (!f) return BM_ERR_IO;
  const uint64_t head[2] = {(uint64_t)total, (uint64_t)p->samples};
  int bad = gzfwrite(probes_magic, sizeof probes_magic, 1, f) != 1 || gzfwrite(head, sizeof head, 1, f) != 1 ||
            gzfwrite(&p->time, sizeof p->time, 1, f) != 1;
  for (int k = 0; k < n && !bad; ++k) bad = bytes[k] && gzfwrite(ptr[k], bytes[k], 1, f) != 1;
  return bm_gz_commit(&wf, bad, err) ? BM_ERR_IO : BM_OK;
}

bm_error_code bm_probes_load(bm_probes *p, const char *path, bm_error *err) {
  void *ptr[2 + BM_MAX_PROBE_LINES + 8];
  size_t bytes[2 + BM_MAX_PROBE_LINES + 8], total = 0;
  const int n = sums_layout(p, ptr, bytes);
  for (int k = 0; k < n; ++k) total += bytes[k];
  gzFile f = bm_gz_open(path, err);
  if (!f) return BM_ERR_IO;
  char magic[8];
  uint64_t head[2];
  double time;
  char *buf = malloc(total ? total : 1);
  int bad = !buf || gzfread(magic, sizeof magic, 1, f) != 1 || gzfread(head, sizeof head, 1, f) != 1 ||
            gzfread(&time, sizeof time, 1, f) != 1;
  if (!bad && memcmp(magic, probes_magic, sizeof magic)) {
    gzclose(f);
    free(buf);
    return bm_error_set(err, BM_ERR_SETUP, "%s: not a probes file of this beadmill (format %.2s "
                        "expected)", path, probes_magic + 6);
  }
  if (!bad && head[0] != total) {
    gzclose(f);
    free(buf);
    return bm_error_set(err, BM_ERR_SETUP, "%s: written for other probes or beads", path);
  }
  if (!bad && total) bad = gzfread(buf, total, 1, f) != 1;
  bad = bm_gz_close_checked(f) || bad;
  if (bad) {
    free(buf);
    return bm_error_set(err, BM_ERR_IO, "%s: truncated or not a probes file", path);
  }
  size_t off = 0;
  for (int k = 0; k < n; ++k) {
    if (bytes[k]) memcpy(ptr[k], buf + off, bytes[k]); /* a scene without a mill has empty parts */
    off += bytes[k];
  }
  free(buf);
  p->samples = (int)head[1];
  p->time = time;
  return BM_OK;
}
