#!/usr/bin/env python3
"""Print a study's table (study.csv) as Markdown, for the README and notes.

    python3 scripts/study_markdown.py runs/minizeta-study [--ratio beads.diameter_mm=2.0]
    python3 scripts/study_markdown.py runs/minizeta-study --matrix

One row per condition: its keys, whether it is steady, E_w with its standard
error, the share of E_w from collisions above 1e-6 J, power, bead collision
rate, simulated and wall time. With --ratio KEY=VALUE a last column gives E_w
over that of the condition with KEY=VALUE and the same other keys. The figures
are read, not typed: rerun this after the study changes.
"""
import csv
import os
import sys


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def fmt(v, digits=3):
    if v is None:
        return ""
    if abs(v) >= 100:
        return f"{v:,.0f}"
    return f"{v:.{digits}g}"


def print_matrix(rows, keys):
    """E_w +- error and wall time, the first key down, the second across."""
    if len(keys) != 2:
        print("study_markdown: --matrix needs a study of two axes", file=sys.stderr)
        return 1
    down = sorted({r[keys[0]] for r in rows}, key=num)
    across = sorted({r[keys[1]] for r in rows}, key=num)
    cell = {(r[keys[0]], r[keys[1]]): r for r in rows}
    for what in ("E_w, J/(kg s)", "wall time, s"):
        print(f"| {what}: {keys[0].split('.')[-1]} \\ {keys[1].split('.')[-1]} | "
              + " | ".join(across) + " |")
        print("|" + "---|" * (len(across) + 1))
        for d in down:
            out = []
            for a in across:
                r = cell.get((d, a))
                if not r or r["state"] != "done":
                    out.append(r["state"] if r else "")
                elif what.startswith("E_w"):
                    mark = "" if r["steady"] == "true" else " (unsteady)"
                    out.append(f"{fmt(num(r['E_w_J_per_kg_s']))} ± {fmt(num(r['E_w_stderr_J_per_kg_s']), 2)}{mark}")
                else:
                    out.append(fmt(num(r["wall_time_s"])))
            print(f"| {d} | " + " | ".join(out) + " |")
        print()
    return 0


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    folder = argv[1]
    ratio = None
    matrix = "--matrix" in argv
    if len(argv) >= 4 and argv[2] == "--ratio" and "=" in argv[3]:
        k, v = argv[3].split("=", 1)
        ratio = (k, num(v))
    path = os.path.join(folder, "study.csv")
    try:
        rows = list(csv.DictReader(open(path, newline="")))
    except OSError as e:
        print(f"study_markdown: {path}: {e.strerror}", file=sys.stderr)
        return 1
    if not rows:
        print(f"study_markdown: {path}: no conditions", file=sys.stderr)
        return 1
    cols = list(rows[0].keys())
    keys = cols[1:cols.index("state")]
    if matrix:
        return print_matrix(rows, keys)

    def other(r):
        return tuple(r.get(k, "") for k in keys if not ratio or k != ratio[0])

    ref = {}
    if ratio:
        for r in rows:
            if num(r.get(ratio[0])) == ratio[1] and num(r["E_w_J_per_kg_s"]):
                ref[other(r)] = num(r["E_w_J_per_kg_s"])
    head = [k.split(".")[-1] for k in keys] + [
        "steady", "E_w J/(kg s)", "share > 1e-6 J", "power W", "bead coll. 1/s",
        "simulated s", "warm-up s", "wall s"]
    if ratio:
        head.append(f"E_w / E_w({ratio[0].split('.')[-1]} {fmt(ratio[1])})")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        ew, se = num(r["E_w_J_per_kg_s"]), num(r["E_w_stderr_J_per_kg_s"])
        cells = [r[k] for k in keys]
        if r["state"] != "done":
            cells += [r["state"]] + [""] * (len(head) - len(cells) - 1)
            print("| " + " | ".join(cells) + " |")
            continue
        share = num(r.get("E_w_share_above_1e-06J"))
        cells += [
            "yes" if r["steady"] == "true" else "**no**",
            f"{fmt(ew)} ± {fmt(se)}" if ew is not None else "",
            fmt(share, 2),
            fmt(num(r["power_W"])),
            fmt(num(r["collisions_bead_per_s"])),
            fmt(num(r["simulated_time_s"])),
            fmt(num(r["warmup_s"])),
            fmt(num(r["wall_time_s"])),
        ]
        if ratio:
            base = ref.get(other(r))
            cells.append(f"{ew / base:.2f}" if base and ew is not None else "")
        print("| " + " | ".join(cells) + " |")
    done = [r for r in rows if r["state"] == "done"]
    wall = sum(num(r["wall_time_s"]) or 0 for r in done)
    print(f"\n{len(done)} of {len(rows)} conditions done; their wall times add up to "
          f"{wall:,.0f} s ({wall / 3600:.2f} h).")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
