"""Run and study folders into numpy arrays or, when pandas is there, pandas
frames: summary.json as a dict, each CSV as a table."""
import csv
import io
import json
import os

import numpy as np

try:
    import pandas as _pd
except ImportError:  # pandas is optional
    _pd = None


def read_csv(path, pandas=None):
    """A CSV file of beadmill's (one header row of names with units, then
    data) as a pandas DataFrame (pandas=None: when pandas is installed) or a
    numpy structured array (numbers as float, the rest as str)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    use_pandas = (_pd is not None) if pandas is None else pandas
    if use_pandas:
        if _pd is None:
            raise ImportError("pandas is not installed")
        return _pd.read_csv(io.StringIO(text))
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return np.zeros(0)
    names, data = rows[0], rows[1:]
    cols = []
    for k in range(len(names)):
        vals = [r[k] if k < len(r) else "" for r in data]
        try:
            cols.append(np.array([float(v) if v != "" else np.nan for v in vals]))
        except ValueError:
            cols.append(np.array(vals, dtype=str))
    out = np.zeros(len(data), dtype=[(n, c.dtype) for n, c in zip(names, cols)])
    for n, c in zip(names, cols):
        out[n] = c
    return out


class Run(dict):
    """A run folder: run["summary"] (dict), and each table the folder holds
    ("timeseries", "spectra", "field", "probe_bottom", "probe_front",
    "trajectory", "contacts", ...) read when first asked for."""

    def __init__(self, path, pandas=None):
        super().__init__()
        self.path = path
        self._pandas = pandas
        with open(os.path.join(path, "summary.json"), encoding="utf-8") as f:
            self["summary"] = json.load(f)
        self.tables = sorted(n[:-4] for n in os.listdir(path) if n.endswith(".csv"))

    def __missing__(self, key):
        p = os.path.join(self.path, key + ".csv")
        if not os.path.exists(p):
            raise KeyError("%s: no %s.csv (tables: %s)" % (self.path, key, ", ".join(self.tables)))
        self[key] = read_csv(p, self._pandas)
        return self[key]


def read_run(path, pandas=None):
    """The run folder at path (Run)."""
    return Run(path, pandas)


def read_study(path, pandas=None):
    """A study folder: {"table": study.csv as a table, "study": study.json,
    "runs": {condition: Run}} for the conditions that have a summary."""
    with open(os.path.join(path, "study.json"), encoding="utf-8") as f:
        study = json.load(f)
    runs = {}
    for name in sorted(os.listdir(path)):
        if os.path.exists(os.path.join(path, name, "summary.json")):
            runs[name] = Run(os.path.join(path, name), pandas)
    return {"table": read_csv(os.path.join(path, "study.csv"), pandas), "study": study, "runs": runs}
