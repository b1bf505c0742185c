#!/usr/bin/env bash
# The agitator's wear map (docs/outputs.md, "Wear") on a small MiniZeta:
# its impact energy is the events' shaft + pin impact energy of the window;
# the same files for 1 and 2 threads; a restart continues them bit for bit.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }

small=(--set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3
       --set output.pictures=false --set output.vtk=false --set output.interval_s=0.0002 --beds "$W/beds")
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/a" --threads 1 --quiet "${small[@]}" --set run.duration_s=0.006
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/b" --threads 2 --quiet "${small[@]}" --set run.duration_s=0.006
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/h1" --threads 2 --quiet "${small[@]}" --set run.duration_s=0.003
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/h2" --threads 1 --quiet "${small[@]}" --set run.duration_s=0.006 --restart "$W/h1"
for f in wear.csv wear_parts.csv spectra_parts.csv; do
  check "[ -s '$W/a/$f' ] && cmp -s '$W/a/$f' '$W/b/$f'" "$f identical for 1 and 2 threads"
  check "cmp -s '$W/a/$f' '$W/h2/$f'" "restart: $f identical to the uninterrupted run"
done

python3 - "$W/a" <<'PY'
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
rows = list(csv.DictReader(open(d + "/wear.csv")))
assert list(rows[0].keys()) == ["part", "part_kind", "surface", "along_mm", "angle_deg", "area_m2", "onsets",
                                "impact_J", "tangential_J", "impact_W_m2", "tangential_W_m2"], rows[0].keys()
kinds = s["E_w_by_kind_J_per_kg_s"]
events = (kinds["shaft"] + kinds["pin"] + kinds["disc"]) * s["sample_mass_kg"] * s["measured_s"]
wear = sum(float(r["impact_J"]) for r in rows)
print("  impact energy in the wear bins %.9g J, events' shaft + pin %.9g J" % (wear, events))
assert events > 0 and abs(wear - events) <= 1e-7 * events
n_pins = sum(1 for r in rows if r["part_kind"] == "pin") // 73
assert n_pins == 9, n_pins
parts = list(csv.DictReader(open(d + "/wear_parts.csv")))
wp = s["wear_by_part"]
for p in parts:
    b = [r for r in rows if r["part"] == p["part"]]
    area = sum(float(r["area_m2"]) for r in b)
    assert abs(area - float(p["area_m2"])) <= 1e-6 * area, (p["part"], area, p["area_m2"])
    power = sum(float(r["impact_J"]) for r in b) / s["measured_s"]
    assert abs(power - float(p["impact_power_W"])) <= 1e-6 * power + 1e-12, p["part"]
    assert abs(wp[p["part"]]["impact_power_W"] - float(p["impact_power_W"])) <= 1e-8 * power + 1e-12
# a pin's surface: 6 x 12 side bins and its tip, 2 pi r L + pi r^2
r, L = 3e-3, 37e-3 - 25e-3
pin = float(parts[1]["area_m2"])
assert abs(pin - (2 * 3.141592653589793 * r * L + 3.141592653589793 * r * r)) < 1e-12, pin
sp = list(csv.DictReader(open(d + "/spectra_parts.csv")))
onsets = sum(int(r["onsets"]) for r in rows if r["part"] == "pin1")
assert sum(int(r["impact_pin1"]) for r in sp) == onsets
print("  ok: wear.csv's header; its impact energy = the events'; parts, summary and spectra_parts agree")
PY
checks=$((checks+1))
echo "cli_wear: $checks checks, $fails failed"
[ "$fails" -eq 0 ]
