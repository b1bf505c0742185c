#!/usr/bin/env bash
# beadmill study end to end on a tiny study (2 x 2 conditions, ~1,000 beads,
# short runs): the table, the same per-condition results under mpirun -n 2
# (when the build has MPI and mpirun is there), a study killed with SIGKILL
# mid-way and started again ends with the same table, a finished study is
# skipped, and a bad study file is refused with its file, line and key.
set -euo pipefail
BM=$1
SRC=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
fails=0
check() {
  if eval "$1"; then echo "ok   $2"; else echo "FAIL $2"; fails=$((fails + 1)); fi
}
STUDY="$SRC/tests/data/tiny_study.yaml"
# the tables less the timings
same_tables() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
bad = [(x["condition"], k) for x, y in zip(a, b) for k in x if k != "wall_time_s" and x[k] != y[k]]
ok = len(a) == len(b) == 4 and not bad and all(x["state"] == "done" for x in a + b)
print("   ", "identical" if ok else "differ: %s (rows %d, %d)" % (bad[:6], len(a), len(b)))
sys.exit(0 if ok else 1)
PY
}

"$BM" study "$STUDY" --out "$W/a" --threads 1 --quiet 2> "$W/a.err"
check "[ -s '$W/a/study.csv' ] && [ -s '$W/a/study.json' ] && python3 -c \"import json; d = json.load(open('$W/a/study.json')); assert len(d['conditions']) == 4\"" "the study writes study.csv and study.json with 4 conditions"
check "ls '$W/a/diameter_mm-2.5_speed_rpm-600/summary.json' '$W/a/diameter_mm-3.0_speed_rpm-1200/config.yaml' >/dev/null" "one folder per condition, named by its values"
check "[ -s '$W/a/ew_speed.png' ] && [ -s '$W/a/power_speed.png' ]" "E_w and power against the speed as pictures"
check "python3 -c \"import csv; r = list(csv.DictReader(open('$W/a/study.csv'))); assert all(float(x['E_w_J_per_kg_s']) > 0 and x['steady'] in ('true', 'false') for x in r)\"" "every row has E_w and a steady flag"
"$BM" study "$STUDY" --out "$W/a" --threads 1 2> "$W/a2.err"
check "grep -q '0 conditions run, 4 done before' '$W/a2.err'" "a finished study started again runs nothing"

# SIGKILL mid-way, then again: the same table
"$BM" study "$STUDY" --out "$W/k" --threads 1 --quiet 2> "$W/k.err" &
pid=$!
for _ in $(seq 1 600); do
  n_done=$(ls "$W"/k/*/summary.json 2>/dev/null | wc -l || true)
  partial=0
  for c in "$W"/k/*/checkpoint.bin; do
    [ -e "$c" ] && [ ! -e "$(dirname "$c")/summary.json" ] && partial=1
  done
  [ "$n_done" -ge 1 ] && [ "$partial" = 1 ] && break
  sleep 0.02
done
kill -9 $pid 2>/dev/null || true
wait $pid 2>/dev/null || true
check "[ \$(ls '$W'/k/*/summary.json 2>/dev/null | wc -l) -lt 4 ]" "the study was killed before its end"
"$BM" study "$STUDY" --out "$W/k" --threads 1 2> "$W/k2.err"
check "grep -q 'going on from its checkpoint' '$W/k2.err'" "started again, it goes on from the killed condition's checkpoint"
check "same_tables '$W/a/study.csv' '$W/k/study.csv'" "killed and started again: the same table as a study never stopped"

if command -v mpirun >/dev/null && ldd "$BM" | grep -q libmpi; then
  mpirun --allow-run-as-root --oversubscribe -n 2 "$BM" study "$STUDY" --out "$W/m" --threads 1 --quiet 2> "$W/m.err"
  check "grep -q 'on 2 ranks' '$W/m.err'" "mpirun -n 2 runs the study on two ranks"
  check "same_tables '$W/a/study.csv' '$W/m/study.csv'" "mpirun -n 2 and one process: the same per-condition results"
else
  echo "skip mpirun -n 2 (no MPI in this build or no mpirun)"
fi

# bad input: the file, the line and the key
printf 'study:\n  case: %s/examples/minizeta.yaml\n  axes:\n    agitator.sped_rpm: [600]\n' "$SRC" > "$W/bad.yaml"
"$BM" study "$W/bad.yaml" --out "$W/bad" 2> "$W/bad.err" && rc=0 || rc=$?
check "[ $rc = 2 ] && grep -q 'bad.yaml:4: condition sped_rpm-600' '$W/bad.err' && grep -q 'agitator.sped_rpm' '$W/bad.err' && [ ! -e '$W/bad' ]" "a bad key is refused naming the study file, line and key; nothing written"
printf 'study:\n  case: x.yaml\n  axis:\n    a: [1]\n' > "$W/bad2.yaml"
"$BM" study "$W/bad2.yaml" 2> "$W/bad2.err" && rc=0 || rc=$?
check "[ $rc = 2 ] && grep -q \"bad2.yaml:3: study: unknown key 'axis'\" '$W/bad2.err'" "an unknown study key is refused with its line"
cat "$W/bad.err" "$W/bad2.err"
[ $fails = 0 ] && echo "cli_study: all passed" || { echo "cli_study: $fails failed"; exit 1; }
