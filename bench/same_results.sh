#!/usr/bin/env bash
# Whether two builds give the same results, bit for bit: a dry and a wet small
# mill and the box example, run by each, and every result file compared with
# cmp (trajectories, time series, spectra, contact records, probes, checkpoint).
# A speed change that should not change the physics must pass this.
#   bash bench/same_results.sh OLD_BEADMILL NEW_BEADMILL [WORK_DIR]
#   (an old build: git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build && cmake --build /tmp/old/build)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,7p "$0" >&2; exit 2; }
OLD=$1; NEW=$2; W=${3:-runs/same_results}
mkdir -p "$W"
common=(--set output.pictures=false --set output.vtk=false --set output.trajectory=true --quiet)
mill=(--set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set statistics.warmup_s=0.001)
for v in old new; do
  B=$OLD; [ $v = new ] && B=$NEW
  rm -rf "$W/$v"
  "$B" run examples/minizeta.yaml --out "$W/$v/dry" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.004 --set slurry.enabled=false --threads 2
  "$B" run examples/minizeta.yaml --out "$W/$v/wet" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.003 --set output.contacts=true --threads 1
  "$B" run examples/box.yaml --out "$W/$v/box" "${common[@]}" --set output.contacts=true --threads 2
done
diffs=0
for c in dry wet box; do
  for f in "$W/old/$c"/*; do
    n=$(basename "$f")
    case $n in summary.json|config.yaml) continue ;; esac  # they hold timings and versions
    # the VTK files name the version in a comment line: compare the rest
    if ! cmp -s <(grep -av '^<!-- beadmill' "$f") <(grep -av '^<!-- beadmill' "$W/new/$c/$n"); then
      echo "differs: $c/$n"; diffs=$((diffs + 1))
    fi
  done
done
[ $diffs -eq 0 ] && echo "same results: every file of the dry mill, the wet mill and the box is identical"
[ $diffs -eq 0 ]
