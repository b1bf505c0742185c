#!/usr/bin/env bash
# fit -> correlate -> predict end to end: three short mill runs give real
# summaries; size data built from their E_w with a known K_p(E_w) must come
# back exactly (the fitted K_p, the relation, and the predicted sizes). Bad
# data and bad options exit 2 with file and line, and write nothing.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fails=0; checks=0
check() { checks=$((checks+1)); if eval "$1"; then echo "  ok: $2"; else echo "  FAILED: $2"; fails=$((fails+1)); fi; }
. "$(dirname "$0")/pictures.sh"
small=(--set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=15 --set beads.diameter_mm=3 --set run.duration_s=0.003
       --set statistics.warmup_s=0.001 --set output.pictures=false --set output.vtk=false --quiet)
for n in 1200 1800 2400; do
  "$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/n$n" "${small[@]}" --set agitator.speed_rpm=$n 2>/dev/null
done

# The example data: fit runs, and writes its tables and pictures.
"$BM" fit "$SRC/examples/kinetics/sizes_synthetic.csv" --out "$W/ex" > "$W/ex.out"
check "[ -s '$W/ex/fits.csv' ] && [ -s '$W/ex/fits.json' ]" "fit of the example data writes fits.csv and fits.json"
pictures "$W/ex/fit_D50_d2mm.png $W/ex/fit_D50_n1200rpm.png $W/ex/kp_vs_speed_D50.png" "fit draws the Fig. 5/6/7 pictures"
check "[ \$(grep -c '^2mm-1200rpm,1200,2,D' '$W/ex/fits.csv') -eq 3 ]" "one fits.csv row per condition and quantile"

# Exact data from the runs' own E_w: K = a + b E_w (a 3 mm condition per run).
python3 - "$W" <<'PY'
import json, math, sys
w = sys.argv[1]
a, b = 0.05, 0.8 / 1e5
d0 = {"D10": 39.55, "D50": 56.8, "D90": 83.79}
dl = {"D10": 2.0, "D50": 4.5, "D90": 9.0}
scale = {"D10": 0.9, "D50": 1.0, "D90": 1.1}
times = [0, 1, 2, 5, 10, 30, 60]
rows = ["# exact Eq. 8 sizes from each run's E_w", "condition,time_min,D10_um,speed_rpm,D50_um,bead_diameter_mm,D90_um"]
for n in (1200, 1800, 2400):
    ew = json.load(open("%s/runs/n%d/summary.json" % (w, n)))["E_w_J_per_kg_s"]
    assert ew > 0, ew
    for t in times:
        s = {q: dl[q] + (d0[q] - dl[q]) * math.exp(-(a + b * ew) * scale[q] * (60.0 * t) ** 0.25) for q in d0}
        rows.append('"c %d",%g,%.15g,%d,%.15g,3,%.15g' % (n, t, s["D10"], n, s["D50"], s["D90"]))
open(w + "/exact.csv", "w").write("\n".join(rows) + "\n")
json.dump({"a": a, "b": b}, open(w + "/truth.json", "w"))
PY
"$BM" fit "$W/exact.csv" --out "$W/fit" --dl D10=2 --dl D50=4.5 --dl D90=9 > /dev/null 2>&1
"$BM" correlate "$W/fit/fits.json" "$W/runs/n1200" "$W/runs/n1800" "$W/runs/n2400" --relation linear --out "$W/model" > "$W/corr.out" 2> "$W/corr.err"
"$BM" predict "$W/model/model.json" "$W/runs/n1800" --times 0,1,2,5,10,30,60 --data "$W/exact.csv" --out "$W/pred" > "$W/pred.out" 2>&1
pictures "$W/model/correlation_D50.png $W/pred/prediction.png" "correlate and predict write their pictures"
python3 - "$W" <<'PY' || fails=$((fails+1))
import csv, json, math, sys
w = sys.argv[1]
truth = json.load(open(w + "/truth.json"))
m = json.load(open(w + "/model/model.json"))
worst = 0
for q, s in (("D10", 0.9), ("D50", 1.0), ("D90", 1.1)):
    lin = m["by_quantile"][q]["linear"]
    assert m["by_quantile"][q]["chosen"] == "linear"
    for got, want in ((lin["a"], truth["a"] * s), (lin["b"], truth["b"] * s)):
        worst = max(worst, abs(got - want) / want)
    assert abs(lin["R2"] - 1) < 1e-12, lin
assert worst < 1e-13, worst  # measured 2.9e-15
print("  ok: correlate recovers K_p = a + b E_w from three real runs (max rel error %.1e, tol 1e-13)" % worst)
rows = list(csv.reader(open(w + "/pred/prediction.csv")))  # one header row, then data
head, rows = rows[0], rows[1:]
data = {}
for r in csv.DictReader(l for l in open(w + "/exact.csv") if not l.startswith("#")):
    if r["condition"] == "c 1800":
        data[float(r["time_min"])] = r
worst = 0
for r in rows:
    rec = dict(zip(head, r))
    want = data[float(rec["time_min"])]
    for q in ("D10", "D50", "D90"):
        got, exp = float(rec[q + "_um"]), float(want[q + "_um"])
        worst = max(worst, abs(got - exp) / exp)
        assert float(rec[q + "_lo_um"]) <= got <= float(rec[q + "_hi_um"])
# measured 1.8e-10: the sizes go through the CSV files' ten digits (%.10g)
assert len(rows) == 7 and worst < 1e-9, (len(rows), worst)
print("  ok: predict reproduces the 1800 rpm sizes it was built from (max rel error %.1e, tol 1e-9)" % worst)
PY
checks=$((checks+2))
check "grep -q 'RMS difference' '$W/pred.out'" "predict compares with the measured points of the same condition"

# Bad input: exit 2, file:line and column named, nothing written.
bad() { # name, expected message part, csv text
  printf '%b' "$3" > "$W/bad.csv"
  set +e; "$BM" fit "$W/bad.csv" --out "$W/badout" > /dev/null 2> "$W/bad.err"; rc=$?; set -e
  check "[ $rc -eq 2 ] && grep -q -- \"$2\" '$W/bad.err' && [ ! -e '$W/badout' ]" "$1 is refused: $(head -c 150 "$W/bad.err")"
}
H='condition,speed_rpm,bead_diameter_mm,time_min,D50_um\n'
bad "a missing column" "bad.csv:1: missing column time_s" 'condition,speed_rpm,bead_diameter_mm,D50_um\na,1200,2,50\n'
bad "an unknown unit" "bad.csv:1: column 4 (time_days): unknown unit" 'condition,speed_rpm,bead_diameter_mm,time_days,D50_um\n'
bad "a negative time" "bad.csv:4: column 4 (time_min): negative grinding time" "${H}a,1200,2,0,50\na,1200,2,5,40\na,1200,2,-1,30\n"
bad "one point only" "bad.csv:2: column 1 (condition): condition 'a' has one point only" "${H}a,1200,2,0,50\n"
bad "a text in a number column" "bad.csv:3: column 5 (D50_um): 'n/a' is not a number" "${H}a,1200,2,0,50\na,1200,2,5,n/a\n"
bad "sizes that grow" "bad.csv:2: column 5 (D50_um): condition 'a': K_p = -" "${H}a,1200,2,0,50\na,1200,2,5,60\na,1200,2,10,70\nb,1200,2,0,50\nb,1200,2,5,40\nb,1200,2,10,30\n"
bad "a time out of range in its unit" "bad.csv:4: column 4 (time_h): '1e306' is out of range" 'condition,speed_rpm,bead_diameter_mm,time_h,D50_um\na,1200,2,0,50\na,1200,2,1,40\na,1200,2,1e306,30\n'
printf '%b' "${H}a,1200,2,0,50\na,1200,2,5,40\na,1200,2,10,30\n" > "$W/dl.csv"
set +e; "$BM" fit "$W/dl.csv" --out "$W/badout" --dl D50=35 > /dev/null 2> "$W/bad.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -q 'dl.csv:4: column 5 (D50_um): 30 um is at or below the given D_l' '$W/bad.err' && [ ! -e '$W/badout' ]" "a size at or below a given D_l is refused with its line"
mkdir -p "$W/full" && echo keep > "$W/full/fits.csv"
set +e; "$BM" fit "$W/dl.csv" --out "$W/full" > /dev/null 2>&1; rc=$?; set -e
check "[ $rc -eq 2 ] && [ \"\$(cat '$W/full/fits.csv')\" = keep ]" "fit refuses a folder that holds files (without --force) and leaves it as it was"
set +e; "$BM" correlate "$W/fit/fits.json" "$W/runs/n1200" "$W/runs/n1800" --out "$W/two" > /dev/null 2> "$W/two.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -q '2 conditions of 3 matched a run' '$W/two.err' && [ ! -e '$W/two' ]" "correlate with two matched conditions is refused"
set +e; "$BM" predict "$W/model/model.json" "$W/runs/n1800" --times 0,-5 --out "$W/p2" > /dev/null 2> "$W/p2.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -q 'expected rising finite times >= 0' '$W/p2.err' && [ ! -e '$W/p2' ]" "predict refuses negative times"

# The library's notes, printed by the CLI: a --dl naming no column, a
# prediction without measured points of its condition, conditions left out.
set +e; "$BM" fit "$W/dl.csv" --out "$W/badout" --dl D42=3 > /dev/null 2> "$W/bad.err"; rc=$?; set -e
check "[ $rc -eq 2 ] && grep -qx 'beadmill: error: fit: --dl D42=3: $W/dl.csv has no such quantile column' '$W/bad.err' && [ ! -e '$W/badout' ]" "a --dl of no column is refused: $(head -c 150 "$W/bad.err")"
"$BM" predict "$W/model/model.json" "$W/runs/n1800" --times 0:60:7 --data "$W/dl.csv" --out "$W/p3" > "$W/p3.out" 2> "$W/p3.err"
check "grep -qx 'beadmill: warning: $W/dl.csv has no condition at 1800 rpm and 3 mm; no measured points to compare' '$W/p3.err' && ! grep -q 'RMS' '$W/p3.out' && grep -q '^D50: K_p .* at 60 min: ' '$W/p3.out'" "predict warns when the data hold no condition of the run"
"$BM" correlate "$W/ex/fits.json" "$W/runs/n1200" "$W/runs/n1800" "$W/runs/n2400" --out "$W/m2" > /dev/null 2> "$W/m2.err"
check "grep -qx 'beadmill: note: 11 conditions without a run, left out: 2mm-600rpm 2mm-800rpm 2mm-1000rpm 2mm-1200rpm 2mm-1800rpm 2mm-2400rpm 1.5mm-800rpm 1.5mm-1200rpm 1.5mm-1800rpm 1.5mm-2400rpm 3mm-800rpm' '$W/m2.err' && [ \$(grep -n '^beadmill: note: 11 conditions' '$W/m2.err' | cut -d: -f1) -lt \$(grep -nF \"beadmill: wrote $W/m2/model.json, correlation.csv\$([ \$PICTURES = 1 ] && echo ' and correlation_*.png')\" '$W/m2.err' | cut -d: -f1) ]" "correlate notes the conditions left out, before it says what it wrote"

echo "$((checks - fails)) of $checks checks passed"
[ "$fails" -eq 0 ]
