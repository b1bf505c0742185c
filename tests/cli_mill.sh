#!/usr/bin/env bash
# The mill end to end on a small charge: the first run settles the bed and
# saves it, the second (another speed) starts from it; the summary reports the
# free volume and no lost bead; `beadmill geometry` writes STL and VTK files.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }
. "$(dirname "$0")/pictures.sh"
small=(--set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set run.duration_s=0.003 --set statistics.warmup_s=0.001)

"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/a" "${small[@]}" 2> "$W/a.err"
check "grep -q 'saved the settled bed' '$W/a.err' && ls '$W/runs/beds/'bed-*.bin >/dev/null" "first run settles and saves the bed beside the output"
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/b" "${small[@]}" --set agitator.speed_rpm=2400 \
  --set 'probes.lines=[{name: rise, a_m: [0.03, 0, -0.042], b_m: [0.03, 0, 0.042], width_mm: 4, bins: 6}]' \
  --set 'probes.boxes=[{name: low, min_m: [0, -0.02, -0.043], max_m: [0.08, 0.02, -0.03]}]' 2> "$W/b.err"
check "grep -q 'starting from the settled bed' '$W/b.err'" "a run at another speed starts from the saved bed"
check "[ \$(ls '$W/runs/beds' | wc -l) -eq 1 ]" "one bed for both speeds"
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/a2" "${small[@]}" --quiet 2>/dev/null
check "cmp -s '$W/runs/a/checkpoint.bin' '$W/runs/a2/checkpoint.bin' && cmp -s '$W/runs/a/timeseries.csv' '$W/runs/a2/timeseries.csv'" "the run that settled and a rerun from the saved bed end identical"
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/h1" "${small[@]}" --set run.duration_s=0.002 --quiet 2>/dev/null
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/h2" "${small[@]}" --restart "$W/runs/h1" --quiet 2>/dev/null
check "[ -s '$W/runs/h1/probes.bin' ] && cmp -s '$W/runs/a/probe_bottom.csv' '$W/runs/h2/probe_bottom.csv' && cmp -s '$W/runs/a/field.csv' '$W/runs/h2/field.csv'" "a restarted run's probes and field equal the uninterrupted run's"
# what a user looks at: pictures, ParaView frames, probes; beadmill plot remakes the pictures
pictures "$(printf "$W/runs/b/%s " front_view.png bottom_view.png side_section.png profile_bottom.png power.png spectra.png)" \
  "run draws its pictures (views, profile, power, spectra)"
for f in beads.pvd vtk/chamber.vtp vtk/beads_0000.vtp vtk/agitator_0000.vtp probe_bottom.csv \
         probe_front.csv field.csv field.vts; do
  check "[ -s '$W/runs/b/$f' ]" "run writes $f"
done
python3 - "$W/runs/b" $PICTURES <<'PY' || fails=$((fails+1))
import sys, struct, xml.etree.ElementTree as ET
d = sys.argv[1]
def head(path):  # the XML before the raw appended data (test cli_vtk reads it all with VTK)
    data = open(path, "rb").read()
    return ET.fromstring(data[:data.index(b"<AppendedData")] + b"</VTKFile>")
pvd = ET.parse(d + "/beads.pvd").getroot()
sets = pvd.findall("./Collection/DataSet")
assert len(sets) >= 4 and {s.get("part") for s in sets} == {"0", "1"}, len(sets)
for s in sets:
    root = head(d + "/" + s.get("file"))
    assert root.get("type") == "PolyData", s.get("file")
beads = head(d + "/" + sets[0].get("file"))
n = int(beads.find("./PolyData/Piece").get("NumberOfPoints"))
names = {a.get("Name") for a in beads.iter("DataArray")}
assert {"velocity", "angular_velocity", "radius", "id", "impact_energy"} <= names, names
w = h = 0
if sys.argv[2] == "1":
    png = open(d + "/front_view.png", "rb").read(24)
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", png[16:24])
    assert w > 500 and h > 500, (w, h)
print("  ok: beads.pvd lists %d datasets whose heads parse; a frame of %d beads with every array; front view %dx%d" % (len(sets), n, w, h))
PY
checks=$((checks+1))
if [ $PICTURES = 1 ]; then
  mkdir "$W/drawn" && cp "$W/runs/b/front_view.png" "$W/runs/b/spectra.png" "$W/drawn/"
  rm "$W/runs/b/front_view.png" "$W/runs/b/spectra.png" "$W/runs/b/report.html"
  "$BM" plot "$W/runs/b" 2> "$W/plot.err"
  check "[ -s '$W/runs/b/front_view.png' ] && [ -s '$W/runs/b/spectra.png' ] && grep -q 'front_view.png' '$W/runs/b/report.html'" "beadmill plot remakes the pictures and report.html"
  # what plot draws from the run's files is what the run drew
  check "python3 '$SRC/tests/png_check.py' --same '$W/drawn/front_view.png' '$W/runs/b/front_view.png' && python3 '$SRC/tests/png_check.py' --same '$W/drawn/spectra.png' '$W/runs/b/spectra.png'" "beadmill plot remakes the run's pictures pixel for pixel"
  "$BM" plot "$W/runs/b" --format svg,pdf 2> "$W/plot.err"
  check "head -c 400 '$W/runs/b/front_view.svg' | grep -q '<svg' && head -c 5 '$W/runs/b/ew.pdf' | grep -q '%PDF' && grep -q 'front_view.svg' '$W/runs/b/report.html'" "beadmill plot --format svg,pdf writes SVG and PDF, and the page links them"
  check "! '$BM' plot '$W/runs/b' --format gif 2> '$W/plot.err' && grep -q 'png, svg, pdf' '$W/plot.err'" "beadmill plot --format gif is refused, naming the formats"
else
  check "! '$BM' plot '$W/runs/b' 2> '$W/plot.err' && grep -q 'built without cairo' '$W/plot.err'" "without cairo, beadmill plot says so and fails"
fi
check "[ \$(grep -c '^rise,' '$W/runs/b/probe_lines.csv') -eq 6 ] && awk -F, '\$1 == \"low\" && \$3 > 0 {ok = 1} END {exit !ok}' '$W/runs/b/probe_boxes.csv'" "user probe line (6 bins) and box (beads counted) from the case"
python3 - "$W/runs/a/summary.json" "$W/runs/b/summary.json" <<'PY' || fails=$((fails+1))
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for s in (a, b):
    assert s["status"] == "finished" and s["lost_beads"] == 0, s
    assert abs(s["free_volume_cm3"] - 319.34) < 0.01, s["free_volume_cm3"]
n = round(15e-6 * 0.6 / (4 / 3 * 3.141592653589793 * 1.5e-3 ** 3))
assert a["beads"] == n == b["beads"], (a["beads"], n)
assert a["settled_bed_reused"] is False and b["settled_bed_reused"] is True
assert a["settle_time_s"] > 0.01
# the agitator turned as asked: angle = omega t
for s, rpm in ((a, 1200), (b, 2400)):
    want = rpm * 2 * 3.141592653589793 / 60 * s["simulated_time_s"]
    assert abs(s["agitator_angle_rad"] - want) < 1e-9 * want, (s["agitator_angle_rad"], want)
print("  ok: summaries: %d beads, free volume %.2f cm3, settled %.3f s, angles" % (a["beads"], a["free_volume_cm3"], a["settle_time_s"]))
PY
checks=$((checks+1))

"$BM" geometry "$SRC/examples/minizeta.yaml" --out "$W/geo" --angle 30 2> "$W/g.err"
check "[ -s '$W/geo/chamber.stl' ] && [ -s '$W/geo/agitator.stl' ] && [ -s '$W/geo/mill.vtp' ]" "geometry writes STL and VTK"
check "grep -q '319.34 cm3' '$W/g.err'" "geometry reports the free volume"
check "[ \$(grep -c 'facet normal' '$W/geo/agitator.stl') -gt 1000 ]" "agitator STL has its facets"
# wet: the summary reports the slurry and the drag power; dry on request
python3 - "$W/runs/a/summary.json" <<'PY' || fails=$((fails+1))
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["slurry_enabled"] is True and s["slurry_field"] == "couette" and s["slurry_drag_law"] == "seed", s
assert s["slurry_density_kg_m3"] == 1029 and abs(s["slurry_viscosity_pa_s"] - 1.1e-3) < 1e-15
assert math.isfinite(s["drag_power_W"]) and s["drag_work_J"] != 0
# the drag power is the drag work over the run's time, and the time series'
# rows add up to the same work (their six digits)
assert abs(s["drag_power_W"] * s["simulated_time_s"] - s["drag_work_J"]) <= 1e-9 * abs(s["drag_work_J"]), s
import csv, os
rows = list(csv.DictReader(open(os.path.dirname(sys.argv[1]) + "/timeseries.csv")))
parts = [float(r["drag_power_W"]) * float(r["duration_s"]) for r in rows]
assert abs(sum(parts) - s["drag_work_J"]) <= 1e-5 * sum(abs(p) for p in parts), (sum(parts), s["drag_work_J"])
print("  ok: wet summary: drag power %.4g W = drag work / time = the rows' sum (%d rows)" % (s["drag_power_W"], len(rows)))
PY
checks=$((checks+1))
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/dry" "${small[@]}" --set slurry.enabled=false --quiet 2>/dev/null
check "grep -q '\"slurry_enabled\": false' '$W/runs/dry/summary.json' && ! grep -q drag_power '$W/runs/dry/summary.json'" "dry on request"

# beadmill flow: the Couette profile's ends along the radius, the lids along the axis
"$BM" flow "$SRC/examples/minizeta.yaml" --out "$W/flow.csv" --points 101 2> /dev/null
python3 - "$W/flow.csv" <<'PY' || fails=$((fails+1))
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
rad = [r for r in rows if r["line"] == "radial"]
axl = [r for r in rows if r["line"] == "axial"]
assert len(rad) == 101 and len(axl) == 101
w = 1200 * 2 * math.pi / 60
wall = rad[-1]
assert abs(float(wall["r_m"]) - 0.0425) < 1e-12 and abs(float(wall["v_theta_m_s"])) < 1e-9
# at the shaft surface the slurry moves with it; between, Couette's A r + B / r
ri, ro = 0.025, 0.0425
for r in rad:
    x = float(r["r_m"])
    if ri <= x <= ro:
        want = w * ri * ri * (ro * ro / x - x) / (ro * ro - ri * ri)
        assert abs(float(r["v_theta_m_s"]) - want) < 1e-6 * w * ri, (x, r["v_theta_m_s"], want)
assert float(axl[0]["v_theta_m_s"]) == 0 and abs(float(axl[-1]["v_theta_m_s"])) < 1e-12
print("  ok: flow.csv: Couette profile, zero at the wall and the lids")
PY
checks=$((checks+1))
echo "cli_mill: $((checks-fails)) passed, $fails failed"
[ $fails -eq 0 ]
