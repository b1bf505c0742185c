/* beadmill VTK XML output for ParaView: bead frames and triangle surfaces
 * (.vtp), binned fields on structured grids (.vts) and time collections
 * (.pvd).
 *
 * Format: VTK XML version="1.0", byte_order="LittleEndian",
 * header_type="UInt64", compressor="vtkZLibDataCompressor" (the .pvd, which
 * holds no arrays, names no compressor). Every data array is
 * format="appended" and lives in one <AppendedData encoding="raw"> element:
 * after its leading '_' come the arrays' blocks, back to back, and an
 * array's offset attribute is the byte offset of its block after the '_'.
 * A block is VTK's compressed form of the array's little-endian values:
 * UInt64 header words (the number of blocks B = ceil(bytes /
 * BM_VTK_BLOCK_BYTES), BM_VTK_BLOCK_BYTES, the uncompressed size of a
 * partial last block, 0 when the last block is full (VTK's convention), then
 * the compressed size of each of the B blocks), then each block's zlib
 * stream (compress2 at level 6). VTK's XML readers (ParaView) read it as it
 * is; the XML head before the appended data is plain XML, but the file as a
 * whole is not (it holds raw bytes). Sizes: a MiniZeta frame of 28,648
 * beads is about 1.2 MB (43 bytes a bead with every array below; the
 * base64 frames before were 2.6 MB with fewer arrays).
 *
 * Types: real values are Float32. A bead frame's positions are rounded to
 * BM_VTK_POSITION_BITS significant bits and its velocity, angular_velocity,
 * force and impact_energy to BM_VTK_VECTOR_BITS (to nearest, ties to even,
 * on the Float32 bits: the low mantissa bits are 0), as random low bits do
 * not compress and frames are for viewing and post-processing at the scale
 * of a bead: exact values are in the checkpoint and
 * trajectory.csv. Ids, material indices, coordination numbers and
 * part numbers Int32; the bead frames' vertex cells Int32 (VTK converts them
 * to vtkIdType on reading), the surfaces' cells Int64.
 *
 * Files: every file is written to PATH.tmp and renamed onto PATH, so a
 * reader (ParaView following a running simulation) never sees half a file;
 * on failure PATH.tmp is removed and PATH is left as it was.
 *
 * Errors: every function returns BM_OK or an error code, with a message in
 * err (which may be NULL) naming the path: BM_ERR_ARGUMENT for NULL or
 * out-of-range arguments (nothing is written then), BM_ERR_IO when the file
 * cannot be created, written or renamed, BM_ERR_MEMORY. */
#ifndef BEADMILL_VTK_H
#define BEADMILL_VTK_H

#include "beadmill/export.h"

#include <stddef.h>
#include <stdint.h>

#include "beadmill/errors.h"
#include "beadmill/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif
BM_API_BEGIN

/* Uncompressed bytes per compressed block (VTK's default). */
#define BM_VTK_BLOCK_BYTES 32768

/* Significant bits kept of a bead frame's Float32 positions: a relative
 * error of at most 2^-18 (0.3 um at 8 cm from the origin, 1.5e-4 of a 2 mm
 * bead). */
#define BM_VTK_POSITION_BITS 18

/* Significant bits kept of a bead frame's velocity, angular_velocity, force
 * and impact_energy: a relative error of at most 2^-14 (6.1e-5; 0.3 mm/s at
 * 5 m/s). */
#define BM_VTK_VECTOR_BITS 14

/* One frame of beads as VTK PolyData (.vtp): points at the centres (m), one
 * vertex cell per bead (Verts, so ParaView shows the points without a
 * filter), point data, in this order: velocity (3, m/s; the active vectors),
 * angular_velocity (3, rad/s) (both rounded to 16 bits, see Types), radius (m), id (Int32), then those of the
 * optional arrays given (each not written when its pointer is NULL):
 * material (Int32, the
 * bead's material index), coordination (Int32, the contacts the bead has
 * now, with beads and walls), force (3, N, rounded as velocity), impact_energy
 * (J per bead, rounded as velocity). Rows are written in the order given;
 * beadmill's runs give them in id order (row k = the bead with id k, ids
 * 0 .. n-1), so a bead is the same row in every frame of a run (ParaView's
 * point ids follow a bead) and the id array is 0 .. n-1.
 * material_names (n_materials >= 0 of them, none NULL) go into the file's
 * FieldData as the String array "material_names": entry k names material
 * index k. n >= 0; for n > 0 x, v, w, radius and id must not be NULL.
 * Nothing derivable is stored: no active scalars (ParaView colours by
 * velocity's Magnitude for the speed), and the Glyph filter scales by radius
 * with a scale factor of 2 for the diameter. */
typedef struct bm_vtk_beads {
  int n;
  const double *x, *v, *w;     /* 3 per bead: position m, velocity m/s, angular velocity rad/s */
  const double *radius;        /* m */
  const int32_t *id;
  const double *impact_energy; /* J per bead, or NULL */
  const double *force;         /* 3 per bead, N, or NULL */
  const uint8_t *material;     /* material index per bead, or NULL */
  const int32_t *coordination; /* contacts per bead, or NULL */
  int n_materials;             /* names of the material indices 0 .. n_materials-1 */
  const char *const *material_names;
} bm_vtk_beads;
bm_error_code bm_vtk_write_beads(const char *path, const bm_vtk_beads *beads, bm_error *err);

/* A triangle surface (.vtp): points (m), Polys (3 vertices each) and cell
 * data "part" (Int32, the active scalars, so ParaView colours by part).
 * Vertex indices outside 0 .. n_vertices-1 are refused (BM_ERR_ARGUMENT). */
bm_error_code bm_vtk_write_surface(const char *path, const bm_surface *s, bm_error *err);

/* Binned fields on a structured grid (.vts) of dims[0] x dims[1] x dims[2]
 * cells (each >= 1); points: (dims[0]+1)(dims[1]+1)(dims[2]+1) Cartesian
 * points, 3 each (m), index i fastest then j then k (the caller maps
 * cylindrical r, theta, z onto them). Cell data: n_fields (>= 0) arrays named
 * names[f] (non-empty; XML special characters are escaped) with
 * components[f] (1 .. 9) values per cell, data[f] in the same cell order
 * (i fastest), written as Float32. */
bm_error_code bm_vtk_write_grid(const char *path, const int dims[3], const double *points,
                                int n_fields, const char *const *names, const int *components,
                                const double *const *data, bm_error *err);

/* A ParaView collection (.pvd): dataset k (0 .. n-1) at time times[k] (s,
 * finite; written with 17 significant digits) with part parts[k] (several
 * parts per time, e.g. 0 beads, 1 agitator surface) and file files[k]
 * (relative to the .pvd; XML special characters are escaped). n >= 0.
 * Rewritten whole each time (call it again after every new frame). */
bm_error_code bm_vtk_write_pvd(const char *path, int n, const double *times, const int *parts,
                               const char *const *files, bm_error *err);

BM_API_END
#ifdef __cplusplus
}
#endif
#endif
