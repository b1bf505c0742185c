#!/usr/bin/env bash
# The two commands of the README's quick start:
#   bash scripts/quickstart.sh run    set up, build, run the default case
#   bash scripts/quickstart.sh test   set up, build, run the test suite
# BUILD_DIR (default build) and JOBS (default nproc) may be set.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-}
case "$what" in run|test) ;; *) echo "usage: bash scripts/quickstart.sh run|test" >&2; exit 2;; esac

bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
WERROR=OFF
[ -n "${CI:-}" ] && WERROR=ON
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBM_WERROR=$WERROR >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"

if [ "$what" = run ]; then
  "$BUILD_DIR"/beadmill run examples/minizeta.yaml --out runs/minizeta --force
else
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" -LE long
fi
