#!/usr/bin/env bash
# docs/img/report.png: the report.html of a run folder in headless Chromium,
# through the browser test's own code (tests/report_browser.py --screenshot).
#   scripts/report_screenshot.sh [RUN_FOLDER] [PNG]
# default: runs/minizeta (beadmill run examples/minizeta.yaml), docs/img/report.png.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RUN=${1:-runs/minizeta}
PNG=${2:-$ROOT/docs/img/report.png}
[ -s "$RUN/report.html" ] || { echo "report_screenshot: no $RUN/report.html (run the case first)" >&2; exit 1; }
mkdir -p "$(dirname "$PNG")"
/usr/bin/python3 "$ROOT/tests/report_browser.py" --screenshot "$RUN/report.html" "$PNG"
