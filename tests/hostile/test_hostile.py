"""Hostile input against the ftlab binary, by class (issue: outputs you can trust): concurrent
writers of one folder (real processes), special files and oversized inputs, signals during every
phase of a run, non-finite and out-of-range numbers, exit codes that must not lie, a full small
file system, and bounds on work. Each class is checked on more cases than the issue lists.

Manifests are verified here with hashlib, sharing no code with ftlab's. Run by ctest
(hostile_tests) in the Release and the ASan/UBSan builds: FTLAB_BINARY names the binary,
FTLAB_HOSTILE_REPEAT the repetitions of the concurrency test (default 5; the closing note's 50),
FTLAB_STOP_S the time a signalled command may take to stop (0.5 s; 1.5 s under ASan/UBSan).
"""
import hashlib
import json
import os
import re
import signal
import stat
import subprocess
import tempfile
import time

import pytest
from conftest import small_tmpfs

SRC = os.environ.get("FTLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FTLAB = os.environ.get("FTLAB_BINARY", os.path.join(SRC, "build", "ftlab"))
REPEAT = int(os.environ.get("FTLAB_HOSTILE_REPEAT", "5"))
STOP_S = float(os.environ.get("FTLAB_STOP_S", "0.5"))  # 1.5 under ASan/UBSan
HOLD = os.path.join(SRC, "scenarios", "hold.yaml")
FIG3 = os.path.join(SRC, "scenarios", "fig3_positioning.yaml")
ARTIFACTS = {"timeseries.csv", "metrics.json", "scenario.yaml", "manifest.json", "video.mp4",
             "frames", "plots", "sweep.csv"}


def ftlab(*args, timeout=120, **kw):
    return subprocess.run([FTLAB, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=SRC, **kw)


def one_clear_line(p):
    """A bad-input failure: exit 2, one line on stderr starting 'ftlab: ', no internal error,
    no number of 30 digits (CLI11's bounds), nothing on stdout that looks like a result."""
    err = p.stderr.strip()
    assert p.returncode == 2, (p.returncode, p.stdout[-300:], err)
    assert err.startswith("ftlab: ") and "\n" not in err, err
    assert "internal error" not in err, err
    assert not re.search(r"\d{30,}", err), err
    return err


def verify(folder):
    """The folder holds one whole set: its manifest lists exactly its artifacts, each with the
    right size and SHA-256 (hashlib), and the set's files agree on the scenario."""
    with open(os.path.join(folder, "manifest.json")) as f:
        m = json.load(f)
    listed = {e["path"]: e for e in m["files"]}
    on_disk = []
    for root, _, files in os.walk(folder):
        for n in files:
            rel = os.path.relpath(os.path.join(root, n), folder)
            if rel != "manifest.json" and rel.split("/")[0] in ARTIFACTS:
                on_disk.append(rel)
    assert sorted(on_disk) == sorted(listed), (sorted(on_disk), sorted(listed))
    for rel, e in listed.items():
        with open(os.path.join(folder, rel), "rb") as f:
            data = f.read()
        assert len(data) == e["size"] and hashlib.sha256(data).hexdigest() == e["sha256"], rel
    return m


def scenario_name(folder):
    with open(os.path.join(folder, "metrics.json")) as f:
        return json.load(f)["scenario"]


# --- 1. concurrency: real processes into one folder ----------------------------------------

@pytest.mark.parametrize("n", [2, 4, 8])
def test_concurrent_runs_into_one_folder_publish_one_whole_set(n, tmp_path):
    out = str(tmp_path / "shared")
    for rep in range(REPEAT):
        procs = [subprocess.Popen([FTLAB, "run", HOLD, "--out", out, "--set", f"name=run{k}",
                                   "--set", "duration=1.0"], cwd=SRC, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True) for k in range(n)]
        t0 = time.monotonic()
        ended = {}
        results = {}
        while len(results) < n:
            for k, p in enumerate(procs):
                if k not in results and p.poll() is not None:
                    results[k] = (p.returncode, p.stderr.read())
                    ended[k] = time.monotonic() - t0
            time.sleep(0.005)
        ok = [k for k, (rc, _) in results.items() if rc in (0, 1)]
        refused = [k for k, (rc, _) in results.items() if rc == 2]
        assert len(ok) + len(refused) == n, results
        assert ok, results
        for k in refused:
            err = results[k][1].strip()
            assert "is in use by another ftlab (pid " in err and "\n" not in err, err
        # Those refused while a holder worked failed fast: before the holder finished.
        if refused and len(ok) == 1:
            assert max(ended[k] for k in refused) <= ended[ok[0]] + 0.05, (ended, ok)
        m = verify(out)
        name = scenario_name(out)
        assert name in {f"run{k}" for k in ok}, (name, ok)
        assert m["scenario"] == name and m["status"] in ("ok", "expect_failed")
        leftovers = [e for e in os.listdir(tmp_path) if ".staging-" in e]
        assert not leftovers, leftovers


def test_render_and_sweep_wait_for_no_one_but_never_mix(tmp_path):
    out = str(tmp_path / "r")
    assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.2", "--set",
                 "loads=[]").returncode == 1
    # A long run holds the folder; a render into it fails at once, naming the holder.
    p = subprocess.Popen([FTLAB, "run", HOLD, "--out", out, "--set", "duration=3000"], cwd=SRC,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            if any(".staging-" in e for e in os.listdir(tmp_path)):
                break
            time.sleep(0.01)
        t0 = time.monotonic()
        r = ftlab("render", out, "--frames", "--width", "32", "--height", "32")
        assert time.monotonic() - t0 < 5
        assert "is in use by another ftlab" in one_clear_line(r)
        s = ftlab("sweep", HOLD, "--vary", "duration=0.1,0.2", "--out", out)
        assert "is in use by another ftlab" in one_clear_line(s)
        pl = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot_run.py"), out],
                            capture_output=True, text=True)
        assert pl.returncode == 2 and "is in use by another ftlab" in pl.stderr, pl.stderr
    finally:
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=5)
    # The earlier set is as it was; a render afterwards replaces only its own artifact.
    verify(out)
    before = {e["path"]: e["sha256"] for e in verify(out)["files"]}
    r = ftlab("render", out, "--frames", "--width", "32", "--height", "32", "--fps", "10")
    assert r.returncode == 0, r.stderr
    after = {e["path"]: e["sha256"] for e in verify(out)["files"]}
    assert {k: v for k, v in after.items() if not k.startswith("frames/")} == before
    assert any(k.startswith("frames/") for k in after)
    # So does plotting (scripts/plot_run.py on a published folder).
    pl = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot_run.py"), out],
                        capture_output=True, text=True)
    assert pl.returncode == 0, pl.stderr
    plotted = {e["path"]: e["sha256"] for e in verify(out)["files"]}
    assert {k: v for k, v in plotted.items() if not k.startswith("plots/")} == after
    assert any(k.startswith("plots/") for k in plotted)


def test_a_rerun_removes_the_earlier_runs_artifacts_but_keeps_a_users_files(tmp_path):
    out = str(tmp_path / "again")
    assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.2", "--set", "loads=[]",
                 "--frames").returncode == 1
    assert os.path.isdir(os.path.join(out, "frames"))
    with open(os.path.join(out, "notes.txt"), "w") as f:
        f.write("my notes")
    assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.3", "--set",
                 "loads=[]").returncode == 1
    assert not os.path.exists(os.path.join(out, "frames"))  # the old run's, not this one's
    assert open(os.path.join(out, "notes.txt")).read() == "my notes"
    verify(out)


# --- 2. special files and oversized inputs --------------------------------------------------

def special_inputs(tmp):
    fifo = os.path.join(tmp, "fifo")
    os.mkfifo(fifo)
    big = os.path.join(tmp, "big.yaml")
    with open(big, "w") as f:
        f.write("name: x\n" + "#" * (17 << 20) + "\n")
    nul = os.path.join(tmp, "nul.yaml")
    with open(nul, "wb") as f:
        f.write(b"name: x\n\0\0")
    return {"dev_zero": "/dev/zero", "dev_null": "/dev/null", "dev_urandom": "/dev/urandom",
            "fifo_no_writer": fifo, "folder": tmp, "big_file": big, "nul_bytes": nul,
            "missing": os.path.join(tmp, "missing.yaml"), "proc_file": "/proc/self/status"}


def test_special_files_as_every_input_end_at_once_with_one_line(tmp_path):
    cases = special_inputs(str(tmp_path))
    tried = 0
    for name, path in cases.items():
        set_file = ["run", HOLD, "--set-file", path, "--out", str(tmp_path / "o")]
        if name in ("dev_null", "fifo_no_writer"):  # empty: no overrides (as no --set at all)
            set_file = ["validate", HOLD, "--set-file", cases["nul_bytes"]]
        for args in (["validate", path], ["run", path, "--out", str(tmp_path / "o")], set_file,
                     ["run", HOLD, "--set", f"model.mjcf={path}", "--out", str(tmp_path / "o")],
                     ["sweep", path, "--vary", "duration=1", "--out", str(tmp_path / "s")],
                     ["render", path]):
            t0 = time.monotonic()
            p = ftlab(*args, timeout=30)
            assert time.monotonic() - t0 < 10, (name, args)
            err = one_clear_line(p)
            tried += 1
    assert tried == len(cases) * 6
    assert not os.path.exists(tmp_path / "o" / "timeseries.csv")


# --- 3. signals during every phase of a run -------------------------------------------------

@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signals_during_every_phase_stop_within_half_a_second(sig, tmp_path):
    out = str(tmp_path / "sig")
    assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.2", "--set",
                 "loads=[]").returncode == 1
    before = verify(out)["files"]
    # load + IK + planning, early stepping, late stepping, video, plots, publishing
    for delay in (0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.5, 2.5):
        p = subprocess.Popen([FTLAB, "run", FIG3, "--out", out, "--video", "--plots"], cwd=SRC, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        t0 = time.monotonic()
        p.send_signal(sig)
        try:
            rc = p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            raise AssertionError(f"ignored signal {sig} at {delay} s")
        stopped = time.monotonic() - t0
        assert stopped < STOP_S or rc in (0, 1), (delay, stopped, rc)
        # (-sig: killed by the signal before main() installed its handlers, nothing written)
        assert rc in (128 + sig, -sig, 0, 1), (delay, rc, p.stderr.read())
        m = verify(out)
        if rc in (128 + sig, -sig):
            assert m["files"] == before, delay  # the earlier set, untouched
        else:
            before = m["files"]  # it finished first: a whole new set
        assert not [e for e in os.listdir(tmp_path) if ".staging-" in e]


# --- 4. non-finite and out-of-range numbers -------------------------------------------------

NUMERIC_KEYS = ["duration", "physics.timestep", "physics.controller_period",
                "physics.max_joint_speed", "loads.0.start", "loads.0.duration",
                "loads.0.rise_time", "phases.0.kp", "initial.q_deg", "loads.0.force"]
BAD_NUMBERS = ["nan", ".nan", "inf", "-.inf", "1e400", "-1e400", "0x1p2000", "1e-400e"]


def test_non_finite_numbers_in_every_key_are_exit_2():
    tried = 0
    for key in NUMERIC_KEYS:
        for bad in BAD_NUMBERS:
            vec = key in ("phases.0.kp", "initial.q_deg", "loads.0.force")
            n = 6 if key in ("phases.0.kp", "initial.q_deg") else 3
            value = "[" + ", ".join([bad] + ["1"] * (n - 1)) + "]" if vec else bad
            p = ftlab("validate", HOLD, "--set", f"{key}={value}")
            err = one_clear_line(p)
            assert key in err, (key, bad, err)
            tried += 1
    assert tried == len(NUMERIC_KEYS) * len(BAD_NUMBERS)


@pytest.mark.parametrize("args", [
    ["ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "nan", "0", "0", "--orient",
     "rpy", "0", "0", "0"],
    ["ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "0", "inf", "0", "--orient",
     "rpy", "0", "0", "0"],
    ["ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "0.5", "0", "0.3", "--orient",
     "rpy", "nan", "0", "0"],
    ["ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "0.5", "0", "0.3", "--orient",
     "rpy", "0", "0", "0", "--seed", "0", "0", "0", "0", "0", "nan"],
    ["ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "0.5", "0", "0.3", "--orient",
     "rpy", "0", "0", "0", "--budget-ms", "nan"],
    ["orient", "--from", "rpy", "nan", "0", "0"],
    ["orient", "--from", "quat", "inf", "0", "0", "0"],
    ["check", "--jobs", "0"], ["check", "--jobs", "1e400"], ["sweep", HOLD, "--vary",
                                                             "duration=1", "--jobs", "-1"],
    ["render", "/tmp", "--fps", "-1"], ["render", "/tmp", "--width", "nan"],
    ["tune", HOLD, "--loop", "position", "--span", "0"],
])
def test_bad_command_line_numbers_are_one_line_and_exit_2(args):
    one_clear_line(ftlab(*args))


# --- 5. exit codes that never lie ------------------------------------------------------------

def test_exit_codes_never_lie(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert "nothing to check" in one_clear_line(ftlab("check", str(empty)))
    dup = ftlab("sweep", HOLD, "--vary", "duration=0.1,0.2", "--vary", "duration=0.3",
                "--out", str(tmp_path / "dup"))
    assert "given twice" in one_clear_line(dup)
    assert "given twice" in one_clear_line(
        ftlab("sweep", HOLD, "--vary", "loads.0.start=0.1", "--vary", "duration=1",
              "--vary", "loads.0.start=0.2", "--out", str(tmp_path / "dup")))
    with open("/dev/full", "w") as full:
        p = subprocess.run([FTLAB, "orient", "--from", "rpy", "0", "0", "0"], stdout=full,
                           stderr=subprocess.PIPE, text=True, cwd=SRC)
    assert p.returncode == 2 and "cannot write to standard output" in p.stderr
    p = ftlab("run", HOLD, "--set", "physics.timestep=1e-20")
    assert "physics steps" in one_clear_line(p)
    p = ftlab("run", HOLD, "--set", "duration=1e-9")
    assert "shorter than one physics step" in one_clear_line(p)
    assert "unknown command 'frobnicate'" in one_clear_line(ftlab("frobnicate"))
    assert "a command is required" in one_clear_line(ftlab())
    # A far IK target is not "converged".
    p = ftlab("ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "1e300", "0", "0",
              "--orient", "rpy", "0", "0", "0")
    assert p.returncode == 1 and json.loads(p.stdout)["converged"] is False


# --- 6. a full small file system ------------------------------------------------------------

def test_a_full_file_system_leaves_the_earlier_set_or_nothing(tmp_path):
    with small_tmpfs(tmp_path, "600k") as mnt:
        out = os.path.join(mnt, "run")
        assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.1", "--set",
                     "loads=[]").returncode == 1
        before = verify(out)["files"]
        # 1.5 s of hold is about 1.2 MB of time series: it cannot fit.
        p = ftlab("run", HOLD, "--out", out)
        err = one_clear_line(p)
        assert "No space left on device" in err, err
        assert verify(out)["files"] == before
        assert [e for e in os.listdir(mnt) if ".staging-" in e] == []
        # A fresh folder on the full disk: nothing at all.
        fresh = os.path.join(mnt, "fresh")
        one_clear_line(ftlab("run", HOLD, "--out", fresh))
        assert not os.path.exists(fresh)


# --- 7. bounds on work -----------------------------------------------------------------------

def test_every_command_honours_its_budget():
    t0 = time.monotonic()
    p = ftlab("ik", "--model", "mjcf/arm6.xml", "--site", "tcp", "--pos", "1e10", "0", "0",
              "--orient", "rpy", "0", "0", "0", "--budget-ms", "50")
    assert p.returncode == 1 and time.monotonic() - t0 < 3  # was 67 s
    t0 = time.monotonic()
    p = ftlab("validate", HOLD, "--set", "initial={pose: {position: [1e6, 0, 0], orientation: "
              "{form: rpy, values: [0, 0, 0]}}}")
    assert p.returncode == 2 and time.monotonic() - t0 < 10


def test_a_start_pose_inside_the_workpiece_or_the_floor_is_refused_before_simulating():
    fig4 = os.path.join(SRC, "scenarios", "fig4_force.yaml")
    cases = [(fig4, "initial.pose.position=[0.56, 0.0, 0.30]", "inside workpiece"),
             (fig4, "initial.pose.position=[0.555, 0.0, 0.30]", "inside workpiece"),
             (HOLD, "initial.q_deg=[0, 30, 0, 0, 0, 0]", "floor"),
             (HOLD, "initial.q_deg=[0, 0, 150, 0, 0, 0]", "inside")]
    for scenario, override, expect in cases:
        for cmd in ("validate", "run"):
            t0 = time.monotonic()
            err = one_clear_line(ftlab(cmd, scenario, "--set", override, "--out", "/tmp/ftlab_never"
                                       ) if cmd == "run" else ftlab(cmd, scenario, "--set", override))
            assert expect in err and "start pose" in err, err
            assert time.monotonic() - t0 < 5
    assert not os.path.exists("/tmp/ftlab_never")


@pytest.mark.parametrize("args", [
    ["check", "--jobs", "2"],
    ["sweep", FIG3, "--vary", "duration=5,6,7,8", "--jobs", "2", "--out", "{tmp}/sw"],
    ["tune", os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--loop", "force", "--out",
     "{tmp}/g.yaml"],
    ["render", "{tmp}/run"],
], ids=["check", "sweep", "tune", "render"])
def test_every_long_command_stops_within_half_a_second_of_sigterm(args, tmp_path):
    assert ftlab("run", HOLD, "--out", str(tmp_path / "run"), "--set", "duration=1.0").returncode == 0
    for delay in (0.1, 0.3, 0.6):
        p = subprocess.Popen([FTLAB, *[a.replace("{tmp}", str(tmp_path)) for a in args]], cwd=SRC,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        time.sleep(delay)
        t0 = time.monotonic()
        p.send_signal(signal.SIGTERM)
        rc = p.wait(timeout=10)
        assert time.monotonic() - t0 < STOP_S or rc in (0, 1), (args[0], delay, rc)
        # (-15: ended by the signal before main() installed its handlers: nothing written)
        assert rc in (143, -15, 0, 1), (args[0], delay, rc, p.stderr.read())
    assert not (tmp_path / "g.yaml").exists() or (tmp_path / "g.yaml").stat().st_size > 0
    verify(str(tmp_path / "run"))


def test_text_that_is_not_utf8_is_refused_naming_the_place(tmp_path):
    with open(HOLD, "rb") as f:
        text = f.read().replace(b"../mjcf/", os.path.join(SRC, "mjcf").encode() + b"/")
    cases = {
        "name": text.replace(b"name: hold", b'name: "ab\xffcd"'),
        "description": text.replace(b"description: ", b"description: \xc0\xaf "),  # overlong
        "key": text.replace(b"duration: 1.5", b"dur\xe2\x82ation: 1.5"),  # truncated sequence
        "comment": text.replace(b"# N*m/rad", b"# \xed\xa0\x80"),  # a surrogate
        "load name": text.replace(b"name: push", b"name: pu\xf8sh"),
    }
    tried = 0
    for what, data in cases.items():
        path = tmp_path / (what.replace(" ", "_") + ".yaml")
        path.write_bytes(data)
        for args in (["validate", str(path)], ["run", str(path), "--out", str(tmp_path / "o")]):
            err = one_clear_line(ftlab(*args))
            assert "not UTF-8 text" in err and str(path) in err, (what, err)
            tried += 1
    for value in (b"name=ab\xffc", b"description=\xc3", b"loads.0.name=\xf4\x90\x80\x80"):
        p = subprocess.run([FTLAB.encode(), b"run", HOLD.encode(), b"--set", value], cwd=SRC,
                           capture_output=True)
        assert p.returncode == 2 and b"not UTF-8 text" in p.stderr, p.stderr
        tried += 1
    assert tried == 13 and not (tmp_path / "o").exists()


def test_render_out_writes_elsewhere_and_only_reads_the_run(tmp_path):
    out = str(tmp_path / "run")
    assert ftlab("run", HOLD, "--out", out, "--set", "duration=0.3", "--set", "loads=[]",
                 "--video").returncode == 1
    before = verify(out)["files"]
    r = ftlab("render", out, "--out", str(tmp_path / "v.mp4"), "--fps", "10")
    assert r.returncode == 0 and os.path.getsize(tmp_path / "v.mp4") > 0, r.stderr
    r = ftlab("render", out, "--frames", "--out", str(tmp_path / "fr"), "--fps", "10")
    assert r.returncode == 0 and len(os.listdir(tmp_path / "fr")) == 3, r.stderr
    assert verify(out)["files"] == before
    assert "need a new folder" in one_clear_line(
        ftlab("render", out, "--frames", "--out", str(tmp_path / "fr")))
