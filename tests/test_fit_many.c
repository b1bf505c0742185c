/* `fit` with many conditions: memory linear in their number, and a fit that
 * fails after writing says what it left. Before, the K_p-vs-speed picture
 * took 3 n^2 numbers (96 MB for 2,000 conditions, 9.6 GB for 20,000, where
 * it failed after writing fits.csv and fits.json without saying so). The
 * memory is the process's peak of address space (VmPeak: what it allocated,
 * touched or not) in a child per count. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "beadmill/kinetics.h"
#include "beadmill/plot.h"
#include "check.h"

static char dir[64];

/* n conditions of one bead diameter at distinct speeds, D50 at 0, 5, 20 min
 * (Eq. 8 with K_p rising with speed): path */
static const char *write_data(int n) {
  static char path[128];
  snprintf(path, sizeof path, "%s/many%d.csv", dir, n);
  FILE *f = fopen(path, "w");
  fprintf(f, "condition,speed_rpm,bead_diameter_mm,time_min,D50_um\n");
  for (int c = 0; c < n; ++c) {
    const double speed = 500 + 0.5 * c, k = 0.1 + 1e-5 * speed;
    const double t[3] = {0, 5, 20};
    for (int i = 0; i < 3; ++i)
      fprintf(f, "c%d,%g,2,%g,%.6f\n", c, speed, t[i], 4 + 46 * exp(-k * pow(60 * t[i], 0.25)));
  }
  fclose(f);
  return path;
}

/* VmPeak of this process, kB */
static long vm_peak_kb(void) {
  FILE *f = fopen("/proc/self/status", "r");
  char line[256];
  long kb = -1;
  while (f && fgets(line, sizeof line, f))
    if (sscanf(line, "VmPeak: %ld kB", &kb) == 1) break;
  if (f) fclose(f);
  return kb;
}

/* fit of n conditions in a child; its VmPeak, kB (-1: the fit failed) */
static long fit_peak(int n) {
  const char *data = write_data(n);
  int fd[2];
  if (pipe(fd)) return -1;
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    char out[128];
    snprintf(out, sizeof out, "%s/fit%d", dir, n);
    bm_fit_options o = bm_fit_options_default();
    o.data_path = data;
    bm_fit_result res;
    bm_error err = {0};
    long kb = bm_kinetics_fit(&o, out, &res, &err) == BM_OK && res.table.n_conditions == n ? vm_peak_kb() : -1;
    if (kb < 0) fprintf(stderr, "fit of %d: %s\n", n, err.message);
    bm_fit_result_free(&res);
    if (write(fd[1], &kb, sizeof kb) != sizeof kb) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  long kb = -1;
  if (read(fd[0], &kb, sizeof kb) != sizeof kb) kb = -1;
  close(fd[0]);
  waitpid(pid, NULL, 0);
  return kb;
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/bm_fit_many_XXXXXX");
  if (!mkdtemp(dir)) return 1;
#if defined(__SANITIZE_ADDRESS__)
  const int asan = 1; /* its shadow memory is address space too: the peak says nothing */
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  const int asan = 1;
#else
  const int asan = 0;
#endif
#else
  const int asan = 0;
#endif
  /* 1. 500, 1,000 and 2,000 conditions complete; the memory each added
   * condition takes does not grow with their number (3 n^2 numbers gave 6,
   * 24 and 96 MB: the second step 4 times the first) */
  const int ns[3] = {500, 1000, 2000};
  long kb[3];
  for (int i = 0; i < 3; ++i) {
    kb[i] = fit_peak(ns[i]);
    printf("%d conditions: VmPeak %ld kB\n", ns[i], kb[i]);
    CHECK(kb[i] > 0);
  }
  if (!asan && kb[0] > 0 && kb[1] > 0 && kb[2] > 0) {
    const double low = (double)(kb[1] - kb[0]) / (ns[1] - ns[0]), high = (double)(kb[2] - kb[1]) / (ns[2] - ns[1]);
    printf("  kB per condition: %.2f from %d to %d, %.2f from %d to %d\n", low, ns[0], ns[1], high, ns[1], ns[2]);
    /* linear: the same slope (a page or so of noise: 8 kB over 1,000);
     * quadratic: the second slope twice the first, 72 kB per condition */
    CHECK(high <= 1.5 * fmax(low, 0.0) + 8.0);
    CHECK(high < 20.0);
  } else if (asan) {
    printf("  (AddressSanitizer build: the address-space peaks are not compared)\n");
  }
  /* 2. a fit that fails after writing says what it left: its fits.json
   * blocked (a folder in its place), then, where pictures are drawn, its
   * last picture */
  for (int which = 0; which < 2; ++which) {
    if (which == 1 && !bm_plot_available()) {
      printf("built without cairo: no pictures to block\n");
      break;
    }
    char out[128], block[192];
    snprintf(out, sizeof out, "%s/blocked%d", dir, which);
    mkdir(out, 0755);
    snprintf(block, sizeof block, "%s/%s", out, which ? "kp_vs_speed_D50.png" : "fits.json");
    mkdir(block, 0755);
    bm_fit_options o = bm_fit_options_default();
    o.data_path = write_data(20);
    o.force = 1;
    bm_fit_result res;
    bm_error err = {0};
    bm_error_code rc = bm_kinetics_fit(&o, out, &res, &err);
    printf("blocked %s: %d: %s\n", which ? "picture" : "fits.json", rc, err.message);
    CHECK(rc != BM_OK);
    char want[256];
    if (which)
      snprintf(want, sizeof want, "(%s holds fits.csv and fits.json of this fit, whole, and 1 picture; the "
               "other pictures were not drawn)", out);
    else
      snprintf(want, sizeof want, "(%s holds fits.csv of this fit, whole; fits.json and the pictures were "
               "not written)", out);
    CHECK(strstr(err.message, want) != NULL);
    bm_fit_result_free(&res);
    rmdir(block);
  }
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd)) return 1;
  return check_summary("test_fit_many");
}
