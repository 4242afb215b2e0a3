"""Hostile input, part 2 (issue: never touch what ftlab did not make), by class against the
binary: what ftlab may replace as an output (only what it made), whether a result is published
before every write of it succeeded (never), what a user's law can take down (only its own run),
and the Python package's guards. Every foreign file is checked afterwards to be byte-identical,
with its type, mode, inode and modification time, by code that shares nothing with ftlab.

Run by ctest (hostile_tests) with FTLAB_BINARY, FTLAB_SOURCE_DIR and FTLAB_LAW_PATH (the folder
of libftlab_hostile.so, the laws that misbehave on purpose: tests/hostile/laws/).
"""
import hashlib
import json
import os
import re
import shutil
import signal
import socket
import stat
import subprocess
import sys
import time

import pytest
from conftest import small_tmpfs

SRC = os.environ.get("FTLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FTLAB = os.environ.get("FTLAB_BINARY", os.path.join(SRC, "build", "ftlab"))
LAWS = os.environ.get("FTLAB_LAW_PATH", os.path.join(SRC, "build", "laws"))
HOLD = os.path.join(SRC, "scenarios", "hold.yaml")
FIG4A = os.path.join(SRC, "scenarios", "fig4_admittance.yaml")
SHORT = ["--set", "duration=0.1", "--set", "loads=[]"]
SANITIZED = os.environ.get("FTLAB_STOP_S", "0.5") != "0.5"
# ASan's runtime can deadlock in a child forked while other threads run (its report and thread
# registry locks): under ASan/UBSan the batches that fork run on one thread.
JOBS = "1" if SANITIZED else "2"


def ftlab(*args, timeout=120, **kw):
    env = dict(os.environ, FTLAB_LAW_PATH=LAWS)
    return subprocess.run([FTLAB, *args], capture_output=True, text=True, timeout=timeout,
                          cwd=SRC, env=env, **kw)


def one_clear_line(p, code=2):
    err = p.stderr.strip()
    assert p.returncode == code, (p.returncode, p.stdout[-300:], err)
    assert err.startswith("ftlab: ") and "\n" not in err, err
    assert "internal error" not in err, err
    return err


def snapshot(path):
    """What a path is, without following a link: type, mode, inode, mtime and, for a file,
    its bytes' SHA-256; for a folder, the same of everything in it."""
    st = os.lstat(path)
    out = {"mode": st.st_mode, "ino": st.st_ino, "mtime": st.st_mtime_ns}
    if stat.S_ISLNK(st.st_mode):
        out["target"] = os.readlink(path)
    elif stat.S_ISREG(st.st_mode):
        with open(path, "rb") as f:
            out["sha"] = hashlib.sha256(f.read()).hexdigest()
    elif stat.S_ISDIR(st.st_mode):
        out["entries"] = {n: snapshot(os.path.join(path, n)) for n in sorted(os.listdir(path))}
    return out


def verify(folder):
    """The manifest's files exist with their sizes and SHA-256 (hashlib)."""
    with open(os.path.join(folder, "manifest.json")) as f:
        m = json.load(f)
    for e in m["files"]:
        with open(os.path.join(folder, e["path"]), "rb") as f:
            data = f.read()
        assert len(data) == e["size"] and hashlib.sha256(data).hexdigest() == e["sha256"], e
    return m


def foreign_things(tmp):
    """Every kind of path ftlab did not make, by name: each must survive as it was."""
    os.makedirs(tmp, exist_ok=True)
    made = {}
    p = os.path.join(tmp, "a_folder")
    os.mkdir(p)
    with open(os.path.join(p, "inside.txt"), "w") as f:
        f.write("mine")
    made["folder"] = p
    p = os.path.join(tmp, "a_fifo")
    os.mkfifo(p)
    made["fifo"] = p
    p = os.path.join(tmp, "a_file.txt")
    with open(p, "w") as f:
        f.write("my own file\n")
    os.chmod(p, 0o640)
    made["user_file"] = p
    p = os.path.join(tmp, "link_to_file")
    os.symlink(made["user_file"], p)
    made["link_to_file"] = p
    p = os.path.join(tmp, "dangling")
    os.symlink(os.path.join(tmp, "nowhere"), p)
    made["dangling_link"] = p
    p = os.path.join(tmp, "link_to_null")
    os.symlink("/dev/null", p)
    made["link_to_dev_null"] = p
    p = os.path.join(tmp, "a_socket")
    s = socket.socket(socket.AF_UNIX)
    s.bind(p)
    s.close()
    made["socket"] = p
    if os.geteuid() == 0:
        p = os.path.join(tmp, "a_device")
        os.mknod(p, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a /dev/null of our own
        made["char_device"] = p
    return made


@pytest.fixture(scope="module")
def a_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("run") / "r")
    assert ftlab("run", HOLD, "--out", out, *SHORT).returncode == 1
    return out


# --- 1. a single output file: only absent, or ftlab's ---------------------------------------

def file_outputs(a_run, tmp):
    """Each option that writes one file, as a function of its path (all refuse before work)."""
    return {
        "render --out": lambda p: ftlab("render", a_run, "--out", p),
        "check --junit": lambda p: ftlab("check", HOLD, "--junit", p),
        "tune --out": lambda p: ftlab("tune", HOLD, "--loop", "position", "--out", p, *SHORT),
    }


@pytest.mark.parametrize("option", ["render --out", "check --junit", "tune --out"])
def test_a_file_output_never_replaces_what_ftlab_did_not_make(option, a_run, tmp_path):
    things = foreign_things(str(tmp_path / "foreign"))
    run = file_outputs(a_run, str(tmp_path))[option]
    for kind, path in things.items():
        before = snapshot(path)
        err = one_clear_line(run(path))
        assert path in err, (kind, err)
        assert snapshot(path) == before, (option, kind)
    # Nothing else appeared beside them (no partial file, no video, no report).
    assert sorted(os.listdir(str(tmp_path / "foreign"))) == sorted(os.path.basename(p) for p in things.values())


def test_a_file_output_ftlab_made_is_replaced_and_the_first_one_is_made(a_run, tmp_path):
    video = str(tmp_path / "v.mp4")
    assert ftlab("render", a_run, "--out", video).returncode == 0
    first = snapshot(video)
    assert ftlab("render", a_run, "--out", video, "--fps", "10").returncode == 0
    assert snapshot(video)["sha"] != first["sha"]
    junit = str(tmp_path / "deep" / "er" / "j.xml")
    for _ in range(2):
        assert ftlab("check", os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--junit", junit).returncode == 0
    assert "<testsuite" in open(junit).read()
    # A user's video (an MP4 by ffmpeg, not ftlab's) is not ftlab's to replace.
    users = str(tmp_path / "users.mp4")
    assert subprocess.run(["ffmpeg", "-loglevel", "error", "-f", "lavfi", "-i",
                           "color=c=red:s=64x64:d=0.2", "-pix_fmt", "yuv420p", users]).returncode == 0
    before = snapshot(users)
    one_clear_line(ftlab("render", a_run, "--out", users))
    assert snapshot(users) == before


def test_a_sweep_part_and_a_baseline_replace_only_their_own_kind(tmp_path):
    d = str(tmp_path / "sw")
    os.mkdir(d)
    part = os.path.join(d, "part-1-of-2.json")
    with open(part, "w") as f:
        json.dump({"format": "something else"}, f)
    before = snapshot(part)
    one_clear_line(ftlab("sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,0.06",
                         "--shard", "1/2", "--out", d))
    assert snapshot(part) == before
    os.remove(part)
    for _ in range(2):  # the part it made is its own to replace
        assert ftlab("sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,0.06",
                     "--shard", "1/2", "--out", d).returncode == 0
    # A baseline file that is no ftlab baseline, and one that is a link.
    b = str(tmp_path / "base")
    os.mkdir(b)
    fig4 = os.path.join(SRC, "scenarios", "fig4_force.yaml")
    with open(os.path.join(b, "fig4_force.json"), "w") as f:
        f.write('{"my": "data"}')
    before = snapshot(os.path.join(b, "fig4_force.json"))
    one_clear_line(ftlab("check", fig4, "--baseline", b, "--update-baseline"))
    assert snapshot(os.path.join(b, "fig4_force.json")) == before
    os.remove(os.path.join(b, "fig4_force.json"))
    for _ in range(2):
        assert ftlab("check", fig4, "--baseline", b, "--update-baseline").returncode == 0
    assert json.load(open(os.path.join(b, "fig4_force.json")))["format"] == "ftlab-baseline/1"


# --- 2. an output folder: a user's files stay as they are -----------------------------------

FOLDER_COMMANDS = {
    "run": lambda d: ftlab("run", HOLD, "--out", d, *SHORT),
    "sweep": lambda d: ftlab("sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,0.06",
                             "--out", d),
    "study": lambda d: ftlab("study", os.path.join(SRC, "tests", "hostile", "tiny_study.yaml"),
                             "--no-figures", "--out", d),
}


@pytest.mark.parametrize("command", sorted(FOLDER_COMMANDS))
def test_an_output_folder_that_is_no_folder_is_refused_and_left_alone(command, tmp_path):
    things = foreign_things(str(tmp_path / "foreign"))
    for kind, path in things.items():
        if kind == "folder":
            continue  # a real folder is an output folder (next test)
        before = snapshot(path)
        err = one_clear_line(FOLDER_COMMANDS[command](path))
        assert path in err, err
        assert snapshot(path) == before, (command, kind)
    # A link to a folder: refused, and neither the link nor the folder changes.
    target = things["folder"]
    link = str(tmp_path / "foreign" / "link_to_folder")
    os.symlink(target, link)
    before = (snapshot(link), snapshot(target))
    one_clear_line(FOLDER_COMMANDS[command](link))
    assert (snapshot(link), snapshot(target)) == before


@pytest.mark.parametrize("command", sorted(FOLDER_COMMANDS))
def test_a_users_files_in_an_output_folder_are_kept_byte_for_byte_with_the_folders_mode(command, tmp_path):
    d = str(tmp_path / "out")
    os.mkdir(d)
    os.chmod(d, 0o1777)
    # A user's files, including names other ftlab commands write (report.md, plots/,
    # figures/, study.csv, part-*.json, *.partial) where this command does not write them.
    names = {"run": ["report.md", "plots", "figures", "study.csv", "notes.partial",
                     "part-1-of-2.json", "sweep.csv", "video.mp4"],
             "sweep": ["report.md", "timeseries.csv", "metrics.json", "frames", "x.partial"],
             "study": ["timeseries.csv", "sweep.csv", "plots", "part-3-of-4.json"]}[command]
    for n in names:
        p = os.path.join(d, n)
        if "." in n:
            with open(p, "w") as f:
                f.write("user's " + n)
            os.chmod(p, 0o604)
        else:
            os.mkdir(p)
            with open(os.path.join(p, "a.png"), "w") as f:
                f.write("user's picture")
    os.utime(os.path.join(d, names[0]), ns=(1_000_000_000, 1_000_000_000))
    before = {n: snapshot(os.path.join(d, n)) for n in names}
    for _ in range(2):  # the first run into the folder, and a re-run over its own set
        p = FOLDER_COMMANDS[command](d)
        assert p.returncode in (0, 1), (p.returncode, p.stderr)
        assert {n: snapshot(os.path.join(d, n)) for n in names} == before
        assert stat.S_IMODE(os.lstat(d).st_mode) == 0o1777
        verify(d)
    assert [e for e in os.listdir(str(tmp_path)) if ".staging-" in e] == []


@pytest.mark.parametrize("command,name", [("run", "timeseries.csv"), ("run", "metrics.json"),
                                          ("run", "manifest.json"), ("run", "scenario.yaml"),
                                          ("sweep", "sweep.csv"), ("sweep", "manifest.json"),
                                          ("study", "report.md"), ("study", "study.csv"),
                                          ("study", "figures")])
def test_a_users_file_where_the_command_writes_is_refused_before_any_work(command, name, tmp_path):
    d = str(tmp_path / "out")
    os.mkdir(d)
    p = os.path.join(d, name)
    with open(p, "w") as f:
        f.write("{}" if name.endswith(".json") else "user's")
    before = snapshot(d)
    err = one_clear_line(FOLDER_COMMANDS[command](d))
    assert name in err, err
    assert snapshot(d) == before


def test_render_into_a_run_folder_replaces_only_its_own_video(a_run, tmp_path):
    run = str(tmp_path / "r")
    shutil.copytree(a_run, run)
    with open(os.path.join(run, "video.mp4"), "w") as f:
        f.write("the user's video")
    before = snapshot(os.path.join(run, "video.mp4"))
    one_clear_line(ftlab("render", run))
    assert snapshot(os.path.join(run, "video.mp4")) == before
    os.remove(os.path.join(run, "video.mp4"))
    os.mkdir(os.path.join(run, "frames"))
    with open(os.path.join(run, "frames", "mine.png"), "w") as f:
        f.write("x")
    before = snapshot(os.path.join(run, "frames"))
    one_clear_line(ftlab("render", run, "--frames"))
    assert snapshot(os.path.join(run, "frames")) == before
    for _ in range(2):
        assert ftlab("render", run).returncode == 0
    verify(run)


def test_latest_is_replaced_only_when_it_is_ftlabs_link(tmp_path):
    work = str(tmp_path / "w")
    shutil.copytree(os.path.join(SRC, "mjcf"), os.path.join(work, "mjcf"))
    shutil.copytree(os.path.join(SRC, "scenarios"), os.path.join(work, "scenarios"))
    base = os.path.join(work, "runs", "hold")
    os.makedirs(base)
    run = lambda: subprocess.run([FTLAB, "run", "scenarios/hold.yaml", *SHORT], cwd=work,
                                 capture_output=True, text=True)
    for make in (lambda p: open(p, "w").write("mine"), os.mkdir,
                 lambda p: os.symlink("/etc", p), lambda p: os.symlink("../../elsewhere", p)):
        latest = os.path.join(base, "latest")
        make(latest)
        before = snapshot(latest)
        one_clear_line(run())
        assert snapshot(latest) == before
        assert sorted(e for e in os.listdir(base) if not e.startswith(".")) == ["latest"]
        (shutil.rmtree if os.path.isdir(latest) and not os.path.islink(latest) else os.remove)(latest)
    assert run().returncode == 1 and run().returncode == 1
    assert os.path.islink(os.path.join(base, "latest"))


def test_an_empty_value_names_nothing_and_is_refused(a_run):
    for args in (["run", HOLD, "--out", ""], ["sweep", HOLD, "--vary", "duration=0.1", "--out", ""],
                 ["check", HOLD, "--junit", ""], ["render", a_run, "--out", ""],
                 ["tune", HOLD, "--loop", "position", "--out", ""], ["run", HOLD, "--set", ""]):
        one_clear_line(ftlab(*args))


# --- 3. a write is done only when it is done ------------------------------------------------

@pytest.mark.parametrize("args", [
    ["run", HOLD, *SHORT],
    ["sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,0.06"],
    ["study", os.path.join(SRC, "tests", "hostile", "tiny_study.yaml"), "--no-figures"],
])
def test_a_report_that_cannot_be_written_publishes_nothing(args, tmp_path):
    out = str(tmp_path / "o")
    with open("/dev/full", "w") as full:
        p = subprocess.run([FTLAB, *args, "--out", out], stdout=full, stderr=subprocess.PIPE,
                           text=True, cwd=SRC)
    assert p.returncode == 2, p.stderr
    assert "stdout" in p.stderr and "internal error" not in p.stderr
    assert not os.path.exists(out) or os.listdir(out) == [], os.listdir(out)


def test_a_render_whose_report_cannot_be_written_keeps_the_earlier_video(a_run, tmp_path):
    run = str(tmp_path / "r")
    shutil.copytree(a_run, run)
    assert ftlab("render", run, "--width", "64", "--height", "48").returncode == 0
    before = snapshot(run)
    with open("/dev/full", "w") as full:
        p = subprocess.run([FTLAB, "render", run, "--width", "96", "--height", "64"], stdout=full,
                           stderr=subprocess.PIPE, text=True, cwd=SRC)
    assert p.returncode == 2 and "stdout" in p.stderr, p.stderr
    assert snapshot(run)["entries"] == before["entries"]  # (its temporary came and went)


def test_check_junit_is_not_written_when_stdout_fails(tmp_path):
    junit = str(tmp_path / "j.xml")
    with open("/dev/full", "w") as full:
        p = subprocess.run([FTLAB, "check", HOLD, "--junit", junit], stdout=full,
                           stderr=subprocess.PIPE, text=True, cwd=SRC)
    assert p.returncode == 2 and not os.path.exists(junit)


def test_a_video_that_ffmpeg_could_not_finish_is_never_published(a_run, tmp_path):
    with small_tmpfs(tmp_path, "120k") as mnt:
        run = os.path.join(mnt, "r")
        shutil.copytree(a_run, run)
        # A good video first, where there is room for it (the run folder's own).
        assert ftlab("render", run, "--width", "64", "--height", "48").returncode == 0
        good = snapshot(os.path.join(run, "video.mp4"))
        manifest = open(os.path.join(run, "manifest.json")).read()
        # Then one too large for the disk: the good one and the manifest stay.
        with open(os.path.join(mnt, "filler"), "wb") as f:
            try:
                f.write(b"\0" * (1 << 20))
            except OSError:
                pass
        p = ftlab("render", run, "--width", "640", "--height", "480", "--fps", "60")
        err = one_clear_line(p)
        assert "video.mp4" in err, err
        assert snapshot(os.path.join(run, "video.mp4")) == good
        assert open(os.path.join(run, "manifest.json")).read() == manifest
        assert [e for e in os.listdir(run) if "partial" in e] == []
        verify(run)


# --- 4. a user's law takes down only its own run --------------------------------------------

def hostile_scenario(tmp, law, **params):
    """fig4_admittance with a law of libftlab_hostile.so."""
    text = open(FIG4A).read()
    text = re.sub(r"law:\n(      .*\n)+", "law:\n      name: %s\n      library: ftlab_hostile\n"
                  "      params: {%s}\n" % (law, ", ".join(f"{k}: {v}" for k, v in params.items())),
                  text)
    text = text.replace("../mjcf/", os.path.join(SRC, "mjcf") + "/")
    path = os.path.join(tmp, f"{law}.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


LAW_FAILURES = {
    "throw_int": "no std::exception", "throw_std": "the law's own error",
    "null_factory": "made no law", "throwing_factory": "no std::exception",
    "bad_kind": "LawOutput of kind 7", "nan": "non-finite",
}
CRASHES = {"segv": "signal 11", "bus": "signal 7", "abort": "signal 6"}


@pytest.mark.parametrize("law", sorted(LAW_FAILURES))
def test_a_law_that_throws_or_returns_nonsense_is_its_runs_failure(law, tmp_path):
    s = hostile_scenario(str(tmp_path), law)
    p = ftlab("run", s, "--out", str(tmp_path / "o"))
    assert p.returncode == 3, (p.returncode, p.stderr)
    assert LAW_FAILURES[law] in p.stderr, p.stderr
    assert "terminate" not in p.stderr and "internal error" not in p.stderr
    m = json.load(open(str(tmp_path / "o" / "metrics.json")))  # the evidence, as for divergence
    assert m["status"] == "diverged"


@pytest.mark.parametrize("law", sorted(CRASHES) + ["hang", "throw_int"])
def test_a_crashing_or_hanging_law_in_a_16_variant_sweep_costs_one_row(law, tmp_path):
    s = hostile_scenario(str(tmp_path), law, bad_variant=7)
    extra = ["--set", "phases.0.law.update_timeout_s=0.5"] if law == "hang" else []
    out = str(tmp_path / "sw")
    p = ftlab("sweep", s, *extra, "--vary",
              "phases.0.law.params.variant=" + ",".join(str(i) for i in range(1, 17)),
              "--out", out, "--jobs", JOBS)
    assert p.returncode == 0, p.stderr  # the sweep ran; its rows say how
    rows = list(csv_rows(os.path.join(out, "sweep.csv")))
    assert len(rows) == 16
    bad = [r for r in rows if r["phases.0.law.params.variant"] == "7"][0]
    good = [r for r in rows if r["phases.0.law.params.variant"] != "7"]
    assert bad["exit_code"] == "3", bad
    want = CRASHES.get(law, "did not return within 0.5 s" if law == "hang" else "no std::exception")
    if SANITIZED and law in CRASHES:
        want = "law library"  # ASan reports the crash itself and exits 1
    assert want in bad["message"], bad["message"]
    assert all(r["exit_code"] in ("0", "1") and r["force_settling_time_s"] != "" for r in good)
    assert len({r["force_settling_time_s"] for r in good}) == 1  # 15 identical runs
    verify(out)


@pytest.mark.parametrize("law", sorted(CRASHES))
def test_a_crashing_law_in_ftlab_run_is_one_line_and_publishes_nothing(law, tmp_path):
    s = hostile_scenario(str(tmp_path), law)
    out = str(tmp_path / "o")
    for _ in range(2):  # into a fresh folder, then over an earlier set of ftlab's
        p = ftlab("run", s, "--out", out)
        assert p.returncode == 3, (p.returncode, p.stderr[-500:])
        last = p.stderr.strip().splitlines()[-1]
        assert "the run crashed" in last and "nothing published" in last, last
        assert ("signal" in last) or SANITIZED, last  # (ASan ends a crash with exit 1)
        if not SANITIZED:  # (ASan prints its own report of the crash first)
            assert "\n" not in p.stderr.strip(), p.stderr
        assert [e for e in os.listdir(str(tmp_path)) if ".staging-" in e] == []
        if os.path.exists(out):
            assert json.load(open(os.path.join(out, "metrics.json")))["scenario"] == "well"
        else:
            assert ftlab("run", hostile_scenario(str(tmp_path), "well_behaved"), "--out", out,
                         "--set", "name=well").returncode in (0, 1)
            s = hostile_scenario(str(tmp_path), law)


def csv_rows(path):
    import csv
    with open(path) as f:
        yield from csv.DictReader(f)


def test_a_crashing_law_in_check_fails_its_scenario_and_the_others_are_checked(tmp_path):
    s = hostile_scenario(str(tmp_path), "segv")
    p = ftlab("check", s, os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--junit",
              str(tmp_path / "j.xml"), "--jobs", JOBS)
    assert p.returncode == 3, p.stderr
    assert "fig4_force.yaml" in p.stdout and "1 passed, 1 failed" in p.stdout, p.stdout
    assert "segv.yaml" in open(str(tmp_path / "j.xml")).read()


def test_a_hanging_law_stops_on_the_watchdog_and_on_signals(tmp_path):
    s = hostile_scenario(str(tmp_path), "hang")
    out = str(tmp_path / "o")
    t0 = time.time()
    p = ftlab("run", s, "--out", out, "--set", "phases.0.law.update_timeout_s=0.3")
    err = one_clear_line(p, code=3)
    assert "did not return within 0.3 s" in err and time.time() - t0 < 5
    assert not os.path.exists(out)
    assert [e for e in os.listdir(str(tmp_path)) if ".staging-" in e] == []
    for sig, args in ((signal.SIGTERM, ["run", s, "--out", out]),
                      (signal.SIGINT, ["run", s, "--out", out]),
                      (signal.SIGTERM, ["sweep", s, "--vary", "phases.0.law.params.variant=1,2",
                                        "--out", out, "--jobs", JOBS])):
        proc = subprocess.Popen([FTLAB, *args], cwd=SRC, stderr=subprocess.PIPE, text=True,
                                env=dict(os.environ, FTLAB_LAW_PATH=LAWS))
        time.sleep(1.0)  # the law hangs at t = 0.1 s
        t0 = time.time()
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=10)
        assert proc.returncode == 128 + sig, (proc.returncode, err)
        assert time.time() - t0 < 3.5, time.time() - t0
        assert not os.path.exists(out)
        assert [e for e in os.listdir(str(tmp_path)) if ".staging-" in e] == []
        ps = subprocess.run(["pgrep", "-f", s], capture_output=True, text=True).stdout
        assert ps.strip() == "", ps  # no child left running


def test_a_library_that_cannot_be_loaded_is_one_line(tmp_path):
    lib = os.path.join(LAWS, "libftlab_hostile.so")
    size = os.path.getsize(lib)
    loaded = mapped_end(lib)  # where the last segment the loader maps ends
    assert 0 < loaded <= size
    cases = {}
    for frac in (0.05, 0.3, 0.5, 0.7, 0.95):
        p = str(tmp_path / f"trunc{frac}.so")
        with open(lib, "rb") as f, open(p, "wb") as g:
            g.write(f.read(int(loaded * frac)))
        cases[f"truncated to {frac:.0%} of its mapped part"] = p
    p = str(tmp_path / "text.so")
    open(p, "w").write("not a library")
    cases["text"] = p
    cases["empty"] = str(tmp_path / "empty.so")
    open(cases["empty"], "w").close()
    cases["throwing registration"] = os.path.join(LAWS, "libftlab_throwing_registration.so")
    cases["a folder"] = str(tmp_path)
    for what, path in cases.items():
        s = hostile_scenario(str(tmp_path), "well_behaved")
        r = ftlab("run", s, "--set", f"phases.0.law.library={path}", "--out", str(tmp_path / "o"))
        err = one_clear_line(r)
        assert "law.library" in err, (what, err)
    # Cut in the tail the loader never maps (section headers): it loads, or is one line;
    # never a crash.
    for keep in {loaded, (loaded + size) // 2, size - 64}:
        p = str(tmp_path / f"tail{keep}.so")
        with open(lib, "rb") as f, open(p, "wb") as g:
            g.write(f.read(keep))
        r = ftlab("run", hostile_scenario(str(tmp_path), "well_behaved"), "--set",
                  f"phases.0.law.library={p}", "--out", str(tmp_path / "o"))
        assert r.returncode in (0, 1, 2), (keep, r.returncode, r.stderr[-500:])
    for law, said in (("empty_range", "is empty"), ("nan_default", "default nan"),
                      ("default_outside", "default 9")):
        r = ftlab("run", hostile_scenario(str(tmp_path), law), "--out", str(tmp_path / "o"))
        assert said in one_clear_line(r), law


def mapped_end(path):
    """The end of the last PT_LOAD segment of a 64-bit ELF file (read with struct, not ftlab)."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    phoff, = struct.unpack_from("<Q", data, 0x20)
    phentsize, phnum = struct.unpack_from("<HH", data, 0x36)
    end = 0
    for i in range(phnum):
        p_type, _, p_offset, _, _, p_filesz = struct.unpack_from("<IIQQQQ", data, phoff + i * phentsize)
        if p_type == 1:
            end = max(end, p_offset + p_filesz)
    return end


# --- 5. Python: copies, interrupts, dying workers, the CLI's checks -------------------------

PY = r"""
import os, sys, signal, json, math, glob, tempfile
sys.path.insert(0, os.environ["FTLAB_PYTHONPATH"])
import ftlab
import numpy as np
"""


PYTHON_MODULE = os.path.join(os.path.dirname(FTLAB), "python")
needs_python = pytest.mark.skipif(not os.path.isdir(os.path.join(PYTHON_MODULE, "ftlab")),
                                  reason="this build has no Python module (the ASan build)")


def python(code, timeout=120):
    env = dict(os.environ, FTLAB_PYTHONPATH=os.path.join(os.path.dirname(FTLAB), "python"),
               FTLAB_LAW_PATH=LAWS)
    return subprocess.run(["/usr/bin/python3", "-c", PY + code], capture_output=True, text=True,
                          timeout=timeout, cwd=SRC, env=env)


@needs_python
def test_python_laws_get_their_own_copy_of_each_input():
    p = python(r"""
kept = []
class Law:
    def __init__(self, params, dt): self.prev = None
    def update(self, inp):
        self.prev = inp.q  # kept across samples: must stay this sample's
        kept.append((inp.k, inp.q, np.array(inp.q, copy=True), inp))
        return ftlab.joint_torque(inp.bias + 2.0 * np.sin(0.3 * inp.k))  # the arm moves
ftlab.register_law("keeper", lambda p, dt: Law(p, dt), ["joint_pd"])
r = ftlab.run("scenarios/hold.yaml", set={"duration": 0.05, "loads": [], "phases.0.law": {"name": "keeper"}})
# After the run, every kept view still holds what its sample had, and every kept input its k.
for k, q, then, inp in kept:
    assert inp.k == k and np.array_equal(q, then) and np.array_equal(inp.q, then), k
    assert not q.flags.writeable
assert len({tuple(x[2]) for x in kept}) > len(kept) // 2, "the arm did not move"
print("ok", len(kept))
""")
    assert p.returncode == 0 and p.stdout.startswith("ok"), p.stderr[-2000:]


@needs_python
def test_python_ctrl_c_in_a_law_raises_keyboard_interrupt_and_none_is_named():
    p = python(r"""
class Law:
    def __init__(self, params, dt): pass
    def update(self, inp):
        if inp.k == 10: raise KeyboardInterrupt
        return ftlab.joint_torque(inp.bias)
ftlab.register_law("ctrl_c", lambda p, dt: Law(p, dt), ["joint_pd"])
try:
    ftlab.run("scenarios/hold.yaml", set={"duration": 0.05, "loads": [], "phases.0.law": {"name": "ctrl_c"}})
    print("no exception")
except KeyboardInterrupt:
    print("KeyboardInterrupt")
class NoneLaw:
    def update(self, inp): return None
ftlab.register_law("none_law", lambda p, dt: NoneLaw(), ["joint_pd"])
r = ftlab.run("scenarios/hold.yaml", set={"duration": 0.05, "loads": [], "phases.0.law": {"name": "none_law"}})
print(r.status, "|", r.diagnostic)
try:
    ftlab.register_law("compliance", lambda p, dt: NoneLaw(), ["force_torque"])
    print("registered")
except ftlab.InputError as e:
    print("refused:", e)
""")
    out = p.stdout.splitlines()
    assert out[0] == "KeyboardInterrupt", p.stdout + p.stderr[-2000:]
    assert "returned None" in out[1], out[1]
    assert out[2].startswith("refused:") and "built-in" in out[2], out[2]


@needs_python
def test_python_sweep_workers_die_with_their_parent_and_leave_no_folder():
    code = r"""
class Slow:
    def __init__(self, params, dt): pass
    def update(self, inp):
        import time; time.sleep(0.01)
        return ftlab.joint_torque(inp.bias)
ftlab.register_law("slow", lambda p, dt: Slow(p, dt), ["joint_pd"])
print(os.getpid(), flush=True)
ftlab.sweep("scenarios/hold.yaml", {"duration": [1.0, 1.1, 1.2, 1.3]}, set={"phases.0.law": {"name": "slow"}}, jobs=2)
"""
    for sig in (signal.SIGTERM, signal.SIGINT):
        before = set(glob_tmp())
        env = dict(os.environ, FTLAB_PYTHONPATH=os.path.join(os.path.dirname(FTLAB), "python"),
                   FTLAB_LAW_PATH=LAWS)
        proc = subprocess.Popen(["/usr/bin/python3", "-c", PY + code], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, cwd=SRC, env=env)
        pid = int(proc.stdout.readline())
        time.sleep(1.5)
        children = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True,
                                  text=True).stdout.split()
        assert len(children) == 2, children
        proc.send_signal(sig)
        proc.communicate(timeout=10)
        assert proc.returncode != 0
        time.sleep(0.3)
        alive = [c for c in children if os.path.exists(f"/proc/{c}")]
        assert alive == [], alive
        assert set(glob_tmp()) - before == set()


def glob_tmp():
    import glob
    import tempfile
    return glob.glob(os.path.join(tempfile.gettempdir(), "ftlab-sweep-*"))


@needs_python
def test_python_takes_the_clis_checks():
    p = python(r"""
def refused(f):
    try:
        f(); return "accepted"
    except (ftlab.InputError, ValueError) as e:
        return "refused"
run_dir = tempfile.mkdtemp()
r = ftlab.run("scenarios/hold.yaml", set={"duration": 0.05, "loads": []}, out=run_dir + "/r")
s = ftlab.Session("scenarios/hold.yaml", set={"duration": 0.05, "loads": []})
print(refused(lambda: s.step(-5)), refused(lambda: s.step(1.5)),
      refused(lambda: ftlab.render(run_dir + "/r", width=-1)),
      refused(lambda: ftlab.render(run_dir + "/r", fps=1e9)),
      refused(lambda: ftlab.ik("mjcf/arm6.xml", "tcp", [0.5, 0, 0.3], ("rpy", 0, 85, 0), degrees=True, seed=[math.nan] * 6)),
      refused(lambda: ftlab.ik("mjcf/arm6.xml", "tcp", [0.5, 0, 0.3], ("rpy", 0, 85, 0), degrees=True, budget_ms=-1)))
r = ftlab.run("scenarios/hold.yaml", set={"duration": 0.05, "loads": [], "name": "run #2"})
print(json.loads(r.metrics_json)["scenario"])
""")
    lines = p.stdout.splitlines()
    assert lines[0].split() == ["refused"] * 6, p.stdout + p.stderr[-2000:]
    assert lines[1] == "run #2", lines


@needs_python
def test_python_runs_a_library_law_in_its_own_process(tmp_path):
    crash = hostile_scenario(str(tmp_path), "segv")
    well = hostile_scenario(str(tmp_path), "well_behaved")
    p = python(f"""
r = ftlab.run({crash!r})
print(r.status, "|", r.diagnostic)
w = ftlab.run({well!r}, out={str(tmp_path / 'py')!r})
print(w.status, w.metrics["force_settling_time_s"], len(w.timeseries["t"]), w.out_dir)
""")
    lines = p.stdout.splitlines()
    assert len(lines) == 2, p.stdout + p.stderr[-2000:]
    assert lines[0].startswith("diverged | the run crashed: signal") or SANITIZED, lines[0]
    cli = str(tmp_path / "cli")
    assert ftlab("run", well, "--out", cli).returncode in (0, 1)
    m = json.load(open(os.path.join(cli, "metrics.json")))["metrics"]
    status, settling, rows, out = lines[1].split()
    assert float(settling) == m["force_settling_time_s"], (settling, m["force_settling_time_s"])
    assert int(rows) == sum(1 for _ in open(os.path.join(cli, "timeseries.csv"))) - 1
    assert open(os.path.join(out, "timeseries.csv")).read() == open(os.path.join(cli, "timeseries.csv")).read()
    verify(out)


@needs_python
def test_python_saves_a_diverged_runs_evidence_as_the_cli_publishes_it(tmp_path):
    s = hostile_scenario(str(tmp_path), "nan")
    p = python(f"""
r = ftlab.run({s!r})
print(r.status)
print(r.save({str(tmp_path / 'saved')!r}))
""")
    assert p.stdout.splitlines()[0] == "diverged", p.stdout + p.stderr[-2000:]
    m = json.load(open(str(tmp_path / "saved" / "metrics.json")))
    assert m["status"] == "diverged"
    verify(str(tmp_path / "saved"))


# --- 6. inputs read once --------------------------------------------------------------------

def edit_after(path, seconds, old, new):
    """Edits `path` after `seconds` on a thread (while the command runs)."""
    import threading

    def edit():
        time.sleep(seconds)
        text = open(path).read()
        assert old in text
        with open(path + ".new", "w") as f:
            f.write(text.replace(old, new))
        os.replace(path + ".new", path)

    t = threading.Thread(target=edit)
    t.start()
    return t


def copy_scenario(tmp, name):
    text = open(os.path.join(SRC, "scenarios", name)).read()
    text = text.replace("../mjcf/", os.path.join(SRC, "mjcf") + "/")
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def test_a_scenario_edited_while_a_sweep_runs_changes_no_variant(tmp_path):
    s = copy_scenario(str(tmp_path), "fig4_force.yaml")
    fps = ",".join(str(v) for v in range(10, 50))  # 40 variants that differ only in render.fps
    edit = edit_after(s, 0.8, "magnitude: 20", "magnitude: 25")
    out = str(tmp_path / "sw")
    t0 = time.time()
    p = ftlab("sweep", s, "--vary", "render.fps=" + fps, "--out", out, "--jobs", "1")
    assert time.time() - t0 > 1.0, "the sweep ended before the edit: the test proves nothing"
    edit.join()
    assert p.returncode == 0, p.stderr
    assert "magnitude: 25" in open(s).read()  # the edit happened during the sweep
    rows = list(csv_rows(os.path.join(out, "sweep.csv")))
    assert len(rows) == 40
    peaks = {r["force_disturbance_peak_N"] for r in rows}
    assert len(peaks) == 1, peaks  # one scenario ran: the one read at the start
    # A shard run after the edit belongs to another sweep: the merge refuses the mix.
    parts = str(tmp_path / "parts")
    text = open(s).read()
    with open(s, "w") as f:
        f.write(text.replace("magnitude: 25", "magnitude: 20"))
    assert ftlab("sweep", s, "--vary", "render.fps=10,11", "--shard", "1/2", "--out", parts).returncode == 0
    with open(s, "w") as f:
        f.write(text)
    assert ftlab("sweep", s, "--vary", "render.fps=10,11", "--shard", "2/2", "--out", parts).returncode == 0
    err = one_clear_line(ftlab("sweep", "--merge", parts))
    assert "different sweep" in err, err


def test_a_study_publishes_the_file_that_ran(tmp_path):
    study = str(tmp_path / "tiny.yaml")
    text = open(os.path.join(SRC, "tests", "hostile", "tiny_study.yaml")).read()
    text = text.replace("../../scenarios/", os.path.join(SRC, "scenarios") + "/")
    # 80 variants (render.fps changes no number): long enough to be edited under.
    text = text.replace("      - key: phases.0.feedback\n        values: [sensor, computed]",
                        "      - key: render.fps\n        values: {from: 10, to: 89, step: 1}")
    text = text.replace("duration: 0.3", "duration: 0.6")
    text = text.replace("    where: {phases.0.feedback: sensor}\n", "")
    with open(study, "w") as f:
        f.write(text)
    edit = edit_after(study, 0.4, "the torque settles", "EDITED")
    t0 = time.time()
    p = ftlab("study", study, "--no-figures", "--out", str(tmp_path / "o"), "--jobs", "1")
    elapsed = time.time() - t0
    edit.join()
    assert p.returncode == 0, p.stderr
    assert elapsed > 0.6, "the study ended before the edit: the test proves nothing"
    assert "EDITED" in open(study).read()
    published = open(str(tmp_path / "o" / "study.yaml")).read()
    report = open(str(tmp_path / "o" / "report.md")).read()
    # What it publishes is what ran: the report's claim and study.yaml's are one version.
    assert ("EDITED" in published) == ("EDITED" in report), (published[-300:], report[:500])
    if not SANITIZED:  # (a slower binary may read the file after the edit: then both say EDITED)
        assert published == text


def write_tampered(path, doc, tamper):
    """Writes `doc` changed by `tamper` to `path` (tamper None: a file that is no JSON)."""
    with open(path, "w") as f:
        if tamper is None:
            f.write("{")
        else:
            tamper(doc)
            json.dump(doc, f)


# --- 7. merges check every part -------------------------------------------------------------

def test_a_tampered_part_is_refused_naming_it(tmp_path):
    d = str(tmp_path / "parts")
    for k in (1, 2):
        assert ftlab("sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,0.06,0.07",
                     "--shard", f"{k}/2", "--out", d).returncode == 0
    part = os.path.join(d, "part-2-of-2.json")
    good = json.load(open(part))
    tampers = {
        "values []": lambda j: j["rows"][0].update(values=[]),
        "other values": lambda j: j["rows"][0].update(values=["0.09"]),
        "other axes": lambda j: j["axes"][0].update(values=["0.05", "0.06", "0.08"]),
        "other total": lambda j: j.update(total=7),
        "metric as text": lambda j: j["rows"][0]["metrics"].update(
            {next(k for k, v in j["rows"][0]["metrics"].items() if isinstance(v, float)): "1.0"}),
        "row of another shard": lambda j: j["rows"][0].update(index=0),
        "index out of range": lambda j: j["rows"][0].update(index=99),
        "shard count 0": lambda j: j.update(shard=[2, 0]),
        "other scenario": lambda j: j.update(scenario="x"),
        "exit code 999": lambda j: j["rows"][0].update(exit_code=999),
        "not JSON": None,
    }
    for what, tamper in tampers.items():
        write_tampered(part, json.loads(json.dumps(good)), tamper)
        p = ftlab("sweep", "--merge", d)
        err = one_clear_line(p)
        assert "part-2-of-2.json" in err, (what, err)
        assert not os.path.exists(os.path.join(d, "sweep.csv")), what
    with open(part, "w") as f:
        json.dump(good, f)
    assert ftlab("sweep", "--merge", d).returncode == 0


@pytest.mark.parametrize("spec", ["1/4294967297", "4294967297/4294967297", "0/1", "2/1", "1/0",
                                  "-1/2", "1/2/3", "1/", "/2", "a/b", "1.5/2", "1/100001", " 1/2"])
def test_shard_arithmetic_is_checked(spec):
    one_clear_line(ftlab("sweep", HOLD, "--vary", "duration=0.1", "--shard", spec))


# --- 8. nothing silently accepted -----------------------------------------------------------

@pytest.mark.parametrize("args,said", [
    (["sweep", HOLD, "--vary", "duration+duration=[[1,1.1]]"], "twice"),
    (["sweep", HOLD, "--vary", "duration=1", "--vary", "loads+duration=[[[],1]]"], "twice"),
    (["sweep", HOLD, "--vary", "phases.0.duration+phases.0.duration=[[1,1]]"], "twice"),
    (["sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,-1"], "variant 1"),
    (["sweep", HOLD, *SHORT, "--vary", "phases.0.duration=0.05,x"], "variant 1"),
    (["run", HOLD, "--set", "loads.0.relative_to=touch"], "force_torque phase"),
    (["run", HOLD, "--set", "duration.=1"], "empty key"),
    (["run", HOLD, "--set", ".duration=1"], "empty key"),
    (["run", HOLD, "--set", "duration=1\n---\n2"], "2 YAML documents"),
    (["run", HOLD, "--set", "duration=1\n--- 2\n--- 3"], "YAML documents"),
    (["run", HOLD, "--set-file", "/dev/null"], "no overrides"),
    (["run", os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--set",
      "initial.pose.seed_deg=[-25, -99, 130, -37, 64, 400]"], "outside joint"),
    (["run", os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--set",
      "initial.pose.seed_deg=[-400, -99, 130, -37, 64, 0]"], "outside joint"),
])
def test_what_was_silently_accepted_is_one_line(args, said):
    assert said in one_clear_line(ftlab(*args))


def test_an_empty_set_file_and_a_baseline_of_another_kind_are_refused(tmp_path):
    empty = str(tmp_path / "empty.yaml")
    open(empty, "w").write("# nothing\n")
    assert "no overrides" in one_clear_line(ftlab("run", HOLD, "--set-file", empty))
    fig4 = os.path.join(SRC, "scenarios", "fig4_force.yaml")
    b = str(tmp_path / "b")
    os.mkdir(b)
    good = json.load(open(os.path.join(SRC, "tests", "baselines", "fig4_force.json")))
    cases = {
        "malformed": "{",
        "other format": json.dumps(dict(good, format="something/1")),
        "other scenario": json.dumps(dict(good, scenario="fig5_torque")),
        "metrics a list": json.dumps(dict(good, metrics=[])),
        "a value as text": json.dumps(dict(good, metrics={"force_overshoot_pct": {"value": "1"}})),
        "a negative tolerance": json.dumps(dict(good, metrics={"force_overshoot_pct": {"value": 1, "rel": -1}})),
    }
    for what, text in cases.items():
        with open(os.path.join(b, "fig4_force.json"), "w") as f:
            f.write(text)
        err = one_clear_line(ftlab("check", fig4, "--baseline", b))
        assert "fig4_force.json" in err, (what, err)
    # Two scenarios of one name would share one baseline.
    twin = str(tmp_path / "twin.yaml")
    shutil.copy(copy_scenario(str(tmp_path), "fig4_force.yaml"), twin)
    err = one_clear_line(ftlab("check", fig4, twin, "--baseline", os.path.join(SRC, "tests", "baselines")))
    assert "both named 'fig4_force'" in err, err


# --- 9. a line naming the place, not "internal error" ---------------------------------------

def test_a_tampered_manifest_is_named_before_any_video_is_made(a_run, tmp_path):
    for what, tamper in {"files not a list": lambda m: m.update(files="x"),
                         "an entry not a map": lambda m: m.update(files=[1]),
                         "a path outside": lambda m: m["files"].append({"path": "../x", "size": 1, "sha256": "0"}),
                         "other format": lambda m: m.update(format="x"),
                         "not JSON": None}.items():
        run = str(tmp_path / what.replace(" ", "_"))
        shutil.copytree(a_run, run)
        mpath = os.path.join(run, "manifest.json")
        write_tampered(mpath, json.load(open(mpath)), tamper)
        before = snapshot(run)
        err = one_clear_line(ftlab("render", run))
        assert "manifest.json" in err, (what, err)
        assert snapshot(run) == before, what


def test_paths_that_would_break_a_json_or_a_name_are_one_line(tmp_path):
    bad = os.path.join(str(tmp_path).encode(), b"sc\xff\xfe.yaml")
    with open(os.path.join(SRC, "scenarios", "hold.yaml"), "rb") as f, open(bad, "wb") as g:
        g.write(f.read().replace(b"../mjcf/", os.path.join(SRC, "mjcf").encode() + b"/"))
    p = subprocess.run([FTLAB.encode(), b"run", bad, b"--out", os.path.join(str(tmp_path).encode(), b"o")],
                       capture_output=True, cwd=SRC)
    assert p.returncode == 2 and b"not UTF-8" in p.stderr and b"internal error" not in p.stderr, p.stderr
    assert p.stderr.count(b"\n") == 1
    long = str(tmp_path / ("x" * 240))
    for args in (["run", HOLD, *SHORT, "--out", long], ["check", HOLD, "--junit", long],
                 ["sweep", HOLD, "--vary", "duration=0.1", "--out", long]):
        assert "at most 200" in one_clear_line(ftlab(*args))
    assert not os.path.exists(long)


def test_a_relative_law_library_from_set_is_the_working_directorys_and_a_replay_needs_none(tmp_path):
    work = str(tmp_path / "work")
    os.makedirs(os.path.join(work, "mylaws"))
    shutil.copy(os.path.join(LAWS, "libftlab_admittance.so"), os.path.join(work, "mylaws", "libadm.so"))
    out = str(tmp_path / "r")
    p = subprocess.run([FTLAB, "run", FIG4A, "--set", "phases.0.law.library=mylaws/libadm.so",
                        "--set", "duration=0.3", "--out", out], cwd=work, capture_output=True, text=True)
    assert p.returncode in (0, 1), p.stderr
    shutil.rmtree(os.path.join(work, "mylaws"))  # the library is gone: the replay needs none
    assert ftlab("render", out, "--width", "64", "--height", "48").returncode == 0
    verify(out)


def test_a_killed_renders_temporaries_are_cleaned_by_the_next_render(a_run, tmp_path):
    run = str(tmp_path / "r")
    shutil.copytree(a_run, run)
    proc = subprocess.Popen([FTLAB, "render", run, "--fps", "200", "--slowmo", "20"], cwd=SRC)
    for _ in range(100):
        time.sleep(0.05)
        if any("partial" in e for e in os.listdir(run)):
            break
    proc.kill()
    proc.wait()
    assert any("partial" in e for e in os.listdir(run)), os.listdir(run)
    # A user's file of a similar name stays.
    mine = os.path.join(run, ".video.mp4.1.partial.mp4")  # pid 1 is alive: not stale
    open(mine, "w").write("mine")
    assert ftlab("render", run, "--width", "64", "--height", "48").returncode == 0
    left = [e for e in os.listdir(run) if "partial" in e]
    assert left == [os.path.basename(mine)], left
    verify(run)
