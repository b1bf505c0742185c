/* Fuzz the size-data CSV reader of `beadmill fit` (bm_size_data_read). */
#include "fuzz.h"

#include "beadmill/kinetics.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file(0, "sizes.csv", data, size);
  bm_size_data d;
  bm_error err = {0};
  if (bm_size_data_read(path, &d, &err) == BM_OK)
    bm_size_data_free(&d);
  else if (!err.message[0])
    abort();
  return 0;
}
