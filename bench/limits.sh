#!/usr/bin/env bash
# The distance to the limit: for each phase of the step, its time, the work it
# does (beads, pairs scanned, contacts, wall candidates) and the bytes it moves
# (counted from the arrays each phase reads and writes, below), against what
# this machine's memory can move (bench/bandwidth.c at the phase's working-set
# size and at 2 GB) and, with linux-perf, the functions the time goes to.
#   bash bench/limits.sh [BUILD_DIR]     env: STEPS (3000), WARMUP (1000), BEAD_MM (2),
#                                         THREADS (2), PERF (1: profile with perf if it runs)
# Prints Markdown for bench/RESULTS.md.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
BM="$BUILD/beadmill"
STEPS=${STEPS:-3000}
WARMUP=${WARMUP:-1000}
BEAD_MM=${BEAD_MM:-2}
THREADS=${THREADS:-2}
PERF=${PERF:-1}
[ -x "$BM" ] || { echo "bench/limits.sh: no $BM; build first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cc -O2 -fopenmp bench/bandwidth.c -o "$tmp/bandwidth"
echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), git $(git rev-parse --short=12 HEAD 2>/dev/null || echo '?')"
echo "# $BM bench --dry --bead-mm $BEAD_MM --threads $THREADS --warmup $WARMUP --steps $STEPS"
# the bed first, not timed
"$BM" bench --dry --bead-mm "$BEAD_MM" --threads "$THREADS" --warmup 0 --steps 1 --quiet > /dev/null
line=$("$BM" bench --dry --bead-mm "$BEAD_MM" --threads "$THREADS" --warmup "$WARMUP" --steps "$STEPS" --quiet | grep '^bench: ')
perf_top=""
if [ "$PERF" = 1 ] && command -v perf > /dev/null &&
   perf record -e cpu-clock -o "$tmp/perf.data" -- "$BM" bench --dry --bead-mm "$BEAD_MM" --threads "$THREADS" \
     --warmup "$WARMUP" --steps "$STEPS" --quiet > /dev/null 2> "$tmp/perf.err"; then
  perf_top=$(perf report -i "$tmp/perf.data" --no-children --stdio 2> /dev/null | grep '%' | grep -v '^#' | head -14 |
             awk '{printf "| %s | %s |\n", $1, $NF}' || true)
fi
beads=$(sed -n 's/.* beads=\([^ ]*\).*/\1/p' <<< "$line")
# the working set of the step: the bead arrays, the lists and the states
ws_mb=$(python3 -c "
import re; d = dict(re.findall(r'(\w+)=([^ ]+)', '''$line'''))
n = float(d['beads']); pairs = float(d['pairs_per_bead']) / 2 * n; contacts = float(d['bead_contacts_per_bead']) / 2 * n
print('%.0f' % max(1, (n * 216 + pairs * 5 + contacts * 2 * 108) / 1e6))" 2>/dev/null || echo 16)
bw_ws=$("$tmp/bandwidth" "$ws_mb" "$THREADS")
bw_mem=$("$tmp/bandwidth" 2048 "$THREADS")
python3 - "$line" "$bw_ws" "$bw_mem" "$THREADS" << 'EOF'
import re, sys
d = dict(re.findall(r'(\w+)=([^ ]+)', sys.argv[1]))
ws = dict(re.findall(r'(\w+)=([^ ]+)', sys.argv[2]))
mem = dict(re.findall(r'(\w+)=([^ ]+)', sys.argv[3]))
threads = int(sys.argv[4])
f = lambda k: float(d[k])
n, steps = f('beads'), f('steps')
pairs = f('pairs_per_bead') / 2 * n          # the half list's pairs, scanned every step
contacts = f('bead_contacts_per_bead') * n / 2
wcand, wcont = f('wall_candidates_per_bead') * n, f('wall_contacts_per_bead') * n
rebuild_every = steps / max(1.0, f('rebuilds'))
# Bytes each phase reads and writes per step (doubles 8 B, xyz 24 B; a contact's
# state 104 B and its partner 4 B, read from the current stream and written to
# the next); the partners' positions count once per bead (they are the
# neighbours' own, in cache: the beads are sorted by cell).
B = {
 'body+slurry': n * (48 + 8),                           # f and t preset, inverse mass read
 'neighbour': n * (24 + 24 + 40 + 4) / rebuild_every + pairs * 5 / rebuild_every * 2
              + contacts * 2 * 112 / rebuild_every,     # positions, x_build, cells; list written; states carried
 'contact': n * (72 + 17 + 96 + 4) + pairs * 5 + contacts * (2 * 108 + 52),
 'walls': n * 4 + wcand * (5 + 72 + 96) + wcont * 2 * 108,
 'integrate': n * 416,                                  # x, v, w, f, t, x_build, 1/m, 1/I: 232 + 184 B a bead
 'statistics': (contacts + wcont) / 9 * 2 * 48,          # onset and end events (a contact lasts ~9 steps)
}
work = {
 'body+slurry': '%.3g beads' % n,
 'neighbour': 'a rebuild every %.1f steps: %.3g pairs listed, cells of %.3g beads' % (rebuild_every, pairs, n),
 'contact': '%.3g pairs scanned, %.3g contacts' % (pairs, contacts),
 'walls': '%.3g wall candidates, %.3g wall contacts' % (wcand, wcont),
 'integrate': '%.3g beads, 2 half steps' % n,
 'statistics': 'about %.3g events (onsets and ends), sorted and counted' % ((contacts + wcont) / 9 * 2),
}
keys = {'body+slurry': 'body_s', 'neighbour': 'neighbour_s', 'contact': 'contact_s', 'walls': 'walls_s',
        'integrate': 'integrate_s', 'statistics': 'statistics_s'}
wall = f('wall_s')
bw_ws, bw_mem = float(ws['triad_gb_s']), float(mem['triad_gb_s'])
print()
print('%d beads, %d threads: %.4g bead-steps/s, %.1f us a step. Memory (bench/bandwidth.c, triad, %d threads): '
      '%.1f GB/s over %s MB (the working set), %.1f GB/s over 2 GB.' %
      (n, threads, f('bead_steps_per_s'), 1e6 * wall / steps, threads, bw_ws, ws['size_mb'], bw_mem))
print()
print('| phase | share | us a step | work a step | MB moved a step | GB/s | share of the working-set bandwidth |')
print('|---|---|---|---|---|---|---|')
for ph, k in keys.items():
    t = f(k) / steps
    gb = B[ph] / 1e9
    rate = gb / t if t > 0 else 0.0
    print('| %s | %.0f %% | %.1f | %s | %.2f | %.1f | %.0f %% |' %
          (ph, 100 * f(k) / wall, 1e6 * t, work[ph], B[ph] / 1e6, rate, 100 * rate / bw_ws))
EOF
if [ -n "$perf_top" ]; then
  echo
  echo "linux-perf (cpu-clock samples of the same bench, both threads; libgomp's own samples are threads waiting at a barrier):"
  echo
  echo "| share | function |"
  echo "|---|---|"
  echo "$perf_top"
fi
