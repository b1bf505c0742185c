/* Fuzz the case reader: the input is the text of a case file (YAML). */
#include "fuzz.h"

#include "beadmill/case.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = fuzz_text(data, size);
  bm_error err = {0};
  bm_case *c = bm_case_load_string(text, "fuzz.yaml", NULL, 0, &err);
  /* a refused case says why */
  if (!c && !err.message[0]) abort();
  bm_case_free(c);
  free(text);
  return 0;
}
