#!/usr/bin/python3
"""A PI force law written in Python, run in ftlab's loop on the seed's Fig. 4 and scored by
ftlab's metrics (README: "Python").

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pi_force_law.py [OUT_DIR]

writes OUT_DIR (default runs/fig4_python) with timeseries.csv, metrics.json, scenario.yaml,
video.mp4 and plots/, as `ftlab run --video --plots` does for a built-in law.

The law, in the base frame, with e = F_p - F_r (the sensed force the tool exerts):
    U_F = F_p + k_p e + k_i * integral(e) - D v       in contact (integrating once regulate is on)
    U_F = D (v_p - v)                                 before the touch (the task's approach)
    U_T = T_p - D_r w + K_o rotvec(R_hold R^T)        (orientation held where the contact is free)
ftlab maps (U_F; U_T) to joint torques through J^T and adds gravity/Coriolis (eq. 15).
"""
import os
import subprocess
import sys

import numpy as np

import ftlab

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "fig4_python.yaml")


def rotvec(R):
    """The rotation vector (axis * angle) of a rotation matrix."""
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = np.linalg.norm(v)
    angle = np.arctan2(0.5 * s, 0.5 * (np.trace(R) - 1.0))
    return v * (0.5 * angle / np.sin(angle) if s > 1e-12 else 0.5)


class PiForceLaw:
    """U_F = F_p + k_p e + k_i * integral(e) - D v; see the module's doc."""

    def __init__(self, params, dt):
        self.k_p = params["k_p"]
        self.k_i = params["k_i"]
        self.D = params["damping"]
        self.D_r = params["rotational_damping"]
        self.K_o = params["orientation_stiffness"]
        self.e_int = np.zeros(3)

    def reset(self, inp):
        self.e_int[:] = 0.0

    def update(self, inp):
        v, w = inp.twist[:3], inp.twist[3:]
        if inp.in_contact:
            e = inp.F_p - inp.F_r
            if inp.regulate:
                self.e_int += inp.dt * e
            U_F = inp.F_p + self.k_p * e + self.k_i * self.e_int - self.D * v
            U_T = inp.T_p.copy()
        else:
            U_F = self.D * (inp.v_p - v)
            U_T = np.zeros(3)
        U_T += -self.D_r * w + self.K_o * rotvec(inp.R_hold @ inp.R_BT.T)
        return ftlab.wrench(U_F, U_T)


def register():
    ftlab.register_law(
        "py_pi_force", PiForceLaw, tasks=["force_torque"],
        params=[
            ftlab.LawParam("k_p", default=0.0, min=0.0, max=100.0, unit="",
                           meaning="proportional gain on the force error"),
            ftlab.LawParam("k_i", default=800.0, min=0.0, max=1e5, unit="1/s",
                           meaning="integral gain on the force error"),
            ftlab.LawParam("damping", default=200.0, min=0.0, max=1e5, unit="N*s/m",
                           meaning="D: Cartesian damping"),
            ftlab.LawParam("rotational_damping", default=5.0, min=0.0, max=1e4, unit="N*m*s/rad",
                           meaning="D_r"),
            ftlab.LawParam("orientation_stiffness", default=500.0, min=0.0, max=1e5,
                           unit="N*m/rad", meaning="K_o: holds the start orientation"),
        ],
        meaning="PI force control through J^T, written in Python")


def main(argv):
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    out = argv[0] if argv else "runs/fig4_python"
    register()
    r = ftlab.run(SCENARIO)
    print(r, "overshoot %.3f %%, steady-state error %.4f %%, settling %.3f s" % (
        r.metrics["force_overshoot_pct"], r.metrics["force_steady_state_error_pct"],
        r.metrics["force_settling_time_s"]))
    if r.status not in ("ok", "expect_failed"):
        print("run failed:", r.diagnostic, file=sys.stderr)
        return r.exit_code
    r.save(out)
    v = ftlab.render(out)
    print("video:", v["path"], v["frames"], "frames")
    plot = os.path.join(HERE, "..", "..", "scripts", "plot_run.py")
    subprocess.run(["/usr/bin/python3", plot, out], check=True)
    print("results:", out)
    return r.exit_code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
