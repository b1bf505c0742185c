#!/usr/bin/env bash
# How long a charge of the MiniZeta takes to settle, by bead size: each size's
# bed is settled afresh (in a scratch beds folder, so nothing cached is used)
# by `beadmill bench --bead-mm D`, dry, 2 threads, one size after the other.
# Prints a Markdown table: beads, simulated time, steps, the settling step and
# the wall time, and the growth of the wall time with the bead count between
# neighbouring sizes (the exponent of N).
#   bash bench/settle_times.sh [BUILD_DIR]
#   env: SIZES ("3 2 1.5 1"; add 0.5 for the 1.8 million-bead charge, about
#        26 minutes here), THREADS (2), KEEP (a folder to keep the beds in)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
BM="$BUILD/beadmill"
SIZES=${SIZES:-"3 2 1.5 1"}
THREADS=${THREADS:-2}
[ -x "$BM" ] || { echo "bench/settle_times.sh: no $BM; build first" >&2; exit 2; }
BEDS=${KEEP:-$(mktemp -d)}
[ -n "${KEEP:-}" ] || trap 'rm -rf "$BEDS"' EXIT
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), git $(git rev-parse --short=12 HEAD 2>/dev/null || echo '?'), $THREADS threads"
echo
echo "| beads of | beads | simulated | steps | step | wall | growth (N^x) |"
echo "|---|---|---|---|---|---|---|"
prev_n=""; prev_w=""
for d in $SIZES; do
  out=$("$BM" bench --dry --bead-mm "$d" --threads "$THREADS" --beds "$BEDS/$d" --warmup 0 --steps 1 2>&1) || {
    echo "bench/settle_times.sh: $d mm failed:" >&2; echo "$out" | tail -5 >&2; exit 1; }
  line=$(grep 'settled in' <<< "$out" | tail -1)
  n=$(sed -n 's/.*settling \([0-9]*\) beads.*/\1/p' <<< "$out" | head -1)
  sim=$(sed -n 's/.*settled in \([^ ]*\) s simulated.*/\1/p' <<< "$line")
  steps=$(sed -n 's/.*simulated (\([0-9]*\) steps of.*/\1/p' <<< "$line")
  step=$(sed -n 's/.*steps of \([^ ]*\) s;.*/\1/p' <<< "$line")
  wall=$(sed -n 's/.*), \([0-9.]*\) s wall.*/\1/p' <<< "$line")
  [ -n "$n" ] && [ -n "$wall" ] || { echo "bench/settle_times.sh: no settling line for $d mm:" >&2; echo "$out" | tail -5 >&2; exit 1; }
  growth="-"
  if [ -n "$prev_n" ]; then
    growth=$(awk -v a="$prev_n" -v b="$n" -v ta="$prev_w" -v tb="$wall" 'BEGIN { printf "%.2f", log(tb / ta) / log(b / a) }')
  fi
  echo "| $d mm | $n | $sim s | $steps | $step s | $wall s | $growth |"
  prev_n=$n; prev_w=$wall
done
