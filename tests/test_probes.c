/* Probes on a synthetic bead set in the default mill (nothing stepped): the
 * binned means are the means of the beads put in each bin, beads off the
 * lines or away from the walls are left out, the solid fraction of a field
 * bin is the beads' volume over the bin's, user lines and boxes see what
 * they should. */
#define _GNU_SOURCE
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "check.h"
#include "scene.h"
#include "core/vec.h"

#include "beadmill/probes.h"

int main(void) {
  bm_sim_def def = bm_sim_def_default();
  def.threads = 1;
  def.mill.enabled = 1;
  def.impact_speed_m_s = 5.0; /* the time-step check: the beads never move here */
  const double d = 2e-3, r = 1e-3, R = 42.5e-3;
  /* gravity -z, axis +x: the bottom is -z, the lid's line points down too */
  bm_bead_def beads[16];
  int n = 0;
  /* bottom line, 40 bins over 80 mm: two beads in the bin of t = 21 mm (bin 10),
   * speeds 1 and 3 m/s along the axis; one at t = 61 mm moving across */
  const double rho = R - r - 0.2e-3, zb = -rho, zs = -sqrt(rho * rho - 1.2e-3 * 1.2e-3);
  beads[n++] = (bm_bead_def){.position_m = {20.5e-3, -1.2e-3, zs}, .velocity_m_s = {1, 0, 0}, .diameter_m = d};
  beads[n++] = (bm_bead_def){.position_m = {21.5e-3, 1.2e-3, zs}, .velocity_m_s = {3, 0, 0}, .diameter_m = d};
  beads[n++] = (bm_bead_def){.position_m = {61e-3, 0, zb}, .velocity_m_s = {0, 2, 0}, .diameter_m = d};
  /* not at the wall (3 mm off it): left out */
  beads[n++] = (bm_bead_def){.position_m = {23e-3, 0, zb + 3e-3}, .velocity_m_s = {100, 0, 0}, .diameter_m = d};
  /* at the wall but off the band (at the side, y = 42 mm): left out */
  beads[n++] = (bm_bead_def){.position_m = {25e-3, R - r - 0.2e-3, 0}, .velocity_m_s = {100, 0, 0}, .diameter_m = d};
  /* the front lid's line (down, 40 bins over 42.5 mm): at radius 20 mm (bin 18)
   * two beads with in-plane speeds 2 and 4 (one with an axial part, not seen) */
  const double tl = r + 0.2e-3;
  beads[n++] = (bm_bead_def){.position_m = {tl, -1.2e-3, -19.6e-3}, .velocity_m_s = {0, 2, 0}, .diameter_m = d};
  beads[n++] = (bm_bead_def){.position_m = {tl, 1.2e-3, -19.6e-3}, .velocity_m_s = {3, 0, -4}, .diameter_m = d};
  /* away from the lid: left out */
  beads[n++] = (bm_bead_def){.position_m = {tl + 2e-3, 0, -30e-3}, .velocity_m_s = {0, 50, 0}, .diameter_m = d};
  def.beads = beads;
  def.n_beads = n;
  bm_sim *s = scene_create(&def);
  bm_probes_def pd = bm_probes_def_default();
  pd.n_lines = 1;
  pd.lines[0] = (bm_probe_line_def){.name = "up", .a_m = {40e-3, 0, -40e-3}, .b_m = {40e-3, 0, 40e-3},
                                    .width_m = 5e-3, .bins = 8};
  pd.n_boxes = 1;
  pd.boxes[0] = (bm_probe_box_def){.name = "bottom", .min_m = {0, -5e-3, -0.043}, .max_m = {0.08, 5e-3, -0.03}};
  bm_error err;
  bm_probes *p = bm_probes_create(&pd, s, &err);
  CHECK(p != NULL);
  if (!p) return check_summary("test_probes");
  bm_probes_sample(p, s, 1e-3);
  bm_probes_sample(p, s, 1e-3); /* the same state twice: the same means, twice the counts */
  bm_probe_bin b[64];
  printf("bottom line\n");
  int nb = bm_probes_profile(p, 0, b, 64);
  CHECK(nb == 40);
  CHECK(b[10].bead_samples == 4.0);
  CHECK_REL(b[10].speed_m_s, 2.0, 1e-12);
  CHECK_REL(b[10].v_axial_m_s, 2.0, 1e-12);
  CHECK_REL(b[10].view_speed_m_s, 2.0, 1e-12);
  CHECK_REL(b[10].position_m, 21e-3, 1e-12); /* the centre of the bin 20..22 mm */
  CHECK(b[30].bead_samples == 2.0);
  CHECK_REL(b[30].speed_m_s, 2.0, 1e-12);
  /* across the axis at the bottom is the tangential direction: theta component */
  CHECK_REL(fabs(b[30].v_theta_m_s), 2.0, 1e-12);
  CHECK_REL(b[10].speed_sd_m_s, 1.0, 1e-12); /* 1 and 3 m/s */
  CHECK(b[30].speed_sd_m_s == 0.0);          /* one bead, sampled twice */
  double total = 0.0;
  for (int k = 0; k < nb; ++k) total += b[k].bead_samples;
  CHECK(total == 6.0);
  printf("front lid line\n");
  nb = bm_probes_profile(p, 1, b, 64);
  CHECK(nb == 40);
  const int k20 = (int)(20e-3 / R * 40);
  CHECK(b[k20].bead_samples == 4.0);
  CHECK_REL(b[k20].view_speed_m_s, 3.0, 1e-12); /* (2 + 4) / 2: the axial 3 m/s is not in view */
  CHECK_REL(b[k20].speed_m_s, 0.5 * (2.0 + 5.0), 1e-12);
  CHECK_REL(b[k20].speed_sd_m_s, 1.5, 1e-12); /* 2 and 5 m/s: 1.5 either side of the mean */
  int empty_nan = 1;
  for (int k = 0; k < nb; ++k)
    if (b[k].bead_samples == 0.0) empty_nan &= isnan(b[k].speed_sd_m_s) != 0;
  CHECK(empty_nan); /* no samples, no spread */
  total = 0.0;
  for (int k = 0; k < nb; ++k) total += b[k].bead_samples;
  CHECK(total == 4.0);
  printf("user line and box\n");
  nb = bm_probes_profile(p, 2, b, 64);
  CHECK(nb == 8);
  total = 0.0;
  for (int k = 0; k < nb; ++k) total += b[k].bead_samples;
  CHECK(total == 0.0); /* no bead within 5 mm of x = 40 mm */
  bm_probe_bin bx = bm_probes_box(p, 0);
  printf("  box: %.0f bead samples\n", bx.bead_samples);
  CHECK(bx.bead_samples == 2.0 * 4); /* the three bottom beads and the one 3 mm off the wall */
  CHECK_REL(bx.speed_m_s, (1.0 + 3.0 + 2.0 + 100.0) / 4.0, 1e-12);
  CHECK_REL(bx.speed_sd_m_s, sqrt((1.0 + 9.0 + 4.0 + 1e4) / 4.0 - 26.5 * 26.5), 1e-12);
  CHECK(bm_probes_samples(p) == 2);
  /* the field: files, and the solid fraction of the bottom beads' bin */
  char dir[] = "/tmp/bm_test_probes_XXXXXX";
  CHECK(mkdtemp(dir) != NULL);
  CHECK(bm_probes_write(p, dir, &err) == 0);
  char path[256];
  snprintf(path, sizeof path, "%s/field.csv", dir);
  FILE *f = fopen(path, "r");
  CHECK(f != NULL);
  double frac_sum = 0.0;
  if (f) {
    char line[1024];
    double vol_frac = 0.0;
    while (fgets(line, sizeof line, f)) {
      double rr, th, t, frac;
      if (sscanf(line, "%lf,%lf,%lf,%lf", &rr, &th, &t, &frac) == 4 && frac > 0.0) {
        /* bin volume: 8 radial bins of 5.3 mm, 24 angular, 16 axial of 5 mm */
        const double dr = R / 8, dth = 2 * BM_PI / 24, dz = 80e-3 / 16;
        const int ir = (int)(rr / dr);
        const double vol = 0.5 * dth * dz * (dr * dr * ((ir + 1) * (ir + 1) - ir * ir));
        vol_frac += frac * vol;
      }
    }
    fclose(f);
    frac_sum = vol_frac;
  }
  printf("  field: bead volume from the solid fractions %.6g m3 (beads %.6g m3)\n", frac_sum,
         n * 4.0 / 3.0 * BM_PI * r * r * r);
  CHECK_REL(frac_sum, n * 4.0 / 3.0 * BM_PI * r * r * r, 5e-6); /* measured 1.4e-6; six digits: 5e-6 */
  const char *files[] = {"probe_bottom.csv", "probe_front.csv", "probe_lines.csv", "probe_boxes.csv", "field.vts",
                         "probes.json"};
  for (int k = 0; k < 6; ++k) {
    snprintf(path, sizeof path, "%s/%s", dir, files[k]);
    f = fopen(path, "r");
    CHECK(f != NULL);
    if (f) fclose(f);
    remove(path);
  }
  snprintf(path, sizeof path, "%s/field.csv", dir);
  remove(path);
  /* probes.bin: a fresh set of probes that loads it has the same sums, spread
   * included (a restart goes on bit for bit); damaged or older files refused */
  printf("probes.bin\n");
  snprintf(path, sizeof path, "%s/probes.bin", dir);
  CHECK(bm_probes_save(p, path, &err) == BM_OK);
  bm_probes *q = bm_probes_create(&pd, s, &err);
  CHECK(q && bm_probes_load(q, path, &err) == BM_OK);
  if (q) {
    const bm_probe_bin a0 = bm_probes_box(p, 0), a1 = bm_probes_box(q, 0);
    CHECK(a1.speed_sd_m_s == a0.speed_sd_m_s && a1.bead_samples == a0.bead_samples && bm_probes_samples(q) == 2);
    FILE *bin = fopen(path, "rb");
    static unsigned char file[1 << 16];
    const size_t size = bin ? fread(file, 1, sizeof file, bin) : 0;
    if (bin) fclose(bin);
    CHECK(size > 100 && size < sizeof file);
    /* a bit changed at 16 places: each load is refused, or (deflate has bits
     * that do not change what it inflates to) gives the same sums, saved
     * again byte for byte */
    char again[sizeof path + 8];
    snprintf(again, sizeof again, "%s.again", path);
    int refused = 0, same = 0;
    for (int k = 0; k < 16; ++k) {
      const size_t at = 10 + (size - 11) * (size_t)k / 15; /* after the gzip header, to the last */
      file[at] ^= 0x10;
      bin = fopen(path, "wb");
      CHECK(bin && fwrite(file, 1, size, bin) == size && fclose(bin) == 0);
      file[at] ^= 0x10;
      const bm_error_code rc = bm_probes_load(q, path, &err);
      if (rc != BM_OK && strstr(err.message, path)) {
        ++refused;
        printf("  byte %zu of %zu changed: %s\n", at, size, err.message);
      } else if (rc == BM_OK && bm_probes_save(q, again, &err) == BM_OK) {
        static unsigned char file2[1 << 16];
        FILE *g = fopen(again, "rb");
        const size_t n2 = g ? fread(file2, 1, sizeof file2, g) : 0;
        if (g) fclose(g);
        same += n2 == size && !memcmp(file, file2, size);
        printf("  byte %zu of %zu changed: loaded, %s\n", at, size,
               n2 == size && !memcmp(file, file2, size) ? "the same sums" : "OTHER SUMS");
      }
    }
    remove(again);
    printf("  %d refused, %d the same, of 16\n", refused, same);
    CHECK(refused + same == 16 && refused >= 8);
    /* the file as an older beadmill wrote it (not gzip): refused, saying so */
    bin = fopen(path, "wb");
    CHECK(bin && fwrite(file, 1, size, bin) == size && fclose(bin) == 0);
    gzFile gz = gzopen(path, "rb");
    static unsigned char raw[1 << 18];
    const int got = gz ? gzread(gz, raw, sizeof raw) : -1;
    if (gz) gzclose(gz);
    CHECK(got > 100);
    bin = fopen(path, "wb");
    CHECK(bin && got > 0 && fwrite(raw, 1, (size_t)got, bin) == (size_t)got && fclose(bin) == 0);
    CHECK(bm_probes_load(q, path, &err) == BM_ERR_IO && strstr(err.message, "not a gzip file"));
    printf("  not gzip: %s\n", err.message);
    bm_probes_free(q);
  }
  remove(path);
  remove(dir);
  bm_probes_free(p);
  bm_sim_free(s);
  return check_summary("test_probes");
}
