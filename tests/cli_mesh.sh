#!/usr/bin/env bash
# Mesh walls from the command line: bad meshes are errors naming the case
# file, line and key and what is wrong with the STL; beadmill check reports
# a mesh's make-up and its open edges with the triangle; the MiniZeta from
# the STL files that beadmill geometry writes (examples/minizeta-mesh.yaml)
# matches them byte for byte, checks with the free volume of its facets, and
# runs; the disc mill's STL is its script's and its discs are closed.
set -uo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
ok() { echo "  ok: $1"; checks=$((checks+1)); }
bad() { echo "  FAILED: $1"; fails=$((fails+1)); checks=$((checks+1)); }

# a 10 mm cube (counter-clockwise from outside) in mm; $2: how many of its 12 triangles
cube() {
  python3 - "$1" "$2" "${3:-1}" <<'EOF'
import sys
path, n, scale = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
c = [((0,0,0),(0,1,0),(1,1,0)), ((0,0,0),(1,1,0),(1,0,0)), ((0,0,1),(1,0,1),(1,1,1)), ((0,0,1),(1,1,1),(0,1,1)),
     ((0,0,0),(1,0,0),(1,0,1)), ((0,0,0),(1,0,1),(0,0,1)), ((0,1,0),(0,1,1),(1,1,1)), ((0,1,0),(1,1,1),(1,1,0)),
     ((0,0,0),(0,0,1),(0,1,1)), ((0,0,0),(0,1,1),(0,1,0)), ((1,0,0),(1,1,0),(1,1,1)), ((1,0,0),(1,1,1),(1,0,1))]
with open(path, "w") as f:
    f.write("solid cube\n")
    for t in c[:n]:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for v in t:
            f.write("   vertex %g %g %g\n" % tuple(scale * (30 + 10 * x) if i == 0 else scale * (-5 + 10 * x) for i, x in enumerate(v)))
        f.write("  endloop\n endfacet\n")
    f.write("endsolid cube\n")
EOF
}
base=$'run: {duration_s: 0.001, dt_s: 1e-6}\nchamber: {diameter_mm: 85}\nagitator: {speed_rpm: 600, walls: none}\nbeads: {count: 50}\n'
# expect_error NAME "walls yaml" "message fragment"
expect_error() {
  local name=$1 walls=$2 want=$3
  printf '%s%s\n' "$base" "$walls" > "$W/$name.yaml"
  local out rc
  out=$("$BM" check "$W/$name.yaml" 2>&1); rc=$?
  if [ $rc -eq 2 ] && grep -qF -- "$want" <<<"$out"; then ok "$name: $out"
  else bad "$name (rc $rc): want '$want', got: $out"; fi
}
cube "$W/cube.stl" 12
cube "$W/open.stl" 11
cube "$W/metres.stl" 12 0.001
printf 'solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 nan 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n' > "$W/nan.stl"
printf 'hello, I am not an STL file\n' > "$W/text.stl"
: > "$W/empty.stl"
mesh() { printf 'walls:\n  meshes:\n    - {file: %s, name: part%s}\n' "$1" "${2:-}"; }
expect_error missing "$(mesh nowhere.stl)" "missing.yaml:7: walls.meshes.0.file: cannot use 'nowhere.stl': No such file or directory (a relative path is from the folder $W)"
expect_error not_stl "$(mesh text.stl)" "not_stl.yaml:7: walls.meshes.0.file: $W/text.stl:1:"
expect_error empty "$(mesh empty.stl)" "empty.yaml:7: walls.meshes.0.file: $W/empty.stl"
expect_error nan "$(mesh nan.stl)" "nan.yaml:7: walls.meshes.0.file: $W/nan.stl:5:"
expect_error metres "$(mesh metres.stl)" "metres.yaml:7: walls.meshes.0.unit: $W/metres.stl spans"
cube "$W/millimetres.stl" 12 1
expect_error millimetres "$(mesh millimetres.stl ', unit: m')" "millimetres.yaml:7: walls.meshes.0.unit: $W/millimetres.stl spans"
expect_error open_vessel "$(mesh open.stl ', side: inside')" "open_vessel.yaml:7: walls.meshes.0.side: inside needs a closed mesh"
printf 'beads: {count: 5, box_max_m: [0.01, 0.01, 0.01]}\nwalls:\n  meshes:\n    - {file: cube.stl, name: c, turning: true}\n' > "$W/turning_no_mill.yaml"
out=$("$BM" check "$W/turning_no_mill.yaml" 2>&1); rc=$?
if [ $rc -eq 2 ] && grep -qF "turning_no_mill.yaml:4: walls.meshes.0.turning: a turning mesh needs the mill" <<<"$out"; then
  ok "turning_no_mill: $out"; else bad "turning_no_mill (rc $rc): $out"; fi
expect_error duplicate "$(printf 'walls:\n  meshes:\n    - {file: cube.stl, name: a}\n    - {file: cube.stl, name: a}\n')" "duplicate.yaml:8: walls.meshes.1.name: duplicate mesh name 'a'"

# check: the make-up, and an open mesh's edges with the triangle
printf '%s%s\n' "$base" "$(mesh open.stl)" > "$W/open_ok.yaml"
out=$("$BM" check "$W/open_ok.yaml" 2>&1); rc=$?
# the last triangle left out: its three edges open, on triangles 2, 4 and 10 (the lowest named)
if [ $rc -eq 0 ] && grep -qF "mesh part ($W/open.stl): 11 triangles, 6 surfaces, 0 of 1 pieces closed" <<<"$out" \
   && grep -qF "3 open, 0 non-manifold and 0 flipped edges (the worst: triangle 2 of the file" <<<"$out"; then
  ok "check reports an open mesh: $(grep -F mesh <<<"$out" | tr '\n' ' ')"
else bad "check of an open mesh (rc $rc): $out"; fi
printf '%s%s\n' "$base" "$(mesh cube.stl)" > "$W/cube_ok.yaml"
out=$("$BM" check "$W/cube_ok.yaml" 2>&1); rc=$?
# the chamber (85 x 80 mm) less the analytic parts kept (none: agitator.walls none) less the cube
want=$(python3 -c 'import math; print("%.2f" % (math.pi * 4.25**2 * 8 - 1))')
if [ $rc -eq 0 ] && grep -qF "mesh part ($W/cube.stl): 12 triangles, 6 surfaces, 1 of 1 pieces closed (solids 1.000 cm3)" <<<"$out" \
   && grep -qF "mill free volume $want cm3 (with the meshes)" <<<"$out"; then
  ok "check of a closed mesh, free volume $want cm3"
else bad "check of a closed mesh (rc $rc), want free volume $want: $out"; fi

# an inside-out cube (every triangle's vertices reversed): turned, and said so
python3 - "$W/cube.stl" "$W/inverted.stl" <<'EOF'
import sys
out, verts = [], []
for l in open(sys.argv[1]).read().split("\n"):
    if l.strip().startswith("vertex"):
        verts.append(l)
        if len(verts) == 3:
            out += [verts[0], verts[2], verts[1]]
            verts = []
    else:
        out.append(l)
open(sys.argv[2], "w").write("\n".join(out))
EOF
printf '%s%s\n' "$base" "$(mesh inverted.stl)" > "$W/inverted.yaml"
out=$("$BM" check "$W/inverted.yaml" 2>&1); rc=$?
if [ $rc -eq 0 ] && grep -qF "mesh part ($W/inverted.stl): 1 closed pieces were inside out for side outside (the first from triangle 0" <<<"$out" \
   && grep -qF "(solids 1.000 cm3)" <<<"$out"; then ok "an inside-out mesh is turned and named"
else bad "inside-out mesh (rc $rc): $out"; fi

# the MiniZeta from meshes: its STL files are what beadmill geometry writes now
"$BM" geometry "$SRC/examples/minizeta.yaml" --out "$W/geo" >/dev/null 2>&1
for f in chamber agitator; do
  if cmp -s "$W/geo/$f.stl" "$SRC/examples/meshes/minizeta/$f.stl"; then ok "examples/meshes/minizeta/$f.stl is current"
  else bad "examples/meshes/minizeta/$f.stl differs from beadmill geometry's: regenerate it (see examples/minizeta-mesh.yaml)"; fi
done
out=$("$BM" check "$SRC/examples/minizeta-mesh.yaml" 2>&1); rc=$?
if [ $rc -eq 0 ] && grep -qF "mill free volume 318.94 cm3 (with the meshes)" <<<"$out"; then
  ok "minizeta-mesh checks: $(grep -F 'free volume' <<<"$out")"
else bad "minizeta-mesh check (rc $rc): $out"; fi
# the disc mill: its STL is what examples/disc_mill_stl.py writes, its discs closed solids
python3 "$SRC/examples/disc_mill_stl.py" "$W/discs.stl" > /dev/null
if cmp -s "$W/discs.stl" "$SRC/examples/meshes/disc-mill/discs.stl"; then ok "examples/meshes/disc-mill/discs.stl is current"
else bad "examples/meshes/disc-mill/discs.stl differs from examples/disc_mill_stl.py's: regenerate it"; fi
out=$("$BM" check "$SRC/examples/disc-mill.yaml" 2>&1); rc=$?
if [ $rc -eq 0 ] && grep -qF "5664 triangles, 60 surfaces, 3 of 3 pieces closed" <<<"$out"; then
  ok "disc-mill checks: $(grep -F 'free volume' <<<"$out")"
else bad "disc-mill check (rc $rc): $out"; fi
# a short run of it with a small charge: the agitator's mesh gives a torque
out=$("$BM" run "$SRC/examples/minizeta-mesh.yaml" --out "$W/run" --quiet --set beads.bulk_volume_cm3=40 \
      --set run.duration_s=0.004 --set run.max_duration_s=0.004 --set statistics.target_rel_error=0 \
      --set output.interval_s=0.001 --set output.pictures=false --set output.vtk=false 2>&1); rc=$?
torque=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["torque_Nm"])' "$W/run/summary.json" 2>/dev/null)
if [ $rc -eq 0 ] && python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) > 0 else 1)' "${torque:-0}"; then
  ok "minizeta-mesh runs: agitator torque $torque N m"
else bad "minizeta-mesh run (rc $rc, torque ${torque:-none}): $out"; fi

echo "cli_mesh: $checks checks, $fails failed"
[ $fails -eq 0 ]
