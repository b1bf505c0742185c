/* Checkpoints of other formats are refused with a message that says why,
 * naming the file: made from a real checkpoint (gunzipped, changed, gzipped
 * again with zlib, so the gzip check holds and only the content is foreign):
 * - an older format (the magic's version one lower),
 * - the other byte order (the header's fields byte-swapped, as a big-endian
 *   machine writes them),
 * - another build's record sizes (the statistics' record 8 bytes longer),
 * - not a checkpoint at all (a gzip file of text),
 * - the right content not gzipped (an older beadmill's plain file).
 * And the unchanged content gzipped again by zlib loads and runs on (so the
 * changes above, not the recompression, are what is refused). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "gunzip.h"
#include "scene.h"

/* The header's fields the test changes (src/sim/checkpoint.c, ckpt_header). */
enum { OFF_MAGIC = 0, OFF_BYTE_ORDER = 8, OFF_N_BEADS = 12, OFF_STATS_BYTES = 32, HEADER_INTS = 13 };

static int write_file(const char *path, const unsigned char *b, long n, int gzipped) {
  if (gzipped) {
    gzFile gz = gzopen(path, "wb");
    int ok = gz && gzwrite(gz, b, (unsigned)n) == (int)n;
    return gz && gzclose(gz) == Z_OK && ok ? 0 : -1;
  }
  FILE *f = fopen(path, "wb");
  int ok = f && fwrite(b, 1, (size_t)n, f) == (size_t)n;
  return f && fclose(f) == 0 && ok ? 0 : -1;
}

static void swap4(unsigned char *p) {
  unsigned char t = p[0];
  p[0] = p[3];
  p[3] = t;
  t = p[1];
  p[1] = p[2];
  p[2] = t;
}

/* The file made from content b refused, with a message naming it that holds want. */
static void refused(const bm_sim_def *def, const char *path, const unsigned char *b, long n,
                    int gzipped, const char *what, const char *want) {
  CHECK(write_file(path, b, n, gzipped) == 0);
  bm_error err;
  bm_sim *s = bm_sim_create_from_checkpoint(def, path, &err);
  printf("  %s: %s\n", what, s ? "ACCEPTED" : err.message);
  CHECK(s == NULL);
  if (s) {
    bm_sim_free(s);
    return;
  }
  CHECK(err.code == BM_ERR_IO);
  CHECK(strstr(err.message, path) != NULL);
  CHECK(strstr(err.message, want) != NULL);
}

int main(void) {
  char path[] = "/tmp/bm_test_checkpoint_formats_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  bm_sim_def def = scene_def(0.8, 0.3);
  def.gravity_m_s2[2] = -9.81;
  def.dt_s = 1e-6;
  def.fill = (bm_fill_def){.count = 100, .diameter_m = 2e-3, .box_min_m = {0, 0, 0},
                           .box_max_m = {0.02, 0.02, 0.02}, .speed_m_s = 0.5};
  scene_box(&def, 0.02, 0);
  bm_sim *a = scene_create(&def);
  bm_sim_step(a, 500);
  bm_error err;
  CHECK(bm_sim_write_checkpoint(a, path, &err) == BM_OK);
  unsigned char *b = NULL;
  const long n = test_gunzip(path, &b);
  CHECK(n > 64 && memcmp(b, "BMCKPT", 6) == 0);
  printf("  checkpoint %.8s, %ld bytes of content\n", (const char *)b, n);
  unsigned char *c = malloc((size_t)n);
  uint32_t order;
  memcpy(&order, b + OFF_BYTE_ORDER, 4);
  int32_t beads;
  memcpy(&beads, b + OFF_N_BEADS, 4);
  CHECK(order == 0x01020304u && beads == 100); /* the layout this test assumes */

  /* the content as it is, gzipped again here: loads and goes on as a */
  CHECK(write_file(path, b, n, 1) == 0);
  bm_sim *back = bm_sim_create_from_checkpoint(&def, path, &err);
  CHECK(back != NULL);
  if (back) {
    bm_sim_step(a, 200);
    bm_sim_step(back, 200);
    CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(back), sizeof(double) * 300) == 0);
    bm_sim_free(back);
  } else {
    fprintf(stderr, "%s\n", err.message);
  }

  memcpy(c, b, (size_t)n);
  c[OFF_MAGIC + 7] = (unsigned char)(c[OFF_MAGIC + 7] == '0' ? '9' : c[OFF_MAGIC + 7] - 1);
  if (c[OFF_MAGIC + 7] == '9') c[OFF_MAGIC + 6] = (unsigned char)(c[OFF_MAGIC + 6] - 1);
  char older[32];
  snprintf(older, sizeof older, "format %.2s", (const char *)c + 6);
  refused(&def, path, c, n, 1, "an older format", older);
  { /* the settled beds' loader reads the same format: refused alike */
    bm_sim *bed = bm_sim_create_from_bed(&def, path, &err);
    printf("  an older format as a bed: %s\n", bed ? "ACCEPTED" : err.message);
    CHECK(bed == NULL && strstr(err.message, older) != NULL);
    bm_sim_free(bed);
  }

  memcpy(c, b, (size_t)n);
  for (int k = 0; k < HEADER_INTS; ++k) swap4(c + OFF_BYTE_ORDER + 4 * k);
  refused(&def, path, c, n, 1, "the other byte order", "other byte order");

  memcpy(c, b, (size_t)n);
  int32_t stats;
  memcpy(&stats, c + OFF_STATS_BYTES, 4);
  stats += 8;
  memcpy(c + OFF_STATS_BYTES, &stats, 4);
  refused(&def, path, c, n, 1, "another build's statistics record", "another build");

  const char text[] = "time_s,id,x_m\n0,0,0.001\n";
  refused(&def, path, (const unsigned char *)text, (long)strlen(text), 1, "a gzipped CSV", "not a beadmill checkpoint");

  refused(&def, path, b, n, 0, "the content not gzipped", "gzip");

  free(b);
  free(c);
  bm_sim_free(a);
  unlink(path);
  return check_summary("test_checkpoint_formats");
}
