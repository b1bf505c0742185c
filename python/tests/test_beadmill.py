"""The Python bindings against the library and the CLI: runs from Python equal
the CLI's bit for bit, the bead arrays are the simulation's own memory, run
folders read into pandas, and errors raise with the library's file:line
message. Run by ctest (test python), with BEADMILL_LIBRARY and BEADMILL_CLI
set to the build's library and tool:
    BEADMILL_LIBRARY=build/libbeadmill.so BEADMILL_CLI=build/beadmill \
        python3 -m pytest python/tests
"""
import ctypes
import filecmp
import os
import subprocess

import numpy as np
import pytest

import beadmill

SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("BEADMILL_CLI", os.path.join(SRC, "build", "beadmill"))
TWO = os.path.join(SRC, "examples", "two_beads.yaml")
BOX = os.path.join(SRC, "examples", "box.yaml")
BOX_SHORT = {"run.duration_s": 0.004, "output.pictures": False, "output.contacts": True}
# files that hold timings or versions, not results
# (report.html shows the wall time and file sizes of these, so it differs too)
NOT_RESULTS = {"summary.json", "config.yaml", "checkpoint.json", "report.html"}


def cli_run(case, out, overrides):
    args = [CLI, "run", case, "--out", str(out), "--quiet"]
    for kv in beadmill._overrides(overrides):
        args += ["--set", kv]
    subprocess.run(args, check=True, capture_output=True)


def same_files(a, b):
    names = sorted(n for n in os.listdir(a) if os.path.isfile(os.path.join(a, n)) and n not in NOT_RESULTS)
    assert names == sorted(n for n in os.listdir(b) if os.path.isfile(os.path.join(b, n)) and n not in NOT_RESULTS)
    differ = [n for n in names if not filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False)]
    assert not differ, "differ from the CLI's: %s" % differ
    return names


@pytest.mark.parametrize("case,overrides", [(TWO, {}), (BOX, BOX_SHORT)], ids=["two_beads", "box"])
def test_run_equals_cli(tmp_path, case, overrides):
    events = []
    res = beadmill.run(case, tmp_path / "py", overrides, progress=lambda *e: events.append(e[0]))
    cli_run(case, tmp_path / "cli", overrides)
    assert res["status"] == "finished" and res["steps_run"] > 0
    assert events[0] in ("settling", "started") and events[-1] == "ended"
    names = same_files(tmp_path / "py", tmp_path / "cli")
    assert "timeseries.csv" in names and "checkpoint.bin" in names


def test_arrays_are_the_simulations_memory():
    sim = beadmill.Simulation(TWO)
    pos = sim.positions
    lib = beadmill._library()
    addr = ctypes.cast(lib.bm_sim_positions(sim._ptr), ctypes.c_void_p).value
    assert pos.ctypes.data == addr and pos.shape == (2, 3)
    assert not pos.flags.owndata and not pos.flags.writeable
    x0 = pos[0, 0]
    assert sim.step(200) == "running"
    assert pos[0, 0] != x0                   # the same array, moved by the step
    assert np.array_equal(pos, sim.positions)
    assert sim.radii.tolist() == [0.001, 0.001]
    assert sim.time == pytest.approx(200 * 1e-8)


def test_overrides_and_dict_cases():
    a = beadmill.Simulation(TWO, {"beads.list.0.velocity_m_s": [2, 0, 0]})
    assert a.velocities[0, 0] == 2.0
    case = {"run": {"duration_s": 1e-4, "dt_s": 1e-8, "gravity_m_s2": [0, 0, 0]},
            "beads": {"list": [{"position_m": [0, 0, 0], "diameter_mm": 2}]}}
    b = beadmill.Simulation(case)
    assert b.n_beads == 1 and b.radii[0] == 0.001


def test_read_run_into_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    beadmill.run(TWO, tmp_path / "r")
    r = beadmill.read_run(tmp_path / "r")
    assert r["summary"]["status"] == "finished"
    ts = r["timeseries"]
    assert isinstance(ts, pd.DataFrame) and len(ts) > 0 and "t_end_s" in ts.columns
    arr = beadmill.read_csv(tmp_path / "r" / "timeseries.csv", pandas=False)
    assert np.array_equal(arr["t_end_s"], ts["t_end_s"].to_numpy())
    tr = r["trajectory"]
    assert set(tr["id"]) == {0, 1} and {"x_m", "vx_m_s"} <= set(tr.columns)
    assert len(r["contacts"]) == 1          # the two beads meet once


def test_bad_case_raises_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("run:\n  duration_s: 1e-4\n  dt_z: 1e-8\n")
    with pytest.raises(beadmill.BeadmillError) as e:
        beadmill.Simulation(bad)
    assert "%s:3" % bad in str(e.value) and "dt_z" in str(e.value)
    with pytest.raises(beadmill.BeadmillError) as e:
        beadmill.Simulation(TWO, {"run.dt_s": -1})
    assert "run.dt_s" in str(e.value)


def test_example_ew_vs_speed(tmp_path):
    """examples/ew_vs_speed.py (quick) runs, and its table's E_w are the runs' own."""
    env = dict(os.environ, PYTHONPATH=os.path.join(SRC, "python"))
    out = subprocess.run([os.sys.executable, os.path.join(SRC, "examples", "ew_vs_speed.py"), str(tmp_path),
                          "--quick", "1200", "2400"], check=True, capture_output=True, text=True, env=env).stdout
    lines = [l.split() for l in out.splitlines() if l.strip() and l.split()[0] in ("1200", "2400")]
    assert len(lines) == 2
    for l in lines:
        s = beadmill.read_run(tmp_path / ("n" + l[0]))["summary"]
        assert float(l[1]) == pytest.approx(s["E_w_J_per_kg_s"], rel=1e-5) and s["E_w_J_per_kg_s"] > 0
