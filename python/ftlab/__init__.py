"""ftlab: a robot force-torque testbed on MuJoCo, from Python.

The same runs, metrics and files as the ``ftlab`` command line (docs/guide/python.md)::

    import ftlab
    r = ftlab.run("scenarios/fig4_force.yaml", set={"phases.0.force.magnitude": 15})
    r.status, r.metrics["force_overshoot_pct"], r.timeseries["F_rx"], r.timeseries.units["F_rx"]
    r.save("runs/fig4_py")

A control law of your own, in Python, for the phases whose scenario says
``law: {name: my_law, params: {...}}`` (no ``library:``)::

    class MyLaw:
        def __init__(self, params, dt): ...
        def reset(self, inp): ...            # optional: phase start and first touch
        def update(self, inp):               # inp: ftlab.LawInput
            return ftlab.wrench(F, T)        # or ftlab.joint_torque(tau)

    ftlab.register_law("my_law", MyLaw, tasks=["force_torque"],
                       params=[ftlab.LawParam("k_i", default=800, min=0, max=1e5, unit="1/s")])

Bad input raises ftlab.InputError (a ValueError) with the CLI's one-line message.
"""

import json
import math
import numbers
import os
import signal
import tempfile
import threading

from . import _ftlab
from ._ftlab import InputError, LawInput, LawOutput, LawParam, joint_torque, wrench

__all__ = [
    "run", "Session", "Result", "Timeseries", "sweep", "ik", "orient", "render", "register_law",
    "InputError", "LawInput", "LawOutput", "LawParam", "joint_torque", "wrench",
]

law_api_version = _ftlab.law_api_version
__version__ = _ftlab.__version__  # the CLI's `ftlab --version`, from CMake's project VERSION
_python_laws = set()  # names registered by register_law (ftlab.sweep forks processes then)


def _yaml_value(v):
    """A Python value as the YAML text of a --set override."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        x = float(v)
        if math.isnan(x):
            return ".nan"
        if math.isinf(x):
            return ".inf" if x > 0 else "-.inf"
        return repr(x)
    if isinstance(v, str):
        # A string is that string ("run #2" stays whole): quoted, as JSON strings are YAML.
        return json.dumps(v)
    if isinstance(v, (list, tuple)) or hasattr(v, "tolist"):
        items = v.tolist() if hasattr(v, "tolist") else v
        return "[" + ", ".join(_yaml_value(x) for x in items) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    raise InputError(f"--set value {v!r}: expected a number, bool, string, list or dict")


def _sets(set):
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in set.items()]
    return [str(s) for s in set]  # already "key=value" strings


class Timeseries(dict):
    """Column name -> numpy array (one value per logged controller sample); ``units`` maps each
    column to its unit ("" for dimensionless), as the CSV header's name[unit]."""

    def __init__(self, columns, units):
        super().__init__(columns)
        self.units = units


class Result:
    """A finished run: ``status`` ("ok", "expect_failed", "diverged", "interrupted"),
    ``exit_code`` (the CLI's), ``diagnostic``, ``metrics`` (dict; None where a metric does not
    apply), ``checks``, ``failures``, ``timeseries`` (Timeseries), and ``save(dir)`` that writes
    timeseries.csv, metrics.json and scenario.yaml as ``ftlab run --out dir`` does."""

    def __init__(self, core):
        self._core = core
        self._timeseries = None

    status = property(lambda self: self._core.status)
    exit_code = property(lambda self: self._core.exit_code)
    diagnostic = property(lambda self: self._core.diagnostic)
    metrics = property(lambda self: self._core.metrics)
    checks = property(lambda self: self._core.checks)
    failures = property(lambda self: self._core.failures)
    steps = property(lambda self: self._core.steps)
    sim_time_s = property(lambda self: self._core.sim_time_s)
    wall_time_s = property(lambda self: self._core.wall_time_s)
    loop_time_s = property(lambda self: self._core.loop_time_s)
    out_dir = property(lambda self: self._core.out_dir)
    metrics_json = property(lambda self: self._core.metrics_json)
    scenario_yaml = property(lambda self: self._core.scenario_yaml)

    @property
    def timeseries(self):
        if self._timeseries is None:
            self._timeseries = Timeseries(self._core.timeseries_columns,
                                          self._core.timeseries_units)
        return self._timeseries

    def save(self, dir):
        """Writes timeseries.csv, scenario.yaml and metrics.json into ``dir``."""
        self._core.save(str(dir))
        return str(dir)

    def __repr__(self):
        return f"<ftlab.Result {self.status}: {self.sim_time_s:.3f} s, {self.steps} steps>"


def run(path, set=None, out=None):
    """Runs a scenario file (``set``: overrides, {key.path: value} or ["key=value"]). With
    ``out``, also writes the run folder as ``ftlab run --out`` does. Returns a Result."""
    return Result(_ftlab.run(str(path), _sets(set), "" if out is None else str(out)))


class Session:
    """A run stepped from Python: ``step(n)`` takes n physics steps (False once the run has
    ended); ``state()`` is the physics time t and the last controller sample (t_sample, k,
    phase, phase_name, status, q, qd, tcp_position, tcp_R, F_sensor, T_sensor, F_true, T_true,
    F_p, T_p, tau_cmd, touched); ``result()`` ends it."""

    def __init__(self, path, set=None, out=None):
        self._core = _ftlab.Session(str(path), _sets(set), "" if out is None else str(out))

    def step(self, n=1):
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0:
            raise InputError(f"Session.step(n={n!r}): expected a whole number of steps >= 0")
        return self._core.step(int(n))

    def state(self):
        return self._core.state()

    def run(self):
        """Steps to the end; returns the Result."""
        while self._core.step(1 << 20):
            pass
        return self.result()

    def result(self):
        """The Result (status "interrupted" if the run was not stepped to its end)."""
        return Result(self._core.finish())

    @property
    def duration(self):
        return self._core.duration

    @property
    def scheduled_steps(self):
        return self._core.scheduled_steps


def sweep(path, vary, set=None, jobs=2, shard=(1, 1), processes=None):
    """Runs the Cartesian product of ``vary`` ({key.path: [values]}, first key fastest) as
    ``ftlab sweep``. Returns {"rows": [...], "csv": sweep.csv's text}; each row has index,
    values, exit_code, message and metrics.

    ``jobs`` runs in parallel: on threads (the GIL is released around the physics), or, with
    ``processes`` (default: when a Python law is registered, whose calls would make the
    threads queue for the GIL), in ``jobs`` forked processes, each one shard, merged as
    ``ftlab sweep --merge`` does: the same table either way."""
    axes = [(k, [_yaml_value(v) for v in vs]) for k, vs in vary.items()]
    sets = _sets(set)
    if processes is None:
        processes = bool(_python_laws)
    if not processes or jobs <= 1:
        return _ftlab.sweep(str(path), axes, sets, int(jobs), int(shard[0]), int(shard[1]))
    if tuple(shard) != (1, 1):
        raise InputError("sweep: shard with processes: give each shard its own process "
                         "(scripts/sweep_slurm.sh), or jobs=1")
    _ftlab.validate(str(path), sets)  # bad input fails here, once
    # SIGTERM ends the sweep as Ctrl-C does: the workers are stopped and the temporary folder
    # removed (Python's default would end this process alone and leave both behind).
    previous = None
    if threading.current_thread() is threading.main_thread():
        def _terminate(signum, frame):
            raise SystemExit(128 + signum)
        previous = signal.signal(signal.SIGTERM, _terminate)
    pids = []
    try:
        with tempfile.TemporaryDirectory(prefix="ftlab-sweep-") as d:
            for j in range(int(jobs)):
                pid = os.fork()
                if pid == 0:  # the child: one shard, then out without the parent's clean-up
                    code = 0
                    try:
                        _ftlab.die_with_parent()
                        signal.signal(signal.SIGTERM, signal.SIG_DFL)
                        _ftlab.sweep_part(str(path), axes, sets, j + 1, int(jobs), d)
                    except BaseException as e:  # noqa: B902 (reported by the parent)
                        with open(os.path.join(d, f"error-{j + 1}.txt"), "w") as f:
                            f.write(str(e))
                        code = 2
                    finally:
                        os._exit(code)
                pids.append(pid)
            codes = []
            for pid in list(pids):
                codes.append(os.waitpid(pid, 0)[1])
                pids.remove(pid)
            errors = sorted(n for n in os.listdir(d) if n.startswith("error-"))
            if errors:
                with open(os.path.join(d, errors[0])) as f:
                    raise InputError(f.read())
            if any(codes):
                raise InputError(f"sweep: a worker process ended abnormally (wait status {codes})")
            return _ftlab.sweep_merge(d)
    finally:
        for pid in pids:  # interrupted: the workers go first, then the folder with them
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except OSError:
                pass
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def orient(from_form, values, degrees=False, extrinsic=False, to=""):
    """A rotation in every orientation form (the JSON of ``ftlab orient``) as a dict."""
    return _ftlab.orient(from_form, [float(v) for v in values], degrees, extrinsic, to)


def ik(model, site, pos, orient, degrees=False, extrinsic=False, seed=None,
       mode="analytic", residual="", budget_ms=50.0):
    """Inverse kinematics for a TCP pose (the JSON of ``ftlab ik``): ``orient`` is
    (FORM, value, ...), e.g. ("rpy", 0, 85, 0) with degrees=True."""
    form, *values = orient
    return _ftlab.ik(str(model), site, [float(x) for x in pos], form,
                     [float(v) for v in values], degrees, extrinsic,
                     [] if seed is None else [float(x) for x in seed], mode, residual,
                     float(budget_ms))


def check(paths=(), baseline=None, update_baseline=False, junit=None, set=None, jobs=1):
    """Runs scenarios against their ``expect:`` bounds and, with ``baseline=DIR``, every metric
    against DIR/<scenario>.json (``ftlab check``; the same checks and messages). ``paths``:
    scenario files or folders (default ``scenarios/``). Returns {"exit_code", "report" (the
    tables ``ftlab check`` prints), "scenarios": [{"file", "scenario", "exit_code", "message",
    "checks": [{"metric", "value", "min", "max", "pass"}], "baseline_note", "baseline_diffs"}]}."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    return _ftlab.check([str(p) for p in paths], "" if baseline is None else str(baseline),
                        bool(update_baseline), "" if junit is None else str(junit), _sets(set),
                        int(jobs))


def render(run_dir, camera="", fps=0, slowmo=0, width=0, height=0, msaa=True, frames=False,
           out=None):
    """Renders a run folder (``ftlab render``): video.mp4 (or PNG frames) from its saved states.
    Returns {"frames", "path", "render_s", "total_s"}."""
    return _ftlab.render(str(run_dir), camera, float(fps), float(slowmo), int(width),
                         int(height), bool(msaa), bool(frames), "" if out is None else str(out))


def register_law(name, make, tasks, params=(), meaning=""):
    """Registers a Python control law for scenarios' ``law: {name: NAME, params: {...}}``.
    ``make(params: dict, dt: float)`` returns an object with ``update(inp) -> LawOutput`` and
    optionally ``reset(inp)``; ``params`` is a list of LawParam (validated like every key)."""
    _ftlab.register_law(name, make, list(tasks), list(params), meaning)
    _python_laws.add(name)
