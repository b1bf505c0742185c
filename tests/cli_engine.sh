#!/usr/bin/env bash
# The engine's refusals as the CLI shows them (issue 19): each an error with
# exit status 2 naming the file, line and key, from check and run alike, and a
# run that is refused writes no result.
set -uo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
# expect_error NAME "yaml text" "expected message fragment" [extra args]: check and run
expect_error() {
  local name=$1 text=$2 want=$3; shift 3
  printf '%s\n' "$text" > "$W/$name.yaml"
  local out rc cmd
  for cmd in check run; do
    if [ $cmd = run ]; then out=$(timeout 20 "$BM" run "$W/$name.yaml" --out "$W/out_$name" --quiet "$@" 2>&1); rc=$?
    else out=$("$BM" check "$W/$name.yaml" "$@" 2>&1); rc=$?; fi
    checks=$((checks+1))
    if [ $rc -eq 2 ] && grep -qF -- "$want" <<<"$out" && [ ! -e "$W/out_$name/summary.json" ]; then
      echo "  ok: $name ($cmd): $out"
    else echo "  FAILED: $name ($cmd, rc $rc): want '$want', got: $out"; fails=$((fails+1)); fi
  done
}
# expect_ok NAME "yaml text" "expected fragment of check's output" [extra args]
expect_ok() {
  local name=$1 text=$2 want=$3; shift 3
  printf '%s\n' "$text" > "$W/$name.yaml"
  local out rc
  out=$("$BM" check "$W/$name.yaml" "$@" 2>&1); rc=$?
  checks=$((checks+1))
  if [ $rc -eq 0 ] && grep -qF -- "$want" <<<"$out"; then echo "  ok: $name: $(tr '\n' ' ' <<<"$out")"
  else echo "  FAILED: $name (rc $rc): want '$want', got: $out"; fails=$((fails+1)); fi
}

# (run has 20 s: a case it should refuse may run on for ever)
# 2. more steps than a run counts: refused, not "finished" with 0 steps
TWO=$'run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}\nbeads:\n  list:\n    - {position_m: [0, 0, 0], velocity_m_s: [1, 0, 0], diameter_mm: 2}\n    - {position_m: [0.0021, 0, 0], velocity_m_s: [-1, 0, 0], diameter_mm: 2}'
expect_error too_many_steps "$TWO" "run.duration_s: 0.0001 s at run.dt_s = 1e-23 s is 1e+19 steps" --set run.dt_s=1e-23
expect_error too_many_steps_file "${TWO/dt_s: 1e-8/dt_s: 1e-20}" "too_many_steps_file.yaml:1: run.duration_s"

echo "cli_engine: $checks checks, $fails failed"
[ $fails -eq 0 ]
