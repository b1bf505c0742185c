"""The seed's analysis in Python: E_w against the agitator speed from a few
runs of the MiniZeta, each from the one settled bed, read back from their
folders into a table (and a plot when matplotlib is there).

    PYTHONPATH=python python3 examples/ew_vs_speed.py runs/ew-speed 600 1200 1800
    PYTHONPATH=python python3 examples/ew_vs_speed.py runs/ew-speed-quick --quick 1200 2400

--quick: a small charge of 3 mm beads for a few milliseconds (a test, not a
figure); without it each run goes on until its E_w is steady, minutes each.
"""
import os
import sys

import beadmill

here = os.path.dirname(os.path.abspath(__file__))
args = [a for a in sys.argv[1:] if a != "--quick"]
quick = "--quick" in sys.argv
if len(args) < 2:
    sys.exit(__doc__)
out, speeds = args[0], [float(s) for s in args[1:]]
small = {"beads.bulk_volume_cm3": 15, "beads.diameter_mm": 3, "run.duration_s": 0.003,
         "statistics.warmup_s": 0.001, "statistics.target_rel_error": 0,
         "output.pictures": False, "output.vtk": False} if quick else {}

rows = []
for rpm in speeds:
    folder = os.path.join(out, "n%g" % rpm)
    res = beadmill.run(os.path.join(here, "minizeta.yaml"), folder, dict(small, **{"agitator.speed_rpm": rpm}),
                       force=True, beds_dir=os.path.join(out, "beds"))
    s = beadmill.read_run(folder)["summary"]
    num = lambda k: float("nan") if s.get(k) is None else s[k]  # null: too short to tell
    rows.append((rpm, num("E_w_J_per_kg_s"), num("E_w_stderr_J_per_kg_s"), num("power_W"), res["status"]))

print("%10s %16s %12s %10s  %s" % ("speed rpm", "E_w J/(kg s)", "+-", "power W", "status"))
for r in rows:
    print("%10g %16.6g %12.3g %10.4g  %s" % r)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.errorbar([r[0] for r in rows], [r[1] for r in rows], yerr=[r[2] for r in rows], marker="o")
    ax.set_xlabel("agitator speed, rpm")
    ax.set_ylabel("E_w, J/(kg s)")
    fig.savefig(os.path.join(out, "ew_vs_speed.png"), dpi=120)
    print("plot: %s" % os.path.join(out, "ew_vs_speed.png"))
except ImportError:
    pass
