#!/usr/bin/env bash
# The Python bindings' suite (python/tests, pytest) on this build's shared
# library and tool. It takes the first python3 that has numpy and pytest
# (Debian's /usr/bin/python3 with python3-numpy and python3-pytest, which
# scripts/setup.sh installs); without one it is skipped (exit 77), saying so.
#   bash tests/python_suite.sh LIBBEADMILL_SO BEADMILL SOURCE_DIR
set -euo pipefail
LIB=$(realpath "$1") CLI=$(realpath "$2") SRC=$(realpath "$3")
PY=""
for p in python3 /usr/bin/python3; do
  if command -v "$p" > /dev/null && "$p" -c "import numpy, pytest" 2> /dev/null; then PY=$p; break; fi
done
if [ -z "$PY" ]; then
  echo "python_suite: skipped: no python3 with numpy and pytest (apt-get install python3-numpy python3-pytest)"
  exit 77
fi
cd "$SRC"
BEADMILL_LIBRARY=$LIB BEADMILL_CLI=$CLI PYTHONPATH=$SRC/python "$PY" -m pytest -q -p no:cacheprovider python/tests

# pip install ./python, as docs/python.md gives it, with no network (PIP_NO_INDEX:
# pip may not look for anything online), into a venv that sees Debian's numpy;
# then the installed package, run from outside the source tree, finds the
# library at $BEADMILL_LIBRARY and steps a case
if ! "$PY" -c "import ensurepip, wheel, setuptools" 2> /dev/null; then
  echo "python_suite: pip install not checked: needs python3-venv and python3-wheel (scripts/setup.sh)"
  exit 0
fi
VENV=$(mktemp -d)
trap 'rm -rf "$VENV"' EXIT
"$PY" -m venv --system-site-packages "$VENV/env"
cp -r "$SRC/python" "$VENV/python"   # pip builds in the tree it is given: not in the source's
PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 "$VENV/env/bin/pip" install -q "$VENV/python" > "$VENV/pip.log" 2>&1 ||
  { cat "$VENV/pip.log"; echo "python_suite: FAIL: pip install ./python (offline)"; exit 1; }
cd "$VENV"
BEADMILL_LIBRARY=$LIB "$VENV/env/bin/python" - "$SRC/examples/two_beads.yaml" <<'PYEOF'
import os, sys
import beadmill
assert os.path.dirname(beadmill.__file__).startswith(os.path.dirname(os.path.dirname(sys.executable))), beadmill.__file__
sim = beadmill.Simulation(sys.argv[1])
x0 = sim.positions.copy()
sim.step(100)
assert sim.steps == 100 and (sim.positions != x0).any(), "the installed package did not step the case"
print("python_suite: pip install ./python (offline) installs a package that runs:", beadmill.__file__)
PYEOF
