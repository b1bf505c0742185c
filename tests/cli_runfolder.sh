#!/usr/bin/env bash
# Run folders, restarts and settled beds under faults (issue 19): a restart
# refuses the bead keys it cannot change; a restarted wet run reports what a
# straight run does; a bed of another set-up is settled anew and a dead
# settler's lock taken; two runs into one folder; a forced run killed early;
# a run killed with kill -9 after a checkpoint restarts to byte-identical
# files; an output that cannot be written (disk full) gives a status saying so.
set -uo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }
# wait until a file exists (at most 20 s)
await() { for _ in $(seq 400); do [ -e "$1" ] && return 0; sleep 0.05; done; return 1; }
# summary.json less what differs between runs of one result: the timings
figures() { python3 -c "
import json, sys
s = json.load(open(sys.argv[1]))
for k in ('wall_time_s', 'wall_time_total_s', 'bead_steps_per_s', 'profile_s', 'settle_wall_time_s'): s.pop(k, None)
print(json.dumps(s, indent=1, sort_keys=True))" "$1"; }

cat > "$W/box.yaml" <<'YAML'
run: {duration_s: 0.02, dt_s: 1e-6, seed: 3}
contact: {impact_speed_m_s: 2}
walls:
  planes:
    - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}
    - {name: west, point_m: [0, 0, 0], normal: [1, 0, 0]}
    - {name: east, point_m: [0.02, 0, 0], normal: [-1, 0, 0]}
beads:
  count: 100
  box_min_m: [0, 0, 0]
  box_max_m: [0.02, 0.02, 0.02]
  speed_m_s: 1.0
slurry: {enabled: false, sample_mass_g: 1}
statistics: {warmup_s: 0.001}
output: {interval_s: 0.0005, trajectory: true, trajectory_interval_s: 0.0005, contacts: true,
         checkpoint_interval_s: 0.001, vtk: false, pictures: false}
YAML
box=(run "$W/box.yaml" --threads 1 --quiet)
run() { "$BM" "${box[@]}" "$@"; }
run --out "$W/ref" 2>/dev/null

# 1. a restart refuses the keys that made its checkpoint's beads, naming each
for kv in beads.diameter_mm=3 beads.count=50 run.seed=9 materials.zirconia.density_kg_m3=5000 \
          beads.speed_m_s=2; do
  out=$(run --out "$W/k_$kv" --restart "$W/ref" --set run.duration_s=0.04 --set "$kv" 2>&1); rc=$?
  check "[ $rc -eq 2 ] && grep -q -- '${kv%%=*} is' <<<\"\$out\" && [ ! -e '$W/k_$kv' ]" \
        "restart with --set $kv is refused, naming the key, nothing written (rc $rc: ${out:0:160})"
done
run --out "$W/k" --restart "$W/ref" --set run.duration_s=0.021 --set interactions.default.friction=0.3 2>/dev/null
check "[ -s '$W/k/summary.json' ]" "restart with a key it can change (interactions.default.friction) runs"

# 6. kill -9 after the first checkpoint, restart: every CSV as the straight run's, byte for byte
"$BM" "${box[@]}" --out "$W/killed" --set run.duration_s=10 2>/dev/null &
pid=$!
await "$W/killed/checkpoint.json"; sleep 0.02
kill -9 $pid; wait $pid 2>/dev/null
ck=$(python3 -c "import json; print(json.load(open('$W/killed/checkpoint.json'))['simulated_time_s'])")
run --out "$W/resumed" --restart "$W/killed" 2>/dev/null
for f in trajectory.csv contacts.csv timeseries.csv spectra.csv; do
  check "cmp -s '$W/ref/$f' '$W/resumed/$f'" "killed at a checkpoint (t = $ck s) and restarted: $f as the straight run's, byte for byte"
done
cp -r "$W/killed" "$W/self" # the same, going on in its own folder (as a study resumes)
run --out "$W/self" --restart "$W/self" --force 2>/dev/null
check "cmp -s '$W/ref/trajectory.csv' '$W/self/trajectory.csv' && cmp -s '$W/ref/contacts.csv' '$W/self/contacts.csv' && cmp -s '$W/ref/timeseries.csv' '$W/self/timeseries.csv' && ! ls '$W/self' | grep -q -e '\.tmp\$' -e '\.prev\$'" \
      "restarted in its own folder (--restart DIR --out DIR --force): the same files, no temporary file left: $(ls "$W/self" | tr '\n' ' ')"
check "[ \$(ls '$W/killed' | grep -c '\\.tmp\$') -ge 1 ]" "(the killed run left streams past its checkpoint: $(ls "$W/killed" | grep '\.tmp$' | tr '\n' ' '))"

# 4. two runs racing for one folder: the second is refused at once, naming the folder and the pid
"$BM" "${box[@]}" --out "$W/race" --set run.duration_s=10 2>/dev/null &
pid=$!
await "$W/race/config.yaml"
out=$(run --out "$W/race" --force --set run.duration_s=0.003 2>&1); rc=$?
check "[ $rc -eq 2 ] && grep -q 'race is in use by another beadmill run (pid $pid' <<<\"\$out\"" \
      "a second run into a running run's folder (even with --force) is refused (rc $rc: ${out:0:200})"
kill -INT $pid; wait $pid; rc=$?
check "[ $rc -eq 130 ] && grep -q 'duration_s: 10 ' '$W/race/config.yaml' && grep -q '\"status\": \"interrupted\"' '$W/race/summary.json'" \
      "the first run ends as itself: its config.yaml, its summary (rc $rc)"
check "[ ! -e '$W/race/beadmill.lock' ]" "the lock is gone with the run"
"$BM" "${box[@]}" --out "$W/race2" 2>"$W/r1.err" & p1=$!
"$BM" "${box[@]}" --out "$W/race2" 2>"$W/r2.err" & p2=$!
wait $p1; rc1=$?; wait $p2; rc2=$?
check "[ \$((rc1 + rc2)) -eq 2 ] && [ \$rc1 -eq 0 -o \$rc2 -eq 0 ] && cmp -s '$W/ref/trajectory.csv' '$W/race2/trajectory.csv' && [ \$(cat '$W/race2/config.yaml' | wc -l) -eq \$(cat '$W/ref/config.yaml' | wc -l) ]" \
      "two runs started at once into one folder: one runs, one is refused (rc $rc1, $rc2: $(cat "$W/r1.err" "$W/r2.err" | head -c 200))"

# 5. a forced run never leaves a folder holding two runs
cp -r "$W/ref" "$W/f"
"$BM" "${box[@]}" --out "$W/f" --force --set run.duration_s=10 --set output.trajectory=false 2>/dev/null &
pid=$!
# until the new run has written its config.yaml and gone on a little
for _ in $(seq 400); do grep -qs 'duration_s: 10 ' "$W/f/config.yaml" && break; sleep 0.05; done; sleep 0.1
kill -9 $pid; wait $pid 2>/dev/null
check "[ ! -e '$W/f/summary.json' ] && [ ! -e '$W/f/trajectory.csv' ] && [ ! -e '$W/f/timeseries.csv' ] && grep -q 'duration_s: 10 ' '$W/f/config.yaml'" \
      "a forced run killed early leaves no file of the run before it: $(ls "$W/f" | tr '\n' ' ')"
cp -r "$W/ref" "$W/f2"
run --out "$W/f2" --force --set output.trajectory=false --set run.duration_s=0.003 2>/dev/null
check "[ ! -e '$W/f2/trajectory.csv' ] && grep -q '\"simulated_time_s\": 0.003' '$W/f2/summary.json'" "a forced run that ends leaves only its own files"
mkdir "$W/notarun"; echo keep > "$W/notarun/notes.txt"
out=$(run --out "$W/notarun" --force 2>&1); rc=$?
check "[ $rc -eq 2 ] && [ -s '$W/notarun/notes.txt' ] && grep -q 'no beadmill run' <<<\"\$out\"" "--force into a folder of no run is refused, its files kept (rc $rc)"

# 7. disk full: an output whose temporary file is /dev/full (ENOSPC)
full_run() { # $1 folder, $2 file made unwritable
  "$BM" "${box[@]}" --out "$1" --set run.duration_s=0.1 --set output.pictures=true 2>"$1.err" &
  local p=$!
  await "$1/config.yaml"
  ln -s /dev/full "$1/$2.$p.tmp"; ln -s /dev/full "$1/$2.tmp" # this beadmill's name, and older ones'
  wait $p; echo $?
}
run --out "$W/full_ref" --set run.duration_s=0.1 --set output.pictures=true 2>/dev/null
# a picture where the build draws them; report.html (written whole at the end too) where not
if "$BM" --version | grep -q 'pictures: none'; then victim=report.html; other=timeseries.csv; else victim=ew.png; other=spectra.png; fi
rc=$(full_run "$W/full" $victim)
st=$(python3 -c "import json; s=json.load(open('$W/full/summary.json')); print(s['status'], '|', s['status_detail'])" 2>&1)
check "[ $rc -eq 1 ] && grep -q '$victim: write failed' '$W/full.err' && [[ '$st' == 'output_failed | '*$victim* ]]" \
      "an unwritable $victim: exit 1, summary.json says output_failed naming it (rc $rc, status: $st)"
check "[ ! -e '$W/full/$victim' ] && cmp -s '$W/full/timeseries.csv' '$W/full_ref/timeseries.csv' && cmp -s '$W/full/trajectory.csv' '$W/full_ref/trajectory.csv' && cmp -s '$W/full/$other' '$W/full_ref/$other'" \
      "no half $victim; the other outputs whole, as a run without the fault writes them"
rc=$(full_run "$W/full2" summary.json)
check "[ $rc -eq 1 ] && grep -q 'summary.json: write failed' '$W/full2.err' && [ ! -e '$W/full2/summary.json' ] && cmp -s '$W/full2/timeseries.csv' '$W/full_ref/timeseries.csv'" \
      "an unwritable summary.json: exit 1 naming it, no summary.json, the rest whole (rc $rc: $(grep -m1 summary.json "$W/full2.err" | head -c 160))"

# 2 and 3: a wet mill from its settled bed (20 beads: settles in about a second)
mill=(--threads 1 --quiet --set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=0 --set beads.count=20
      --set beads.diameter_mm=3 --set statistics.warmup_s=0.0005 --set output.pictures=false --set output.vtk=false
      --set output.probes=false --set run.duration_s=0.002)
mrun() { "$BM" run "$SRC/examples/minizeta.yaml" --beds "$W/beds" "${mill[@]}" "$@"; }
mrun --out "$W/m0" --set run.duration_s=0.0005 2>/dev/null # settles the bed the others start from
mrun --out "$W/m1" --set run.duration_s=0.001 2>/dev/null
mrun --out "$W/m_straight" 2>/dev/null
mrun --out "$W/m2" --restart "$W/m1" 2>/dev/null
check "grep -q '\"settled_bed\"' '$W/m2/summary.json' && cmp -s <(figures '$W/m_straight/summary.json') <(figures '$W/m2/summary.json')" \
      "a wet run stopped and restarted reports what a straight run does (drag_power_W, settled_bed...): $(diff <(figures "$W/m_straight/summary.json") <(figures "$W/m2/summary.json") 2>&1 | grep '^[<>]' | head -4 | tr '\n' ' ')"
bed=$(ls "$W/beds"/bed-*.bin)
mrun --out "$W/m_other" --set beads.count=24 2>/dev/null
other=$(ls "$W/beds"/bed-*.bin | grep -v "$bed")
cp "$other" "$bed"
mrun --out "$W/m3" 2>"$W/m3.err"
check "grep -q '\"beads\": 20,' '$W/m3/summary.json' && grep -q 'another set-up' '$W/m3.err'" \
      "another set-up's bed (24 beads) under this set-up's name is settled anew with a warning: $(grep -m1 -o '\"beads\": [0-9]*' "$W/m3/summary.json"); $(head -c 200 "$W/m3.err")"
rm -f "$bed"
sleep 3 & holder=$!
printf '%s %s\n' $holder "$(hostname)" > "$bed.lock"
SECONDS=0
timeout 60 "$BM" run "$SRC/examples/minizeta.yaml" --beds "$W/beds" "${mill[@]}" --out "$W/m4" 2>"$W/m4.err"; rc=$?
check "[ $rc -eq 0 ] && grep -q 'waiting for pid $holder' '$W/m4.err' && grep -q 'not running: taken' '$W/m4.err' && [ \$SECONDS -lt 30 ] && [ -s '$bed' ]" \
      "a settler's lock: the run says it waits for the live pid, then takes the dead one's lock at once (rc $rc, $SECONDS s: $(head -c 300 "$W/m4.err" | tr '\n' ' '))"

echo "cli_runfolder: $((checks-fails)) passed, $fails failed"
[ $fails -eq 0 ]
