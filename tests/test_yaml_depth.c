/* Deeply nested YAML and JSON ([[[...]]] of 100,000 and 200,000 levels, 200 and
 * 400 KB) are refused at the depth limit while parsing: the error names the
 * file, the line where the limit is crossed and the limit, and the work done
 * does not grow with the depth (the same number of parser events for both
 * depths). Before the check, libyaml loaded the whole document first, in time
 * growing with the square of the depth (100,000 levels: 80 s). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "beadmill/case.h"
#include "check.h"

#if defined(__has_include)
#if __has_include("core/yaml_depth.h")
#include "core/json.h"
#include "core/yaml_depth.h"
#define HAVE_DEPTH_CHECK 1
#endif
#endif

enum { PER_LINE = 10, LIMIT = 64 };

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* head, then depth '[' ten to a line (the lines indented), then as many ']' */
static char *deep_text(const char *head, long depth) {
  size_t n = strlen(head) + (size_t)depth * 2 + (size_t)depth / PER_LINE * 5 + 8;
  char *s = malloc(n), *p = s;
  if (!s) return NULL;
  p += sprintf(p, "%s", head);
  for (long i = 0; i < depth; ++i) {
    *p++ = '[';
    if ((i + 1) % PER_LINE == 0) p += sprintf(p, "\n    "); /* indented under its key */
  }
  for (long i = 0; i < depth; ++i) *p++ = ']';
  *p++ = '\n';
  *p = '\0';
  return s;
}

int main(void) {
  /* The case: root mapping (depth 0), run (1), x (the first '[', depth 2): the
   * k-th '[' is at depth k + 1, so the 64th passes the limit of 64 levels. It
   * lies on line 3 + (64 - 1) / 10 = 9 (the brackets start on line 3). */
  const char *head = "run:\n  x:\n    ";
  const int want_line = 3 + (LIMIT - 1) / PER_LINE;
  char want[64];
  snprintf(want, sizeof want, "deep.yaml:%d: run.x.0.", want_line);
  double t_case[2];
  long events[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    long depth = 100000L << k;
    char *text = deep_text(head, depth);
    CHECK(text != NULL);
    if (!text) return 1;
    bm_error err = {0};
    double t0 = now_s();
    bm_case *c = bm_case_load_string(text, "deep.yaml", NULL, 0, &err);
    t_case[k] = now_s() - t0;
    printf("depth %ld (%zu bytes): %.4f s: %s\n", depth, strlen(text), t_case[k], err.message);
    CHECK(c == NULL);
    bm_case_free(c);
    CHECK(strstr(err.message, want) != NULL);
    CHECK(strstr(err.message, "nesting deeper than 64 levels") != NULL);
    /* a guard only (the measured time is a few milliseconds): the real check
     * is the event count below */
    CHECK(t_case[k] < 2.0);
#ifdef HAVE_DEPTH_CHECK
    bm_yaml_depth d;
    CHECK(bm_yaml_depth_check(text, strlen(text), LIMIT, &d) == 0);
    events[k] = d.events;
    printf("  parser events consumed: %ld, refused at line %d, path %s\n", d.events, d.line, d.path);
    CHECK(d.too_deep == 1 && d.line == want_line);
    /* stream, document, the two mappings' start and two keys, 64 '[' */
    CHECK(d.events == 2 + 2 + 2 + LIMIT);
#endif
    free(text);
  }
  /* twice the depth: the same work, not four times */
  CHECK(events[0] == events[1]);
  printf("time at 2x depth / time at 1x: %.2f (was ~4 when the document was loaded first)\n",
         t_case[1] / (t_case[0] > 0 ? t_case[0] : 1e-9));

  /* a --set value nests too: "--set KEY: nesting deeper ..." */
  {
    char *val = deep_text("run.x=", 200000);
    const char *ov[1] = {val};
    bm_error err = {0};
    double t0 = now_s();
    bm_case *c = bm_case_load_string("run:\n  duration_s: 1e-3\n", "s.yaml", ov, 1, &err);
    double t = now_s() - t0;
    printf("--set of depth 200000: %.4f s: %.80s...\n", t, err.message);
    CHECK(c == NULL);
    bm_case_free(c);
    CHECK(strncmp(err.message, "--set run.x.0.0.", 16) == 0);
    CHECK(strstr(err.message, "nesting deeper than 64 levels") != NULL);
    CHECK(t < 2.0);
    free(val);
  }
  /* a nesting within the limit still loads (the limit is not off by one):
   * 63 '[' under run.x put the innermost (empty) list at depth 64 */
  {
    char *text = deep_text("run:\n  x:\n    ", 63);
    bm_error err = {0};
    bm_case *c = bm_case_load_string(text, "ok.yaml", NULL, 0, &err);
    /* run.x is no key of the case: the reader gets past the nesting to say so */
    printf("64 levels under run.x: %s\n", err.message);
    CHECK(c == NULL && strstr(err.message, "nesting") == NULL && strstr(err.message, "run.x") != NULL);
    bm_case_free(c);
    free(text);
  }
#ifdef HAVE_DEPTH_CHECK
  /* the JSON reader (summary.json, study.json, fits.json, model.json) */
  {
    char *text = deep_text("{\"a\":\n", 200000);
    char path[] = "/tmp/bm_deep_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    bm_json j;
    bm_error err = {0};
    double t0 = now_s();
    int rc = bm_json_load(&j, path, &err);
    double t = now_s() - t0;
    printf("JSON of depth 200000: %.4f s: %s\n", t, err.message);
    CHECK(rc == BM_ERR_DATA);
    /* the mapping is depth 0, the k-th '[' depth k: the 65th passes, on line 2 + 64 / 10 */
    char w[80];
    snprintf(w, sizeof w, ":%d: not valid JSON: nesting deeper than 64 levels", 2 + LIMIT / PER_LINE);
    CHECK(strstr(err.message, w) != NULL);
    CHECK(t < 2.0);
    if (!rc) bm_json_free(&j);
    remove(path);
    free(text);
  }
#endif
  return check_summary("test_yaml_depth");
}
