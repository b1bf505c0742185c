#!/usr/bin/env python3
"""The layering test: no module includes a header above its layer.

The library's folders under src/ are layers, each allowed to use the ones
below it (docs/architecture.md draws them):

    core 0 < stats 1 < engine 2 < mill 3 < sim 4 < io 5 < viz 6, kinetics 6 < run 7

A public header include/beadmill/X.h belongs to the layer that implements it
(PUBLIC below). The rules:
  - a file in src/L/ includes private headers "M/x.h" only for rank(M) <= rank(L),
    and public headers "beadmill/X.h" only for rank(X) <= rank(L);
  - only the simulation module (src/sim/) includes sim/sim.h, the struct bm_sim;
  - private headers are named with their folder ("engine/beads.h"), so that an
    include says which layer it reaches into;
  - a public header includes public headers only, none above its own layer;
  - apps/ (the command-line tool) includes public headers and its own only;
  - every library file lives in a layer's folder.

    python3 tests/layers.py [SOURCE_DIR]     check the tree (exit 1 on a violation)
    python3 tests/layers.py --self-test      check that the checker finds planted violations
"""
import os
import re
import sys
import tempfile

LAYERS = {"core": 0, "stats": 1, "engine": 2, "mill": 3, "sim": 4, "io": 5, "viz": 6,
          "kinetics": 6, "run": 7}
# public header -> the layer that implements it (the umbrella is above all;
# export.h, the shared library's visibility macros, below all);
# statistics.h holds the plain data of the collision statistics and the
# functions of stats/ (a simulation's figures are read through sim.h), so the
# stats, engine and mill layers can use its types
PUBLIC = {"export": 0, "errors": 0, "definition": 0, "statistics": 1, "geometry": 3, "sim": 4,
          "checkpoint": 4, "case": 5, "output": 5, "vtk": 5, "probes": 5, "plot": 6,
          "pictures": 6, "report": 6, "kinetics": 6, "run": 7, "study": 7, "beadmill": 8}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE = (".c", ".h", ".in")


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    for m in INCLUDE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group(1)


def check_tree(root):
    bad = []
    src, inc, apps = (os.path.join(root, d) for d in ("src", "include/beadmill", "apps"))
    for dirpath, _, files in os.walk(src):
        rel = os.path.relpath(dirpath, src)
        layer = rel.split(os.sep)[0]
        for name in sorted(files):
            if not name.endswith(SOURCE):
                continue
            where = os.path.join("src", rel, name) if rel != "." else os.path.join("src", name)
            if layer not in LAYERS or rel != layer:
                bad.append("%s: not in a layer's folder (src/<layer>/, layers: %s)"
                           % (where, ", ".join(LAYERS)))
                continue
            rank = LAYERS[layer]
            for line, h in includes(os.path.join(dirpath, name)):
                parts = h.split("/")
                if h == "version.h":  # constants CMake writes (core/version.h.in)
                    pass
                elif len(parts) == 2 and parts[0] == "beadmill":
                    pub = parts[1][:-2]
                    if pub not in PUBLIC:
                        bad.append("%s:%d: %s: a public header the layer table does not know"
                                   % (where, line, h))
                    elif PUBLIC[pub] > rank:
                        bad.append("%s:%d: %s (layer %d) is above %s (layer %d)"
                                   % (where, line, h, PUBLIC[pub], layer, rank))
                elif len(parts) == 2 and parts[0] in LAYERS:
                    if LAYERS[parts[0]] > rank:
                        bad.append("%s:%d: %s (layer %s %d) is above %s (layer %d)"
                                   % (where, line, h, parts[0], LAYERS[parts[0]], layer, rank))
                    if h == "sim/sim.h" and layer != "sim":
                        bad.append("%s:%d: sim/sim.h (struct bm_sim) is the simulation module's "
                                   "own: use the public accessors or pass the arrays" % (where, line))
                else:
                    bad.append("%s:%d: \"%s\": name a private header with its folder "
                               "(\"engine/beads.h\") or a public one as \"beadmill/X.h\""
                               % (where, line, h))
    for name in sorted(os.listdir(inc)) if os.path.isdir(inc) else []:
        if not name.endswith(".h"):
            continue
        where = os.path.join("include/beadmill", name)
        own = PUBLIC.get(name[:-2])
        if own is None:
            bad.append("%s: a public header the layer table (tests/layers.py) does not know" % where)
            continue
        for line, h in includes(os.path.join(inc, name)):
            parts = h.split("/")
            if len(parts) != 2 or parts[0] != "beadmill":
                bad.append("%s:%d: %s: a public header includes public headers only" % (where, line, h))
            elif PUBLIC.get(parts[1][:-2], 99) > own:
                bad.append("%s:%d: %s is above %s" % (where, line, h, name))
    for name in sorted(os.listdir(apps)) if os.path.isdir(apps) else []:
        if not name.endswith((".c", ".h")):
            continue
        for line, h in includes(os.path.join(apps, name)):
            if not (h.startswith("beadmill/") or os.path.exists(os.path.join(apps, h))):
                bad.append("apps/%s:%d: %s: the apps include public headers only" % (name, line, h))
    return bad


def self_test():
    """Plant each kind of violation in a small tree; the checker must find it."""
    cases = {
        "pass includes sim.h": ("src/engine/contact.c", '#include "sim/sim.h"\n'),
        "upward private": ("src/engine/contact.c", '#include "mill/walls.h"\n'),
        "upward public": ("src/mill/walls.c", '#include "beadmill/output.h"\n'),
        "app reaches into src": ("apps/main.c", '#include "core/csv.h"\n'),
        "unqualified": ("src/engine/contact.c", '#include "beads.h"\n'),
        "loose file": ("src/loose.c", "\n"),
        "public includes private": ("include/beadmill/sim.h", '#include "engine/beads.h"\n'),
    }
    good = {"src/engine/contact.c": '#include "engine/beads.h"\n#include "core/vec.h"\n',
            "src/sim/sim.c": '#include "sim/sim.h"\n#include "beadmill/sim.h"\n',
            "include/beadmill/sim.h": '#include "beadmill/errors.h"\n',
            "apps/main.c": '#include "beadmill/beadmill.h"\n#include "cli.h"\n',
            "apps/cli.h": "\n"}
    failures = 0
    for label, planted in [("clean tree", None)] + list(cases.items()):
        with tempfile.TemporaryDirectory() as t:
            files = dict(good)
            if planted:
                files[planted[0]] = files.get(planted[0], "") + planted[1]
            for rel, text in files.items():
                os.makedirs(os.path.dirname(os.path.join(t, rel)), exist_ok=True)
                with open(os.path.join(t, rel), "w") as f:
                    f.write(text)
            found = check_tree(t)
            ok = (not found) if planted is None else bool(found)
            print("  %s: %s (%d found)" % ("ok" if ok else "FAILED", label, len(found)))
            failures += not ok
    return failures


def main():
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(1 if self_test() else 0)
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    bad = check_tree(root)
    for b in bad:
        print(b)
    if bad:
        print("layers: %d includes break the layering (docs/architecture.md)" % len(bad))
        sys.exit(1)
    print("layers: every include keeps to its layer")


if __name__ == "__main__":
    main()
