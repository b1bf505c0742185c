/* Internal: triangle meshes from STL files (ASCII and binary), the walls of a
 * meshed mill part. The reader keeps the triangles as they are (in the
 * file's unit, times `scale`); normals are recomputed from the vertices'
 * order (counter-clockwise seen from outside), the file's are ignored. */
#ifndef BM_STL_H
#define BM_STL_H

#include <stddef.h>

#include "beadmill/errors.h"

typedef struct bm_mesh {
  int n_tri;
  double (*v)[3][3]; /* n_tri triangles, 3 vertices of 3 coordinates, m */
  int binary;        /* 1: read from a binary STL, 0: ASCII */
} bm_mesh;

/* Reads path into mesh (coordinates times scale, e.g. 1e-3 for mm). Binary
 * when the size is 84 + 50 n for the count n in its header (a header with a
 * NUL byte or not starting "solid" must fit so), else ASCII
 * ("solid", then "facet normal ... outer loop, 3 x vertex, endloop,
 * endfacet", "endsolid"). BM_OK, or BM_ERR_IO (unreadable) or BM_ERR_DATA
 * naming the file and, for ASCII, the line: a word out of place, a
 * coordinate that is not a finite number, a truncated file, no triangle.
 * mesh is empty on error. */
bm_error_code bm_mesh_read_stl(const char *path, double scale, bm_mesh *mesh, bm_error *err);

void bm_mesh_free(bm_mesh *mesh);

/* The area of triangle k, m2, and its unit normal (0 for a degenerate one). */
double bm_mesh_triangle_area(const bm_mesh *mesh, int k, double normal[3]);

/* The vertex id of every corner (id[3 k + corner]): corners with equal
 * coordinates share one; ids ascend in coordinate order. Returns the number
 * of vertices, or -1 when out of memory. */
int bm_mesh_weld(const bm_mesh *mesh, int *id);

/* A mesh's fitness as a closed wall. Vertices are the same when their
 * coordinates are equal exactly (as CAD exports write them). An edge used by
 * one triangle is open, by three or more non-manifold; two triangles that
 * run a shared edge the same way disagree on which side is out; a closed,
 * consistent mesh whose enclosed volume is negative is inside out. */
typedef struct bm_mesh_topology {
  int open_edges, nonmanifold_edges, flipped_edges;
  int first_bad_triangle; /* 0-based: the triangle with the most bad edges (the lowest
                             index of a tie); -1: none */
  double volume_m3;       /* enclosed volume (divergence theorem); meaningful when closed */
  int closed;             /* 1: no open, non-manifold or flipped edge */
  int inside_out;         /* 1: closed with a negative volume */
} bm_mesh_topology;

/* BM_OK with *topo filled, or BM_ERR_MEMORY. */
bm_error_code bm_mesh_topology_check(const bm_mesh *mesh, bm_mesh_topology *topo, bm_error *err);

/* Where on a triangle the closest point to p lies: inside the face, on one
 * of its edges (0: v0-v1, 1: v1-v2, 2: v2-v0), or at a vertex (0, 1, 2). A
 * contact code uses it to keep one contact where neighbouring triangles of a
 * surface meet (an edge or vertex point is shared by them). */
typedef enum bm_tri_region { BM_TRI_FACE = 0, BM_TRI_EDGE = 1, BM_TRI_VERTEX = 2 } bm_tri_region;

/* The point q of triangle t closest to p, the region it lies in and which
 * edge or vertex (*index, 0 for the face); returns |p - q|^2. Barycentric
 * regions after Ericson, "Real-Time Collision Detection", 5.1.5. */
double bm_triangle_closest(const double p[3], const double t[3][3], double q[3], bm_tri_region *region,
                           int *index);

#endif
