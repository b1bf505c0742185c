#!/usr/bin/env bash
# beadmill run end to end: the output files, repeatability (same case and
# thread count: byte-identical summaries less the timings), and 1 vs 2
# threads: identical trajectories to the last printed digit; the collision
# statistics agree with the contact records and survive a restart; output
# intervals far beyond the run (1e300 s, whose steps no int64 holds) mean
# "once", as one of 1 s does, and the run still takes every step.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }

cat > "$W/case.yaml" <<'YAML'
run: {duration_s: 0.004, dt_s: 1e-6, seed: 3}
contact: {impact_speed_m_s: 2}
walls:
  planes:
    - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}
    - {name: west, point_m: [0, 0, 0], normal: [1, 0, 0]}
    - {name: east, point_m: [0.02, 0, 0], normal: [-1, 0, 0]}
beads:
  count: 400
  box_min_m: [0, 0, 0]
  box_max_m: [0.02, 0.02, 0.02]
  speed_m_s: 1.0
  list:
    - {position_m: [0.01, 0.01, 0.03], velocity_m_s: [0, 0, -1], diameter_mm: 3}
slurry: {enabled: false, sample_mass_g: 1}
statistics: {warmup_s: 0.001}
output: {interval_s: 0.0005, trajectory: true, trajectory_interval_s: 0.002, contacts: true}
YAML

"$BM" run "$W/case.yaml" --out "$W/a" --threads 1 --quiet
"$BM" run "$W/case.yaml" --out "$W/b" --threads 1 --quiet
"$BM" run "$W/case.yaml" --out "$W/c" --threads 2 --quiet

for f in config.yaml summary.json timeseries.csv spectra.csv trajectory.csv contacts.csv; do
  check "[ -s '$W/a/$f' ]" "run writes $f"
done
check "! ls '$W/a' | grep -q -e '\.part$' -e '\.tmp$'" "no partial files left"
strip() { grep -v -e '"wall_time_s"' -e '"wall_time_total_s"' -e '"bead_steps_per_s"' -e '"profile_s"' -e '"neighbor"' \
  -e '"body"' -e '"contact"' -e '"wall"' -e '"integrate"' -e '"statistics"' -e '^  }' "$1"; }
check "cmp -s <(strip '$W/a/summary.json') <(strip '$W/b/summary.json')" "same case, same threads: identical summaries less the timings"
check "cmp -s '$W/a/trajectory.csv' '$W/c/trajectory.csv'" "1 and 2 threads: identical trajectories"
check "cmp -s '$W/a/contacts.csv' '$W/c/contacts.csv'" "1 and 2 threads: identical contact records"
check "cmp -s <(strip '$W/a/summary.json' | grep -v '\"threads\"') <(strip '$W/c/summary.json' | grep -v '\"threads\"')" "1 and 2 threads: identical summaries less timings and thread count"

python3 - "$W/a" <<'PY' || fails=$((fails+1))
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
need = ["status", "beads", "steps", "dt_s", "simulated_time_s", "wall_time_s", "threads",
        "bead_steps_per_s", "lost_beads"]
missing = [k for k in need if k not in s]
assert not missing, f"summary.json lacks {missing}"
assert s["status"] == "finished", s["status"]
assert s["beads"] == 401 and s["steps"] == 4000 and s["lost_beads"] == 0, s
assert abs(s["simulated_time_s"] - 0.004) < 1e-12
rows = list(csv.DictReader(open(d + "/trajectory.csv")))
frames = sorted({float(r["time_s"]) for r in rows})
assert frames == [0.0, 0.002, 0.004], frames
assert len(rows) == 3 * 401
c = list(csv.DictReader(open(d + "/contacts.csv")))
assert len(c) > 50, len(c)
walls = {r["partner_wall"] for r in c if r["partner_wall"]}
assert walls <= {"floor", "west", "east"} and walls, walls
for r in c:
    assert float(r["t_end_s"]) > float(r["t_begin_s"])
    assert float(r["max_overlap_m"]) > 0 and float(r["max_normal_force_N"]) > 0
print("  ok: summary keys, trajectory frames, contact rows (%d)" % len(c))
# the statistics: the issue's keys, and agreement with the records
need = ["E_w_J_per_kg_s", "E_w_stderr_J_per_kg_s", "E_w_normal_J_per_kg_s", "warmup_s", "measured_s",
        "collisions_per_s", "torque_Nm", "power_W", "power_stderr_W", "sample_mass_kg",
        "E_w_first_half_J_per_kg_s", "E_w_second_half_J_per_kg_s"]
missing = [k for k in need if k not in s]
assert not missing, f"summary.json lacks {missing}"
assert abs(s["sample_mass_kg"] - 1e-3) < 1e-15 and abs(s["warmup_s"] - 0.001) < 1e-12, s
assert abs(s["measured_s"] - 0.003) < 1e-9, s["measured_s"]
assert s["E_w_J_per_kg_s"] > s["E_w_normal_J_per_kg_s"] > 0 and s["E_w_stderr_J_per_kg_s"] > 0, s
assert s["collisions_per_s"]["bead"] > 0 and s["collisions_per_s"]["plane"] > 0, s["collisions_per_s"]
ts = list(csv.DictReader(open(d + "/timeseries.csv")))
assert len(ts) == 8, len(ts)
win = [r for r in ts if r["in_window"] == "1"]
assert len(win) == 6, len(win)
kinds = ["bead", "chamber", "lid", "shaft", "pin", "disc", "plane"]
onsets = sum(int(r["events_" + k]) for r in ts for k in kinds)
# every onset has ended (a record) or is still touching at the end
assert onsets == len(c) + s["contacts_bead_bead"] + s["contacts_bead_wall"], (onsets, len(c))
ew = sum(float(r["impact_J"]) for r in win) / (1e-3 * s["measured_s"])
assert abs(ew / s["E_w_J_per_kg_s"] - 1) < 1e-5, (ew, s["E_w_J_per_kg_s"])
halves = 0.5 * (s["E_w_first_half_J_per_kg_s"] + s["E_w_second_half_J_per_kg_s"])
assert abs(halves / s["E_w_J_per_kg_s"] - 1) < 1e-9, (halves, s["E_w_J_per_kg_s"])
rate = sum(int(r["events_bead"]) for r in win) / s["measured_s"]
assert abs(rate / s["collisions_per_s"]["bead"] - 1) < 1e-9, rate
diss_rows = sum(float(r["dissipated_J"]) for r in ts)
diss_records = sum(float(r["dissipated_J"]) for r in c)
assert abs(diss_rows / diss_records - 1) < 1e-5, (diss_rows, diss_records)
sp = list(csv.DictReader(open(d + "/spectra.csv")))
assert len(sp) == 80 and "impact_bead" in sp[0] and "stress_plane" in sp[0], list(sp[0])
n_win = sum(int(r["events_bead"]) for r in win)
assert sum(int(r["impact_bead"]) for r in sp) == n_win
assert sum(int(r["stress_bead"]) for r in sp) == n_win
print("  ok: statistics keys; onsets = records + open contacts (%d); E_w, rates, dissipation and "
      "spectra agree with the rows and records" % onsets)
PY
checks=$((checks+1))

# the effective configuration loads back and describes the same run
"$BM" run "$W/a/config.yaml" --out "$W/d" --threads 1 --quiet
check "cmp -s '$W/a/trajectory.csv' '$W/d/trajectory.csv'" "config.yaml reruns the same trajectory"

# --set overrides
"$BM" run "$W/case.yaml" --out "$W/e" --quiet --set run.duration_s=0.001 --set beads.count=50
check "grep -q '\"beads\": 51' '$W/e/summary.json' && grep -q '\"steps\": 1000' '$W/e/summary.json'" "--set changes duration and count"

# stop half way, restart from the checkpoint: the same end state and records
"$BM" run "$W/case.yaml" --out "$W/h1" --threads 2 --quiet --set run.duration_s=0.002
"$BM" run "$W/case.yaml" --out "$W/h2" --threads 1 --quiet --restart "$W/h1"
last() { awk -F, '$1 == "0.004"' "$1"; }
check "[ -n \"\$(last '$W/a/trajectory.csv')\" ] && cmp -s <(last '$W/a/trajectory.csv') <(last '$W/h2/trajectory.csv')" "restart: final frame identical to the uninterrupted run"
check "cmp -s '$W/a/trajectory.csv' '$W/h2/trajectory.csv' && cmp -s '$W/a/contacts.csv' '$W/h2/contacts.csv'" "restart: trajectory.csv and contacts.csv identical to the uninterrupted run's (the checkpoint's rows, then the rest)"
check "grep -q '\"steps\": 4000' '$W/h2/summary.json'" "restart: step count continues"
check "cmp -s '$W/a/timeseries.csv' '$W/h2/timeseries.csv' && cmp -s '$W/a/spectra.csv' '$W/h2/spectra.csv'" "restart: time series and spectra identical to the uninterrupted run"
check "cmp -s <(grep -e E_w -e torque -e power -e collisions '$W/a/summary.json') <(grep -e E_w -e torque -e power -e collisions '$W/h2/summary.json')" "restart: E_w, torque, power, collision rates identical"
out=$("$BM" run "$W/case.yaml" --out "$W/h3" --quiet --restart "$W/a" 2>&1) && rc=0 || rc=$?
check "[ $rc -eq 2 ] && grep -q 'run.duration_s' <<<\"\$out\" && [ ! -e '$W/h3' ]" "restart at the end asks for a longer duration, writes nothing"

# Ctrl-C: status interrupted, exit 130, a checkpoint to go on from
"$BM" run "$W/case.yaml" --out "$W/int" --quiet --set run.duration_s=50 --set output.trajectory=false --set output.contacts=false &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid && rc=0 || rc=$?
check "[ $rc -eq 130 ] && grep -q '\"status\": \"interrupted\"' '$W/int/summary.json' && [ -s '$W/int/checkpoint.bin' ]" "SIGINT: interrupted, exit 130, summary and checkpoint written"
"$BM" run "$W/case.yaml" --out "$W/int2" --quiet --restart "$W/int" --set run.duration_s=50 --set output.trajectory=false --set output.contacts=false &
pid=$!
sleep 1
kill -INT $pid
wait $pid && rc=0 || rc=$?
check "[ $rc -eq 130 ] && python3 -c \"import json,sys; a=json.load(open('$W/int/summary.json')); b=json.load(open('$W/int2/summary.json')); sys.exit(0 if b['steps'] > a['steps'] else 1)\"" "an interrupted run restarts and goes on"

for iv in 1 1e300; do
  "$BM" run "$W/case.yaml" --out "$W/iv$iv" --quiet --threads 1 --set output.trajectory=false \
    --set output.contacts=false --set output.pictures=false --set output.interval_s=$iv \
    --set output.vtk_interval_s=$iv --set output.checkpoint_interval_s=$iv --set statistics.warmup_s=0
done
check "python3 -c \"import json,sys; a=json.load(open('$W/iv1/summary.json')); b=json.load(open('$W/iv1e300/summary.json')); sys.exit(0 if a['steps'] == b['steps'] == 4000 else 1)\" && cmp -s '$W/iv1/timeseries.csv' '$W/iv1e300/timeseries.csv' && [ \"\$(ls '$W/iv1e300/vtk' | grep -c beads_)\" = \"\$(ls '$W/iv1/vtk' | grep -c beads_)\" ]" "intervals of 1e300 s: every step run, the same rows and frames as intervals of 1 s"

echo "cli_run: $((checks-fails)) passed, $fails failed"
[ $fails -eq 0 ]
