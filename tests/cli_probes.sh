#!/usr/bin/env bash
# Probe values of a real run against the run's own trajectory: a small wet
# MiniZeta charge writes trajectory.csv at every probe sample (ten per
# output.interval_s); the samples after the summary's warm-up, taken from the
# trajectory and binned here by the rules of docs/outputs.md (a box; a line
# with its width; the bottom line: beads at the chamber wall, their gap below
# half a radius, within band_m of the bottom along the wall), give each
# bin's bead_samples exactly and its means (speed, view speed, axial, radial,
# tangential, the speed's standard deviation) to the CSV's six digits.
set -euo pipefail
BM=$1; SRC=$2
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
"$BM" run "$SRC/examples/minizeta.yaml" --out "$W/runs/a" --quiet \
  --set statistics.target_rel_error=0 --set beads.bulk_volume_cm3=10 --set beads.diameter_mm=3 \
  --set run.duration_s=0.002 --set statistics.warmup_s=0.0005 --set output.interval_s=0.0003 \
  --set output.trajectory=true --set output.trajectory_interval_s=0.00003 \
  --set output.pictures=false --set output.vtk=false \
  --set 'probes.lines=[{name: rise, a_m: [0.03, 0, -0.042], b_m: [0.03, 0, 0.042], width_mm: 4, bins: 6}]' \
  --set 'probes.boxes=[{name: low, min_m: [0, -0.02, -0.043], max_m: [0.08, 0.02, -0.03]}]' 2> "$W/err" ||
  { cat "$W/err"; exit 1; }
/usr/bin/python3 - "$W/runs/a" <<'PY'
import csv, json, math, sys
d = sys.argv[1]
summary = json.load(open(d + "/summary.json"))
probes = json.load(open(d + "/probes.json"))
config = open(d + "/config.yaml").read()
dt = summary.get("dt_s") or float(next(l.split()[1] for l in config.splitlines() if l.strip().startswith("dt_s:")))
warmup = summary["warmup_s"]
R = 0.0425; L = 0.080; band = probes["band_m"]; r_bead = 1.5e-3
frames = {}
with open(d + "/trajectory.csv") as f:
    for row in csv.DictReader(f):
        frames.setdefault(float(row["time_s"]), []).append(row)
used = [t for t in sorted(frames) if t > warmup + 0.5 * dt]
assert len(used) == probes["samples"], (len(used), probes["samples"])
assert abs(probes["sampled_s"] - len(used) * (used[1] - used[0])) < 1e-3 * probes["sampled_s"]

class Bin:
    def __init__(s): s.n = 0; s.sums = [0.0] * 5; s.sq = 0.0
    def add(s, speed, view, va, vr, vt):
        s.n += 1; s.sq += speed * speed
        for k, x in enumerate((speed, view, va, vr, vt)): s.sums[k] += x
    def row(s):
        m = [x / s.n for x in s.sums]
        return [s.n] + m + [math.sqrt(max(s.sq / s.n - m[0] ** 2, 0.0))]

box, line, bottom = Bin(), [Bin() for _ in range(6)], [Bin() for _ in range(40)]
lo, hi = [0, -0.02, -0.043], [0.08, 0.02, -0.03]
a, b = [0.03, 0, -0.042], [0.03, 0, 0.042]
ll = math.dist(a, b)
for t in used:
    for r in frames[t]:
        x = [float(r[k]) for k in ("x_m", "y_m", "z_m")]
        v = [float(r[k]) for k in ("vx_m_s", "vy_m_s", "vz_m_s")]
        speed = math.sqrt(sum(c * c for c in v)); rho = math.hypot(x[1], x[2])
        va = v[0]; vr = (x[1] * v[1] + x[2] * v[2]) / rho; vt = (x[1] * v[2] - x[2] * v[1]) / rho
        if all(lo[k] <= x[k] < hi[k] for k in range(3)):
            box.add(speed, speed, va, vr, vt)
        s = sum((x[k] - a[k]) * (b[k] - a[k]) for k in range(3)) / ll
        off = math.sqrt(sum((x[k] - a[k] - s * (b[k] - a[k]) / ll) ** 2 for k in range(3)))
        if 0 <= s < ll and off <= 0.004:
            line[int(s / ll * 6)].add(speed, speed, va, vr, vt)
        theta = math.atan2(x[2], x[1])  # from e1 = +y towards e2 = +z
        arc = abs(math.remainder(theta + math.pi / 2, 2 * math.pi)) * R
        if R - (rho + r_bead) < 0.5 * r_bead and arc < band and 0 <= x[0] < L:
            bottom[int(x[0] / L * 40)].add(speed, math.hypot(va, vt), va, vr, vt)

def compare(name, rows, bins):
    worst = 0.0; n = 0
    for row, mine in zip(rows, bins):
        got = int(row["bead_samples"]); assert got == mine.n, (name, row, mine.n)
        if not got: continue
        want = mine.row()
        for k, key in enumerate(("speed_m_s", "view_speed_m_s", "v_axial_m_s", "v_radial_m_s",
                                 "v_theta_m_s", "speed_sd_m_s")):
            e = abs(float(row[key]) - want[k + 1]) / max(abs(want[k + 1]), 1e-4)
            worst = max(worst, e)
        n += got
    print("  %s: %d bead samples in %d bins, largest difference %.2g (six digits: 5e-6)" % (name, n, len(rows), worst))
    assert n > 100 and worst < 1e-5, (name, worst)

compare("box low", list(csv.DictReader(open(d + "/probe_boxes.csv"))), [box])
compare("line rise", list(csv.DictReader(open(d + "/probe_lines.csv"))), line)
compare("bottom line", list(csv.DictReader(open(d + "/probe_bottom.csv"))), bottom)
print("ok: %d probe samples after the warm-up of %g s agree with trajectory.csv" % (len(used), warmup))
PY
