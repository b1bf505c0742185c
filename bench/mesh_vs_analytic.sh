#!/usr/bin/env bash
# The MiniZeta from meshes (examples/minizeta-mesh.yaml, the STL files of
# beadmill geometry at SEGMENTS facets around, the chamber's moved out to touch
# the analytic cylinder) against the analytic MiniZeta
# (examples/minizeta.yaml), dry and wet, every run from the one settled bed of
# the analytic mill (beadmill run --bed) and measured over its own steady
# window. Prints a table: E_w, power and the mean bead speed in the seed's two
# camera views, each with its standard error, and each mesh run's difference
# from the analytic one in units of their combined error.
#   bash bench/mesh_vs_analytic.sh [BUILD_DIR]
#   env: OUT (runs/mesh-vs-analytic), SEGMENTS ("24 48 72", dry), WET_SEGMENTS ("72"), THREADS (2),
#        SLURRIES ("dry wet"), SET (more overrides for every run, e.g. "run.duration_s=0.35"),
#        SEEDS (fill seeds of more analytic runs, "analytic_seedS-SLURRY": the spread
#        between runs of one mill, to set the stated errors against)
# Each run goes until E_w is steady at 3 % (the case's target), 3 to 8 minutes
# on 2 cores; the table is remade from the folders with TABLE_ONLY=1.
set -euo pipefail
cd "$(dirname "$0")/.."
BM=${1:-build}/beadmill
OUT=${OUT:-runs/mesh-vs-analytic}
SEGMENTS=${SEGMENTS-"24 48 72"}
WET_SEGMENTS=${WET_SEGMENTS-"72"}
THREADS=${THREADS:-2}
SLURRIES=${SLURRIES:-"dry wet"}
SEEDS=${SEEDS:-""}
EXTRA=()
for kv in ${SET:-}; do EXTRA+=(--set "$kv"); done
[ -x "$BM" ] || { echo "bench/mesh_vs_analytic.sh: no $BM; build first" >&2; exit 2; }
mkdir -p "$OUT"
run() { # NAME CASE ARGS...
  local name=$1 case=$2; shift 2
  [ -f "$OUT/$name/summary.json" ] && return 0 # done before: kept
  echo "bench/mesh_vs_analytic.sh: $name ($(date -u +%H:%M))" >&2
  "$BM" run "$case" --out "$OUT/$name" --force --quiet --threads "$THREADS" --beds "$OUT/beds" \
    --set output.vtk=false "${EXTRA[@]}" "$@"
}
if [ -z "${TABLE_ONLY:-}" ]; then
  for n in $(echo "$SEGMENTS $WET_SEGMENTS" | tr ' ' '\n' | sort -un); do
    [ -f "$OUT/meshes-$n/agitator.stl" ] || "$BM" geometry examples/minizeta.yaml --segments "$n" --out "$OUT/meshes-$n" 2>/dev/null
    # the chamber's facets moved out to touch the analytic cylinder (vertices at
    # R / cos(pi / n)), as the shaft's and pins' facets lie inside theirs: every
    # bead of the analytic bed then clears every mesh, at any n
    python3 - "$OUT/meshes-$n/chamber.stl" "$OUT/meshes-$n/chamber-out.stl" "$n" <<'PY'
import math, sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
k = 1.0 / math.cos(math.pi / n)
with open(src) as f, open(dst, "w") as g:
    for line in f:
        w = line.split()
        if w and w[0] == "vertex":
            x, y, z = map(float, w[1:])
            line = "    vertex %.17g %.17g %.17g\n" % (x, k * y, k * z)
        g.write(line)
PY
  done
  for slurry in $SLURRIES; do
    wet=$([ $slurry = wet ] && echo true || echo false)
    run "analytic-$slurry" examples/minizeta.yaml --set slurry.enabled=$wet
    for seed in $SEEDS; do
      run "analytic_seed$seed-$slurry" examples/minizeta.yaml --set slurry.enabled=$wet --set run.seed=$seed
    done
    bed=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["settled_bed"])' "$OUT/analytic-$slurry/summary.json")
    segs=$([ $slurry = dry ] && echo "$SEGMENTS" || echo "$WET_SEGMENTS")
    for n in $segs; do
      run "mesh$n-$slurry" examples/minizeta-mesh.yaml --bed "$bed" --set slurry.enabled=$wet \
        --set walls.meshes.0.file="$PWD/$OUT/meshes-$n/chamber-out.stl" \
        --set walls.meshes.1.file="$PWD/$OUT/meshes-$n/agitator.stl"
    done
  done
fi
python3 - "$OUT" <<'EOF'
import csv, json, math, os, sys
out = sys.argv[1]

def view(run, probe):
    """Sample-weighted mean view speed and its error from the probe's bins (m/s)."""
    path = os.path.join(out, run, "probe_%s.csv" % probe)
    if not os.path.exists(path):
        return float("nan"), float("nan")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    n = [float(r["bead_samples"]) for r in rows]
    v = [float(r["view_speed_m_s"]) for r in rows]
    ok = [(a, b) for a, b in zip(n, v) if a > 0 and math.isfinite(b)]
    sw = sum(a for a, _ in ok)
    return (sum(a * b for a, b in ok) / sw if sw else float("nan")), float("nan")

def load(run):
    p = os.path.join(out, run, "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None

print("| run | steady | window s | E_w J/(kg s) | diff | impact power W | power W | diff | view speed bottom m/s | diff | front m/s | diff | free volume cm3 |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
runs = sorted(d for d in os.listdir(out) if os.path.exists(os.path.join(out, d, "summary.json")))
runs.sort(key=lambda d: (d.split("-")[-1], d.startswith("mesh"), int("".join(c for c in d.split("-")[0] if c.isdigit()) or 0)))
for r in runs:
    s = load(r)
    ref = load("analytic-" + r.split("-")[-1])
    def diff(key, err):
        if not ref or r == "analytic-" + r.split("-")[-1]:
            return ""
        e = math.hypot(s[err], ref[err])
        return "%+.2f %% (%+.1f sigma)" % (100 * (s[key] / ref[key] - 1), (s[key] - ref[key]) / e)
    vb, _ = view(r, "bottom")
    vf, _ = view(r, "front")
    def vdiff(v, probe):
        if not ref or r == "analytic-" + r.split("-")[-1]:
            return ""
        v0, _ = view("analytic-" + r.split("-")[-1], probe)
        return "%+.1f %%" % (100 * (v / v0 - 1))
    print("| %s | %s | %.3f | %.4g +- %.2g | %s | %.4g | %.4g +- %.2g | %s | %.4f | %s | %.4f | %s | %.2f |" % (
        r, "yes" if s["steady"] else "NO", s["measured_s"], s["E_w_J_per_kg_s"], s["E_w_stderr_J_per_kg_s"],
        diff("E_w_J_per_kg_s", "E_w_stderr_J_per_kg_s"), s["impact_power_W"], s["power_W"], s["power_stderr_W"],
        diff("power_W", "power_stderr_W"), vb, vdiff(vb, "bottom"), vf, vdiff(vf, "front"), s["free_volume_cm3"]))
EOF
