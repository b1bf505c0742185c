#!/usr/bin/env bash
# Run the libFuzzer harnesses for a set time each, two at a time:
#   CC=clang cmake -S . -B build-fuzz -DBM_FUZZ=ON -DBM_SHARED=OFF -DBM_CAIRO=OFF
#   cmake --build build-fuzz -j2
#   bash fuzz/run.sh SECONDS [NAME...]      (NAME: case set sizedata json checkpoint)
# Each starts from a copy of its seeds (fuzz/corpus/NAME) in
# build-fuzz/fuzz/work/NAME, logs to build-fuzz/fuzz/logs/NAME.log and leaves
# what crashes in build-fuzz/fuzz/crashes/NAME/ (copy a fixed one into
# fuzz/regressions/NAME/: the default suite replays it). Prints one line per
# harness: seconds, executions, exec/s, coverage (libFuzzer's cov: and ft:),
# findings. Exit status 1 when anything was found.
set -uo pipefail
SECONDS_EACH=${1:?usage: fuzz/run.sh SECONDS [NAME...]}
shift
SRC=$(cd "$(dirname "$0")/.." && pwd)
B=${BM_FUZZ_BUILD:-$SRC/build-fuzz}
NAMES=("$@")
[ ${#NAMES[@]} -gt 0 ] || NAMES=(case set sizedata json checkpoint)
declare -A MAXLEN=([case]=16384 [set]=4096 [sizedata]=16384 [json]=16384 [checkpoint]=262144)
mkdir -p "$B/fuzz/logs"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

one() {
  local n=$1 exe="$B/fuzz/fuzz_$1"
  [ -x "$exe" ] || { echo "fuzz/run.sh: $exe missing (build with -DBM_FUZZ=ON)" >&2; return 2; }
  local work="$B/fuzz/work/$n" crashes="$B/fuzz/crashes/$n"
  mkdir -p "$work" "$crashes"
  cp -n "$SRC/fuzz/corpus/$n"/* "$work/" 2>/dev/null
  local t0=$(date +%s)
  "$exe" "$work" -max_total_time="$SECONDS_EACH" -max_len="${MAXLEN[$n]:-16384}" -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$crashes/" > "$B/fuzz/logs/$n.log" 2>&1
  echo $(( $(date +%s) - t0 )) > "$B/fuzz/logs/$n.seconds"
}

status=0
i=0
for n in "${NAMES[@]}"; do
  one "$n" &
  i=$((i + 1))
  if [ $((i % 2)) -eq 0 ]; then wait; fi
done
wait
printf '%-11s %8s %12s %8s %8s %8s %s\n' harness seconds executions exec/s cov ft findings
for n in "${NAMES[@]}"; do
  log="$B/fuzz/logs/$n.log"
  [ -f "$log" ] || continue
  execs=$(awk '/stat::number_of_executed_units:/ {print $2}' "$log")
  rate=$(awk '/stat::average_exec_per_sec:/ {print $2}' "$log")
  secs=$(cat "$B/fuzz/logs/$n.seconds" 2>/dev/null)
  cov=$(grep -ao '^#[0-9].* cov: [0-9]*' "$log" | tail -1 | awk '{print $NF}')
  ft=$(grep -ao '^#[0-9].* ft: [0-9]*' "$log" | tail -1 | awk '{print $NF}')
  found=$(find "$B/fuzz/crashes/$n" -type f | wc -l)
  [ "$found" -eq 0 ] || status=1
  printf '%-11s %8s %12s %8s %8s %8s %s\n' "$n" "${secs:-?}" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$found"
done
exit $status
