/* report.html from crafted folders: the figures of summary.json shown (old
 * and new key names alike), a warning box for a run that is not steady, and
 * every hostile text (case path, status, kinds, CSV cells, file names) escaped
 * in the source, links percent-encoded, no script element. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "beadmill/report.h"
#include "check.h"

#define EVIL "<script>alert(1)</script>'\""
#define EVIL_JSON "<script>alert(1)</script>'\\\""
#define EVIL_CSV "<script>alert(1)</script>'\"\"" /* a quote doubled in a quoted field */
#define EVIL_HTML "&lt;script&gt;alert(1)&lt;/script&gt;&#39;&quot;"

static char dir[64];

static void put(const char *name, const char *text) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static char *page(const char *sub) {
  char path[256];
  snprintf(path, sizeof path, "%s/%s/report.html", dir, sub);
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  static char buf[1 << 17];
  buf[fread(buf, 1, sizeof buf - 1, f)] = '\0';
  fclose(f);
  return buf;
}

static int has(const char *text, const char *s) { return text && strstr(text, s) != NULL; }

/* no <script in any case: the only way markup could run */
static int no_script(const char *text) {
  for (const char *p = text; p && *p; ++p)
    if (!strncasecmp(p, "<script", 7)) return 0;
  return 1;
}

static const char *summary_old =
    "{\"status\": \"finished\", \"case\": \"cases/" EVIL_JSON ".yaml\", \"beads\": 637, \"dt_s\": 1.1e-06,\n"
    " \"simulated_time_s\": 0.003, \"agitator_speed_rpm\": 1200, \"slurry_enabled\": 1, \"steady\": false,\n"
    " \"E_w_J_per_kg_s\": 953.24, \"E_w_stderr\": 12.5, \"E_w_normal_J_per_kg_s\": 415.3, \"E_w_normal_stderr\": 3.25,\n"
    " \"power_W\": 3.6308, \"power_stderr_W\": 0.125, \"torque_Nm\": 0.028893,\n"
    " \"E_w_by_kind\": {\"bead\": 673.51, \"" EVIL_JSON "\": 45.04},\n"
    " \"collisions_per_s\": {\"bead\": 1123600, \"" EVIL_JSON "\": 307530},\n"
    " \"E_w_share_above_J\": {\"1e-08\": 0.9999, \"1e-06\": 0.99},\n"
    " \"chamber_force_N\": [0.5, 0.25, -2.125]}\n";

static const char *summary_new =
    "{\"status\": \"interrupted\", \"case\": \"x.yaml\", \"beads\": 10, \"steady\": true,\n"
    " \"E_w_J_per_kg_s\": 50110, \"E_w_stderr_J_per_kg_s\": 170.5, \"E_w_normal_stderr_J_per_kg_s\": 57.5,\n"
    " \"E_w_by_kind_J_per_kg_s\": {\"bead\": 36361}, \"collisions_per_s\": {\"bead\": 1.5e8},\n"
    " \"chamber_force_lab_N\": [1.5, 2.5, -8.25], \"slurry_enabled\": false}\n";

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/bm_test_report_XXXXXX");
  if (!mkdtemp(dir)) return 1;
  char path[256];
  const char *subs[] = {"old", "new", "study", "study/c1", "empty"};
  for (int i = 0; i < 5; ++i) {
    snprintf(path, sizeof path, "%s/%s", dir, subs[i]);
    mkdir(path, 0755);
  }
  bm_error err = {0};

  /* a run folder of the old key names, hostile texts and file names */
  put("old/summary.json", summary_old);
  put("old/config.yaml", "chamber:\n  enabled: true\n  diameter_mm: 85\n  length_mm: 80\nbeads:\n  diameter_mm: 3\n"
                         "  material: zirconia\nagitator:\n  pin_rows: [{count: 3}, {count: 3}]\n  discs: []\n");
  put("old/ew.png", "not really a PNG");
  put("old/x\" onerror=\"alert(1).png", "");
  put("old/javascript:alert(1).csv", "");
  CHECK(bm_report_run((snprintf(path, sizeof path, "%s/old", dir), path), &err) == BM_OK);
  const char *t = page("old");
  CHECK(t != NULL);
  CHECK(no_script(t));
  CHECK(has(t, "cases/" EVIL_HTML ".yaml"));                     /* the case path, as text */
  CHECK(has(t, "<th>" EVIL_HTML "</th>"));                        /* a kind */
  CHECK(has(t, "953.24 &plusmn; 12") && has(t, "415.3 &plusmn; 3.2")); /* E_w +- its old-named error */
  CHECK(has(t, "3.6308 &plusmn; 0.12") && has(t, "0.028893"));
  CHECK(has(t, "0.5, 0.25, -2.125"));                             /* chamber_force_N */
  CHECK(has(t, "99.99 %") && has(t, "637, 3 mm, zirconia"));
  CHECK(has(t, "2 pin rows (6 pins)"));
  CHECK(has(t, "class=\"warn\"") && has(t, "not steady"));
  CHECK(has(t, "<img src=\"ew.png\""));
  CHECK(has(t, "src=\"x%22%20onerror%3D%22alert%281%29.png\""));  /* a file name cannot leave its attribute */
  CHECK(has(t, "href=\"javascript%3Aalert%281%29.csv\""));         /* ... nor become a scheme */
  CHECK(has(t, "href=\"summary.json\"") && has(t, "href=\"config.yaml\""));
  CHECK(!has(t, "http://") && !has(t, "https://"));

  /* the new key names and true/false flags */
  put("new/summary.json", summary_new);
  CHECK(bm_report_run((snprintf(path, sizeof path, "%s/new", dir), path), &err) == BM_OK);
  t = page("new");
  CHECK(has(t, "50110 &plusmn; 170") && has(t, "1.5, 2.5, -8.25") && has(t, "<td>off</td>"));
  CHECK(has(t, "<td class=\"n\">36361</td>"));
  CHECK(has(t, "did not finish: status interrupted"));

  /* a folder without results still gets a page, with the reason */
  CHECK(bm_report_run((snprintf(path, sizeof path, "%s/empty", dir), path), &err) == BM_OK);
  CHECK(has(page("empty"), "No results"));

  /* a study: the table's cells as text, the condition linking to its page */
  put("study/study.csv", "condition,agitator.speed_rpm,state,E_w_J_per_kg_s\nc1,1200,done,953.24\n"
                         "\"" EVIL_CSV ",x\",\"a\"\"b\",done,1\n../old,1,done,2\n");
  put("study/study.json", "{\"study\": \"s/" EVIL_JSON ".yaml\", \"case\": \"c.yaml\", \"set\": [\"" EVIL_JSON "\"],\n"
                          " \"conditions\": [{\"condition\": \"c1\", \"state\": \"done\", \"status\": \"finished\", "
                          "\"steady\": false}]}\n");
  put("study/ew_speed.png", "");
  put("study/c1/summary.json", summary_new);
  CHECK(bm_report_folder((snprintf(path, sizeof path, "%s/study", dir), path), &err) == BM_OK);
  t = page("study");
  CHECK(no_script(t));
  CHECK(has(t, "<th><a href=\"c1/report.html\">c1</a></th>"));   /* its run page made too */
  CHECK(page("study/c1") && has(page("study/c1"), "50110"));
  t = page("study");
  CHECK(has(t, "<th>" EVIL_HTML ",x</th><td>a&quot;b</td>"));     /* quoted CSV cells */
  CHECK(has(t, "<th>../old</th>"));                               /* no link out of the study */
  CHECK(has(t, "s/" EVIL_HTML ".yaml") && has(t, "<code>" EVIL_HTML "</code>"));
  CHECK(has(t, "<img src=\"ew_speed.png\"") && has(t, "1 not steady"));

  if (!check_failures) {
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd)) return 1;
  } else {
    printf("pages left in %s\n", dir);
  }
  return check_summary("test_report");
}
