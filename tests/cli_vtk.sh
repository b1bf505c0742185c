#!/usr/bin/env bash
# The ParaView files of a run, opened with VTK's own XML readers (Debian's
# python3-vtk9: what ParaView reads them with): a small MiniZeta run (about
# 600 beads of 3 mm, four frames) and examples/box.yaml (no mill).
#  - box: beads.pvd lists one file per frame and every file exists (frames
#    are numbered by frame, not by .pvd entry); checked with any python3.
#  - bead frames (vtkXMLPolyDataReader): points and vertices = summary.json
#    "beads", the arrays and their components, material_names (FieldData)
#    = the case's materials, rows in id order (the id array is 0 .. n-1), row
#    k's position and velocity = trajectory.csv's bead of id k at the same
#    time (to 2^-18 for positions and 2^-14 for velocities: they are rounded
#    to 18 and 14 significant bits, angular velocity, force and impact
#    energy to 14 too; the dropped mantissa bits are 0 and the lowest kept
#    one is used), the vertex cells, velocity the active
#    vectors and no active scalars,
#    and at the last frame the coordination numbers add up to 2 bead-bead +
#    bead-wall contacts of summary.json; agitator and chamber surfaces.
#  - field.vts (vtkXMLStructuredGridReader): the grid's size, and at every bin
#    with beads the Cartesian velocity = the cylindrical one turned with the
#    radial and tangential directions found from the cell's own corner
#    points.
# Exits 77 (skipped) when /usr/bin/python3 (or python3) cannot import vtk.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3

# No mill: every frame its own file.
"$BM" run "$SRC/examples/box.yaml" --out "$W/box" --threads 1 --quiet --set beads.count=200 \
  --set run.duration_s=0.002 --set output.vtk_interval_s=0.0001 --set output.pictures=false
"$PY" - "$W/box" <<'PY'
import os, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
ds = ET.parse(os.path.join(d, 'beads.pvd')).getroot().findall('Collection/DataSet')
files = [e.get('file') for e in ds]
missing = [f for f in files if not os.path.exists(os.path.join(d, f))]
on_disk = sorted(f for f in os.listdir(os.path.join(d, 'vtk')) if f.startswith('beads_'))
print('box: %d datasets in beads.pvd, %d distinct, %d bead files, %d missing' %
      (len(files), len(set(files)), len(on_disk), len(missing)))
ok = len(files) > 2 and len(set(files)) == len(files) and not missing and \
    sorted(os.path.basename(f) for f in files) == on_disk
sys.exit(0 if ok else 1)
PY

if ! "$PY" -c 'import vtkmodules.vtkIOXML' 2>/dev/null; then
  echo "SKIP: $PY cannot import vtkmodules (VTK's Python readers): apt-get install python3-vtk9"
  exit 77
fi

"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/run" --beds "$W/beds" --threads 1 --quiet \
  --set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set run.duration_s=0.003 \
  --set run.min_revolutions=0 --set statistics.warmup_s=0.001 --set statistics.target_rel_error=0 \
  --set output.pictures=false --set output.vtk_interval_s=0.001 --set output.trajectory=true \
  --set output.trajectory_interval_s=0.001
"$PY" - "$W/run" <<'PY'
import csv, json, math, os, sys, xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLStructuredGridReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

d = sys.argv[1]
fails = checks = 0
def check(ok, what):
    global fails, checks
    checks += 1
    print(('  ok: ' if ok else '  FAILED: ') + what)
    fails += 0 if ok else 1

def read(reader_type, path):
    r = reader_type()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()

summary = json.load(open(os.path.join(d, 'summary.json')))
n = summary['beads']
# the case's materials: config.yaml's "materials:" mapping, in order
materials, inside = [], False
for line in open(os.path.join(d, 'config.yaml')):
    if line.startswith('materials:'):
        inside = True
    elif inside and line[:1].strip():
        break
    elif inside and line.startswith('  ') and not line.startswith('   ') and line.strip().endswith(':'):
        materials.append(line.strip()[:-1])
# trajectory rows by (time, id)
traj = {}
with open(os.path.join(d, 'trajectory.csv')) as f:
    for row in csv.DictReader(f):
        traj.setdefault(float(row['time_s']), {})[int(row['id'])] = row

ds = ET.parse(os.path.join(d, 'beads.pvd')).getroot().findall('Collection/DataSet')
frames = [(float(e.get('timestep')), e.get('file')) for e in ds if e.get('part') == '0']
surfaces = [e.get('file') for e in ds if e.get('part') == '1']
check(len(frames) >= 3 and len(surfaces) == len(frames), '%d bead frames, %d agitator surfaces' % (len(frames), len(surfaces)))
want_arrays = ['velocity', 'angular_velocity', 'radius', 'id', 'material', 'coordination', 'force',
               'impact_energy']
want_comps = {'velocity': 3, 'angular_velocity': 3, 'force': 3}
# Float32 rounding (2^-24 relative) of a value the CSV gives to 10 digits,
# then rounded on (beadmill/vtk.h): positions to 18 significant bits, the
# vectors to 14 (2^-bits relative)
POSITION_BITS, VECTOR_BITS = 18, 14
def f32_close(a, b, rel=2.0 ** -24):
    return abs(a - b) <= (rel + 5e-10) * abs(b) + 1e-300
compared = 0
for t, file in frames:
    pd = read(vtkXMLPolyDataReader, os.path.join(d, file))
    pts = pd.GetPointData()
    names = [pts.GetArrayName(k) for k in range(pts.GetNumberOfArrays())]
    ok = pd.GetNumberOfPoints() == n and pd.GetNumberOfVerts() == n and names == want_arrays
    ok = ok and all(pts.GetArray(a).GetNumberOfComponents() == want_comps.get(a, 1) for a in names)
    ok = ok and all(pts.GetArray(a).GetNumberOfTuples() == n for a in names)
    check(ok, '%s: %d points and vertices (summary: %d), arrays %s' % (file, pd.GetNumberOfPoints(), n, ','.join(names)))
    mn = pd.GetFieldData().GetAbstractArray('material_names')
    got = [mn.GetValue(k) for k in range(mn.GetNumberOfValues())] if mn else None
    mat = vtk_to_numpy(pts.GetArray('material'))
    check(got == materials and mat.min() >= 0 and mat.max() < len(materials),
          '%s: material_names %s = the case\'s materials %s, indices in range' % (file, got, materials))
    a = {k: vtk_to_numpy(pts.GetArray(k)).astype(float) for k in names}
    x = vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    low = lambda arr: int(np.bitwise_or.reduce(vtk_to_numpy(arr).astype(np.float32).view(np.uint32).ravel() & 0x7fffff))
    conn = vtk_to_numpy(pd.GetVerts().GetConnectivityArray())
    offs = vtk_to_numpy(pd.GetVerts().GetOffsetsArray())
    # kept bits: the lowest one used somewhere, none below it
    kept = lambda m, bits: m & ((1 << (24 - bits)) - 1) == 0 and (m >> (24 - bits)) & 1 == 1
    check(all(kept(low(pts.GetArray(k)), VECTOR_BITS) for k in ('velocity', 'angular_velocity', 'force')) and
          low(pts.GetArray('impact_energy')) & ((1 << (24 - VECTOR_BITS)) - 1) == 0 and
          kept(low(pd.GetPoints().GetData()), POSITION_BITS) and np.array_equal(conn, np.arange(n)) and
          np.array_equal(offs, np.arange(n + 1)),
          '%s: velocity, angular_velocity, force, impact_energy at %d significant bits, points at %d; vertices 0 .. n-1' % (file, VECTOR_BITS, POSITION_BITS))
    active = (pts.GetScalars(), pts.GetVectors().GetName() if pts.GetVectors() else None)
    # the run's beads are 3 mm: Glyph's scale factor 2 on radius gives the diameter
    check(active == (None, 'velocity') and np.all(np.abs(2 * a['radius'] - 3e-3) <= 3e-3 * 2.0 ** -23) and
          np.all(np.isfinite(a['force'])) and np.any(a['force'] != 0) and a['coordination'].min() >= 0,
          '%s: velocity the active vectors, no active scalars; 2 radius = 3 mm, force finite, coordination >= 0' % file)
    # rows in id order: row k is the bead with id k, in every frame
    ids = vtk_to_numpy(pts.GetArray('id'))
    check(np.array_equal(ids, np.arange(n)), '%s: id = row (0 .. n-1), beads in id order' % file)
    rows = next((r for tt, r in traj.items() if abs(tt - t) <= 1e-9 * max(1.0, t) + 1e-12), None)
    if rows is not None:
        bad = 0
        for k in range(n):
            r = rows.get(k)  # the bead of id k, by row, not through the id array
            if r is None:
                bad += 1
                continue
            bad += not all(f32_close(x[k][c], float(r[q]), 2.0 ** -POSITION_BITS + 2.0 ** -24) for c, q in enumerate(('x_m', 'y_m', 'z_m')))
            bad += not all(f32_close(a['velocity'][k][c], float(r[q]), 2.0 ** -VECTOR_BITS + 2.0 ** -24) for c, q in enumerate(('vx_m_s', 'vy_m_s', 'vz_m_s')))
        compared += 1
        check(bad == 0 and len(rows) == n, '%s: positions and velocities of %d beads = trajectory.csv at t = %.6g s (%d off)' % (file, len(rows), t, bad))
check(compared >= 2, '%d frames compared with trajectory.csv' % compared)
# the last frame is written after the last step, as summary.json's contact counts
coord = a['coordination'].sum()
want = 2 * summary['contacts_bead_bead'] + summary['contacts_bead_wall']
check(coord == want and coord > 0, 'last frame: coordination sums to %d = 2 x %d bead-bead + %d bead-wall contacts' %
      (coord, summary['contacts_bead_bead'], summary['contacts_bead_wall']))
for file in (surfaces[-1], 'vtk/chamber.vtp'):
    s = read(vtkXMLPolyDataReader, os.path.join(d, file))
    part = s.GetCellData().GetArray('part')
    check(s.GetNumberOfPolys() > 0 and part is not None and part.GetNumberOfTuples() == s.GetNumberOfCells(),
          '%s: %d triangles with part' % (file, s.GetNumberOfPolys()))

g = read(vtkXMLStructuredGridReader, os.path.join(d, 'field.vts'))
dims = g.GetDimensions()
cd = g.GetCellData()
names = [cd.GetArrayName(k) for k in range(cd.GetNumberOfArrays())]
check(dims == (9, 25, 17) and g.GetNumberOfCells() == 8 * 24 * 16 and
      names == ['solid_fraction', 'velocity', 'velocity_r_theta_axial', 'collisions_per_s_m3', 'impact_power_W_m3'],
      'field.vts: %s points, %d cells, arrays %s' % (dims, g.GetNumberOfCells(), ','.join(names)))
P = vtk_to_numpy(g.GetPoints().GetData()).astype(float).reshape(dims[2], dims[1], dims[0], 3)  # k, j, i
V = vtk_to_numpy(cd.GetArray('velocity')).astype(float).reshape(dims[2] - 1, dims[1] - 1, dims[0] - 1, 3)
C = vtk_to_numpy(cd.GetArray('velocity_r_theta_axial')).astype(float).reshape(V.shape)
unit = lambda v: v / np.linalg.norm(v)
axis = unit(P[1, 0, 0] - P[0, 0, 0])  # i = 0 lies on the axis
tested = worst = 0
for k in range(V.shape[0]):
    for j in range(V.shape[1]):
        # the cell's two angular edges at the outer radius: their bisector is the
        # radial direction at the centre's angle, their chord the tangential one
        d0, d1 = unit(P[k, j, -1] - P[k, j, 0]), unit(P[k, j + 1, -1] - P[k, j + 1, 0])
        er, et = unit(d0 + d1), unit(d1 - d0)
        for i in range(V.shape[2]):
            c = C[k, j, i]
            if not np.all(np.isfinite(c)):
                continue
            want = c[0] * er + c[1] * et + c[2] * axis
            # Float32 components and points: a few 2^-24 of the largest term
            err = np.abs(V[k, j, i] - want).max() / np.abs(c).sum()
            worst = max(worst, err)
            tested += 1
check(tested >= 20 and worst <= 1e-6, 'field.vts: velocity = cylindrical turned into x y z at %d bins with beads (worst %.2g of |v_r|+|v_t|+|v_a|)' % (tested, worst))
print('cli_vtk: %d checks, %d failed' % (checks, fails))
sys.exit(1 if fails else 0)
PY
