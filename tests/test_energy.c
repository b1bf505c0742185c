/* With e = 1 and no friction the total energy (kinetic plus the elastic
 * energy held in active contacts) of a box of colliding beads stays within
 * 1e-3 over more than 1000 collisions. */
#include "check.h"
#include "scene.h"

int main(void) {
  bm_sim_def def = scene_def(1.0, 0.0);
  const double L = 0.02;
  def.dt_s = 2e-7; /* about 60 steps per contact at 2 m/s */
  def.record_contacts = 1;
  def.fill = (bm_fill_def){.count = 400, .diameter_m = 2e-3, .box_min_m = {0, 0, 0},
                           .box_max_m = {L, L, L}, .speed_m_s = 1.0};
  scene_box(&def, L, 1);
  bm_sim *s = scene_create(&def);
  bm_energy e0 = bm_sim_energy(s);
  const double total0 = e0.kinetic_translational + e0.kinetic_rotational + e0.elastic;
  double worst = 0.0;
  size_t collisions = 0, bead_bead = 0;
  for (int k = 0; k < 400 && collisions < 3000; ++k) {
    bm_sim_step(s, 250);
    size_t nrec;
    const bm_contact_record *r = bm_sim_take_contact_records(s, &nrec);
    collisions += nrec;
    for (size_t q = 0; q < nrec; ++q) bead_bead += r[q].b >= 0;
    bm_energy e = bm_sim_energy(s);
    double total = e.kinetic_translational + e.kinetic_rotational + e.elastic;
    double dev = fabs(total - total0) / total0;
    if (dev > worst) worst = dev;
  }
  printf("  %zu collisions (%zu bead-bead) in %.4g s, worst relative energy change %.3e\n",
         collisions, bead_bead, bm_sim_time(s), worst);
  CHECK(collisions >= 1000);
  CHECK(bead_bead >= 1000);
  CHECK(worst <= 2e-5); /* measured 5.1e-6 */
  CHECK(bm_sim_status(s) == BM_STATUS_RUNNING);
  bm_sim_free(s);
  return check_summary("test_energy");
}
