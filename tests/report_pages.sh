#!/usr/bin/env bash
# report.html end to end: a short MiniZeta run and a two-condition study, the
# study's case and study file under names holding markup and quotes. Each page
# is well-formed, shows the figures of its summary.json, links only to files
# that exist, names no http(s) URL, and shows the hostile names as text
# (tests/report_check.py). The folders stay in WORK for the browser test.
#   report_pages.sh BEADMILL SOURCE_DIR WORK
set -euo pipefail
BM=$1
SRC=$2
W=$3
PY=/usr/bin/python3  # Debian's python (html.parser is in any python3)
[ -x "$PY" ] || PY=python3
rm -rf "$W"
mkdir -p "$W"
fails=0
check() {
  if eval "$1"; then echo "ok   $2"; else echo "FAIL $2"; fails=$((fails + 1)); fi
}
SHORT=(--set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set run.duration_s=0.003
       --set statistics.warmup_s=0.001 --set statistics.target_rel_error=0 --set output.vtk=false)
EVIL="<script>alert(1)</script>'\""
# a path may hold any byte but / and NUL: the markup spans a folder and a file
EDIR="$W/x<script>alert(1)<"
mkdir -p "$EDIR"
ECASE="$EDIR/script>'\".yaml"
cp "$SRC/examples/minizeta.yaml" "$ECASE"

"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/run" --beds "$W/beds" --threads 1 --quiet "${SHORT[@]}" 2> "$W/run.err"
check "[ -s '$W/run/report.html' ]" "a run writes report.html"
check "$PY '$SRC/tests/report_check.py' '$W/run/report.html' --summary '$W/run/summary.json' --has 'E_w, J/(kg s)' --has 'ew.png' --has 'summary.json'" "the run's page: well-formed, its figures, links to files that exist"

cat > "$EDIR/script>'\"-study.yaml" <<YAML
study:
  case: "script>'\\".yaml"
  set:
    beads.bulk_volume_cm3: 15
    beads.diameter_mm: 3
    run.duration_s: 0.003
    statistics.warmup_s: 0.001
    statistics.target_rel_error: 0
    output.vtk: false
  axes:
    agitator.speed_rpm: [1200, 2400]
YAML
"$BM" study "$EDIR/script>'\"-study.yaml" --out "$W/study" --beds "$W/beds" --threads 1 --quiet 2> "$W/study.err"
check "[ -s '$W/study/report.html' ] && [ -s '$W/study/speed_rpm-1200/report.html' ]" "a study writes report.html, and each condition its own"
check "$PY '$SRC/tests/report_check.py' '$W/study/report.html' --has speed_rpm-1200 --has speed_rpm-2400 --literal \"\$EVIL\"" "the study's page: well-formed, its conditions, the hostile study file's name as text"
check "grep -q 'href=\"speed_rpm-1200/report.html\"' '$W/study/report.html'" "each condition links to its run's page"
check "grep -q 'ew_speed.png' '$W/study/report.html' || ! grep -q '^pictures: PNG' <(\"$BM\" --version)" "the study's page shows its plots"
for c in 1200 2400; do
  d="$W/study/speed_rpm-$c"
  check "$PY '$SRC/tests/report_check.py' '$d/report.html' --summary '$d/summary.json' --literal \"\$EVIL\"" "condition $c: its figures, the hostile case name as text"
done
check "! grep -qi '<script' '$W/study/report.html' '$W'/study/*/report.html" "no page holds a <script> element"
echo "$fails failed"
[ $fails = 0 ]
