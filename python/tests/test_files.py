"""A run folder's files open as they are in the common tools: every CSV has
one header row of names (with units) and then data, so pandas.read_csv and
numpy.genfromtxt(names=True) take it without options; summary.json's flags
are JSON booleans and its dimensional keys carry their unit; every
summary.json key is in docs/outputs.md's table. Run by ctest (test python)."""
import glob
import json
import os
import re

import numpy as np
import pytest

import beadmill

SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MINIZETA = os.path.join(SRC, "examples", "minizeta.yaml")
SMALL = {"beads.bulk_volume_cm3": 15, "beads.diameter_mm": 3, "run.duration_s": 0.003,
         "statistics.warmup_s": 0.001, "statistics.target_rel_error": 0, "output.pictures": False,
         "output.vtk": False, "output.probes": True, "output.trajectory": True, "output.contacts": True,
         "probes.lines": [{"name": "rise", "a_m": [0.03, 0, -0.042], "b_m": [0.03, 0, 0.042],
                           "width_mm": 4, "bins": 6}],
         "probes.boxes": [{"name": "low", "min_m": [0, -0.02, -0.043], "max_m": [0.08, 0.02, -0.03]}]}
FLAGS = ["steady", "error_batches_uncorrelated", "E_w_trend", "slurry_enabled", "settled_bed_reused"]
# dimensional keys, each named with its unit (the contract others read)
WITH_UNITS = ["E_w_J_per_kg_s", "E_w_stderr_J_per_kg_s", "E_w_normal_J_per_kg_s",
              "E_w_normal_stderr_J_per_kg_s", "E_w_by_kind_J_per_kg_s", "E_w_first_half_J_per_kg_s",
              "E_w_second_half_J_per_kg_s", "chamber_force_lab_N", "power_W", "power_stderr_W",
              "torque_Nm", "torque_stderr_Nm", "warmup_s", "measured_s", "simulated_time_s",
              "agitator_speed_rpm", "sample_mass_kg", "dt_s", "impact_power_W", "dissipated_power_W"]
OLD_NAMES = ["E_w_stderr", "E_w_normal_stderr", "E_w_by_kind", "chamber_force_N"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("files") / "run"
    res = beadmill.run(MINIZETA, out, SMALL)
    assert res["status"] == "finished"
    return str(out)


def header(path):
    with open(path, encoding="utf-8") as f:
        return f.readline().rstrip("\n").split(",")


def test_every_csv_reads_as_it_is(run_dir):
    pd = pytest.importorskip("pandas")
    csvs = sorted(glob.glob(os.path.join(run_dir, "*.csv")))
    names = {os.path.basename(p) for p in csvs}
    assert {"timeseries.csv", "spectra.csv", "trajectory.csv", "contacts.csv", "field.csv", "probe_bottom.csv",
            "probe_front.csv", "probe_lines.csv", "probe_boxes.csv"} <= names, names
    for path in csvs:
        head = header(path)
        with open(path, encoding="utf-8") as f:
            rows = sum(1 for _ in f) - 1
        assert not any(h.startswith("#") or h == "" for h in head), (path, head)
        df = pd.read_csv(path)
        cols = [str(c) for c in df.columns]
        assert cols == head and not any(c.startswith("Unnamed") for c in cols), (path, cols)
        assert len(df) == rows > 0, (path, len(df), rows)
        arr = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
        assert list(arr.dtype.names) == head, (path, arr.dtype.names)
        assert np.atleast_1d(arr).shape[0] == rows, path


def test_probe_profiles_carry_their_spread(run_dir):
    pd = pytest.importorskip("pandas")
    for name in ("probe_bottom.csv", "probe_front.csv", "probe_lines.csv", "probe_boxes.csv"):
        p = pd.read_csv(os.path.join(run_dir, name))
        assert {"bead_samples", "speed_m_s", "speed_sd_m_s"} <= set(p.columns), name
        seen = p[p["bead_samples"] > 1]
        assert (seen["speed_sd_m_s"] >= 0).all() and np.isfinite(seen["speed_sd_m_s"]).all(), name
        assert p[p["bead_samples"] == 0]["speed_sd_m_s"].isna().all(), name
    bottom = pd.read_csv(os.path.join(run_dir, "probe_bottom.csv"))
    assert (bottom["speed_sd_m_s"] > 0).any()  # beads at the wall do not all move alike
    with open(os.path.join(run_dir, "probes.json"), encoding="utf-8") as f:
        meta = json.load(f)
    assert meta["samples"] > 0 and meta["sampled_s"] > 0
    assert {"probe_bottom.csv", "probe_front.csv", "field.csv", "probe_lines.csv",
            "probe_boxes.csv"} <= set(meta["files"])
    assert meta["files"]["probe_bottom.csv"]["bins"] == len(bottom)


def test_summary_flags_are_booleans_and_keys_have_units(run_dir):
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    for k in FLAGS:
        assert k in s and isinstance(s[k], bool), (k, s.get(k))
    # these and no others: a flag written as 0/1 would be missing here
    assert {k for k, v in s.items() if isinstance(v, bool)} == set(FLAGS)
    missing = [k for k in WITH_UNITS if k not in s]
    assert not missing, missing
    old = [k for k in OLD_NAMES if k in s]
    assert not old, old
    assert len(s["chamber_force_lab_N"]) == 3
    with open(os.path.join(run_dir, "checkpoint.json"), encoding="utf-8") as f:
        keys = set(json.load(f))
    # always these; the settled bed and the streams' places when the run has them
    base = {"step", "simulated_time_s", "wall_time_total_s"}
    optional = {"settled_bed", "settled_bed_reused", "settle_time_s", "settle_wall_time_s", "trajectory_file",
                "trajectory_bytes", "contacts_file", "contacts_bytes", "previous"}
    assert base <= keys <= base | optional, keys


def test_every_summary_key_is_documented(run_dir):
    """docs/outputs.md's table of summary.json keys names every key a run writes."""
    with open(os.path.join(SRC, "docs", "outputs.md"), encoding="utf-8") as f:
        doc = f.read()
    table = doc.split("## summary.json, key by key", 1)[1].split("\n## ", 1)[0]
    documented = set()
    for line in table.splitlines():
        if line.startswith("| `"):
            documented |= set(re.findall(r"`([^`]+)`", line.split("|")[1]))
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    lacking = sorted(set(s) - documented)
    assert not lacking, "docs/outputs.md lacks summary.json keys: %s" % lacking
