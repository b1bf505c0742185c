/* Fuzz the JSON readers of what beadmill reads back: fits.json
 * (bm_kp_table_read), model.json (bm_kp_model_read), a run's summary.json
 * (bm_kp_run_read, beside a fixed config.yaml) and a study folder's
 * study.json (bm_study_folder_runs). The same input goes to each. */
#include "fuzz.h"

#include "beadmill/kinetics.h"
#include "beadmill/study.h"

static const char config[] =
    "agitator:\n  speed_rpm: 1200\nbeads:\n  diameter_mm: 2\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file(0, "input.json", data, size);
  bm_error err = {0};
  bm_kp_table t;
  if (bm_kp_table_read(path, &t, &err) == BM_OK) bm_kp_table_free(&t);
  bm_kp_model m;
  if (bm_kp_model_read(path, &m, &err) == BM_OK) bm_kp_model_free(&m);

  fuzz_file(1, "summary.json", data, size);
  fuzz_file(2, "config.yaml", (const uint8_t *)config, sizeof config - 1);
  bm_kp_run r;
  (void)bm_kp_run_read(fuzz_dir(), BM_ENERGY_TOTAL, &r, &err);
  (void)bm_kp_run_read(fuzz_dir(), BM_ENERGY_NORMAL, &r, &err);

  fuzz_file(3, "study.json", data, size);
  char **dirs = NULL;
  int n = 0;
  if (bm_study_folder_runs(fuzz_dir(), &dirs, &n, &err) >= 0) free(dirs); /* one block */
  return 0;
}
