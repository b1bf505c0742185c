#!/usr/bin/env bash
# Whether two builds give the same results, bit for bit: a dry and a wet small
# mill, the box and the two-bead examples, and the kinetics walk-through (fit
# the example sizes, correlate with three short mill runs, predict), run by
# each, and the MiniZeta from meshes and the disc mill (mesh walls, turning
# and still), and every result file compared with cmp (trajectories, time series,
# spectra, contact records, probes, checkpoints, fits, models, predictions,
# pictures). A change that should not change the physics must pass this.
#   bash bench/same_results.sh OLD_BEADMILL NEW_BEADMILL [WORK_DIR]
#   (an old build: git worktree add /tmp/old COMMIT && cmake -S /tmp/old -B /tmp/old/build && cmake --build /tmp/old/build)
#   env: REUSE_OLD=1 keeps WORK_DIR/old when it is there (the old build's
#   results, made once); NEW_NAME (default new) names the new build's folder,
#   so that several new builds can be checked against one old.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,12p "$0" >&2; exit 2; }
OLD=$1; NEW=$2; W=${3:-runs/same_results}; NN=${NEW_NAME:-new}
# threads sleep at barriers: on a busy machine spinning threads starve each
# other (results do not depend on it)
export OMP_WAIT_POLICY=PASSIVE
mkdir -p "$W"
common=(--set output.pictures=false --set output.vtk=false --set output.trajectory=true --quiet)
mill=(--set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set statistics.warmup_s=0.001
      --set statistics.target_rel_error=0) # the duration as given, not on to a target error
cases=(dry wet box two_beads mesh disc n1200 n1800 n2400 fit model pred)
for v in old "$NN"; do
  B=$OLD; [ "$v" = old ] || B=$NEW
  [ "$v" = old ] && [ -n "${REUSE_OLD:-}" ] && [ -d "$W/old" ] && continue
  rm -rf "$W/$v"
  "$B" run examples/minizeta.yaml --out "$W/$v/dry" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.004 --set slurry.enabled=false --threads 2
  "$B" run examples/minizeta.yaml --out "$W/$v/wet" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.003 --set output.contacts=true --threads 1
  "$B" run examples/box.yaml --out "$W/$v/box" "${common[@]}" --set output.contacts=true --threads 2
  "$B" run examples/two_beads.yaml --out "$W/$v/two_beads" --quiet --threads 1
  "$B" run examples/minizeta-mesh.yaml --out "$W/$v/mesh" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.003 --set output.contacts=true --threads 2
  "$B" run examples/disc-mill.yaml --out "$W/$v/disc" --beds "$W/beds" "${common[@]}" "${mill[@]}" \
    --set run.duration_s=0.003 --set output.contacts=true --threads 2
  # the kinetics walk-through: real runs (3 mm beads, as in the example data), pictures on
  for n in 1200 1800 2400; do
    "$B" run examples/minizeta.yaml --out "$W/$v/n$n" --beds "$W/beds" --quiet --set output.vtk=false \
      "${mill[@]}" --set run.duration_s=0.003 --set agitator.speed_rpm=$n --threads 2
  done
  "$B" fit examples/kinetics/sizes_synthetic.csv --out "$W/$v/fit" > "$W/$v/fit.out"
  "$B" correlate "$W/$v/fit/fits.json" "$W/$v/n1200" "$W/$v/n1800" "$W/$v/n2400" --out "$W/$v/model" > "$W/$v/model.out" 2>&1
  "$B" predict "$W/$v/model/model.json" "$W/$v/n1200" --times 0:60:61 --data examples/kinetics/sizes_synthetic.csv \
    --out "$W/$v/pred" > "$W/$v/pred.out" 2>&1
done
# FILE, the run folder's prefix to drop, the file's name: its comparable text
comparable() {
  case $(basename "$3") in
    *.out) grep -av '^<!-- beadmill' "$1" | sed "s#$2#DIR/#g" | tr -s ' ' ;;
    # the wall time so far is the machine's, not a result
    checkpoint.json) sed 's/"wall_time_total_s": [^,}]*//' "$1" ;;
    *) grep -av '^<!-- beadmill' "$1" | sed "s#$2#DIR/#g" ;;
  esac
}
diffs=0 files=0
for c in "${cases[@]}"; do
  for f in "$W/old/$c"/* "$W/old/$c.out"; do
    [ -f "$f" ] || continue
    n=${f#"$W/old/"}
    case $(basename "$n") in summary.json|config.yaml|report.html|checkpoint.json) continue ;; esac  # they hold timings and versions
    files=$((files + 1))
    [ -f "$W/$NN/$n" ] || { echo "missing: $n"; diffs=$((diffs + 1)); continue; }
    # the VTK files name the version in a comment line, the model and the
    # prediction their inputs' paths (old/ or new/), whose lengths pad the
    # printed tables' columns (*.out: runs of spaces count as one): compare the rest
    if ! cmp -s <(comparable "$f" "$W/old/" "$n") <(comparable "$W/$NN/$n" "$W/$NN/" "$n"); then
      echo "differs: $n"; diffs=$((diffs + 1))
    fi
  done
done
[ $diffs -eq 0 ] && echo "same results: all $files files of ${cases[*]} are identical"
[ $diffs -eq 0 ]
