/* Fuzz the checkpoint and settled-bed loaders (bm_sim_create_from_checkpoint,
 * bm_sim_create_from_bed) with the definition of examples/two_beads.yaml.
 * The files are gzip: the input is what they hold inflated, so the fuzzer
 * works on the loader's own format and not on zlib's; it is written as a
 * gzip file here with a right CRC-32. An input starting with the two gzip
 * magic bytes is written as it is (the damaged-file paths). */
#include "fuzz.h"

#include <zlib.h>

#include "beadmill/case.h"
#include "beadmill/checkpoint.h"

#ifndef BM_SOURCE_DIR
#error "BM_SOURCE_DIR: the source tree, for examples/two_beads.yaml"
#endif

static bm_case *the_case;

static void case_free(void) { bm_case_free(the_case); }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!the_case) {
    bm_error err = {0};
    the_case = bm_case_load(BM_SOURCE_DIR "/examples/two_beads.yaml", NULL, 0, &err);
    if (!the_case) {
      fprintf(stderr, "fuzz_checkpoint: %s\n", err.message);
      abort();
    }
    atexit(case_free);
  }
  const char *path;
  if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
    path = fuzz_file(0, "checkpoint.bin", data, size);
  } else {
    path = fuzz_file(0, "checkpoint.bin", NULL, 0);
    gzFile gz = gzopen(path, "wb1");
    if (!gz || (size && gzfwrite(data, 1, size, gz) != size) || gzclose(gz) != Z_OK) abort();
  }
  const bm_sim_def *def = bm_case_sim_def(the_case);
  bm_error err = {0};
  bm_sim *s = bm_sim_create_from_checkpoint(def, path, &err);
  if (!s && !err.message[0]) abort();
  bm_sim_free(s);
  err.message[0] = '\0';
  s = bm_sim_create_from_bed(def, path, &err);
  if (!s && !err.message[0]) abort();
  bm_sim_free(s);
  return 0;
}
