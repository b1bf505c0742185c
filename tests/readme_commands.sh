#!/usr/bin/env bash
# The README's commands, run in order, as written, in a clean copy of the
# repository: what a newcomer is shown must work. Labelled long (it builds
# and runs the quick start's case, about a quarter of an hour on 2 cores);
# .ci/run runs it after the suite.
#   bash tests/readme_commands.sh SOURCE_DIR [WORK_DIR]
#
# The copy holds the files a clean clone would: git's tracked files and the
# untracked ones it does not ignore. Every indented block of README.md is a
# list of commands (a line ending in \ goes on), run by one bash in the copy's
# root, stopping at the first that fails and naming it. Three things differ
# from a user's shell, each for a reason:
#   - `scripts/quickstart.sh test` is skipped: it is .ci/run's first step,
#     which runs this test;
#   - HOME is a folder of the work dir, so `--prefix $HOME/.local` installs
#     there, not into the tester's home;
#   - python3 is the first python3 with numpy (this machine's PATH may start
#     with a Python that cannot see Debian's packages), and as root OpenMPI's
#     mpirun is allowed to run (its OMPI_ALLOW_RUN_AS_ROOT variables).
# Then the files the README says the commands write are checked.
set -euo pipefail
SRC=$(realpath "$1")
WORK=${2:-$(mktemp -d)}
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
CLONE=$WORK/clone
fail() { echo "readme: FAIL: $*" >&2; exit 1; }

rm -rf "$CLONE"
mkdir -p "$CLONE" "$WORK/home" "$WORK/bin"
if git -C "$SRC" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  (cd "$SRC" && git ls-files -z --cached --others --exclude-standard |
     while IFS= read -r -d '' f; do [ -e "$f" ] && printf '%s\0' "$f"; done |
     tar --null -T - -cf -) | tar -xf - -C "$CLONE"
else
  fail "$SRC is not a git work tree: cannot tell its files from build outputs"
fi
[ -e "$CLONE/build" ] && fail "the copy holds build/: it is not clean"

for p in python3 /usr/bin/python3; do
  if command -v "$p" > /dev/null && "$p" -c "import numpy" 2> /dev/null; then
    ln -sf "$(command -v "$p")" "$WORK/bin/python3"
    break
  fi
done

# README.md -> one script: each command echoed, then run; set -e stops at the first failure
python3 - "$CLONE/README.md" > "$WORK/readme_commands.sh" <<'PYEOF'
import shlex, sys
lines = open(sys.argv[1]).read().split("\n")
cmds, prev_blank, in_block, cur = [], True, False, ""
for line in lines:
    if line.startswith("    ") and (in_block or prev_blank):
        in_block = True
        text = line[4:]
        cur = cur + text[:-1] + " " if text.endswith("\\") else cur + text
        if not text.endswith("\\"):
            cmds.append(cur.strip())
            cur = ""
    else:
        in_block = False
    prev_blank = line.strip() == ""
print("set -euo pipefail")
n = 0
for c in cmds:
    if "scripts/quickstart.sh test" in c:
        print("echo %s" % shlex.quote("readme: skipped (it is .ci/run's first step): " + c))
        continue
    n += 1
    print("echo %s" % shlex.quote("readme: [%d] $ %s" % (n, c)))
    print("SECONDS=0")
    print(c)
    print("echo \"readme: [%d] done in ${SECONDS} s\"" % n)
if n < 10:
    sys.exit("readme: found only %d commands in the README" % n)
PYEOF

cd "$CLONE"
export HOME=$WORK/home PATH=$WORK/bin:$PATH
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
bash "$WORK/readme_commands.sh" 2>&1 | tee "$WORK/readme.log" | grep --line-buffered '^readme:' ||
  { tail -40 "$WORK/readme.log"; fail "a README command failed (the last one named above; log: $WORK/readme.log)"; }

# what the README says those commands write
status() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$1"; }
for run in runs/minizeta runs/n1800 runs/disc-mill; do
  for f in summary.json config.yaml timeseries.csv spectra.csv; do
    [ -s "$run/$f" ] || fail "$run/$f: missing or empty"
  done
  [ "$(status "$run/summary.json")" = finished ] || fail "$run: status $(status "$run/summary.json")"
done
for f in runs/quick-study/study.csv kinetics/fit/fits.json kinetics/model/model.json \
         kinetics/predict/prediction.csv runs/flow.csv runs/ew-speed/n1200/summary.json runs/from-c/summary.json; do
  [ -s "$f" ] || fail "$f: missing or empty"
done
ls runs/geometry/*.stl > /dev/null 2>&1 || fail "runs/geometry: no STL files"
[ "$(tail -n +2 runs/quick-study/study.csv | wc -l)" -eq 3 ] || fail "runs/quick-study/study.csv: not 3 conditions"
[ -e "$HOME/.local/include/beadmill/run.h" ] || fail "cmake --install: no headers under \$HOME/.local"
# The default run's folder at most half of what the same case wrote before its
# frames and checkpoint were compressed: 96,846,544 bytes with 32 frames at
# afd42f6, a base64 frame 2.6 MB (docs/outputs.md). The run lasts until E_w is
# steady, so its frame count follows the results: the reference is taken for
# as many frames (beads and agitator: 2 data sets a frame).
size=$(du -sb runs/minizeta | cut -f1)
sets=$(grep -c '<DataSet' runs/minizeta/beads.pvd)
frames=$((sets / 2))
ref=$((96846544 + (frames - 32) * 2600000))
echo "readme: runs/minizeta: $size bytes, $sets data sets in beads.pvd; the old format's $ref bytes for $frames frames"
[ "$frames" -ge 8 ] && [ $((sets % 2)) -eq 0 ] || fail "runs/minizeta/beads.pvd: $sets data sets, not 2 for each of 8 frames or more"
[ "$size" -le $((ref / 2)) ] || fail "runs/minizeta: $size bytes, more than half of the $ref the old format took for $frames frames"
echo "readme: every README command worked, in order, in a clean copy"
