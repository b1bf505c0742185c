#!/usr/bin/env bash
# The speed of the meshed MiniZeta against the analytic one, and against
# LIGGGHTS on the same STL files, dry, 2 threads (2 ranks for LIGGGHTS), all
# from the analytic mill's settled bed, one after the other in the same
# minutes, REPS alternating rounds. Prints each round's bead-steps/s and the
# ratios; the medians last.
#   bash bench/mesh_speed.sh [BUILD_DIR]
#   env: REPS (3), STEPS (10000), WARMUP (2000), LIGGGHTS_WORK (runs/liggghts, as
#        bench/vs_liggghts.sh: the deck's settled restart is made there once)
# With LIGGGHTS installed (apt-get install liggghts), each round also times
# LIGGGHTS on the deck's chamber.stl and agitator.stl (../shared/bench/liggghts)
# and beadmill on those same files.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
BM="$BUILD/beadmill"
REPS=${REPS:-3}
STEPS=${STEPS:-10000}
WARMUP=${WARMUP:-2000}
W=${LIGGGHTS_WORK:-runs/liggghts}
DECK=${DECK:-../shared/bench/liggghts}
[ -x "$BM" ] || { echo "bench/mesh_speed.sh: no $BM; build first" >&2; exit 2; }
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), git $(git rev-parse --short=12 HEAD 2>/dev/null || echo '?')"
# the analytic bed (not timed); its path from the bench's own report
bed=$("$BM" bench --dry --threads 2 --warmup 0 --steps 1 2>&1 | sed -n 's/.*bed as \([^ ]*\.bin\).*/\1/p; s/.*from the settled bed \([^ ]*\.bin\).*/\1/p' | head -1)
[ -n "$bed" ] || bed=$(ls -t runs/beds/bed-*.bin | head -1)
echo "# every run from $bed; $WARMUP warm-up and $STEPS timed steps"
lig=0
if command -v liggghts > /dev/null; then
  lig=1
  mkdir -p "$W"
  W=$(cd "$W" && pwd)
fi
speed() { sed -n 's/^bench: .* bead_steps_per_s=\([^ ]*\).*/\1/p'; }
walls() { sed -n 's/^bench: .* walls_s=\([^ ]*\).*/\1/p'; }
rows=()
for r in $(seq 1 "$REPS"); do
  a_out=$("$BM" bench --dry --threads 2 --warmup "$WARMUP" --steps "$STEPS" --quiet)
  m_out=$("$BM" bench examples/minizeta-mesh.yaml --dry --threads 2 --warmup "$WARMUP" --steps "$STEPS" --bed "$bed" --quiet)
  a=$(speed <<< "$a_out"); m=$(speed <<< "$m_out")
  line="round $r: analytic $a, meshed (beadmill geometry's STL, 72 segments) $m bead-steps/s: cost ratio $(python3 -c "print('%.3f' % ($a / $m))"); wall phase $(walls <<< "$a_out") s and $(walls <<< "$m_out") s"
  if [ $lig = 1 ]; then
    TAG="_m$r" GRIDS="2:1x1x2" bash "$DECK/run_bench.sh" "$W" 0.002 28600 100000 "$WARMUP" "$STEPS" > "$W/liggghts_m$r.txt" 2>&1
    l=$(grep "rot_np2_1x1x2_m$r timed" "$W/liggghts_m$r.txt" | sed -n 's/.* \([0-9.e+]*\) bead-steps\/s.*/\1/p' | tail -1)
    g_out=$("$BM" bench examples/minizeta-mesh.yaml --dry --threads 2 --warmup "$WARMUP" --steps "$STEPS" --bed "$bed" --quiet \
            --set walls.meshes.0.file="$W/case/chamber.stl" --set walls.meshes.1.file="$W/case/agitator.stl")
    g=$(speed <<< "$g_out")
    line="$line; LIGGGHTS (2 ranks, 1x1x2) $l, beadmill on its STL $g bead-steps/s: $(python3 -c "print('%.2f' % ($g / $l))") x LIGGGHTS"
  fi
  echo "$line"
  rows+=("$line")
done
printf '%s\n' "${rows[@]}" | python3 -c '
import re, statistics, sys
cost = [float(m) for m in re.findall(r"cost ratio ([0-9.]+)", sys.stdin.read())]
print("median cost ratio meshed / analytic: %.3f (of %d rounds)" % (statistics.median(cost), len(cost)))' 
if [ $lig = 1 ]; then
  printf '%s\n' "${rows[@]}" | python3 -c '
import re, statistics, sys
x = [float(m) for m in re.findall(r"([0-9.]+) x LIGGGHTS", sys.stdin.read())]
print("median beadmill / LIGGGHTS on the same STL files: %.2f (lowest %.2f)" % (statistics.median(x), min(x)))'
fi
