#!/usr/bin/env bash
# The CLI's mill runs do not depend on the thread count: a small wet MiniZeta
# charge (shaft, pins, Couette slurry), settled and run on 1 thread and on 2
# (each settling its own bed), gives the same settled bed, the same final
# checkpoint content, the same time series, spectra, wear and probes, and the
# same summary less its timings. (Every other CLI mill test runs on one
# thread; this one claims two processors.)
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
# pins reaching 41 mm (not 37) so that they sweep through this small bed
small=(--quiet --set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=10 --set beads.diameter_mm=3
       --set agitator.pin_reach_mm=41 --set run.duration_s=0.002 --set statistics.warmup_s=0.0005
       --set output.pictures=false --set output.vtk=false)
# a build without OpenMP runs one thread whatever it is asked (the same
# results), and its summary says 1
OPENMP=0; "$BM" --version | grep -q '^threads: OpenMP' && OPENMP=1
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/t1/run" --threads 1 "${small[@]}" 2> "$W/t1.err" || { cat "$W/t1.err"; exit 1; }
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/t2/run" --threads 2 "${small[@]}" 2> "$W/t2.err" || { cat "$W/t2.err"; exit 1; }
/usr/bin/python3 - "$W/t1" "$W/t2" "$OPENMP" <<'PY'
import glob, gzip, json, sys
a, b = sys.argv[1:3]
def content(p):
    return gzip.open(p).read()
beds = [sorted(glob.glob(d + "/beds/bed-*.bin")) for d in (a, b)]
assert len(beds[0]) == 1 and len(beds[1]) == 1, beds
assert content(beds[0][0]) == content(beds[1][0]), "the settled beds differ"
assert content(a + "/run/checkpoint.bin") == content(b + "/run/checkpoint.bin"), "the final checkpoints differ"
for f in ("timeseries.csv", "spectra.csv", "wear.csv", "wear_parts.csv", "probe_bottom.csv", "field.csv"):
    assert open(a + "/run/" + f).read() == open(b + "/run/" + f).read(), f + " differs"
sa, sb = (json.load(open(d + "/run/summary.json")) for d in (a, b))
assert sa["threads"] == 1 and sb["threads"] == (2 if sys.argv[3] == "1" else 1), (sa["threads"], sb["threads"])
timing = ("wall", "_s_wall", "threads", "bead_steps_per_s", "profile", "time_", "speed")
keys = [k for k in sa if not any(t in k for t in timing)]
same_file = lambda x, y: isinstance(x, str) and "/" in x and x.rsplit("/", 1)[1] == str(y).rsplit("/", 1)[1]
diff = [k for k in keys if sa[k] != sb.get(k) and not same_file(sa[k], sb.get(k))]  # the beds' folders differ
assert not diff, [(k, sa[k], sb.get(k)) for k in diff]
assert sa["slurry_enabled"] is True and sa["drag_work_J"] != 0 and sa["E_w_J_per_kg_s"] > 0
rows = open(a + "/run/timeseries.csv").read().splitlines()
head = rows[0].split(",")
pins = sum(int(r.split(",")[head.index("events_pin")]) for r in rows[1:])
torque = [float(r.split(",")[head.index("torque_Nm")]) for r in rows[1:]]
assert pins > 10 and min(torque) > 0, (pins, torque)  # the agitator works on the beads
print("ok: 1 and 2 threads: the same bed, checkpoint, time series, spectra, wear, probes and "
      "%d summary keys (E_w %.6g J/kg/s, drag work %.6g J, %d pin events)" % (len(keys), sa["E_w_J_per_kg_s"], sa["drag_work_J"], pins))
PY
