/* Internal: where the agitator wears (docs/outputs.md, "Wear").
 *
 * Each analytic agitator part (the shaft, each pin, each disc) has a grid of
 * bins on its surface in the agitator's own, turning frame. The wall pass adds
 * to a bin, per contact with the part: at the onset the impact energy
 * 1/2 m v^2 of the collision event (the same as E_w's, above the same
 * threshold) and one onset; at every step of the contact the tangential work
 * -(F_t . v_t) dt, F_t the tangential force on the bead, v_t the contact
 * point's slip velocity relative to the part (positive when the friction
 * dissipates; the tangential spring's stored energy comes and goes in it).
 *
 * Every sum is an int64 of quanta (BM_WEAR_QUANTUM_J, rounded to nearest),
 * per thread, so that the sums are exact and the same for any thread count
 * and any order. Like the spectra, the window is kept in blocks of
 * BM_MSER_BATCH rows when it is found at the end (auto warm-up), or summed
 * from window_step on when fixed. The per-part impact spectra
 * (spectra_parts.csv) are cells of the same arrays. */
#ifndef BM_WEAR_H
#define BM_WEAR_H

#include <stdint.h>

#include "beadmill/errors.h"
#include "beadmill/statistics.h"

/* J per quantum: an int64 then holds 9.2e3 J per bin, an hour of a 2.5 W
 * bin, while a single step's work of a contact (1e-12 J and more) is
 * resolved to 1e-3 or better. */
#define BM_WEAR_QUANTUM_J 1e-15

#define BM_WEAR_PIN_ALONG 6   /* pin bins from root to tip */
#define BM_WEAR_AROUND 12     /* bins around a pin, the shaft, a disc: 30 deg each */
#define BM_WEAR_SHAFT_ALONG 12
#define BM_WEAR_DISC_RADIAL 6

typedef enum bm_wear_part_kind { BM_WEAR_SHAFT = 0, BM_WEAR_PIN, BM_WEAR_DISC } bm_wear_part_kind;

/* The surfaces a bin lies on. */
typedef enum bm_wear_surface {
  BM_WEAR_SIDE = 0, /* pin, shaft: the cylinder's side */
  BM_WEAR_TIP,      /* pin: the flat tip */
  BM_WEAR_FRONT,    /* shaft, disc: the end face towards the front lid */
  BM_WEAR_BACK,     /* shaft, disc: the end face towards the back lid */
  BM_WEAR_RIM       /* disc: its rim */
} bm_wear_surface;

/* One part: a closed cylinder of radius `radius` about axis point `point`,
 * extent t0..t1 along its axis (a pin's axis turns; shaft and disc lie along
 * the mill's axis). */
typedef struct bm_wear_part {
  bm_wear_part_kind kind;
  int wall;           /* the wall it is */
  char name[32];
  double point[3];    /* m */
  double radius;      /* m */
  double t0, t1;      /* m; a pin: from the mill axis, t0 its root (the shaft's surface) */
  double r_in;        /* disc: the faces' bins start at this radius (the shaft's), m */
  int first_bin, n_bins;
  double area_m2;
} bm_wear_part;

/* Bin b's place: part, surface, the bin's centre (along: a pin's distance
 * from the mill axis, the shaft's and a rim's axial position from the mill's
 * origin, a face's radius; angle: around, deg, see docs/outputs.md) and its
 * area. */
typedef struct bm_wear_bin {
  int part;
  bm_wear_surface surface;
  double along_m, angle_deg, area_m2;
} bm_wear_bin;

/* The cells of a bin: onsets, impact and tangential quanta. */
enum { BM_WEAR_ONSETS = 0, BM_WEAR_IMPACT, BM_WEAR_TANGENTIAL, BM_WEAR_CELLS };

#define BM_WEAR_MAX_PARTS 1024

typedef struct bm_wear {
  int n_parts;
  bm_wear_part *parts;
  int16_t part_of_wall[1024]; /* -1: no wear kept (not the agitator, or a mesh) */
  int n_bins;
  bm_wear_bin *bins;
  int n_cells;           /* BM_WEAR_CELLS per bin, then BM_SPECTRUM_BINS per part */
  double axis[3], e1[3], e2[3], origin[3]; /* the mill's frame */
  double lead_sign;      /* +1: the agitator turns right-handed about axis (or rests), -1 */
  double min_energy;     /* J: onsets below it count for neither (as for E_w) */
  /* per step, set by the simulation: the agitator's angle (cos, sin) */
  double cos_a, sin_a;
  int n_threads;
  int64_t **pending;     /* per thread: n_cells, not yet in a block */
  int64_t *window;       /* fixed window: n_cells */
  int64_t *blocks;       /* auto window: n_blocks x n_cells */
  int n_blocks, cap_blocks;
  int auto_window;
  int64_t *scratch;      /* n_cells: the window's sums */
} bm_wear;

/* Empty, with the mill's frame and the agitator's turning sense. */
int bm_wear_init(bm_wear *w, int n_threads, const double origin[3], const double axis[3],
                 const double e1[3], const double e2[3], double speed_sign);
void bm_wear_free(bm_wear *w);

/* Part p appended (its bins laid out); 0 or -1 (no memory). */
int bm_wear_add_part(bm_wear *w, const bm_wear_part *p);

/* Sums afresh for a window found at the end (auto) or fixed; onsets below
 * min_energy J are not counted. */
void bm_wear_reset(bm_wear *w, int auto_window, double min_energy);

/* The bin of a contact with part `part` at surface point c (m) with the
 * outward unit normal n, the part's axis u now (a pin's; the mill's for the
 * others). */
int bm_wear_bin_of(const bm_wear *w, int part, const double u[3], const double c[3], const double n[3]);

static inline int64_t bm_wear_quanta(double j) {
  const double q = j * (1.0 / BM_WEAR_QUANTUM_J);
  return (int64_t)(q >= 0.0 ? q + 0.5 : q - 0.5);
}

/* From the wall pass, thread `thread`: an onset of impact energy e (J) in
 * bin b of part `part`; tangential work (J) in bin b. */
void bm_wear_onset(bm_wear *w, int thread, int part, int b, double e);
static inline void bm_wear_tangential(bm_wear *w, int thread, int b, double work) {
  w->pending[thread][BM_WEAR_CELLS * b + BM_WEAR_TANGENTIAL] += bm_wear_quanta(work);
}

/* The pending sums into the block `block` (auto) or the window (fixed):
 * before a row that ends a block closes, and before sums are read or saved. */
int bm_wear_flush(bm_wear *w, int block);

/* The window's sums (n_cells, after a flush): the fixed window's, or the auto
 * window's blocks from b0 on. */
const int64_t *bm_wear_window(bm_wear *w, int b0);

/* The parts' figures from the window's sums (bm_wear_window) over
 * duration_s into out (w->n_parts of them). */
void bm_wear_parts_summary(const bm_wear *w, const int64_t *sums, double duration_s, bm_wear_part_summary *out);

/* wear.csv, wear_parts.csv and spectra_parts.csv from the window's sums over
 * duration_s (docs/outputs.md). 0, or -1 with the error set. */
int bm_wear_write(const bm_wear *w, const int64_t *sums, double duration_s, const char *bins_path,
                  const char *parts_path, const char *spectra_path, bm_error *err);

#endif
