#!/usr/bin/env bash
# beadmill bench on a small charge: it settles the bed once, times the steps,
# and reports every phase, the contacts and the memory; a bad option exits 2.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }
small=(--set beads.bulk_volume_cm3=15 --bead-mm 3 --warmup 20 --steps 50 --beds "$W/beds")
"$BM" bench "$SRC/examples/minizeta.yaml" "${small[@]}" --dry --threads 2 > "$W/a.out" 2> "$W/a.err"
line=$(grep '^bench: ' "$W/a.out")
get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$line"; }
check "ls '$W/beds/'bed-*.bin > /dev/null" "the bed is settled and kept"
check "[ \"$(get steps)\" = 50 ] && [ \"$(get threads)\" = 2 ] && [ \"$(get wet)\" = 0 ]" "50 timed steps, 2 threads, dry"
# the timed phases must cover the step: what no phase timer saw ("other") stays small
check "python3 -c 'import sys; v = [float(x) for x in sys.argv[1:]]; sys.exit(not (v[0] > 0 and v[1] > 0 and v[2] > 0 and -1e-4 < v[3] < 0.1 * v[1] + 1e-3))' $(get bead_steps_per_s) $(get wall_s) $(get peak_bytes_per_bead) $(get other_s)" "positive speed and memory; the phase timers cover over 90 % of the wall time"
check "grep -q 'phases: body+slurry' '$W/a.out' && grep -q 'per bead:' '$W/a.out'" "the human-readable lines"
"$BM" bench "$SRC/examples/minizeta.yaml" "${small[@]}" --wet --threads 1 > "$W/b.out" 2> "$W/b.err"
check "grep -q 'wet=1 threads=1' '$W/b.out' && grep -q 'starting from the settled bed' '$W/b.err'" "a wet run at 1 thread reuses the bed"
"$BM" bench "$SRC/examples/minizeta.yaml" "${small[@]}" --dry --threads 1,2 --block 10 > "$W/d.out" 2> "$W/d.err"
line=$(grep '^bench: ' "$W/d.out")
check "[ \"\$(grep -o 'threads=[0-9]*' <<< \"\$line\" | tr '\n' ' ')\" = 'threads=1 threads=2 ' ] && grep -q 'scaling=1.0000 ' <<< \"\$line\" && grep -q '^2 threads: .* times 1 thread' '$W/d.out'" "--threads 1,2: both counts in one run, the second's ratio to the first"
set +e; "$BM" bench --threads 1,x > /dev/null 2> "$W/e.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -q -- '--threads' '$W/e.err'" "a bad --threads list exits 2 with the option named"
set +e; "$BM" bench --steps 0 > /dev/null 2> "$W/c.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -q -- '--steps' '$W/c.err'" "a bad --steps exits 2 with the option named"
echo "$((checks - fails)) of $checks checks passed"
[ "$fails" -eq 0 ]
