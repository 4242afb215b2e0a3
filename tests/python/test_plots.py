"""scripts/plot_run.py's helpers against hand values, and its plots of a fig4 run."""
import math
import os
import subprocess
import sys

SRC = os.environ.get("FTLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
FTLAB = os.environ.get("FTLAB_BINARY", os.path.join(SRC, "build", "ftlab"))
sys.path.insert(0, os.path.join(SRC, "scripts"))
import plot_run  # noqa: E402


def test_unwrap_removes_the_jump_at_180_degrees():
    got = plot_run.unwrap([math.radians(a) for a in (170, 179, -179, -170, 175)])
    # 170, 179, 181, 190, then 175 (back down through the same branch)
    assert [round(math.degrees(a), 9) for a in got] == [170, 179, 181, 190, 175]
    assert plot_run.unwrap([0.1, float("nan"), 0.2])[2] == 0.2


def test_touch_time_is_the_first_sample_in_contact():
    cols = {"t": [0.0, 0.1, 0.2, 0.3], "in_contact": [0, 0, 1, 1]}
    assert plot_run.touch_time(cols) == 0.2
    assert plot_run.touch_time({"t": [0.0], "in_contact": [0]}) is None


def test_fig4_plots_are_written_and_the_manifest_follows(tmp_path):
    out = str(tmp_path / "fig4")
    p = subprocess.run([FTLAB, "run", os.path.join(SRC, "scenarios", "fig4_force.yaml"), "--out",
                        out], capture_output=True, text=True, cwd=SRC)
    assert p.returncode == 0, p.stderr
    p = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot_run.py"), out],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    names = sorted(os.listdir(os.path.join(out, "plots")))
    assert names == ["force.png", "joints.png", "moduli.png", "position.png", "torque.png"]
    with open(os.path.join(out, "manifest.json")) as f:
        listed = f.read()
    assert all("plots/" + n in listed for n in names)
