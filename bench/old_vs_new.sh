#!/usr/bin/env bash
# Two builds' speed side by side: `beadmill bench` of each on the MiniZeta
# 2 mm bed, dry and wet, 2 threads, in alternating pairs in one run (the
# machine's speed drifts by tens of percent between minutes; alternating
# slows both alike). For a change meant to keep the speed: the ratio new/old
# of each pair, and their median. Run it on a quiet machine.
#   bash bench/old_vs_new.sh OLD_BEADMILL NEW_BEADMILL
#   env: REPS (3) pairs per case; STEPS (10000), WARMUP (2000); BEDS (runs/beds);
#        CASES ("dry wet")
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || { sed -n 2,9p "$0" >&2; exit 2; }
OLD=$1; NEW=$2
REPS=${REPS:-3}; STEPS=${STEPS:-10000}; WARMUP=${WARMUP:-2000}; BEDS=${BEDS:-runs/beds}
CASES=${CASES:-"dry wet"}
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p')"
echo "# old: $OLD ($("$OLD" --version)); new: $NEW ($("$NEW" --version))"
echo "# each: beadmill bench --<case> --threads 2 --warmup $WARMUP --steps $STEPS, 2 mm beds, 1200 rpm"
rate() { "$1" bench --"$2" --threads 2 --warmup "$WARMUP" --steps "$STEPS" --beds "$BEDS" --quiet |
         sed -n 's/^bench: .* bead_steps_per_s=\([^ ]*\).*/\1/p'; }
for c in $CASES; do
  # the bed first, made once and not timed (both builds read the same bed when their keys agree)
  "$OLD" bench --"$c" --threads 2 --warmup 0 --steps 1 --beds "$BEDS" --quiet > /dev/null
  "$NEW" bench --"$c" --threads 2 --warmup 0 --steps 1 --beds "$BEDS" --quiet > /dev/null
  ratios=()
  for r in $(seq 1 "$REPS"); do
    # alternate which goes first, so that neither always gets the cooler machine
    if [ $((r % 2)) -eq 1 ]; then o=$(rate "$OLD" "$c"); n=$(rate "$NEW" "$c")
    else n=$(rate "$NEW" "$c"); o=$(rate "$OLD" "$c"); fi
    q=$(python3 -c "print('%.3f' % ($n / $o))")
    ratios+=("$q")
    echo "$c pair $r: old $o bead-steps/s, new $n bead-steps/s, new/old $q"
  done
  python3 -c "import statistics as s; r=[float(x) for x in '${ratios[*]}'.split()]; print('$c: new/old median %.3f (min %.3f, max %.3f) over %d pairs' % (s.median(r), min(r), max(r), len(r)))"
done
