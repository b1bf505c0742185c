#!/usr/bin/env bash
# Every case in examples/ loads, sets up and runs (shortened to a few hundred
# steps) to status finished with no bead lost.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; n=0
for f in "$SRC"/examples/*.yaml; do
  n=$((n+1)); name=$(basename "$f" .yaml)
  if grep -q '^study:' "$f"; then  # a study file: its conditions load
    if "$BM" study "$f" --list --out "$W/$name" > "$W/$name.out" 2>&1; then echo "  ok: $name (study)"
    else echo "  FAILED: $name: $(cat "$W/$name.out")"; fails=$((fails+1)); fi
    continue
  fi
  dt=$(awk '/dt_s:/ {for (i=1;i<=NF;i++) if ($i ~ /dt_s:/) {v=$(i+1); gsub(/[,}]/,"",v); print v; exit}}' "$f")
  dur=$(python3 -c "print(300 * float('${dt:-1.1e-6}'))")
  small=()  # a mill case runs with a small charge: settling 28,600 beads takes a minute
  grep -q 'bulk_volume_cm3' "$f" && small=(--set beads.bulk_volume_cm3=10)
  if "$BM" run "$f" --out "$W/$name" --beds "$W/beds" --quiet --set run.duration_s="$dur" --set statistics.target_rel_error=0 "${small[@]}" 2>"$W/$name.err" &&
     grep -q '"status": "finished"' "$W/$name/summary.json" && grep -q '"lost_beads": 0' "$W/$name/summary.json"; then
    echo "  ok: $name"
  else
    echo "  FAILED: $name: $(cat "$W/$name.err")"; fails=$((fails+1))
  fi
done
# the two-bead example: its contact row gives the restitution it asks for
"$BM" run "$SRC/examples/two_beads.yaml" --out "$W/full" --quiet
python3 - "$W/full/contacts.csv" <<'PY' || fails=$((fails+1))
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1, rows
e = -float(rows[0]["vn_end_m_s"]) / float(rows[0]["vn_begin_m_s"])
assert abs(e - 0.9) < 0.009, e
print("  ok: two_beads restitution %.4f" % e)
PY
n=$((n+1))
# the C example of the README (examples/run_case.c): the same run through the
# library alone writes the same files as the CLI's
EX="$(dirname "$BM")/example_run_case"
n=$((n+1))
if "$EX" "$SRC/examples/two_beads.yaml" "$W/lib" > "$W/lib.out" 2>&1 && grep -q '^finished after 10000 steps' "$W/lib.out" &&
   cmp -s "$W/lib/contacts.csv" "$W/full/contacts.csv" && cmp -s "$W/lib/trajectory.csv" "$W/full/trajectory.csv" &&
   cmp -s "$W/lib/checkpoint.bin" "$W/full/checkpoint.bin"; then
  echo "  ok: examples/run_case.c runs two_beads through bm_run_case: contacts, trajectory, checkpoint as the CLI's"
else
  echo "  FAILED: examples/run_case.c: $(cat "$W/lib.out")"; fails=$((fails+1))
fi
echo "cli_examples: $((n-fails)) passed, $fails failed"
[ $fails -eq 0 ]
