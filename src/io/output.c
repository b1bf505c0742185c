/* summary.json, CSV streams and whole-file replacement. */
#include "beadmill/output.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/case.h"
#include "beadmill/geometry.h"
#include "core/error.h"
#include "core/json.h"
#include "core/threads.h"
#include "core/wholefile.h"

bm_error_code bm_stream_open(bm_stream *s, const char *path, bm_error *err) {
  s->file = malloc(sizeof *s->file);
  if (!s->file) return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  s->f = bm_whole_open(s->file, path, "w", err);
  if (s->f) return BM_OK;
  free(s->file);
  s->file = NULL;
  return err->code;
}

bm_error_code bm_stream_close(bm_stream *s, bm_error *err) {
  if (!s->f) return BM_OK;
  bm_error scratch;
  bm_error *e = err ? err : &scratch;
  const bm_error_code rc = bm_whole_close(s->file, 0, e);
  free(s->file);
  s->file = NULL;
  s->f = NULL;
  return rc;
}

/* The whole file closed and renamed into place, as a code (bm_whole_close
 * fills err, which may be NULL here). */
static bm_error_code whole_close(bm_whole_file *wf, bm_error *err) {
  bm_error scratch;
  bm_error *e = err ? err : &scratch;
  return bm_whole_close(wf, 0, e) ? e->code : BM_OK;
}

static void json_number(FILE *f, double x) { bm_json_number(f, x, 10); }

/* One "key": value line of the summary (two-space indent, comma before). */
static void key_str(FILE *f, const char *key, const char *v) {
  fprintf(f, ",\n  \"%s\": ", key);
  bm_json_string(f, v);
}
static void key_num(FILE *f, const char *key, double v) {
  fprintf(f, ",\n  \"%s\": ", key);
  json_number(f, v);
}
static void key_int(FILE *f, const char *key, long long v) { fprintf(f, ",\n  \"%s\": %lld", key, v); }
/* flags as JSON booleans, so that a reader gets True/False, not 1/0 */
static void key_bool(FILE *f, const char *key, int v) { fprintf(f, ",\n  \"%s\": %s", key, v ? "true" : "false"); }

bm_error_code bm_output_write_summary(const bm_sim *s, const bm_run_info *info, const char *path,
                            bm_error *err) {
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", err);
  if (!f) return err ? err->code : BM_ERR_IO;
  bm_status st = bm_sim_status(s);
  if (st == BM_STATUS_RUNNING) st = info->status_unsteady ? BM_STATUS_UNSTEADY : BM_STATUS_FINISHED;
  const int n = bm_sim_bead_count(s);
  bm_energy e = bm_sim_energy(s);
  bm_timestep_report ts = bm_sim_timestep(s);
  bm_profile pr = bm_sim_profile(s);
  int64_t bb, bw;
  bm_sim_contact_counts(s, &bb, &bw);
  if (info->output_failed && (st == BM_STATUS_FINISHED || st == BM_STATUS_UNSTEADY)) st = BM_STATUS_OUTPUT_FAILED;
  fprintf(f, "{\n  \"status\": ");
  bm_json_string(f, bm_status_name(st));
  key_str(f, "status_detail", st == BM_STATUS_OUTPUT_FAILED ? info->output_failed : bm_sim_status_detail(s));
  key_str(f, "beadmill_version", bm_version());
  key_str(f, "git_hash", bm_git_hash());
  key_str(f, "case", info->case_path ? info->case_path : "");
  key_int(f, "beads", n);
  key_int(f, "steps", (long long)bm_sim_steps(s));
  key_num(f, "dt_s", bm_sim_dt(s));
  key_num(f, "simulated_time_s", bm_sim_time(s));
  key_num(f, "requested_time_s", info->requested_s);
  key_int(f, "threads", bm_threads_running(bm_sim_threads(s))); /* not the count asked */
  key_int(f, "lost_beads", bm_sim_lost_beads(s));
  const bm_mill_def *mill = &bm_sim_definition(s)->mill;
  if (mill->enabled) {
    key_num(f, "free_volume_cm3", 1e6 * bm_sim_free_volume(s, NULL));
    key_num(f, "agitator_speed_rpm", mill->speed_rpm);
    key_num(f, "agitator_angle_rad", bm_sim_agitator_angle(s));
  }
  if (info->bed_path) {
    key_str(f, "settled_bed", info->bed_path);
    key_bool(f, "settled_bed_reused", info->bed_reused);
    key_num(f, "settle_time_s", info->settle_s);
    key_num(f, "settle_wall_time_s", info->settle_wall_s);
  }
  key_num(f, "impact_speed_m_s", ts.impact_speed_m_s);
  key_num(f, "contact_time_s", ts.contact_time_s);
  key_num(f, "steps_per_contact", ts.steps_per_contact);
  key_int(f, "steps_per_contact_needed", ts.steps_needed);
  key_num(f, "rayleigh_time_s", ts.rayleigh_time_s);
  const bm_slurry_def *sl = &bm_sim_definition(s)->slurry;
  key_bool(f, "slurry_enabled", sl->enabled);
  if (sl->enabled) {
    key_num(f, "slurry_density_kg_m3", sl->density_kg_m3);
    key_num(f, "slurry_viscosity_pa_s", sl->viscosity_pa_s);
    key_str(f, "slurry_field", bm_flow_field_name(sl->field));
    key_str(f, "slurry_drag_law", bm_drag_law_name(sl->drag_law));
    key_num(f, "drag_work_J", bm_sim_drag_work(s));
    /* the mean rate over the stepped time, restarts included (the work is the
     * whole run's: a restart's checkpoint holds it) */
    const int64_t steps = bm_sim_steps(s);
    key_num(f, "drag_power_W", steps > 0 ? bm_sim_drag_work(s) / ((double)steps * bm_sim_dt(s)) : 0.0);
  }
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  /* collision statistics over the measured window (MODEL.md section 5) */
  key_num(f, "warmup_s", cs.warmup_s);
  key_str(f, "warmup_rule", cs.warmup_auto ? "MSER-5" : "given");
  key_bool(f, "steady", cs.steady);
  key_str(f, "stop", info->stop ? info->stop : bm_status_name(st));
  key_num(f, "target_rel_error", bm_sim_definition(s)->stats.target_rel_error);
  key_num(f, "E_w_rel_error", cs.e_w_rel_error);
  key_num(f, "error_batch_lag1", cs.batch_lag1);
  key_bool(f, "error_batches_uncorrelated", cs.batches_uncorrelated);
  key_num(f, "E_w_drift", cs.e_w_drift);
  key_num(f, "E_w_drift_t", cs.e_w_drift_t);
  key_bool(f, "E_w_trend", cs.e_w_trend);
  key_num(f, "drift_tolerance", cs.drift_tolerance);
  key_num(f, "min_impact_energy_J", cs.min_impact_energy_j);
  fprintf(f, ",\n  \"E_w_share_above_J\": {");
  for (int k = 0; k < BM_N_ABOVE; ++k) {
    fprintf(f, "%s\"%g\": ", k ? ", " : "", bm_above_edge(k));
    json_number(f, cs.e_w_share_above[k]);
  }
  fprintf(f, "}");
  key_num(f, "measured_s", cs.measured_s);
  key_num(f, "sample_mass_kg", cs.sample_mass_kg);
  key_num(f, "E_w_J_per_kg_s", cs.e_w);
  key_num(f, "E_w_stderr_J_per_kg_s", cs.e_w_stderr);
  key_num(f, "E_w_normal_J_per_kg_s", cs.e_w_normal);
  key_num(f, "E_w_normal_stderr_J_per_kg_s", cs.e_w_normal_stderr);
  key_num(f, "E_w_first_half_J_per_kg_s", cs.e_w_first_half);
  key_num(f, "E_w_second_half_J_per_kg_s", cs.e_w_second_half);
  key_num(f, "impact_power_W", cs.impact_power_w);
  key_int(f, "error_batches", cs.batches);
  const double ts_s = cs.measured_s;
  fprintf(f, ",\n  \"E_w_by_kind_J_per_kg_s\": {");
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", bm_event_kind_name((bm_event_kind)k));
    json_number(f, cs.e_w_kind[k]);
  }
  fprintf(f, "}");
  /* the agitator's wear, per part (docs/outputs.md, "Wear") */
  bm_wear_part_summary *wp = NULL;
  const int n_wear = bm_sim_wear_parts(s, NULL, 0);
  if (n_wear > 0 && (wp = calloc((size_t)n_wear, sizeof *wp)) && bm_sim_wear_parts(s, wp, n_wear) == n_wear) {
    fprintf(f, ",\n  \"wear_by_part\": {");
    for (int k = 0; k < n_wear; ++k) {
      fprintf(f, "%s\n    \"%s\": {\"kind\": \"%s\", \"area_m2\": ", k ? "," : "", wp[k].name, wp[k].kind);
      json_number(f, wp[k].area_m2);
      const char *keys[] = {"onsets_per_s", "impact_power_W", "tangential_power_W", "impact_W_m2_mean",
                            "impact_W_m2_max", "tangential_W_m2_mean", "tangential_W_m2_max"};
      const double v[] = {wp[k].onsets_per_s, wp[k].impact_power_w, wp[k].tangential_power_w,
                          wp[k].impact_w_m2_mean, wp[k].impact_w_m2_max, wp[k].tangential_w_m2_mean,
                          wp[k].tangential_w_m2_max};
      for (int q = 0; q < 7; ++q) {
        fprintf(f, ", \"%s\": ", keys[q]);
        json_number(f, v[q]);
      }
      fputc('}', f);
    }
    fprintf(f, "\n  }");
  }
  free(wp);
  fprintf(f, ",\n  \"collisions_per_s\": {");
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", bm_event_kind_name((bm_event_kind)k));
    json_number(f, ts_s > 0 ? (double)cs.events[k] / ts_s : NAN);
  }
  fprintf(f, "}");
  fprintf(f, ",\n  \"dissipated_power_W\": {");
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", bm_event_kind_name((bm_event_kind)k));
    json_number(f, ts_s > 0 ? cs.dissipated_j[k] / ts_s : NAN);
  }
  fprintf(f, "}");
  key_num(f, "torque_Nm", cs.torque_nm);
  key_num(f, "torque_stderr_Nm", cs.torque_stderr_nm);
  key_num(f, "power_W", cs.power_w);
  key_num(f, "power_stderr_W", cs.power_stderr_w);
  if (sl->enabled) key_num(f, "drag_power_window_W", cs.drag_power_w);
  fprintf(f, ",\n  \"chamber_force_lab_N\": [");
  for (int k = 0; k < 3; ++k) {
    if (k) fputs(", ", f);
    json_number(f, cs.chamber_force_n[k]);
  }
  fputs("]", f);
  key_num(f, "kinetic_energy_J", e.kinetic_translational);
  key_num(f, "rotational_energy_J", e.kinetic_rotational);
  key_num(f, "elastic_energy_J", e.elastic);
  key_int(f, "contacts_bead_bead", (long long)bb);
  key_int(f, "contacts_bead_wall", (long long)bw);
  key_int(f, "neighbor_rebuilds", (long long)pr.rebuilds);
  key_num(f, "wall_time_s", info->wall_time_s);
  key_num(f, "wall_time_total_s", info->wall_time_total_s > 0.0 ? info->wall_time_total_s : info->wall_time_s);
  key_num(f, "bead_steps_per_s",
          info->wall_time_s > 0 ? (double)n * (double)info->steps_run / info->wall_time_s : 0.0);
  fprintf(f, ",\n  \"profile_s\": {\n");
  fprintf(f, "    \"body\": %.6g,\n", pr.body_s);
  fprintf(f, "    \"neighbor\": %.6g,\n    \"contact\": %.6g,\n    \"wall\": %.6g,\n",
          pr.neighbor_s, pr.contact_s, pr.wall_s);
  fprintf(f, "    \"integrate\": %.6g,\n    \"statistics\": %.6g\n  }\n}\n", pr.integrate_s,
          pr.statistics_s);
  return whole_close(&wf, err);
}

void bm_output_trajectory_header(FILE *f) {
  fputs("time_s,id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s\n", f);
}

void bm_output_trajectory_frame(FILE *f, const bm_sim *s) {
  const int n = bm_sim_bead_count(s);
  const double *x = bm_sim_positions(s), *v = bm_sim_velocities(s), *w = bm_sim_angular_velocities(s);
  const int32_t *id = bm_sim_ids(s);
  const double t = bm_sim_time(s);
  for (int32_t k = 0; k < n; ++k) {
    const int i = bm_sim_bead_index(s, k); /* rows in id order */
    fprintf(f, "%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, id[i],
            x[3 * i], x[3 * i + 1], x[3 * i + 2], v[3 * i], v[3 * i + 1], v[3 * i + 2], w[3 * i],
            w[3 * i + 1], w[3 * i + 2]);
  }
}

void bm_output_contacts_header(FILE *f) {
  fputs("bead,partner_bead,partner_wall,t_begin_s,t_end_s,max_overlap_m,max_normal_force_N,"
        "vn_begin_m_s,vt_begin_m_s,vn_end_m_s,vt_end_m_s,kind,x_m,y_m,z_m,mass_kg,"
        "partner_mass_kg,v_begin_m_s,duration_s,impact_energy_J,impact_energy_com_J,dissipated_J\n", f);
}

void bm_output_contacts(FILE *f, const bm_sim *s, const bm_contact_record *r, size_t n) {
  for (size_t k = 0; k < n; ++k) {
    const bm_contact_record *c = &r[k];
    if (c->b >= 0) fprintf(f, "%d,%d,,", c->a, c->b);
    else fprintf(f, "%d,,%s,", c->a, bm_sim_wall_name(s, -1 - c->b));
    /* impact_energy_J: the seed's Eq. 9, 1/2 m v^2 with m the bead's mass on a wall and
     * 2 m1 m2 / (m1 + m2) for a pair (the bead's own mass for equal beads), as E_w counts
     * it; impact_energy_com_J: the kinetic energy of the relative motion, 1/2 mu v^2 with
     * the reduced mass mu (m1 m2 / (m1 + m2); the bead's mass on a wall), the most a
     * contact can take out of the centres' motion: dissipated_J over it is the loss's
     * share for pairs and walls alike (1 - e^2 head-on). Half the first for a pair. */
    const double m = c->mass_b_kg > 0.0 ? 2.0 * c->mass_a_kg * c->mass_b_kg / (c->mass_a_kg + c->mass_b_kg)
                                         : c->mass_a_kg;
    const double mu = c->mass_b_kg > 0.0 ? c->mass_a_kg * c->mass_b_kg / (c->mass_a_kg + c->mass_b_kg)
                                          : c->mass_a_kg;
    fprintf(f, "%.10g,%.10g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%.7g,%.7g,%.7g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
            c->t_begin_s, c->t_end_s, c->max_overlap_m, c->max_normal_force_n, c->vn_begin_m_s,
            c->vt_begin_m_s, c->vn_end_m_s, c->vt_end_m_s, bm_event_kind_name((bm_event_kind)c->kind),
            c->x_begin_m[0], c->x_begin_m[1], c->x_begin_m[2], c->mass_a_kg, c->mass_b_kg,
            c->v_begin_m_s, c->t_end_s - c->t_begin_s, 0.5 * m * c->v_begin_m_s * c->v_begin_m_s,
            0.5 * mu * c->v_begin_m_s * c->v_begin_m_s, c->dissipated_j);
  }
}

static void timeseries_row(FILE *f, const bm_stats_row *r, int in_window, double w) {
  double imp = 0.0, imp_n = 0.0, diss = 0.0;
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    imp += r->impact_j[k];
    imp_n += r->impact_normal_j[k];
    diss += r->dissipated_j[k];
  }
  fprintf(f, "%.10g,%.6g,%d,%.6g", r->t_end_s, r->duration_s, in_window, r->kinetic_j);
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) fprintf(f, ",%lld", (long long)r->events[k]);
  fprintf(f, ",%.6g,%.6g,", imp, diss);
  if (w > 0.0) fprintf(f, "%.6g,%.6g", imp / (w * r->duration_s), imp_n / (w * r->duration_s));
  else fputs(",", f);
  fprintf(f, ",%.6g,%.6g,%.6g\n", r->torque_nm, r->power_w, r->drag_power_w);
}

bm_error_code bm_output_write_timeseries(const bm_sim *s, const char *path, bm_error *err) {
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", err);
  if (!f) return err ? err->code : BM_ERR_IO;
  fputs("t_end_s,duration_s,in_window,kinetic_J", f);
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) fprintf(f, ",events_%s", bm_event_kind_name((bm_event_kind)k));
  fputs(",impact_J,dissipated_J,E_w_J_per_kg_s,E_w_normal_J_per_kg_s,torque_Nm,power_W,drag_power_W\n", f);
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  int n;
  const bm_stats_row *rows = bm_sim_stats_rows(s, &n);
  const double w = bm_sim_sample_mass(s), t0 = cs.warmup_s;
  for (int r = 0; r < n; ++r)
    timeseries_row(f, &rows[r], rows[r].t_end_s - rows[r].duration_s >= t0 - 1e-3 * rows[r].duration_s, w);
  bm_stats_row partial;
  if (bm_sim_stats_partial_row(s, &partial))
    timeseries_row(f, &partial, partial.t_end_s - partial.duration_s >= t0 - 1e-3 * partial.duration_s, w);
  return whole_close(&wf, err);
}

bm_error_code bm_output_write_spectra(const bm_sim *s, const char *path, bm_error *err) {
  static const char *quantity[BM_N_SPECTRA] = {"impact", "impact_normal", "stress", "dissipated"};
  bm_whole_file wf;
  FILE *f = bm_whole_open(&wf, path, "w", err);
  if (!f) return err ? err->code : BM_ERR_IO;
  const int64_t *c = bm_sim_spectra(s);
  /* only the kinds that had events, so the columns are the mill's parts */
  int used[BM_N_EVENT_KINDS];
  for (int k = 0; k < BM_N_EVENT_KINDS; ++k) {
    used[k] = 0;
    for (int b = 0; b < BM_SPECTRUM_BINS; ++b) used[k] |= c[(k * BM_N_SPECTRA + BM_SPECTRUM_IMPACT) * BM_SPECTRUM_BINS + b] > 0;
  }
  used[BM_EVENT_BEAD] = 1;
  fputs("bin,E_low_J,E_high_J", f);
  for (int q = 0; q < BM_N_SPECTRA; ++q)
    for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
      if (used[k]) fprintf(f, ",%s_%s", quantity[q], bm_event_kind_name((bm_event_kind)k));
  fputc('\n', f);
  for (int b = 0; b < BM_SPECTRUM_BINS; ++b) {
    /* the end bins are open: they hold everything beyond the range */
    fprintf(f, "%d,", b);
    if (b > 0) fprintf(f, "%.6g", bm_spectrum_edge(b));
    fputc(',', f);
    if (b + 1 < BM_SPECTRUM_BINS) fprintf(f, "%.6g", bm_spectrum_edge(b + 1));
    for (int q = 0; q < BM_N_SPECTRA; ++q)
      for (int k = 0; k < BM_N_EVENT_KINDS; ++k)
        if (used[k]) fprintf(f, ",%lld", (long long)c[(k * BM_N_SPECTRA + q) * BM_SPECTRUM_BINS + b]);
    fputc('\n', f);
  }
  return whole_close(&wf, err);
}
