/* Fuzz the --set override parser: each line of the input is one
 * "key=value" override, applied to a small valid case. */
#include "fuzz.h"

#include "beadmill/case.h"

/* examples/two_beads.yaml */
static const char base[] =
    "run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}\n"
    "interactions:\n  default: {restitution: 0.9, friction: 0.2}\n"
    "beads:\n  list:\n"
    "    - {position_m: [0, 0, 0], velocity_m_s: [1, 0, 0], diameter_mm: 2}\n"
    "    - {position_m: [0.0021, 0, 0], velocity_m_s: [-1, 0, 0], diameter_mm: 2}\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  enum { MAX_SETS = 16 };
  char *text = fuzz_text(data, size);
  const char *sets[MAX_SETS];
  int n = 0;
  for (char *p = text; p && *p && n < MAX_SETS;) {
    char *nl = strchr(p, '\n');
    if (nl) *nl = '\0';
    sets[n++] = p;
    p = nl ? nl + 1 : NULL;
  }
  bm_error err = {0};
  bm_case *c = bm_case_load_string(base, "base.yaml", sets, n, &err);
  if (!c && !err.message[0]) abort();
  bm_case_free(c);
  free(text);
  return 0;
}
