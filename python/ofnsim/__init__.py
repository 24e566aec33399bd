"""ofnsim from Python: run scenarios, read their results as numpy arrays, step a simulation,
fly a guidance plug-in written in Python, run sweeps. docs/python.md documents the API.

The package runs the same C++ code as the ``ofnsim`` program: ``run(..., out=DIR)`` writes the
same files as ``ofnsim run ... --out DIR``, byte for byte, and bad input raises
:class:`ConfigError` with the program's exit-2 message (file:line:col: key: what was expected).
"""

import csv
import io
import json
import math
import numbers
import os
import shutil
import tempfile

import numpy as np

from . import _ofnsim, _paths

# The mesh importer the kernel starts for mesh files (ofnsim-mesh-import) is installed next to
# the ofnsim program; in this process the executable is Python's, so say where it is (a value
# the user set is kept).
os.environ.setdefault("OFN_MESH_IMPORTER",
                      os.path.join(os.path.dirname(_paths.OFNSIM), "ofnsim-mesh-import"))

__all__ = ["ConfigError", "OutputError", "Run", "Simulation", "load", "run", "sweep", "units_of"]

#: Bad input (scenario, scene, override, plug-in configuration); a ValueError. Its message is the
#: ofnsim program's exit-2 message without the "ofnsim: error: " prefix.
ConfigError = _ofnsim.ConfigError
#: An output folder that cannot be written (the program's exit 1); an OSError.
OutputError = _ofnsim.OutputError

#: The numpy dtype of one LIDAR point as a guidance plug-in receives it (the C struct
#: ofn_lidar_point): t_s, origin_W (3), point_W (3), range, hit, object_class.
LIDAR_POINT_DTYPE = _ofnsim.lidar_dtype()

_KERNEL_UNITS = _ofnsim.kernel_units()
# Unit suffixes of column names (README, "timeseries.csv"), longest first.
_SUFFIX_UNITS = [
    ("_mps2", "m/s^2"),
    ("_radps", "rad/s"),
    ("_rad_s", "rad/s"),
    ("_mps", "m/s"),
    ("_rad", "rad"),
    ("_deg", "deg"),
    ("_kg", "kg"),
    ("_Nm", "N*m"),
    ("_ms", "ms"),
    ("_m", "m"),
    ("_s", "s"),
    ("_W", "W"),
    ("_N", "N"),
    ("_Hz", "Hz"),
]


def units_of(column):
    """The SI unit of a timeseries column: the kernel's table for its own columns, the name's
    suffix for the vehicle's and the plug-in's ("1": dimensionless, a flag or a count)."""
    if column in _KERNEL_UNITS:
        return _KERNEL_UNITS[column]
    for suffix, unit in _SUFFIX_UNITS:
        if column.endswith(suffix):
            return unit
    return "1"


def _overrides(overrides):
    """{key: value} -> ["KEY=VALUE", ...]: strings as given (units allowed: "5 ft/s"), numbers
    exactly (repr), booleans as true/false, lists and dicts as JSON (which YAML reads)."""
    if overrides is None:
        return []
    if isinstance(overrides, (list, tuple)):
        return [str(s) for s in overrides]
    sets = []
    for key, value in overrides.items():
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, str):
            text = value
        elif isinstance(value, numbers.Integral):
            text = str(int(value))
        elif isinstance(value, numbers.Real):
            text = repr(float(value))
        else:
            text = json.dumps(_plain(value))
        sets.append(f"{key}={text}")
    return sets


def _plain(v):
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _scenario(scenario):
    """(text or path, is_text): a dict is given to the kernel as JSON text (relative paths in it
    are taken from the current folder); a path as a path."""
    if isinstance(scenario, dict):
        return json.dumps(_plain(scenario), indent=1), True
    if isinstance(scenario, (str, os.PathLike)):
        return os.fspath(scenario), False
    raise TypeError("scenario: expected a file path or a dict, got " + type(scenario).__name__)


def _seed(seed):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed: expected an integer >= 0, got {seed!r}")
    return int(seed)


class Run:
    """A finished run: ``status``, ``summary`` (summary.json as a dict), ``columns`` (the
    timeseries columns, in file order), ``units`` (column -> SI unit), ``events`` (events.jsonl,
    a list of dicts), ``lidar`` (lidar_hits.csv as a dict of arrays, or None), ``dir`` (the run
    folder, or None when the run was made without ``out``). ``run["z_m"]`` is a column as a
    float64 array; ``run.timeseries`` the whole table as a dict of arrays."""

    def __init__(self, folder, keep_dir=True):
        folder = os.fspath(folder)
        summary_path = os.path.join(folder, "summary.json")
        if not os.path.isfile(summary_path):
            raise ConfigError(f"{folder}: no summary.json: not a finished ofnsim run folder")
        with open(summary_path, encoding="utf-8") as f:
            self.summary = json.load(f)
        self.status = self.summary.get("status")
        self.timeseries, self.columns = _read_csv(os.path.join(folder, "timeseries.csv"))
        self.units = {c: units_of(c) for c in self.columns}
        self.events = []
        ev = os.path.join(folder, "events.jsonl")
        if os.path.isfile(ev):
            with open(ev, encoding="utf-8") as f:
                self.events = [json.loads(line) for line in f if line.strip()]
        hits = os.path.join(folder, "lidar_hits.csv")
        self.lidar = _read_csv(hits)[0] if os.path.isfile(hits) else None
        rs = os.path.join(folder, "scenario.resolved.yaml")
        self.resolved_yaml = None
        if os.path.isfile(rs):
            with open(rs, encoding="utf-8") as f:
                self.resolved_yaml = f.read()
        self.dir = folder if keep_dir else None

    def __getitem__(self, column):
        return self.timeseries[column]

    def __contains__(self, column):
        return column in self.timeseries

    def __repr__(self):
        t = self.summary.get("time_to_goal_s")
        return (f"<ofnsim.Run {self.status}, time to goal {t} s, "
                f"{len(self.columns)} columns x {len(self)} rows>")

    def __len__(self):
        return len(next(iter(self.timeseries.values()))) if self.timeseries else 0


def _read_csv(path):
    """A numeric CSV file as ({column: float64 array}, [columns])."""
    if not os.path.isfile(path):
        return {}, []
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip()
        columns = header.split(",") if header else []
        body = f.read()
    if not columns:
        return {}, []
    if body.strip():
        data = np.loadtxt(io.StringIO(body), delimiter=",", dtype=np.float64, ndmin=2)
    else:
        data = np.empty((0, len(columns)))
    return {c: np.ascontiguousarray(data[:, i]) for i, c in enumerate(columns)}, columns


def load(folder):
    """Loads a finished run folder (written by ``ofnsim run`` or ``run(..., out=...)``)."""
    return Run(folder)


def run(scenario, overrides=None, seed=None, out=None, force_out=False):
    """Runs a scenario (a file path, or a dict with the keys of a scenario file) to its end and
    returns a :class:`Run`. ``overrides`` are ``--set`` keys ({"guidance.cruise_speed":
    "5 ft/s"} or ["KEY=VALUE", ...]); ``seed`` is ``--seed``. With ``out``, the run folder is
    written there exactly as ``ofnsim run ... --out OUT`` writes it (the same rules: new, empty,
    or an earlier ofnsim run's; ``force_out`` is ``--force-out``); without, it is written to a
    temporary folder, read, and removed. The GIL is released while the run goes on."""
    text, is_text = _scenario(scenario)
    sets = _overrides(overrides)
    if out is not None:
        _ofnsim.run(text, is_text, sets, _seed(seed), os.fspath(out), bool(force_out))
        return Run(out)
    tmp = tempfile.mkdtemp(prefix="ofnsim-run-")
    try:
        folder = os.path.join(tmp, "run")
        _ofnsim.run(text, is_text, sets, _seed(seed), folder, False)
        return Run(folder, keep_dir=False)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


class Simulation:
    """A simulation stepped from Python. ``Simulation(scenario, overrides)`` checks the scenario
    (ConfigError on bad input); ``reset(seed)`` builds and starts a run (every module rebuilt
    with the seed, the vehicle at the mission's start, tick 0); ``step(n_ticks)`` runs ticks of
    the kernel's step and returns False once the run has ended; ``state()``, ``nav()``,
    ``command()``, ``lidar()`` read it between ticks; ``finish()`` writes the run's files and
    returns its :class:`Run`. A run stepped to its end is the same run as ``run()``'s: with
    ``out`` its folder is byte-identical to ``ofnsim run``'s."""

    def __init__(self, scenario, overrides=None, out=None, force_out=False):
        self._text, self._is_text = _scenario(scenario)
        self._sets = _overrides(overrides)
        self._out = None if out is None else os.fspath(out)
        self._force_out = bool(force_out)
        self._tmp = None
        self._sim = None
        # Built now, so that bad input is an exception here; the first reset() without a seed
        # flies this instance.
        self._spare = _ofnsim.Simulation(self._text, self._is_text, self._sets, None)

    def reset(self, seed=None):
        """Starts a new run (seed None: the scenario's run.seed). Returns the state at tick 0."""
        self.close()
        spare, self._spare = self._spare, None
        if seed is None and spare is not None:
            self._sim = spare
        else:
            del spare
            self._sim = _ofnsim.Simulation(self._text, self._is_text, self._sets, _seed(seed))
        if self._out is not None:
            folder = self._out
        else:
            self._tmp = tempfile.mkdtemp(prefix="ofnsim-sim-")
            folder = os.path.join(self._tmp, "run")
        self._sim.begin(folder, self._force_out)
        self._folder = folder
        return self.state()

    def _live(self):
        if self._sim is None:
            raise RuntimeError("Simulation: call reset() first")
        return self._sim

    def step(self, n_ticks=1):
        """Runs n_ticks ticks (fewer if the run ends); returns False once the run has ended."""
        return self._live().step(int(n_ticks))

    def done(self):
        return self._live().done()

    @property
    def tick(self):
        """The tick the next step runs (its time is ``tick * base_step_s``)."""
        return self._live().tick()

    @property
    def t_s(self):
        return self._live().time_s()

    @property
    def base_step_s(self):
        return self._live().base_step_s()

    @property
    def guidance_period_ticks(self):
        return self._live().guidance_period_ticks()

    @property
    def waypoints(self):
        return self._live().waypoints()

    def state(self):
        """The vehicle's true state now: t_s, p_W, v_W, a_W [m, m/s, m/s^2], q_WB (w, x, y, z),
        w_B [rad/s], rotor_speed_rad_s, power_W, on_ground."""
        return self._live().state()

    def nav(self):
        """The navigation solution on the bus (what the guidance receives)."""
        return self._live().nav()

    def command(self):
        """The command held on the bus (valid, p_W, v_W, a_W, yaw, yaw_rate)."""
        return self._live().command()

    def lidar(self):
        """The LIDAR points of the scans delivered during the last step() (LIDAR_POINT_DTYPE)."""
        return self._live().lidar()

    def finish(self):
        """Ends the run (one not ended is ended with status interrupted), writes its files and
        returns its Run."""
        sim = self._live()
        sim.finish()
        result = Run(self._folder, keep_dir=self._tmp is None)
        self.close()
        return result

    def close(self):
        """Drops the run (its folder, if temporary, is removed)."""
        self._sim = None
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown
            pass


def _value(text):
    """A runs.csv cell: an int, a float, or the text."""
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def sweep(spec, out=None, jobs=2):
    """Runs ``ofnsim sweep SPEC --out OUT --jobs JOBS`` (each run a child process of the ofnsim
    program, resumable as the program's) and returns the rows of runs.csv as a list of dicts,
    numbers as numbers. Without ``out`` the sweep goes to a temporary folder, removed after. Raises
    ConfigError on a bad spec, RuntimeError if runs failed (the rows are in its ``rows``)."""
    if not os.path.exists(_paths.OFNSIM):
        raise RuntimeError(f"sweep: the ofnsim program is not at {_paths.OFNSIM}")
    tmp = None
    if out is None:
        tmp = tempfile.mkdtemp(prefix="ofnsim-sweep-")
        out = os.path.join(tmp, "sweep")
    try:
        rc = _ofnsim.sweep(os.fspath(spec), os.fspath(out), int(jobs), _paths.OFNSIM)
        rows = []
        table = os.path.join(out, "runs.csv")
        if os.path.isfile(table):
            with open(table, newline="", encoding="utf-8") as f:
                rows = [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(f)]
        if rc != 0:
            err = RuntimeError(f"sweep {spec}: exit status {rc} (see {out}/runs.csv)")
            err.rows = rows
            raise err
        return rows
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
