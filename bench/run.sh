#!/usr/bin/env bash
# The speed matrix of beadmill on the MiniZeta case: 2 mm dry and wet at 1 and
# 2 threads, and the 1.5 mm and 3 mm beds (dry, 2 threads), each in its own
# process (so its peak memory is its own). Prints one table row per run.
#   bash bench/run.sh [BUILD_DIR]        env: STEPS (10000), WARMUP (2000), BEDS (runs/beds)
#   ONLY="2:dry:2 2:wet:2" bash bench/run.sh    # a subset: DIAMETER_MM:dry|wet:THREADS
# Each row is appended to bench/history.csv (bench/history.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/history.sh
BUILD=${1:-build}
BM="$BUILD/beadmill"
STEPS=${STEPS:-10000}
WARMUP=${WARMUP:-2000}
BEDS=${BEDS:-runs/beds}
ONLY=${ONLY:-"2:dry:1 2:dry:2 2:wet:1 2:wet:2 3:dry:2 1.5:dry:2 3:wet:2 1.5:wet:2"}
[ -x "$BM" ] || { echo "bench/run.sh: no $BM; build first (cmake --build $BUILD)" >&2; exit 2; }
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), git $(git rev-parse --short=12 HEAD 2>/dev/null || echo '?')"
echo "# $BM bench examples/minizeta.yaml --warmup $WARMUP --steps $STEPS (1200 rpm, from the settled bed)"
printf '| bead mm | slurry | threads | beads | bead-steps/s | ns/bead-step/thread | body | neighbour | contact | walls | integrate | statistics | rebuilds | contacts/bead | pairs/bead | peak B/bead |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
for cfg in $ONLY; do
  IFS=: read -r d slurry th <<< "$cfg"
  # settle the bed first, in a process of its own, so it is not in the peak memory
  "$BM" bench --bead-mm "$d" --"$slurry" --threads "$th" --warmup 0 --steps 1 --beds "$BEDS" --quiet > /dev/null
  line=$("$BM" bench --bead-mm "$d" --"$slurry" --threads "$th" --warmup "$WARMUP" --steps "$STEPS" --beds "$BEDS" --quiet | grep '^bench: ')
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$line"; }
  w=$(get wall_s)
  pc() { python3 -c "print('%.0f%%' % (100 * $1 / $w))"; }
  printf '| %s | %s | %s | %s | %.3g | %.0f | %s | %s | %s | %s | %s | %s | %s | %.3g | %.3g | %.0f |\n' \
    "$d" "$slurry" "$(get threads)" "$(get beads)" "$(get bead_steps_per_s)" \
    "$(python3 -c "print(1e9 * $w * $(get threads) / ($(get beads) * $(get steps)))")" \
    "$(pc "$(get body_s)")" "$(pc "$(get neighbour_s)")" "$(pc "$(get contact_s)")" "$(pc "$(get walls_s)")" \
    "$(pc "$(get integrate_s)")" "$(pc "$(get statistics_s)")" "$(get rebuilds)" \
    "$(get contacts_per_bead)" "$(get pairs_per_bead)" "$(get peak_bytes_per_bead)"
  bench_history "minizeta $d mm $slurry ($(get beads) beads)" "$(get threads)" "$(get bead_steps_per_s)"
done
