#!/usr/bin/env python3
"""What the bead size's effect on E_w rests on, as Markdown tables.

    python3 scripts/bead_size_markdown.py runs/minizeta-study runs/minizeta-bead-size [--rpm 1200]

Reads the Table 2 study (examples/minizeta-study.yaml) and the bead-size study
(examples/minizeta-bead-size.yaml). Prints (1) E_w per bead size for each
model variant at the speed (the Table 2 runs are the default: Hertz-Mindlin,
e = 0.8), with the ratios to 2 mm beads; (2) from the Table 2 runs, the E_w of
the collisions above each energy threshold (E_w times its share above it),
with the same ratios. The figures are read from study.csv, not typed.
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from study_markdown import num  # noqa: E402  (the same reading of a CSV cell)


def load(folder):
    path = os.path.join(folder, "study.csv")
    try:
        return list(csv.DictReader(open(path, newline="")))
    except OSError as e:
        sys.exit(f"bead_size_markdown: {path}: {e.strerror}")


def variant(r):
    """A bead-size condition's variant, from the keys it sets besides the size."""
    if r.get("contact.model"):
        k = r.get("contact.linear_stiffness_n_m")
        if k:
            return f"contact law {r['contact.model']}, one K = {num(k):.4g} N/m"
        return f"contact law {r['contact.model']}, k per pair from Hertz at 5 m/s"
    e = r.get("interactions.default.restitution")
    if e:
        return f"restitution {e}"
    return "?"


def fmt(v):
    return "" if v is None else f"{v:,.0f}"


def ratio(a, b):
    return f"{a / b:.2f}" if a is not None and b else ""


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    rpm = 1200.0
    if "--rpm" in argv:
        rpm = float(argv[argv.index("--rpm") + 1])
    table2, sizes = load(argv[1]), load(argv[2])
    sizes_mm = ["1.5", "2.0", "3.0"]
    rows = {}  # variant -> size -> (E_w, stderr, steady)
    base = "Hertz-Mindlin, e = 0.8 (Table 2)"
    for r in table2:
        if num(r["agitator.speed_rpm"]) == rpm and r["state"] == "done":
            rows.setdefault(base, {})[r["beads.diameter_mm"]] = r
    for r in sizes:
        if r["state"] == "done":
            rows.setdefault(variant(r), {})[r["beads.diameter_mm"]] = r
    print(f"| {rpm:.0f} rpm | " + " | ".join(f"E_w {d} mm" for d in sizes_mm)
          + " | 1.5 / 2 mm | 3 / 2 mm |")
    print("|" + "---|" * (len(sizes_mm) + 3))
    for name, by in rows.items():
        cells, ew = [], {}
        for d in sizes_mm:
            r = by.get(d)
            if not r:
                cells.append("not run")
                continue
            ew[d] = num(r["E_w_J_per_kg_s"])
            se = num(r["E_w_stderr_J_per_kg_s"])
            cells.append(f"{fmt(ew[d])} ± {fmt(se)}" + ("" if r["steady"] == "true" else " (unsteady)"))
        cells += [ratio(ew.get("1.5"), ew.get("2.0")), ratio(ew.get("3.0"), ew.get("2.0"))]
        print(f"| {name} | " + " | ".join(cells) + " |")
    # thresholds, from the Table 2 runs at the speed
    by = rows.get(base, {})
    edges = [k for k in (table2[0].keys() if table2 else []) if k.startswith("E_w_share_above_")]
    print()
    print(f"| collisions counted ({rpm:.0f} rpm, Table 2) | "
          + " | ".join(f"E_w {d} mm" for d in sizes_mm) + " | 1.5 / 2 mm | 3 / 2 mm |")
    print("|" + "---|" * (len(sizes_mm) + 3))
    print("| all | " + " | ".join(fmt(num(by[d]["E_w_J_per_kg_s"])) if d in by else "" for d in sizes_mm)
          + " | " + ratio(num(by.get("1.5", {}).get("E_w_J_per_kg_s")), num(by.get("2.0", {}).get("E_w_J_per_kg_s")))
          + " | " + ratio(num(by.get("3.0", {}).get("E_w_J_per_kg_s")), num(by.get("2.0", {}).get("E_w_J_per_kg_s"))) + " |")
    for k in edges:
        edge = k[len("E_w_share_above_"):-1]
        ew = {d: num(by[d]["E_w_J_per_kg_s"]) * num(by[d][k]) for d in sizes_mm
              if d in by and num(by[d][k]) is not None}
        print(f"| above {edge} J | " + " | ".join(fmt(ew.get(d)) for d in sizes_mm)
              + f" | {ratio(ew.get('1.5'), ew.get('2.0'))} | {ratio(ew.get('3.0'), ew.get('2.0'))} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
