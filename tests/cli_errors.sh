#!/usr/bin/env bash
# Bad input is an error naming file, line and key, with exit status 2, and
# nothing already written is touched.
set -uo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
# expect_error NAME "yaml text" "expected message fragment" [extra args]
expect_error() {
  local name=$1 text=$2 want=$3; shift 3
  printf '%s\n' "$text" > "$W/$name.yaml"
  local out rc
  out=$("$BM" check "$W/$name.yaml" "$@" 2>&1); rc=$?
  checks=$((checks+1))
  if [ $rc -eq 2 ] && grep -qF -- "$want" <<<"$out"; then echo "  ok: $name: $out"
  else echo "  FAILED: $name (rc $rc): want '$want', got: $out"; fails=$((fails+1)); fi
}
expect_error unknown_key $'run:\n  duration_s: 0.01\n  dtt_s: 1e-6' "unknown_key.yaml:3: run.dtt_s"
expect_error unknown_section $'run:\n  dt_s: 1e-6\nrunn:\n  x: 1' "unknown_section.yaml:3: runn"
expect_error missing_value $'run:\n  dt_s:\n' "missing_value.yaml:2: run.dt_s"
expect_error negative_dt $'run:\n  dt_s: -1e-6' "negative_dt.yaml:2: run.dt_s"
expect_error not_a_number $'run:\n  duration_s: 1.0x' "not_a_number.yaml:2: run.duration_s"
expect_error bad_restitution $'interactions:\n  default:\n    restitution: 1.5' "bad_restitution.yaml:3: interactions.default.restitution"
expect_error bad_poisson $'materials:\n  zr:\n    poisson_ratio: 0.7' "bad_poisson.yaml:3: materials.zr.poisson_ratio"
expect_error bad_model $'contact:\n  model: hooke' "bad_model.yaml:2: contact.model"
expect_error unknown_material $'beads:\n  material: steel\n  count: 1\n  box_max_m: [0.01, 0.01, 0.01]' "unknown_material.yaml:2: beads.material"
expect_error plane_without_normal $'walls:\n  planes:\n    - name: floor\n      point_m: [0, 0, 0]' "plane_without_normal.yaml:3: walls.planes"
expect_error bad_vector $'run:\n  gravity_m_s2: [0, -9.81]' "bad_vector.yaml:2: run.gravity_m_s2"
expect_error bad_set $'run:\n  dt_s: 1e-6' "--set run.dt_s" --set run.dt_s=-3
# rules across keys: the library's check of the definition, at the line of a key the case gives
expect_error shaft_in_chamber $'chamber:\n  diameter_mm: 35\nagitator:\n  shaft_diameter_mm: 40' "shaft_in_chamber.yaml:4: agitator.shaft_diameter_mm: 40 mm must be below chamber.diameter_mm (35 mm)"
expect_error short_chamber $'chamber:\n  length_mm: 75' "short_chamber.yaml:2: chamber.length_mm: agitator.shaft_end_mm: 80 mm must be at most chamber.length_mm (75 mm)"
expect_error region_needs_mill $'beads:\n  region: mill' "region_needs_mill.yaml:2: beads.region: mill needs the mill"
expect_error unstable_dt $'run: {dt_s: 5e-5}\nbeads: {count: 10, box_max_m: [0.02, 0.02, 0.02]}\ncontact: {impact_speed_m_s: 5}' "run.dt_s"

# a finished result is not overwritten without --force, and stays intact
printf 'run: {duration_s: 0.0005}\nbeads: {count: 20, box_max_m: [0.01, 0.01, 0.01]}\n' > "$W/ok.yaml"
"$BM" run "$W/ok.yaml" --out "$W/out" --quiet 2>/dev/null
before=$(md5sum "$W/out/summary.json")
out=$("$BM" run "$W/ok.yaml" --out "$W/out" --quiet 2>&1); rc=$?
checks=$((checks+1))
if [ $rc -eq 2 ] && grep -q -- "--force" <<<"$out" && [ "$(md5sum "$W/out/summary.json")" = "$before" ]; then
  echo "  ok: existing output refused and untouched: $out"
else echo "  FAILED: existing output (rc $rc): $out"; fails=$((fails+1)); fi
# a bad case aimed at an existing result leaves it as it was, even with --force
printf 'run: {duration_s: -1}\n' > "$W/bad.yaml"
out=$("$BM" run "$W/bad.yaml" --out "$W/out" --force --quiet 2>&1); rc=$?
checks=$((checks+1))
if [ $rc -eq 2 ] && [ "$(md5sum "$W/out/summary.json")" = "$before" ] && ! ls "$W/out" | grep -q '\.tmp$'; then
  echo "  ok: bad case with --force leaves the old result: $out"
else echo "  FAILED: bad case with --force (rc $rc): $out"; fails=$((fails+1)); fi
"$BM" run "$W/ok.yaml" --out "$W/out" --quiet --force 2>/dev/null; rc=$?
checks=$((checks+1))
if [ $rc -eq 0 ]; then echo "  ok: --force reuses the folder"; else echo "  FAILED: --force"; fails=$((fails+1)); fi
out=$("$BM" run "$W/ok.yaml" --bogus 2>&1); rc=$?
checks=$((checks+1))
if [ $rc -eq 2 ] && grep -q -- "--bogus" <<<"$out"; then echo "  ok: unknown option: $out"
else echo "  FAILED: unknown option"; fails=$((fails+1)); fi
out=$("$BM" run "$W/missing.yaml" 2>&1); rc=$?
checks=$((checks+1))
if [ $rc -eq 2 ] && grep -q "missing.yaml" <<<"$out"; then echo "  ok: missing file: $out"
else echo "  FAILED: missing file: $out"; fails=$((fails+1)); fi

echo "cli_errors: $((checks-fails)) passed, $fails failed"
[ $fails -eq 0 ]
