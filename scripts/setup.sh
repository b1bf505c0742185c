#!/usr/bin/env bash
# Install every Debian package beadmill needs to build, test and run.
# Idempotent: installs only what is missing. Run as root (or with sudo).
set -euo pipefail

PACKAGES=(
  build-essential  # gcc (C11, OpenMP via libgomp), make
  cmake
  pkg-config
  libyaml-dev      # case files
  zlib1g-dev       # the ParaView files' compression (vtkZLibDataCompressor)
  libcairo2-dev    # PNG pictures
  python3          # the CLI tests read JSON and CSV with it
  python3-numpy    # the Python bindings (python/beadmill): bead arrays, tables
  python3-pandas   # ... run folders as data frames (optional for users)
  python3-pytest   # ... their test suite
  python3-venv     # ... `pip install ./python` into a venv (docs/python.md)
  python3-wheel    # ... which then builds offline with Debian's setuptools
  python3-vtk9     # test cli_vtk: VTK's own XML readers (ParaView's) open the run's files
  libopenmpi-dev   # studies across cores and machines (mpirun -n K beadmill study)
  openmpi-bin      # mpirun
  chromium         # the browser test of report.html (ctest -L browser) and its screenshot
  chromium-driver  # ... driven through chromedriver
  python3-selenium # ... from Python (tests/report_browser.py)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present (${PACKAGES[*]})"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
