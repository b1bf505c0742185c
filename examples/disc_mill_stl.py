#!/usr/bin/env python3
"""Writes the agitator discs of a horizontal disc mill as one STL file: three
discs on the shaft, each with four kidney-shaped slots the beads pass through,
the slots of each disc turned 45 degrees from the last one's. No analytic
primitive of beadmill describes such a disc; examples/disc-mill.yaml runs it.

    python3 examples/disc_mill_stl.py [OUT.stl]   (default: examples/meshes/disc-mill/discs.stl)

Each disc is an annulus on a polar grid (rings in radius, sectors in angle);
the slots are whole cells of the grid left out. The faces are the kept cells,
the walls the cell edges between a kept cell and a gap, each triangle turned
to face out of the disc, so every disc is a closed solid (beadmill check says
so). Binary STL, coordinates in mm; the mill's axis is x, angles from +y
towards +z."""
import math
import os
import struct
import sys

SHAFT_R = 15.0                         # the disc's bore: the shaft's radius (examples/disc-mill.yaml)
RINGS = [15.0, 17.5, 20.0, 25.0, 30.0, 32.5, 35.0]  # ring radii, mm: the disc reaches 35 mm
SECTORS = 72                           # 5 degrees each
SLOT_RINGS = (2, 4)                    # slots span rings 2..4: radii 20 to 30 mm
SLOT_SECTORS = 10                      # 50 degrees each
SLOTS = 4                              # per disc, equally spaced
DISCS = [(20.0, 0), (40.0, 9), (60.0, 18)]  # (axial position of the mid-plane, mm; slots turned by sectors)
THICKNESS = 8.0


def kept(i, j, turn):
    """Whether cell (ring i, sector j) is solid."""
    if i < 0 or i >= len(RINGS) - 1:
        return False
    if SLOT_RINGS[0] <= i < SLOT_RINGS[1]:
        k = (j - turn) % SECTORS
        pitch = SECTORS // SLOTS
        if k % pitch < SLOT_SECTORS:
            return False
    return True


def point(x, i, j):
    a = 2.0 * math.pi * (j % SECTORS) / SECTORS
    r = RINGS[i]
    return (x, r * math.cos(a), r * math.sin(a))


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def facing(tri, out):
    """The triangle in the vertex order whose normal points along out."""
    n = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]))
    return tri if dot(n, out) > 0 else (tri[0], tri[2], tri[1])


def quad(tris, a, b, c, d, out):
    tris.append(facing((a, b, c), out))
    tris.append(facing((a, c, d), out))


def disc(tris, centre, turn):
    x0, x1 = centre - 0.5 * THICKNESS, centre + 0.5 * THICKNESS
    for i in range(len(RINGS) - 1):
        for j in range(SECTORS):
            if not kept(i, j, turn):
                continue
            for x, sign in ((x0, -1.0), (x1, 1.0)):  # the two faces
                quad(tris, point(x, i, j), point(x, i + 1, j), point(x, i + 1, j + 1), point(x, i, j + 1),
                     (sign, 0.0, 0.0))
            # walls where the neighbour is a gap: inner and outer arcs, then the radial sides
            am = 2.0 * math.pi * (j + 0.5) / SECTORS
            radial = (0.0, math.cos(am), math.sin(am))
            if not kept(i - 1, j, turn):
                quad(tris, point(x0, i, j), point(x0, i, j + 1), point(x1, i, j + 1), point(x1, i, j),
                     (0.0, -radial[1], -radial[2]))
            if not kept(i + 1, j, turn):
                quad(tris, point(x0, i + 1, j), point(x0, i + 1, j + 1), point(x1, i + 1, j + 1), point(x1, i + 1, j),
                     radial)
            for dj, edge in ((-1, j), (1, j + 1)):
                if kept(i, j + dj, turn):
                    continue
                ae = 2.0 * math.pi * edge / SECTORS
                tangent = (0.0, -math.sin(ae) * dj, math.cos(ae) * dj)
                quad(tris, point(x0, i, edge), point(x0, i + 1, edge), point(x1, i + 1, edge), point(x1, i, edge),
                     tangent)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "meshes", "disc-mill", "discs.stl")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tris = []
    for centre, turn in DISCS:
        disc(tris, centre, turn)
    with open(out, "wb") as f:  # binary STL: an 80-byte header, the count, 50 bytes a triangle
        f.write(b"beadmill examples/disc_mill_stl.py: three discs with kidney slots, mm".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<12fH", 0.0, 0.0, 0.0, *[c for v in t for c in v], 0))
    print("wrote %s: %d discs, %d triangles" % (out, len(DISCS), len(tris)))


if __name__ == "__main__":
    main()
