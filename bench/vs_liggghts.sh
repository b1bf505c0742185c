#!/usr/bin/env bash
# beadmill against LIGGGHTS 3.8 (Debian package liggghts) on the dry MiniZeta
# case, one after the other on this machine, both on 2 cores, and the ratio.
#   bash bench/vs_liggghts.sh [LIGGGHTS_WORKDIR] [BUILD_DIR]
#   env: REPS (1): alternating pairs of runs; STEPS (10000), WARMUP (2000);
#        SKIN_M: both codes with this Verlet skin, m (LIGGGHTS from a copy of
#        the deck with its 'neighbor' line changed; beadmill with
#        --set neighbor.skin_m). Unset: the deck as it is (0.3 mm, 0.15 bead
#        diameters) against beadmill's default (BM_SKIN_DIAMETERS, 0.6 mm).
# The LIGGGHTS deck is ../shared/bench/liggghts (run_bench.sh, summarize.py).
# Its settled restart is made once in the work dir (about 5 minutes) and kept.
# Each pair is appended to bench/history.csv (bench/history.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/history.sh
W=${1:-runs/liggghts}
BUILD=${2:-build}
REPS=${REPS:-1}
STEPS=${STEPS:-10000}
WARMUP=${WARMUP:-2000}
DECK=${DECK:-../shared/bench/liggghts}
command -v liggghts > /dev/null || {
  echo "bench/vs_liggghts.sh: liggghts is not installed: apt-get install -y --no-install-recommends liggghts" >&2; exit 2; }
[ -x "$BUILD/beadmill" ] || { echo "bench/vs_liggghts.sh: no $BUILD/beadmill; build first" >&2; exit 2; }
mkdir -p "$W"
W=$(cd "$W" && pwd)
SKIN_M=${SKIN_M:-}
BM_SKIN=()
LABEL="minizeta 2 mm dry (28648 beads) vs LIGGGHTS 2 ranks"
if [ -n "$SKIN_M" ]; then
  deck_copy=$(mktemp -d)
  trap 'rm -rf "$deck_copy"' EXIT
  cp -r "$DECK"/. "$deck_copy"/
  sed -i "s/^neighbor [0-9.e+-]* bin/neighbor $SKIN_M bin/" "$deck_copy/in.rotate"
  grep -q "^neighbor $SKIN_M bin" "$deck_copy/in.rotate" || {
    echo "bench/vs_liggghts.sh: no 'neighbor ... bin' line in $DECK/in.rotate to change" >&2; exit 2; }
  DECK=$deck_copy
  BM_SKIN=(--set "neighbor.skin_m=$SKIN_M")
  LABEL="$LABEL; both with skin $SKIN_M m"
  echo "# both codes with a skin of $SKIN_M m"
fi
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), git $(git rev-parse --short=12 HEAD 2>/dev/null || echo '?')"
# beadmill's bed first (not timed)
"$BUILD/beadmill" bench --dry --threads 2 --warmup 0 --steps 1 "${BM_SKIN[@]}" --quiet > /dev/null
for r in $(seq 1 "$REPS"); do
  TAG="_r$r" GRIDS="2:1x1x2" bash "$DECK/run_bench.sh" "$W" 0.002 28600 100000 "$WARMUP" "$STEPS" > "$W/liggghts_r$r.txt" 2>&1
  lig=$(grep "rot_np2_1x1x2_r$r timed" "$W/liggghts_r$r.txt" | sed -n 's/.* \([0-9.e+]*\) bead-steps\/s.*/\1/p' | tail -1)
  bm=$("$BUILD/beadmill" bench --dry --threads 2 --warmup "$WARMUP" --steps "$STEPS" "${BM_SKIN[@]}" --quiet | sed -n 's/^bench: .* bead_steps_per_s=\([^ ]*\).*/\1/p')
  python3 -c "print('run %d: LIGGGHTS (2 ranks, grid 1x1x2) %.3g bead-steps/s, beadmill (2 threads) %.3g bead-steps/s, ratio %.2f' % ($r, $lig, $bm, $bm / $lig))"
  bench_history "$LABEL" 2 "$bm" "$lig" "$(python3 -c "print('%.3f' % ($bm / $lig))")"
done
