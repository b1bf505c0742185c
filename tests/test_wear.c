/* The wear map's tangential work against an analytic answer: a bead set
 * sliding along the top of a resting, horizontal pin, pressed on it by
 * gravity, slides until it rolls at 5/7 v0, and friction has then taken
 * m v0^2 / 7 (a sphere's sliding-to-rolling: the energy of 1/2 m v0^2 less
 * (1/2 m + 1/2 I / r^2) (5/7 v0)^2 with I = 2/5 m r^2). All of it lands on that
 * pin's top bins (the leading face, angle 0, of the pin at agitator angle 0
 * pointing along +y: its motion ax x u is +z) and on no other part. */
#include <math.h>

#include "check.h"
#include "scene.h"
#include "sim/sim.h"

int main(void) {
  bm_sim_def def = bm_sim_def_default();
  def.threads = 1;
  def.dt_s = 1e-6;
  def.duration_s = 0.012;
  def.slurry.enabled = 0;
  def.default_interaction.friction = 0.5;
  def.default_interaction.rolling_friction = 0.0;
  def.stats.warmup_s = 0.0;
  def.mill.enabled = 1;
  def.mill.speed_rpm = 0.0;
  def.mill.n_pin_rows = 1;
  def.mill.pin_rows[0] = (bm_pin_row_def){.axial_m = 0.030, .count = 1, .angle_deg = 0.0};
  const double r = 1e-3, v0 = 0.1, top = 0.5 * def.mill.pin_diameter_m;
  static bm_bead_def bead;
  bead.diameter_m = 2.0 * r;
  bead.position_m[0] = 0.030;
  bead.position_m[1] = 0.027;
  bead.position_m[2] = top + r; /* touching, not pressed: gravity presses it */
  bead.velocity_m_s[1] = v0;
  def.beads = &bead;
  def.n_beads = 1;
  bm_sim *s = scene_create(&def);
  bm_sim_step(s, 12000);
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING || bm_sim_status(s) == BM_STATUS_FINISHED);
  const double m = 1.0 / s->beads.inv_mass[0], expect = m * v0 * v0 / 7.0;
  const double v = s->beads.v[1];
  printf("  speed at the end %.6g m/s, 5/7 v0 = %.6g m/s\n", v, 5.0 / 7.0 * v0);
  CHECK_REL(v, 5.0 / 7.0 * v0, 2e-5); /* measured 3.7e-6 */

  bm_wear_part_summary ps[8];
  const int n = bm_sim_wear_parts(s, ps, 8);
  CHECK(n == 2 && !strcmp(ps[0].name, "shaft") && !strcmp(ps[1].name, "pin1"));
  bm_collision_summary cs;
  bm_sim_collision_summary(s, &cs);
  const double work = ps[1].tangential_power_w * cs.measured_s;
  printf("  tangential work on pin1 %.6g J, m v0^2 / 7 = %.6g J (window %.6g s)\n", work, expect, cs.measured_s);
  CHECK_REL(work, expect, 5e-4); /* measured 1.8e-4 */
  CHECK(ps[0].tangential_power_w == 0.0 && ps[0].onsets_per_s == 0.0);

  /* every quantum in the pin's angle-0 side bins, along its path 27..28 mm
   * from the axis: bin 1 of 6 over 25..37 mm */
  const int64_t *sums = bm_wear_window(&s->wear, 0);
  const bm_wear_part *pin = &s->wear.parts[1];
  int64_t in_top = 0, elsewhere = 0;
  for (int b = 0; b < s->wear.n_bins; ++b) {
    const int64_t q = sums[BM_WEAR_CELLS * b + BM_WEAR_TANGENTIAL];
    const int top_bin = b == pin->first_bin + 1 * BM_WEAR_AROUND + 0;
    if (top_bin) in_top += q;
    else elsewhere += q != 0;
    if (top_bin) CHECK(sums[BM_WEAR_CELLS * b + BM_WEAR_ONSETS] == 1);
  }
  const bm_wear_bin *tb = &s->wear.bins[pin->first_bin + BM_WEAR_AROUND];
  printf("  top bin at %.4g mm, %.4g deg: %lld quanta; %lld other bins with any\n", 1e3 * tb->along_m,
         tb->angle_deg, (long long)in_top, (long long)elsewhere);
  CHECK(tb->angle_deg == 0.0 && tb->along_m > 0.027 && tb->along_m < 0.029);
  CHECK(elsewhere == 0 && in_top > 0);
  bm_sim_free(s);
  return check_summary("test_wear");
}
