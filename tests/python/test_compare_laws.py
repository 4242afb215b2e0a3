"""scripts/compare_laws.py on a sweep table written here by hand: the verdict of each cell is
judged on the ground truth's metric, the feedback's twin is shown beside and never judged, and
lost or failed cells are not judged."""
import os
import subprocess
import sys

SRC = os.environ.get("FTLAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(SRC, "scripts", "compare_laws.py")

HEADER = ("phases.0.law,phases.0.motion.speed,exit_code,message,motion_contact_lost_s,"
          "contact_motion_force_error_rms_pct,motion_force_error_rms_pct\n")
ROWS = [
    # speed 0.02: on the feedback 3x lower, on the truth only 1.5x: the cell fails.
    "ft_pid,0.02,0,,0,0.002,0.001",
    "compliance,0.02,0,,0,0.003,0.003",
    # speed 0.05: 4x lower on the truth: holds.
    "ft_pid,0.05,0,,0,0.001,0.001",
    "compliance,0.05,0,,0,0.004,0.002",
    # speed 0.1: the baseline lost the contact: not judged.
    "ft_pid,0.1,0,,0,0.001,0.001",
    "compliance,0.1,1,,0.2,50,40",
    # speed 0.2: ft_pid diverged: not judged, its reason shown.
    "ft_pid,0.2,3,FT sensor overload,,,",
    "compliance,0.2,0,,0,0.01,0.01",
]


def run(tmp_path, *args):
    p = tmp_path / "sweep.csv"
    p.write_text(HEADER + "\n".join(ROWS) + "\n")
    out = subprocess.run([sys.executable, SCRIPT, str(p), *args], capture_output=True, text=True,
                         check=True).stdout
    return {line.split(" | ")[0]: line for line in out.splitlines() if not line.startswith("#")}, out


def test_the_truth_is_judged_and_the_feedback_shown_beside(tmp_path):
    cells, out = run(tmp_path)
    assert "# contact_motion_force_error_rms_pct: ft_pid against compliance" in out
    assert "beside, not judged: motion_force_error_rms_pct" in out
    assert cells["0.02"].endswith("| 1.5 | 0.001 | 0.003 | no")
    assert cells["0.05"].endswith("| 4 | 0.001 | 0.002 | yes")
    assert cells["0.1"].endswith("lost: compliance")
    assert "FT sensor overload" in cells["0.2"] and cells["0.2"].endswith("n/a")
    assert "1 cells hold, 1 fail, 2 cannot be judged" in out


def test_the_feedback_alone_would_pass_the_cell_the_truth_fails(tmp_path):
    cells, _ = run(tmp_path, "--metric", "motion_force_error_rms_pct")
    assert cells["0.02"].endswith("| 3 | yes")
    cells, out = run(tmp_path, "--beside", "none")
    assert "beside" not in out and cells["0.02"].endswith("| 1.5 | no")
