/* Checkpoints: the whole state of a run, so it can stop and go on bit for bit.
 *
 * Forces do not depend on when the neighbour list was rebuilt (pairs that do
 * not touch add nothing, and sums run in ascending partner order), so the
 * lists are rebuilt on reading; what must be saved is the beads (with the
 * forces of the last step, used by the next half kick) and the state of every
 * touching contact, and the collision statistics so far (a run that goes on
 * reports the same window as one that never stopped). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beadmill/checkpoint.h"
#include "core/error.h"
#include "core/gzfile.h"
#include "sim/sim.h"

static const char magic[8] = {'B', 'M', 'C', 'K', 'P', 'T', '0', '7'};
static const char trailer[8] = {'B', 'M', 'C', 'K', 'E', 'N', 'D', '.'};
static const uint32_t byte_order = 0x01020304u;

typedef struct ckpt_header {
  char magic[8];
  uint32_t byte_order;
  int32_t n_beads, n_materials, n_walls;
  int32_t n_rows;   /* collision statistics: time-series rows */
  int32_t has_drag; /* per-bead drag work follows */
  int32_t stats_bytes, row_bytes; /* sizes of the statistics' records, checked on reading */
  int32_t n_blocks; /* the auto window's spectra blocks */
  int32_t wear_blocks; /* the wear map's blocks (auto window); its cells: wear_cells */
  int32_t wear_cells;
  uint32_t setup_key; /* a settled bed's: the low 32 bits of its set-up's key; 0: none */
  double dt, time;
  int64_t step;
  int64_t n_bead_contacts, n_wall_contacts;
  int64_t rebuilds; /* decides when beads are next sorted */
  double agitator_angle;
} ckpt_header;

typedef struct ckpt_contact {
  int32_t owner, other;
  double shear[3];
  double fj[3], ti[3], tj[3], pw, work; /* the last step's forces and the work so far */
  bm_contact_track track;
} ckpt_contact;

static int64_t count_touching(const bm_pairlist *l) {
  int64_t c = 0;
  for (int32_t p = 0; p < l->n; ++p) c += l->touching[p];
  return c;
}

/* bead_partners: a bead-bead list (the partner's torque), else bead-wall (the
 * wall's power). The contacts in pair order, from the parts' streams. */
static int write_contacts(gzFile f, const bm_pairlist *l, int bead_partners) {
  for (int part = 0; part < l->n_parts; ++part) {
    const bm_state_stream *st = &l->cur[part];
    int32_t r = 0;
    for (int i = l->part[part]; i < l->part[part + 1]; ++i)
      for (int32_t p = l->start[i]; p < l->start[i + 1]; ++p) {
        if (!l->touching[p]) continue;
        if (r >= st->n) return -1;
        ckpt_contact c;
        memset(&c, 0, sizeof c);
        c.owner = i;
        c.other = l->other[p];
        const bm_contact_state *cs = &st->cs[r];
        memcpy(c.shear, cs->shear, sizeof c.shear);
        memcpy(c.fj, cs->fj, sizeof c.fj);
        memcpy(c.ti, cs->ti, sizeof c.ti);
        if (bead_partners) memcpy(c.tj, cs->tj, sizeof c.tj);
        else c.pw = cs->pw;
        c.work = cs->work;
        if (l->track) c.track = st->track[r];
        ++r;
        if (gzfwrite(&c, sizeof c, 1, f) != 1) return -1;
      }
  }
  return 0;
}

/* Per-bead values, kept in bead order, written by bead id (what the format
 * holds). 0 or -1. */
static int write_by_id(gzFile f, const double *v, const int32_t *id, size_t n) {
  double *by_id = malloc(sizeof(double) * (n ? n : 1));
  if (!by_id) return -1;
  for (size_t k = 0; k < n; ++k) by_id[id[k]] = v[k];
  const int bad = gzfwrite(by_id, sizeof(double), n, f) != n;
  free(by_id);
  return bad ? -1 : 0;
}

static bm_error_code write_checkpoint(const bm_sim *s, const char *path, uint32_t setup_key, bm_error *err);

bm_error_code bm_sim_write_checkpoint(const bm_sim *s, const char *path, bm_error *err) {
  return write_checkpoint(s, path, 0, err);
}

bm_error_code bm_sim_write_bed(const bm_sim *s, const char *path, uint32_t setup_key, bm_error *err) {
  return write_checkpoint(s, path, setup_key, err);
}

bm_error_code bm_checkpoint_setup_key(const char *path, uint32_t *setup_key, bm_error *err) {
  gzFile f = bm_gz_open(path, err);
  if (!f) return BM_ERR_IO;
  ckpt_header h;
  const int ok = gzfread(&h, sizeof h, 1, f) == 1 && !memcmp(h.magic, magic, sizeof magic) &&
                 h.byte_order == byte_order;
  gzclose(f);
  if (!ok) return bm_error_set(err, BM_ERR_IO, "%s: not a beadmill checkpoint of this version and byte order", path);
  *setup_key = h.setup_key;
  return BM_OK;
}

static bm_error_code write_checkpoint(const bm_sim *s, const char *path, uint32_t setup_key, bm_error *err) {
  if (s->lists_lost) /* an older checkpoint at path stays as it was */
    return bm_error_set(err, BM_ERR_MEMORY, "%s: not written: the contact state was lost when "
                        "memory ran out", path);
  bm_gz_writer wf;
  /* the wear sums pending into the block under way: exact, so the same later */
  bm_wear *wear = (bm_wear *)&s->wear;
  if (wear->window && bm_wear_flush(wear, s->events.n_rows / BM_MSER_BATCH))
    return bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
  gzFile f = bm_gz_create(&wf, path, err);
  if (!f) return BM_ERR_IO;
  const bm_beads *b = &s->beads;
  const size_t n = (size_t)b->n;
  ckpt_header h;
  memset(&h, 0, sizeof h);
  memcpy(h.magic, magic, sizeof magic);
  h.byte_order = byte_order;
  h.n_beads = b->n;
  h.n_materials = s->mat.n;
  h.n_walls = s->n_walls;
  h.n_rows = s->events.n_rows;
  h.has_drag = s->drag_work != NULL;
  h.stats_bytes = (int32_t)sizeof(bm_stats);
  h.row_bytes = (int32_t)sizeof(bm_stats_row);
  h.n_blocks = s->events.n_blocks;
  h.wear_blocks = wear->window ? wear->n_blocks : 0;
  h.wear_cells = wear->window ? wear->n_cells : 0;
  h.dt = s->dt;
  h.time = s->time;
  h.step = s->step;
  h.n_bead_contacts = count_touching(&s->pairs);
  h.n_wall_contacts = count_touching(&s->wpairs);
  h.rebuilds = s->profile.rebuilds;
  h.agitator_angle = s->agitator_angle;
  h.setup_key = setup_key;
  int bad = gzfwrite(&h, sizeof h, 1, f) != 1;
  /* x_build too: the next rebuilds then come at the same steps */
  const double *vec[6] = {b->x, b->v, b->w, b->f, b->t, b->x_build};
  for (int k = 0; k < 6 && !bad; ++k) bad = gzfwrite(vec[k], sizeof(double) * 3, n, f) != n;
  const double *sc[3] = {b->radius, b->inv_mass, b->inv_inertia};
  for (int k = 0; k < 3 && !bad; ++k) bad = gzfwrite(sc[k], sizeof(double), n, f) != n;
  if (!bad) bad = gzfwrite(b->id, sizeof(int32_t), n, f) != n;
  if (!bad) bad = gzfwrite(b->material, 1, n, f) != n;
  if (!bad) bad = write_contacts(f, &s->pairs, 1) || write_contacts(f, &s->wpairs, 0);
  if (!bad) bad = gzfwrite(&s->events.stats, sizeof s->events.stats, 1, f) != 1;
  if (!bad && h.n_rows)
    bad = gzfwrite(s->events.rows, sizeof *s->events.rows, (size_t)h.n_rows, f) != (size_t)h.n_rows;
  if (!bad && h.n_blocks)
    bad = gzfwrite(s->events.blocks, sizeof *s->events.blocks, (size_t)h.n_blocks, f) != (size_t)h.n_blocks;
  if (!bad && h.has_drag) bad = gzfwrite(s->drag_work, sizeof(double), n, f) != n;
  if (!bad) bad = write_by_id(f, s->events.bead_events, b->id, n) ||
                  write_by_id(f, s->events.bead_energy, b->id, n);
  if (!bad && h.wear_cells) {
    const size_t c = (size_t)h.wear_cells;
    bad = gzfwrite(wear->window, sizeof(int64_t), c, f) != c ||
          (h.wear_blocks > 0 && /* no blocks yet: no array (a write of NULL is undefined) */
           gzfwrite(wear->blocks, sizeof(int64_t), c * (size_t)h.wear_blocks, f) != c * (size_t)h.wear_blocks);
  }
  if (!bad) bad = gzfwrite(trailer, sizeof trailer, 1, f) != 1;
  return bm_gz_commit(&wf, bad, err) ? BM_ERR_IO : BM_OK;
}

/* The saved contacts (in pair order) into set. */
static int read_contact_set(gzFile f, const bm_pairlist *l, bm_contact_set *set, int64_t n,
                            int bead_partners) {
  if (n < 0 || n > l->n || bm_contact_set_reserve(set, l->n_owner, (int32_t)n, 1, l->track)) return -1;
  memset(set->start, 0, sizeof(int32_t) * ((size_t)l->n_owner + 1));
  int32_t last_owner = -1, last_other = -1;
  for (int64_t k = 0; k < n; ++k) {
    ckpt_contact c;
    if (gzfread(&c, sizeof c, 1, f) != 1 || c.owner < 0 || c.owner >= l->n_owner ||
        c.owner < last_owner || (c.owner == last_owner && c.other <= last_other))
      return -1;
    last_owner = c.owner;
    last_other = c.other;
    set->start[c.owner + 1]++;
    bm_contact_state *cs = &set->cs[k];
    memset(cs, 0, sizeof *cs);
    set->other[k] = c.other;
    memcpy(cs->shear, c.shear, sizeof c.shear);
    memcpy(cs->fj, c.fj, sizeof c.fj);
    memcpy(cs->ti, c.ti, sizeof c.ti);
    if (bead_partners) memcpy(cs->tj, c.tj, sizeof c.tj);
    else cs->pw = c.pw;
    cs->work = c.work;
    if (set->track) set->track[k] = c.track;
  }
  for (int i = 0; i < l->n_owner; ++i) set->start[i + 1] += set->start[i];
  set->n = (int32_t)n;
  return 0;
}

static int read_contacts(gzFile f, bm_pairlist *l, int64_t n, int bead_partners, int threads) {
  bm_contact_set got = {0}, *set = &got;
  int rc = read_contact_set(f, l, set, n, bead_partners) ||
           bm_pairlist_carry(set, l, threads) != n ? -1 : 0;
  bm_contact_set_free(set);
  return rc;
}

static bm_sim *create(const bm_sim_def *def, const char *path, int other_walls, bm_error *err);

/* count items of size bytes from f into *buf (realloc'd), the buffer grown
 * (doubling from 1 MB) as the items arrive: a damaged header's count cannot
 * ask for more memory than the file holds, twice that at most (fuzz_checkpoint
 * found a 160 kB file asking 2.5 GB). 0, or -1 when the file ends first or
 * memory runs out (*buf then holds what was read, for its owner to free). */
static int read_grown(gzFile f, void **buf, size_t size, size_t count) {
  size_t have = 0;
  while (have < count) {
    size_t want = have ? have : ((size_t)1 << 20) / size + 1;
    if (want > count - have) want = count - have;
    void *nb = realloc(*buf, size * (have + want));
    if (!nb) return -1;
    *buf = nb;
    if (gzfread((char *)nb + size * have, size, want, f) != want) return -1;
    have += want;
  }
  return 0;
}

/* The rest of a bed's file, not needed (the old walls' contacts, the
 * statistics), read through so that the gzip check covers the whole file. 0
 * when it ends with the trailer and the check holds; f is closed. */
static int skip_rest_checked(gzFile f) {
  unsigned char buf[1 << 16], last[sizeof trailer];
  size_t have = 0;
  int got;
  while ((got = gzread(f, buf, sizeof buf)) > 0) {
    const size_t g = (size_t)got, keep = g >= sizeof last ? 0 : sizeof last - g;
    memmove(last, last + sizeof last - keep, keep);
    memcpy(last + keep, buf + g - (sizeof last - keep), sizeof last - keep);
    have += g;
  }
  int errnum = Z_OK;
  gzerror(f, &errnum);
  const int ok = got == 0 && errnum == Z_OK && have >= sizeof last && !memcmp(last, trailer, sizeof last);
  return gzclose(f) == Z_OK && ok ? 0 : -1;
}

bm_sim *bm_sim_create_from_checkpoint(const bm_sim_def *def, const char *path, bm_error *err) {
  return create(def, path, 0, err);
}

bm_sim *bm_sim_create_from_bed(const bm_sim_def *def, const char *path, bm_error *err) {
  return create(def, path, 1, err);
}

/* other_walls: a bed of another set-up's walls (bm_sim_create_from_bed). */
static bm_sim *create(const bm_sim_def *def, const char *path, int other_walls, bm_error *err) {
  gzFile f = bm_gz_open(path, err);
  if (!f) return NULL;
  bm_sim *s = NULL;
  ckpt_header h;
  if (gzfread(&h, sizeof h, 1, f) != 1 || memcmp(h.magic, magic, 6)) {
    bm_error_set(err, BM_ERR_IO, "%s: not a beadmill checkpoint", path);
    goto fail;
  }
  if (memcmp(h.magic, magic, sizeof magic)) { /* say which format, so the user knows why */
    bm_error_set(err, BM_ERR_IO, "%s: a checkpoint of format %.2s; this beadmill reads version %.2s "
                 "only: rerun from the start (or with the beadmill that wrote it)", path, h.magic + 6, magic + 6);
    goto fail;
  }
  if (h.byte_order != byte_order) {
    bm_error_set(err, BM_ERR_IO, "%s: written on a machine of %s byte order; rerun from the start",
                 path, h.byte_order == 0x04030201u ? "the other" : "another");
    goto fail;
  }
  if (h.n_beads < 0) {
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (header)", path);
    goto fail;
  }
  if (h.stats_bytes != (int32_t)sizeof(bm_stats) || h.row_bytes != (int32_t)sizeof(bm_stats_row)) {
    bm_error_set(err, BM_ERR_IO, "%s: written by another build of beadmill (its statistics records "
                 "differ); rerun from the start", path);
    goto fail;
  }
  s = bm_sim_new_empty(def, err);
  if (!s) goto fail;
  if (other_walls && h.step != 0) {
    bm_error_set(err, BM_ERR_SETUP, "%s: a run's checkpoint (step %lld), not a settled bed", path,
                 (long long)h.step);
    goto fail;
  }
  if ((!other_walls && h.n_walls != s->n_walls) || h.n_materials != s->mat.n) {
    bm_error_set(err, BM_ERR_SETUP,
                 "%s: written for a case with %d walls and %d materials, this one has %d and %d",
                 path, h.n_walls, h.n_materials, s->n_walls, s->mat.n);
    goto fail;
  }
  bm_beads *b = &s->beads;
  const size_t n = (size_t)h.n_beads;
  /* the positions first, read as they come: the beads' arrays are reserved
   * only for as many beads as the file holds positions of */
  double *x0 = NULL;
  if (read_grown(f, (void **)&x0, sizeof(double) * 3, n)) {
    free(x0);
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (bead data)", path);
    goto fail;
  }
  if (bm_beads_reserve(b, h.n_beads > 0 ? h.n_beads : 1)) {
    free(x0);
    bm_error_set(err, BM_ERR_MEMORY, "out of memory reading %s", path);
    goto fail;
  }
  b->n = h.n_beads;
  if (n) memcpy(b->x, x0, sizeof(double) * 3 * n);
  free(x0);
  int bad = 0;
  double *vec[6] = {b->x, b->v, b->w, b->f, b->t, b->x_build};
  for (int k = 1; k < 6 && !bad; ++k) bad = gzfread(vec[k], sizeof(double) * 3, n, f) != n;
  double *sc[3] = {b->radius, b->inv_mass, b->inv_inertia};
  for (int k = 0; k < 3 && !bad; ++k) bad = gzfread(sc[k], sizeof(double), n, f) != n;
  if (!bad) bad = gzfread(b->id, sizeof(int32_t), n, f) != n;
  if (!bad) bad = gzfread(b->material, 1, n, f) != n;
  for (size_t i = 0; i < n && !bad; ++i) bad = b->material[i] >= s->mat.n;
  if (bad) {
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (bead data)", path);
    goto fail;
  }
  /* a bead's size and inverse mass and inertia: positive and finite, or the
   * cell grid and the time-step check have nothing to go on (a fuzzed file
   * with a radius of 0 or NaN kept the grid's sizing loop going forever) */
  for (size_t i = 0; i < n; ++i)
    if (!(b->radius[i] > 0.0 && isfinite(b->radius[i])) || !(b->inv_mass[i] > 0.0 && isfinite(b->inv_mass[i])) ||
        !(b->inv_inertia[i] > 0.0 && isfinite(b->inv_inertia[i]))) {
      bm_error_set(err, BM_ERR_IO, "%s: damaged (bead data: the bead in row %zu has radius %g m, inverse "
                   "mass %g 1/kg, inverse inertia %g; each must be positive and finite)", path, i,
                   b->radius[i], b->inv_mass[i], b->inv_inertia[i]);
      goto fail;
    }
  /* each of 0 .. n-1 once: the engine's id -> index map and the id-ordered
   * ParaView frames rely on it */
  unsigned char *seen = calloc(n ? n : 1, 1);
  if (!seen) {
    bm_error_set(err, BM_ERR_MEMORY, "%s: out of memory", path);
    goto fail;
  }
  for (size_t i = 0; i < n && !bad; ++i) {
    bad = b->id[i] < 0 || (size_t)b->id[i] >= n || seen[b->id[i]];
    if (!bad) seen[b->id[i]] = 1;
  }
  free(seen);
  if (bad) {
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (bead ids)", path);
    goto fail;
  }
  /* the checkpoint's clock; with the same step, the same time = step * dt as
   * a run that never stopped */
  s->time = h.time;
  s->step = h.step;
  if (h.dt != s->dt) {
    s->time_base = h.time;
    s->step_base = h.step;
  }
  s->agitator_angle = h.agitator_angle;
  s->agitator_omega = bm_sim_agitator_speed_at(s, s->time);
  bm_sim_update_walls(s);
  /* lists for the saved order and x_build, as they were */
  s->no_sort = 1;
  s->profile.rebuilds = h.rebuilds;
  if (bm_sim_finish_setup(s, err)) {
    char why[BM_MESSAGE_MAX];
    snprintf(why, sizeof why, "%s", err ? err->message : "");
    if (err) bm_error_set(err, err->code, "%s: %s", path, why);
    goto fail;
  }
  s->no_sort = 0;
  char end[8];
  if (read_contacts(f, &s->pairs, h.n_bead_contacts, 1, s->threads) ||
      (!other_walls && read_contacts(f, &s->wpairs, h.n_wall_contacts, 0, s->threads))) {
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (contact data)", path);
    goto fail;
  }
  if (other_walls) { /* the walls' contacts begin now, as at a set-up's start */
    const int damaged = skip_rest_checked(f);
    f = NULL;
    if (damaged) {
      bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (its gzip check fails)", path);
      goto fail;
    }
    bm_sim_start_stats(s);
    s->stats_on = 0;
    bm_sim_compute_forces(s);
    s->stats_on = 1;
    bm_sim_clear_drag_work(s);
    if (s->escaped_bead >= 0) {
      bm_error_set(err, BM_ERR_SETUP, "%s: bead %d lies behind wall %s of this case", path,
                   s->beads.id[s->escaped_bead], s->walls[s->escaped_wall].name);
      bm_sim_free(s);
      return NULL;
    }
    s->overlap_bead = -1; /* overlaps with the new walls are the start's, not a fault */
    return s;
  }
  /* the statistics: a settled bed (step 0) starts them afresh with this
   * case's intervals; a run that goes on keeps its own */
  bm_stats st;
  bad = gzfread(&st, sizeof st, 1, f) != 1 || h.n_rows < 0;
  if (!bad && h.n_rows > 0) {
    bad = read_grown(f, (void **)&s->events.rows, sizeof *s->events.rows, (size_t)h.n_rows);
    if (!bad) s->events.cap_rows = h.n_rows;
  }
  if (!bad && h.n_blocks < 0) bad = 1;
  if (!bad && h.n_blocks > 0) {
    bad = read_grown(f, (void **)&s->events.blocks, sizeof *s->events.blocks, (size_t)h.n_blocks);
    if (!bad) s->events.cap_blocks = h.n_blocks;
  }
  if (!bad && (h.wear_cells < 0 || h.wear_blocks < 0)) bad = 1;
  double *drag = h.has_drag ? malloc(sizeof(double) * (n ? n : 1)) : NULL;
  if (!bad && h.has_drag) bad = !drag || gzfread(drag, sizeof(double), n, f) != n;
  double *be = malloc(sizeof(double) * (n ? n : 1)), *bi = malloc(sizeof(double) * (n ? n : 1));
  if (!bad) bad = !be || !bi || gzfread(be, sizeof(double), n, f) != n || gzfread(bi, sizeof(double), n, f) != n;
  if (!bad && h.step > 0 && s->events.bead_events) /* by id in the file */
    for (size_t k = 0; k < n; ++k) {
      s->events.bead_events[k] = be[s->beads.id[k]];
      s->events.bead_energy[k] = bi[s->beads.id[k]];
    }
  free(be);
  free(bi);
  /* the wear sums: kept when the run goes on (the same parts: the same walls) */
  const size_t wc = (size_t)h.wear_cells, wn = wc * (size_t)(h.wear_blocks > 0 ? h.wear_blocks : 0);
  int64_t *wear = NULL;
  if (!bad && wc) bad = read_grown(f, (void **)&wear, sizeof(int64_t), wc + wn);
  if (!bad && h.step > 0 && !other_walls && wc) {
    s->wear.auto_window = st.auto_window;
    bad = (int)wc != s->wear.n_cells || !s->wear.window ||
          (h.wear_blocks > 0 && bm_wear_flush(&s->wear, h.wear_blocks - 1));
    if (!bad) {
      memcpy(s->wear.window, wear, sizeof(int64_t) * wc);
      if (wn) memcpy(s->wear.blocks, wear + wc, sizeof(int64_t) * wn);
      s->wear.n_blocks = h.wear_blocks;
    }
  }
  free(wear);
  if (bad || gzfread(end, sizeof end, 1, f) != 1 || memcmp(end, trailer, sizeof end)) {
    free(drag);
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (statistics)", path);
    goto fail;
  }
  if (drag && s->drag_work) memcpy(s->drag_work, drag, sizeof(double) * n);
  free(drag);
  if (h.step > 0) {
    s->events.stats = st;
    s->events.n_rows = h.n_rows;
    s->events.n_blocks = h.n_blocks;
  } else {
    bm_sim_start_stats(s);
  }
  const int damaged = bm_gz_close_checked(f);
  f = NULL;
  if (damaged) {
    bm_error_set(err, BM_ERR_IO, "%s: truncated or damaged (its gzip check fails)", path);
    goto fail;
  }
  return s;
fail:
  if (f) gzclose(f);
  bm_sim_free(s);
  return NULL;
}
