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

# 4. listed beads that overlap each other or a wall: refused, naming both and by how much
expect_error list_overlap "${TWO/0.0021, 0, 0/0.0019, 0, 0}" "beads.list.0: the bead overlaps beads.list.1 by 0.0001 m (0.1 of the smaller radius)"
FLOOR=$'walls:\n  planes:\n    - {name: floor, point_m: [0, 0, -0.0009], normal: [0, 0, 1]}'
expect_error wall_overlap "$TWO"$'\n'"$FLOOR" "beads.list.0: the bead overlaps wall floor by 0.0001 m (0.1 of its radius)"
expect_error wall_overlap_second "$TWO"$'\n'"${FLOOR/-0.0009/-0.00099}" "beads.list.0: the bead overlaps wall floor by 1e-05 m"
# touching, not overlapping: accepted (a bead on the floor, two beads side by side)
expect_ok list_touching "${TWO/0.0021, 0, 0/0.002, 0, 0}"$'\n'"${FLOOR/-0.0009/-0.001}" "is ready to run"

# 3. the time-step check: only contacts that can happen, a wall's impact at the bead's
# speed plus the wall's, a warning from the measured steps per contact, no advice <= 0
SLURRY1=$'run: {duration_s: 1e-3, dt_s: 1e-4, gravity_m_s2: [0, 0, 0]}\nslurry: {enabled: true, field: still}\nbeads:\n  list:\n    - {position_m: [0, 0, 0], diameter_mm: 2}'
expect_ok one_bead_slurry "$SLURRY1" "no contact can happen"
E01=$'run: {duration_s: 1e-4, dt_s: 5.9e-7, gravity_m_s2: [0, 0, 0]}\ninteractions: {default: {restitution: 0.1}}\nbeads:\n  list:\n    - {position_m: [0, 0, 0], velocity_m_s: [1, 0, 0], diameter_mm: 2}\n    - {position_m: [0.003, 0, 0], velocity_m_s: [-1, 0, 0], diameter_mm: 2}'
expect_ok warn_e01 "$E01" "warning: fewer than 40 steps per contact"
expect_ok wall_speed $'run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}\nbeads:\n  list:\n    - {position_m: [0, 0, 0.01], velocity_m_s: [0, 0, -1], diameter_mm: 2}\nwalls:\n  planes:\n    - {name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}' "at the fastest expected impact (1 m/s"
expect_ok mill_tip $'run: {duration_s: 1e-4, dt_s: 1e-7}\nchamber: {enabled: true}\nbeads:\n  list:\n    - {position_m: [0.02, 0, 0.04], diameter_mm: 2}' "at the fastest expected impact (4.65 m/s"
expect_error no_step "${TWO/velocity_m_s: \[1, 0, 0\]/velocity_m_s: [1e200, 0, 0]}" "run.dt_s: no step resolves the shortest contact"
printf -v out '%s' "$("$BM" check "$W/no_step.yaml" 2>&1)"
checks=$((checks+1))
if grep -qF "<= 0" <<<"$out"; then echo "  FAILED: no_step advises run.dt_s <= 0: $out"; fails=$((fails+1)); else echo "  ok: no advice <= 0"; fi

# 5. a wall's material: named when several are listed (it fell back to the first), or rigid
MATS=$'materials:\n  zirconia: {density_kg_m3: 6000}\n  steel: {density_kg_m3: 7900}'
expect_error plane_unnamed "$TWO"$'\n'"$MATS"$'\n'"${FLOOR/-0.0009/-0.002}" "plane_unnamed.yaml:11: walls.planes.0.material: not given, and the case lists 2 materials (zirconia, steel)"
expect_error chamber_unnamed $'materials:\n  zirconia: {}\n  steel: {}\nchamber:\n  diameter_mm: 85\nagitator:\n  material: steel' "chamber_unnamed.yaml:4: chamber.material: not given, and the case lists 2 materials"
expect_error bead_rigid "${TWO/diameter_mm: 2\}/diameter_mm: 2, material: rigid\}}" "beads.list.0.material: rigid is a wall's material, not a bead's"
expect_error named_rigid $'materials:\n  rigid: {density_kg_m3: 6000}' "named_rigid.yaml:2: materials.rigid: the name rigid is kept for rigid walls"
expect_ok plane_rigid "$TWO"$'\n'"$MATS"$'\n'"${FLOOR/-0.0009\]/-0.002], material: rigid}"$'\ninteractions:\n  zirconia-rigid: {restitution: 0.5}' "is ready to run"
expect_ok plane_steel "$TWO"$'\n'"$MATS"$'\n'"${FLOOR/-0.0009\]/-0.002], material: steel}" "is ready to run"
# one material: an unnamed wall is of it, as before
expect_ok plane_one_material "$TWO"$'\n'"${FLOOR/-0.0009/-0.002}" "is ready to run"

# 6. contacts.csv: the centre-of-mass impact energy beside the seed's, on a known head-on
# pair (2 m/s, two 2 mm zirconia beads) and a bead on a floor (1 m/s), e = 0.9, no friction
printf '%s\n' 'run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}' \
  'interactions: {default: {restitution: 0.9, friction: 0}}' 'output: {contacts: true}' \
  'beads: {list: [{position_m: [0, 0, 0], velocity_m_s: [1, 0, 0], diameter_mm: 2},' \
  '               {position_m: [0.0021, 0, 0], velocity_m_s: [-1, 0, 0], diameter_mm: 2}]}' > "$W/pair.yaml"
printf '%s\n' 'run: {duration_s: 1e-4, dt_s: 1e-8, gravity_m_s2: [0, 0, 0]}' \
  'interactions: {default: {restitution: 0.9, friction: 0}}' 'output: {contacts: true}' \
  'beads: {list: [{position_m: [0, 0, 0.00102], velocity_m_s: [0, 0, -1], diameter_mm: 2}]}' \
  'walls: {planes: [{name: floor, point_m: [0, 0, 0], normal: [0, 0, 1]}]}' > "$W/floor.yaml"
for c in pair floor; do "$BM" run "$W/$c.yaml" --out "$W/out_$c" --quiet 2>/dev/null; done
checks=$((checks+1))
if python3 - "$W/out_pair/contacts.csv" "$W/out_floor/contacts.csv" <<'PY'
import csv, math, sys
m = 6000 * 4 / 3 * math.pi * 1e-3 ** 3  # a 2 mm zirconia bead, kg
ok = True
for path, v, mu, m_seed in ((sys.argv[1], 2.0, m / 2, m), (sys.argv[2], 1.0, m, m)):
    rows = list(csv.DictReader(open(path)))
    assert len(rows) == 1, (path, len(rows))
    r = rows[0]
    com, seed, diss = float(r["impact_energy_com_J"]), float(r["impact_energy_J"]), float(r["dissipated_J"])
    e = -float(r["vn_end_m_s"]) / float(r["vn_begin_m_s"])  # vn > 0 approaching
    want_com, want_seed = 0.5 * mu * v * v, 0.5 * m_seed * v * v
    share = diss / com
    print(f"  {r['kind']}: impact_energy_com_J {com:.6g} (1/2 mu v^2 = {want_com:.6g}), impact_energy_J "
          f"{seed:.6g} ({want_seed:.6g}), dissipated/com {share:.6f}, 1 - e^2 {1 - e * e:.6f} (e = {e:.6f})")
    # the file holds 6 significant digits: a relative rounding of at most 5e-6
    ok &= abs(com / want_com - 1) < 5e-6 and abs(seed / want_seed - 1) < 5e-6
    ok &= abs(share - (1 - e * e)) < 2e-5 and abs(e - 0.9) < 0.01
sys.exit(0 if ok else 1)
PY
then echo "  ok: contacts.csv impact energies"; else echo "  FAILED: contacts.csv impact energies"; fails=$((fails+1)); fi

echo "cli_engine: $checks checks, $fails failed"
[ $fails -eq 0 ]
