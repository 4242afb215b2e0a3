"""The Python package against independent references: the ftlab command line's own outputs (the
same runs must give the same metrics and bytes), the CSV recomputation of
tests/recompute/recompute_metrics.py (shares no code with src/metrics), and hand-derived values.

Run by ctest (python_tests) with PYTHONPATH=build/python and FTLAB_BINARY set."""
import glob
import hashlib
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import ftlab

SRC = os.environ.get("FTLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FTLAB = os.environ.get("FTLAB_BINARY", os.path.join(SRC, "build", "ftlab"))
PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
SCENARIOS = sorted(glob.glob(os.path.join(SRC, "scenarios", "*.yaml")))
FIG4 = os.path.join(SRC, "scenarios", "fig4_force.yaml")
HOLD = os.path.join(SRC, "scenarios", "hold.yaml")

sys.path.insert(0, os.path.join(SRC, "examples", "python"))
import pi_force_law  # noqa: E402  (the example law)


def cli(*args, check=True):
    p = subprocess.run([FTLAB, *args], capture_output=True, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"ftlab {' '.join(args)}: exit {p.returncode}: {p.stderr}")
    return p


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def without_timing(metrics_doc):
    d = json.loads(metrics_doc)
    for k in ("wall_time_s", "loop_time_s", "peak_rss_mb", "realtime_factor"):
        d["run"].pop(k)
    return d


# --- ftlab.run against the CLI, every shipped scenario --------------------------------------

@pytest.mark.parametrize("scenario", SCENARIOS, ids=os.path.basename)
def test_run_gives_the_cli_metrics_and_files(scenario, tmp_path):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    p = cli("run", scenario, "--out", str(cli_dir))
    r = ftlab.run(scenario)
    assert r.exit_code == p.returncode, (r.diagnostic, p.stderr)
    assert r.metrics == json.loads(read(cli_dir / "metrics.json"))["metrics"]
    r.save(py_dir)
    # The same bytes: the time series (every double round-trips), the resolved scenario, and
    # metrics.json up to its wall-clock fields.
    assert read(py_dir / "timeseries.csv", "rb") == read(cli_dir / "timeseries.csv", "rb")
    assert read(py_dir / "scenario.yaml") == read(cli_dir / "scenario.yaml")
    assert without_timing(read(py_dir / "metrics.json")) == \
        without_timing(read(cli_dir / "metrics.json"))


def test_timeseries_columns_carry_units_and_the_csv_values():
    r = ftlab.run(HOLD, set={"duration": 0.1, "loads": []})
    ts = r.timeseries
    assert ts.units["t"] == "s" and ts.units["q1"] == "rad" and ts.units["tau1"] == "N*m"
    assert ts.units["F_rx"] == "N" and ts.units["phase"] == ""
    # t = k * Ts exactly, one row per controller sample (hold.yaml logs every sample).
    period = json.loads(r.metrics_json)["run"]["controller_period_s"]
    n = len(ts["t"])
    assert n == round(0.1 / period)
    np.testing.assert_array_equal(ts["t"], np.arange(n) * period)
    assert all(len(v) == n for v in ts.values())


# --- a Python control law --------------------------------------------------------------------

def test_python_pi_law_runs_fig4_and_its_metrics_match_the_csv_recomputation(tmp_path):
    pi_force_law.register()
    r = ftlab.run(pi_force_law.SCENARIO)
    assert r.status == "ok", r.diagnostic
    m = r.metrics
    # The seed's Fig. 4 goals hold under this plain PI law too (20 N, 10 N load at t_L).
    assert m["force_overshoot_pct"] < 1.0
    assert m["force_steady_state_error_pct"] < 0.1
    assert m["force_settling_time_s"] < 0.05
    out = tmp_path / "fig4_python"
    r.save(out)
    p = subprocess.run([PY, os.path.join(SRC, "tests", "recompute", "recompute_metrics.py"),
                        str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr


def test_a_python_joint_torque_law_commands_the_drives():
    # Gravity compensation alone, tau = bias(q, qd): the arm released at rest stays at rest
    # (no load acts in the first 0.2 s of hold.yaml), and the logged tau is the law's command.
    calls = []

    class GravityLaw:
        def __init__(self, params, dt):
            pass

        def update(self, inp):
            calls.append(np.array(inp.bias))
            return ftlab.joint_torque(inp.bias)

    ftlab.register_law("py_gravity", GravityLaw, tasks=["hold", "joint_pd", "move"], params=[])
    r = ftlab.run(HOLD, set={"duration": 0.2, "loads": [], "phases.0.law": {"name": "py_gravity"}})
    assert r.status in ("ok", "expect_failed"), r.diagnostic
    ts = r.timeseries
    assert len(calls) == len(ts["t"])
    np.testing.assert_array_equal(np.stack([ts[f"tau{j}"] for j in range(1, 7)], axis=1),
                                  np.stack(calls))
    for j in range(1, 7):
        assert np.max(np.abs(ts[f"q{j}"] - ts[f"q{j}"][0])) < 1e-3


def test_law_parameters_are_validated_like_every_key():
    pi_force_law.register()
    with pytest.raises(ftlab.InputError) as e:
        ftlab.run(pi_force_law.SCENARIO, set={"phases.0.law.params.k_i": -1})
    msg = str(e.value)
    assert "phases.0.law.params.k_i" in msg and "-1" in msg and "[0, 100000]" in msg
    assert "\n" not in msg
    with pytest.raises(ftlab.InputError) as e:
        ftlab.run(pi_force_law.SCENARIO, set={"phases.0.law.params.k_ii": 1})
    assert "phases.0.law.params.k_ii" in str(e.value)
    with pytest.raises(ftlab.InputError) as e:
        ftlab.run(pi_force_law.SCENARIO, set={"phases.0.law.name": "no_such_law"})
    assert "no_such_law" in str(e.value) and "py_pi_force" in str(e.value)


def test_a_law_that_raises_or_returns_garbage_stops_the_run_with_its_message():
    class Raises:
        def __init__(self, params, dt):
            pass

        def update(self, inp):
            raise ZeroDivisionError("my law divided by zero")

    class Garbage:
        def __init__(self, params, dt):
            pass

        def update(self, inp):
            return [1, 2, 3]

    class NotFinite:
        def __init__(self, params, dt):
            pass

        def update(self, inp):
            return ftlab.joint_torque(np.full(6, np.nan))

    for name, law, expected in [("py_raises", Raises, "my law divided by zero"),
                                ("py_garbage", Garbage, "expected ftlab.LawOutput"),
                                ("py_nan", NotFinite, "non-finite")]:
        ftlab.register_law(name, law, tasks=["hold", "joint_pd"], params=[])
        r = ftlab.run(HOLD, set={"duration": 0.1, "loads": [], "phases.0.law": {"name": name}})
        assert r.status == "diverged" and r.exit_code == 3
        assert expected in r.diagnostic and name in r.diagnostic, r.diagnostic
        assert "\n" not in r.diagnostic


def test_register_law_refuses_bad_definitions():
    with pytest.raises(ftlab.InputError):
        ftlab.register_law("x", 42, tasks=["hold"], params=[])
    with pytest.raises(ftlab.InputError):
        ftlab.register_law("x", lambda p, dt: None, tasks=["polish"], params=[])
    with pytest.raises(ftlab.InputError, match="none of joint_pd, move, hold, force_torque"):
        ftlab.register_law("x", lambda p, dt: None, tasks=["hold", "polish"], params=[])


# --- the step-wise session -------------------------------------------------------------------

def test_session_steps_and_ends_with_the_run_result():
    s = ftlab.Session(FIG4, set={"duration": 0.3})
    assert s.step(10)
    st = s.state()
    # 10 physics steps at 0.5 ms, controller at 1 ms: the last sample was k = 4 at t = 4 ms.
    assert st["steps"] == 10 and st["k"] == 4 and st["t"] == pytest.approx(0.005)
    assert st["t_sample"] == 0.004
    assert st["phase_name"] == "force_operation" and st["status"] == "running"
    assert st["q"].shape == (6,) and st["tcp_R"].shape == (3, 3)
    while s.step(1000):
        pass
    r = s.result()
    full = ftlab.run(FIG4, set={"duration": 0.3})
    assert r.status == full.status and r.metrics == full.metrics
    with pytest.raises(ftlab.InputError):
        s.result()


def test_a_session_ended_early_reports_no_metrics():
    s = ftlab.Session(HOLD)
    s.step(100)
    r = s.result()
    assert r.status == "interrupted" and "before the run was done" in r.diagnostic
    with pytest.raises(ftlab.InputError):
        r.save("/tmp/never")


# --- errors: the CLI's messages -------------------------------------------------------------

@pytest.mark.parametrize("sets", [
    {"duration": -1}, {"physics.timestep": "abc"}, {"phases.0.controller": "nope"},
    {"model.mjcf": "/no/such.xml"}, {"nosuchkey": 1},
])
def test_bad_input_raises_the_cli_message(sets):
    args = [f"--set={k}={ftlab._yaml_value(v)}" for k, v in sets.items()]
    p = cli("run", HOLD, "--out", "/tmp/ftlab_py_never", *args, check=False)
    assert p.returncode == 2
    with pytest.raises(ftlab.InputError) as e:
        ftlab.run(HOLD, set=sets)
    assert "ftlab: " + str(e.value) == p.stderr.strip()


def test_missing_scenario_raises():
    with pytest.raises(ftlab.InputError) as e:
        ftlab.run("/no/such/scenario.yaml")
    assert "/no/such/scenario.yaml" in str(e.value)


# --- the CLI mirrors -------------------------------------------------------------------------

def test_orient_is_the_cli_json_and_hand_values():
    got = ftlab.orient("rpy", [0, 90, 0], degrees=True)
    want = json.loads(cli("orient", "--from", "rpy", "--deg", "0", "90", "0").stdout)
    assert got == want
    # RPY(0, 90 deg, 0) = rotation about y by 90 deg: o = (0, 0, -1), a = (1, 0, 0).
    R = np.array(got["matrix"])
    np.testing.assert_allclose(R, [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-15)


def test_ik_is_the_cli_json():
    model = os.path.join(SRC, "mjcf", "arm6.xml")
    got = ftlab.ik(model, "tcp", [0.5, 0.0, 0.3], ("rpy", 0, 85, 0), degrees=True,
                   seed=[-25, -99, 130, -37, 64, -88])
    p = cli("ik", "--model", model, "--site", "tcp", "--pos", "0.5", "0", "0.3", "--orient",
            "rpy", "0", "85", "0", "--deg", "--seed", "-25", "-99", "130", "-37", "64", "-88")
    want = json.loads(p.stdout)
    got.pop("time_ms"), want.pop("time_ms")
    assert got == want and got["converged"]
    with pytest.raises(ftlab.InputError):
        ftlab.ik(model, "tcp", [float("nan"), 0, 0.3], ("rpy", 0, 85, 0), degrees=True)
    # The library's checks of the command (commands/ik_command.h), with their one line.
    with pytest.raises(ftlab.InputError, match=r"^ik: pos needs 3 values \(x, y, z in m\), got 2$"):
        ftlab.ik(model, "tcp", [0.5, 0.0], ("rpy", 0, 85, 0), degrees=True)
    with pytest.raises(ftlab.InputError, match=r"^ik: seed needs 6 joint values, got 5$"):
        ftlab.ik(model, "tcp", [0.5, 0.0, 0.3], ("rpy", 0, 85, 0), seed=[0, 0, 0, 0, 0])


def test_orient_refuses_what_the_cli_refuses():
    with pytest.raises(ftlab.InputError, match="non-finite"):
        ftlab.orient("rpy", [0, float("nan"), 0], degrees=True)
    assert ftlab.orient("rpy", [0, 0, 90], degrees=True, to="quat")["quat"][3] == pytest.approx(0.5 ** 0.5)


def test_check_is_the_cli_report_and_junit(tmp_path):
    # A bound made to fail (the hold's joint error bounded at 1e-9 rad), with a baseline folder
    # that has no file for it: the same report, exit code and JUnit as `ftlab check` (both front
    # ends call commands/check_command.h: this checks the binding; the tables' format is checked
    # against lines written out by hand in tests/commands/commands_test.cc), and the failed
    # bound as set here.
    sets = ["expect.joint_error_max_rad={max: 1e-9}"]
    scenario = os.path.join(SRC, "scenarios", "hold.yaml")
    got = ftlab.check(scenario, baseline=tmp_path / "none", junit=tmp_path / "py.xml",
                      set={"expect.joint_error_max_rad": {"max": 1e-9}})
    p = cli("check", scenario, "--baseline", str(tmp_path / "none"), "--junit",
            str(tmp_path / "cli.xml"), "--set", sets[0], "--jobs", "1")
    assert got["report"] == p.stdout
    assert got["exit_code"] == p.returncode == 1
    assert read(tmp_path / "py.xml") == read(tmp_path / "cli.xml")
    (s,) = got["scenarios"]
    failed = [c for c in s["checks"] if not c["pass"]]
    assert [c["metric"] for c in failed] == ["joint_error_max_rad"] and failed[0]["max"] == 1e-9
    assert failed[0]["value"] > 1e-9
    assert s["baseline_note"].startswith("no baseline ")
    with pytest.raises(ftlab.InputError, match="^check: --update-baseline needs --baseline DIR$"):
        ftlab.check(scenario, update_baseline=True)


def test_sweep_is_the_cli_table(tmp_path):
    vary = {"phases.0.force.magnitude": [10, 20]}
    got = ftlab.sweep(FIG4, vary, set={"duration": 0.3}, jobs=2)
    cli("sweep", FIG4, "--vary", "phases.0.force.magnitude=10,20", "--set", "duration=0.3",
        "--jobs", "2", "--out", str(tmp_path))
    assert got["csv"] == read(tmp_path / "sweep.csv")
    assert [r["values"]["phases.0.force.magnitude"] for r in got["rows"]] == ["10", "20"]
    # In forked processes (the default once a Python law is registered): the same table.
    forked = ftlab.sweep(FIG4, vary, set={"duration": 0.3}, jobs=2, processes=True)
    assert forked["csv"] == got["csv"]


def test_a_sweep_value_is_taken_whole_not_split_at_its_commas():
    # vary's values reach the sweep as they are (MakeSweepAxis): the text of a string with a
    # comma was once joined into "key=v1,v2" and split again, into three variants.
    got = ftlab.sweep(os.path.join(SRC, "scenarios", "hold.yaml"), {"description": ["x, y", "z"]},
                      set={"duration": 0.6}, jobs=1)
    assert [r["values"]["description"] for r in got["rows"]] == ['"x, y"', '"z"']
    with pytest.raises(ftlab.InputError, match="sweep: axis description: no values"):
        ftlab.sweep(os.path.join(SRC, "scenarios", "hold.yaml"), {"description": []})


def test_sweep_of_a_python_law_in_processes_is_the_serial_table():
    pi_force_law.register()
    vary = {"phases.0.law.params.k_i": [400, 800, 1600]}
    serial = ftlab.sweep(pi_force_law.SCENARIO, vary, set={"duration": 0.3}, jobs=1)
    forked = ftlab.sweep(pi_force_law.SCENARIO, vary, set={"duration": 0.3}, jobs=2)
    assert forked["csv"] == serial["csv"]
    assert [r["exit_code"] for r in forked["rows"]] == [r["exit_code"] for r in serial["rows"]]
    # A bad variant is that row's exit 2 with its message (as in the CLI), not the sweep's end.
    # A bad value of one variant: one error naming it, before any run (no table of good rows
    # beside a bad one).
    with pytest.raises(ftlab.InputError, match=r"variant 0 \(phases.0.law.params.k_i=-1\)"):
        ftlab.sweep(pi_force_law.SCENARIO, {"phases.0.law.params.k_i": [-1, 800]},
                    set={"duration": 0.3}, jobs=2)
    with pytest.raises(ftlab.InputError):  # bad input of the base scenario: before any run
        ftlab.sweep(pi_force_law.SCENARIO, vary, set={"duration": -1}, jobs=2)


def test_render_of_a_python_law_run(tmp_path):
    pi_force_law.register()
    r = ftlab.run(pi_force_law.SCENARIO, set={"duration": 0.2})
    r.save(tmp_path)
    v = ftlab.render(tmp_path, width=160, height=120, fps=10, slowmo=1)
    assert v["frames"] == round(0.2 * 10) and os.path.getsize(v["path"]) > 0
    # As `ftlab render`: the video is in the run folder's manifest (size and SHA-256, hashlib).
    with open(tmp_path / "manifest.json") as f:
        listed = {e["path"]: e for e in json.load(f)["files"]}
    with open(tmp_path / "video.mp4", "rb") as f:
        data = f.read()
    assert listed["video.mp4"]["size"] == len(data)
    assert listed["video.mp4"]["sha256"] == hashlib.sha256(data).hexdigest()


def test_the_version_is_the_clis_and_every_run_states_it(tmp_path):
    # One version: the CLI's --version, Python's ftlab.__version__, a run's manifest.
    out = cli("--version").stdout.strip()
    assert out == "ftlab " + ftlab.__version__, out
    assert ftlab.__version__.count(".") == 2 and all(p.isdigit() for p in ftlab.__version__.split("."))
    cli("run", os.path.join(SRC, "scenarios", "hold.yaml"), "--set", "duration=0.05", "--set",
        "loads=[]", "--out", str(tmp_path / "run"), check=False)
    with open(tmp_path / "run" / "manifest.json") as f:
        assert json.load(f)["ftlab_version"] == ftlab.__version__
