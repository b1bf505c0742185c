"""beadmill from Python: build a simulation from a case file or a dict, step
it or run it into a folder, read the beads' state as numpy arrays that are
the simulation's own memory, and read run folders into numpy or pandas.

    import beadmill
    sim = beadmill.Simulation("examples/two_beads.yaml", {"run.dt_s": 1e-6})
    sim.step(1000)
    sim.positions            # (n, 3) numpy view of the simulation's positions, m
    res = beadmill.run("examples/box.yaml", "runs/box", progress=print)
    run = beadmill.read_run("runs/box")   # summary, timeseries, spectra, ...

Errors of the library raise beadmill.BeadmillError with its message (a case
file's errors name the file, line and key). The library is found at
$BEADMILL_LIBRARY, in the source tree's build/, or installed.
"""
import ctypes
import json

import numpy as np

from . import _lib
from .results import read_run, read_study, read_csv

__all__ = ["BeadmillError", "Simulation", "run", "read_run", "read_study", "read_csv", "version"]

_L = None


def _library():
    global _L
    if _L is None:
        _L = _lib.load()
    return _L


class BeadmillError(Exception):
    """An error of the library: .code (its bm_error_code) and the message."""

    def __init__(self, err):
        self.code = err.code
        super().__init__(err.message.decode("utf-8", "replace"))


def version():
    """The library's version and git hash, "0.1.0 (git ...)"."""
    L = _library()
    return "%s (git %s)" % (L.bm_version().decode(), L.bm_git_hash().decode())


def _overrides(overrides):
    """KEY=VALUE strings from a dict ({"agitator.speed_rpm": 1800}; a list
    value as JSON) or a list of such strings."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        out = []
        for k, v in overrides.items():
            if isinstance(v, bool):
                v = "true" if v else "false"
            elif isinstance(v, (list, tuple, dict)):
                v = json.dumps(v)
            out.append("%s=%s" % (k, v))
        return out
    return [str(x) for x in overrides]


class _Case:
    """A loaded case (bm_case), freed with the object."""

    def __init__(self, case, overrides=None):
        L = _library()
        ov = [s.encode() for s in _overrides(overrides)]
        arr = (ctypes.c_char_p * max(len(ov), 1))(*ov)
        err = _lib.Error()
        if isinstance(case, dict):  # JSON is YAML
            self.ptr = L.bm_case_load_string(json.dumps(case).encode(), b"<dict>", arr, len(ov), ctypes.byref(err))
        else:
            self.ptr = L.bm_case_load(str(case).encode(), arr, len(ov), ctypes.byref(err))
        if not self.ptr:
            raise BeadmillError(err)

    def __del__(self):
        if getattr(self, "ptr", None) and _L is not None:
            _L.bm_case_free(self.ptr)
            self.ptr = None


class Simulation:
    """A simulation built from a case (a file's path, or a dict of its
    sections) with overrides ({"key.path": value} or ["key=value"]), stepped
    by hand. The bead arrays are numpy views of the simulation's own memory:
    they change as it steps, and must not be written."""

    def __init__(self, case, overrides=None):
        self._case = _Case(case, overrides)
        L = _library()
        err = _lib.Error()
        self._ptr = L.bm_sim_create(L.bm_case_sim_def(self._case.ptr), ctypes.byref(err))
        if not self._ptr:
            raise BeadmillError(err)

    def __del__(self):
        if getattr(self, "_ptr", None) and _L is not None:
            _L.bm_sim_free(self._ptr)
            self._ptr = None

    def step(self, n=1):
        """n steps; returns the status name ("running", or why it stopped)."""
        L = _library()
        return L.bm_status_name(L.bm_sim_step(self._ptr, int(n))).decode()

    @property
    def time(self):
        """Simulated time, s."""
        return _library().bm_sim_time(self._ptr)

    @property
    def steps(self):
        return _library().bm_sim_steps(self._ptr)

    @property
    def n_beads(self):
        return _library().bm_sim_bead_count(self._ptr)

    def _view(self, getter, cols):
        n = self.n_beads
        p = getter(self._ptr)
        if n == 0 or not p:
            return np.zeros((0, cols) if cols > 1 else 0)
        a = np.ctypeslib.as_array(p, shape=(n, cols) if cols > 1 else (n,))
        a.flags.writeable = False
        return a

    @property
    def positions(self):
        """(n, 3) bead centres, m: a view of the simulation's memory."""
        return self._view(_library().bm_sim_positions, 3)

    @property
    def velocities(self):
        """(n, 3), m/s."""
        return self._view(_library().bm_sim_velocities, 3)

    @property
    def angular_velocities(self):
        """(n, 3) spins, rad/s."""
        return self._view(_library().bm_sim_angular_velocities, 3)

    @property
    def radii(self):
        """(n,), m."""
        return self._view(_library().bm_sim_radii, 1)


_STAGES = ["settling", "settled", "started", "progress", "warning", "ended", "settle_progress"]


def run(case, out_dir, overrides=None, progress=None, force=False, restart=None, beds_dir=None):
    """Run a case into out_dir, as `beadmill run` does (bm_run_case); returns
    a dict: status, steps_run, time_s, wall_time_s. progress(stage, time_s,
    t_end_s, message) is called at each event (stage: "settling", "settled",
    "started", "progress", "warning", "ended", "settle_progress": every 2 s
    of a bed's settling)."""
    L = _library()
    c = _Case(case, overrides)
    rd = L.bm_run_def_default()
    rd.out_dir = str(out_dir).encode()
    rd.force = 1 if force else 0
    if restart:
        rd.restart = str(restart).encode()
    if beds_dir:
        rd.beds_dir = str(beds_dir).encode()
    errors = []

    def on_event(ev, user):
        try:
            e = ev.contents
            t = L.bm_sim_time(e.sim) if e.sim else 0.0
            msg = e.message.decode("utf-8", "replace") if e.message else None
            progress(_STAGES[e.stage] if 0 <= e.stage < len(_STAGES) else str(e.stage), t, e.t_end_s, msg)
        except Exception as x:  # never raise through C
            errors.append(x)

    cb = _lib.RUN_CALLBACK(on_event) if progress else _lib.RUN_CALLBACK()
    rd.callback = cb
    res = ctypes.create_string_buffer(L.bm_run_result_size())
    err = _lib.Error()
    rc = L.bm_run_case(c.ptr, ctypes.byref(rd), res, ctypes.byref(err))
    if errors:
        raise errors[0]
    if rc:
        raise BeadmillError(err)

    # the head of bm_run_result: status, detail[256], wall_time_s, wall_time_total_s, steps_run, time_s
    class _Head(ctypes.Structure):
        _fields_ = [("status", ctypes.c_int), ("detail", ctypes.c_char * 256), ("wall_time_s", ctypes.c_double),
                    ("wall_time_total_s", ctypes.c_double), ("steps_run", ctypes.c_int64), ("time_s", ctypes.c_double)]

    h = _Head.from_buffer(res)
    return {"status": L.bm_status_name(h.status).decode(), "detail": h.detail.decode("utf-8", "replace"),
            "steps_run": h.steps_run, "time_s": h.time_s, "wall_time_s": h.wall_time_s}
