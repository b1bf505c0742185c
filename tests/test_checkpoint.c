/* A run stopped at a checkpoint and restarted continues bit for bit: same
 * positions, velocities, spins and contact records as the run that never
 * stopped. A damaged checkpoint is refused (truncated; one bit changed
 * anywhere; two beads with one id; not gzip). */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "gunzip.h"
#include "scene.h"

/* A file's bytes (malloc'd), their count in *n; NULL when unreadable. */
static unsigned char *read_bytes(const char *path, long *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  *n = ftell(f);
  rewind(f);
  unsigned char *b = malloc(*n > 0 ? (size_t)*n : 1);
  if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) {
    free(b);
    b = NULL;
  }
  fclose(f);
  return b;
}

/* A squeezed lattice bed in a box: every neighbour pair touches from the
 * start, and random velocities load the tangential springs. */
static bm_bead_def beads[512];

static bm_sim_def bed(void) {
  bm_sim_def def = bm_sim_def_default();
  def.threads = 2;
  def.record_contacts = 1;
  def.default_interaction.rolling_friction = 0.02;
  const double d = 2e-3, a = 0.9995 * d;
  unsigned seed = 12345;
  for (int i = 0; i < 512; ++i) {
    int ix = i % 8, iy = (i / 8) % 8, iz = i / 64;
    bm_bead_def *bd = &beads[i];
    memset(bd, 0, sizeof *bd);
    bd->diameter_m = d;
    bd->position_m[0] = 0.5 * d + ix * a;
    bd->position_m[1] = 0.5 * d + iy * a;
    bd->position_m[2] = 0.5 * d + iz * a;
    for (int k = 0; k < 3; ++k) {
      seed = seed * 1103515245u + 12345u;
      bd->velocity_m_s[k] = 0.2 * ((double)(seed >> 8) / 16777216.0 - 0.5);
    }
  }
  def.beads = beads;
  def.n_beads = 512;
  const double L = 8 * a + 0.0004 * d;
  scene_box(&def, L, 0);
  return def;
}

int main(void) {
  char path[] = "/tmp/bm_test_checkpoint_XXXXXX";
  int fd = mkstemp(path);
  CHECK(fd >= 0);
  close(fd);
  const int64_t half = 2000;
  bm_sim_def def = bed();

  bm_sim *a = scene_create(&def);
  bm_sim_step(a, half);
  size_t na;
  bm_sim_take_contact_records(a, &na);
  bm_sim_step(a, half);
  const bm_contact_record *ra = bm_sim_take_contact_records(a, &na);

  bm_sim *b = scene_create(&def);
  bm_sim_step(b, half);
  size_t nb;
  bm_sim_take_contact_records(b, &nb);
  bm_error err;
  CHECK(bm_sim_write_checkpoint(b, path, &err) == 0);
  const int n_ids = bm_sim_bead_count(b);
  int32_t *ids = malloc(sizeof(int32_t) * (size_t)n_ids);
  memcpy(ids, bm_sim_ids(b), sizeof(int32_t) * (size_t)n_ids);
  int64_t touching_before;
  bm_sim_contact_counts(b, &touching_before, NULL);
  bm_sim_free(b);
  b = bm_sim_create_from_checkpoint(&def, path, &err);
  CHECK(b != NULL);
  if (!b) {
    fprintf(stderr, "%s\n", err.message);
    return check_summary("test_checkpoint");
  }
  int64_t touching_after;
  bm_sim_contact_counts(b, &touching_after, NULL);
  printf("  %lld contacts touching at the checkpoint, %lld after reading it\n",
         (long long)touching_before, (long long)touching_after);
  CHECK(touching_before > 100 && touching_after == touching_before);
  CHECK(bm_sim_steps(b) == half);
  bm_sim_step(b, half);
  const bm_contact_record *rb = bm_sim_take_contact_records(b, &nb);
  const int n = bm_sim_bead_count(a);
  const size_t bytes = sizeof(double) * 3 * (size_t)n;
  printf("  %zu contacts finished after the restart (%zu without it)\n", nb, na);
  CHECK(bm_sim_bead_count(b) == n);
  CHECK(bm_sim_time(a) == bm_sim_time(b));
  CHECK(memcmp(bm_sim_positions(a), bm_sim_positions(b), bytes) == 0);
  CHECK(memcmp(bm_sim_velocities(a), bm_sim_velocities(b), bytes) == 0);
  CHECK(memcmp(bm_sim_angular_velocities(a), bm_sim_angular_velocities(b), bytes) == 0);
  CHECK(na > 100 && na == nb);
  size_t differ = 0;
  for (size_t k = 0; k < na && k < nb; ++k)
    if (memcmp(&ra[k], &rb[k], sizeof *ra) != 0) {
      if (!differ++)
        printf("  first difference: %d-%d t %.9g..%.9g vs %d-%d t %.9g..%.9g, ov %g vs %g\n", ra[k].a,
               ra[k].b, ra[k].t_begin_s, ra[k].t_end_s, rb[k].a, rb[k].b, rb[k].t_begin_s,
               rb[k].t_end_s, ra[k].max_overlap_m, rb[k].max_overlap_m);
    }
  printf("  %zu records differ\n", differ);
  CHECK(na == nb && differ == 0);
  bm_sim_free(a);
  bm_sim_free(b);

  /* two beads with the same id (each id in range): refused, as the id ->
   * index map and the id-ordered ParaView frames need each id once */
  unsigned char *file = NULL;
  const long size = test_gunzip(path, &file);
  CHECK(size > 0);
  if (size > 0) {
    const size_t id_bytes = sizeof(int32_t) * (size_t)n_ids;
    long at = -1;
    for (long o = 0; o + (long)id_bytes <= size && at < 0; ++o)
      if (!memcmp(file + o, ids, id_bytes)) at = o;
    CHECK(at >= 0 && ids[0] != ids[1]);
    if (at >= 0) {
      memcpy(file + at + sizeof(int32_t), ids, sizeof(int32_t)); /* bead 1 gets bead 0's id */
      char dup[sizeof path + 8];
      snprintf(dup, sizeof dup, "%s.dup", path);
      gzFile h = gzopen(dup, "wb1");
      CHECK(h && gzfwrite(file, 1, (size_t)size, h) == (size_t)size && gzclose(h) == Z_OK);
      bm_sim *c = bm_sim_create_from_checkpoint(&def, dup, &err);
      CHECK(c == NULL);
      CHECK(err.code == BM_ERR_IO && strstr(err.message, "bead ids") != NULL);
      printf("  duplicate id: %s\n", err.message);
      bm_sim_free(c);
      /* the same content unzipped (what a beadmill before format 07 read):
       * refused, saying it is not gzip */
      FILE *raw = fopen(dup, "wb");
      CHECK(raw && fwrite(file, 1, (size_t)size, raw) == (size_t)size && fclose(raw) == 0);
      c = bm_sim_create_from_checkpoint(&def, dup, &err);
      CHECK(c == NULL && err.code == BM_ERR_IO && strstr(err.message, "not a gzip file"));
      printf("  unzipped: %s\n", err.message);
      bm_sim_free(c);
      remove(dup);
    }
  }
  free(file);
  free(ids);

  /* one bit changed at 12 places from the gzip header's end to the
   * trailer's length: each refused, naming the file (inflate or the CRC-32),
   * or, where deflate has bits that do not change what it inflates to,
   * accepted with the content unchanged */
  unsigned char *orig = NULL;
  const long content = test_gunzip(path, &orig);
  long fsize = 0;
  unsigned char *gzbytes = read_bytes(path, &fsize);
  CHECK(gzbytes && orig && fsize > 100);
  int refused = 0, same = 0;
  for (int k = 0; gzbytes && orig && k < 12; ++k) {
    const long at = 10 + (fsize - 11) * k / 11;
    char bad[sizeof path + 8];
    snprintf(bad, sizeof bad, "%s.bad", path);
    gzbytes[at] ^= 0x04;
    FILE *h = fopen(bad, "wb");
    CHECK(h && fwrite(gzbytes, 1, (size_t)fsize, h) == (size_t)fsize && fclose(h) == 0);
    gzbytes[at] ^= 0x04;
    bm_sim *c = bm_sim_create_from_checkpoint(&def, bad, &err);
    if (!c && err.code == BM_ERR_IO && strstr(err.message, bad)) ++refused;
    if (c) {
      unsigned char *got = NULL;
      const long ng = test_gunzip(bad, &got);
      same += ng == content && !memcmp(got, orig, (size_t)ng);
      free(got);
    }
    printf("  byte %ld of %ld changed: %s\n", at, fsize, c ? "accepted" : err.message);
    bm_sim_free(c);
    remove(bad);
  }
  printf("  %d refused, %d accepted with the same content, of 12\n", refused, same);
  CHECK(refused + same == 12 && refused >= 6);
  free(gzbytes);
  free(orig);

  /* truncate the file: refused with a message naming it */
  CHECK(truncate(path, fsize / 2) == 0);
  bm_sim *c = bm_sim_create_from_checkpoint(&def, path, &err);
  CHECK(c == NULL);
  CHECK(err.code == BM_ERR_IO && strstr(err.message, path) != NULL);
  printf("  damaged: %s\n", err.message);
  remove(path);
  return check_summary("test_checkpoint");
}
