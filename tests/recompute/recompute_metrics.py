#!/usr/bin/env python3
"""Recomputes every scalar metric of a run from its timeseries.csv and resolved scenario.yaml,
with code that shares nothing with ftlab's src/metrics: the definitions are those of
docs/metrics.md and the metric reference, written again here in numpy.

  recompute_metrics.py RUN_DIR...           compare with RUN_DIR/metrics.json; exit 1 on a mismatch
  recompute_metrics.py --ftlab BIN SCENARIO...   run each scenario into a temporary folder first

A metric is equal when both are null, or both are numbers within 1e-9 relative (+ a small
absolute floor for values that are rounding noise around zero). Drive peaks (motor_*_peak_*)
are taken over every physics step by definition and cannot come from a controller-rate log;
they are the only metrics not recomputed, but every logged sample's |current| and |voltage| is
one of the states they are taken over, so they are checked to be at least the log's largest.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml

NEVER = 1 << 62
CONTACT_N = 0.1  # ground-truth contact: |F_true| >= 0.1 N


def load(run_dir):
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        header = f.readline().strip().split(",")
    names = [h.split("[")[0] for h in header]
    data = np.loadtxt(os.path.join(run_dir, "timeseries.csv"), delimiter=",", skiprows=1, ndmin=2)
    cols = {n: data[:, i] for i, n in enumerate(names)}
    with open(os.path.join(run_dir, "scenario.yaml")) as f:
        scen = yaml.safe_load(f)
    with open(os.path.join(run_dir, "metrics.json")) as f:
        metrics = json.load(f)["metrics"]
    return cols, scen, metrics


def vec(cols, base, axes="xyz"):
    return np.stack([cols[base + a] for a in axes], axis=1)


def joints(cols, base):
    return np.stack([cols[base + str(i)] for i in range(1, 7)], axis=1)


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def rotation_angle(a, b):
    r = a @ b.T
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return math.atan2(np.linalg.norm(v), np.trace(r) - 1.0)


def stays_within(err, band):
    """Samples from the window's start after which err <= band to the end; None if the last is out."""
    out = np.nonzero(err > band)[0]
    if len(err) == 0 or (len(out) and out[-1] == len(err) - 1):
        return None
    return 0 if len(out) == 0 else int(out[-1]) + 1


def spread_pct(times):
    if not times or any(t is None for t in times):
        return None
    hi, lo = max(times), min(times)
    return None if hi <= 0 else 100.0 * (hi - lo) / hi


def worst(values):
    vals = [v for v in values if v is not None]
    return max(vals) if vals else None


class Run:
    def __init__(self, cols, scen):
        self.c, self.s = cols, scen
        self.ts = scen["physics"]["controller_period"]
        self.k = np.rint(cols["t"] / self.ts).astype(np.int64)
        self.n = int(math.ceil(round(scen["duration"] / scen["physics"]["timestep"]) /
                               round(self.ts / scen["physics"]["timestep"])))
        self.phase = cols["phase"].astype(int)
        self.phases = scen["phases"]
        # Phase starts from the durations (k = round(t / Ts)).
        t, self.k_start = 0.0, []
        for ph in self.phases:
            self.k_start.append(round(t / self.ts))
            t += ph.get("duration") or 0.0
        touched = np.nonzero(cols["in_contact"] > 0.5)[0]
        self.k_touch = int(self.k[touched[0]]) if len(touched) else None
        self.loads = []
        for l in scen.get("loads") or []:
            start = round(l["start"] / self.ts)
            if l.get("relative_to") == "touch":
                start = NEVER if self.k_touch is None else self.k_touch + start
            dur = l.get("duration")
            length = NEVER if dur is None or dur == float("inf") or dur > 1e300 else round(dur / self.ts)
            self.loads.append({"k": start, "len": length, "F": np.linalg.norm(l.get("force", [0, 0, 0])),
                               "T": np.linalg.norm(l.get("torque", [0, 0, 0]))})

    def rows(self, lo, hi):
        """Row mask for samples lo <= k < hi."""
        return (self.k >= lo) & (self.k < hi)

    def phase_end(self, p):
        return self.k_start[p + 1] if p + 1 < len(self.phases) else self.n


def run_level(r, out):
    c = r.c
    q_err = joints(c, "q_err")
    have = ~np.isnan(q_err).any(axis=1)
    out["joint_error_max_rad"] = float(np.abs(q_err[have]).max()) if have.any() else None
    out["joint_error_rms_rad"] = (float(np.sqrt((q_err[have] ** 2).mean(axis=0)).max())
                                  if have.any() else None)
    out["joint_error_final_rad"] = float(np.abs(q_err[-1]).max()) if have[-1] else None
    p = vec(c, "tcp_", "xyz")
    moves = any(ph["controller"] == "move" or
                (ph["controller"] == "joint_pd" and ("target_q" in ph or "target_pose" in ph)) or
                (ph["controller"] == "force_torque" and "approach" in ph) for ph in r.phases)
    drift = np.linalg.norm(p - p[0], axis=1)
    out["tcp_drift_max_m"] = None if moves else float(drift.max())
    out["tcp_drift_final_m"] = None if moves else float(drift[-1])
    k_load = min([l["k"] for l in r.loads], default=NEVER)
    out["tcp_disturbance_peak_m"] = None
    if k_load != NEVER:
        k_next = min([ks for ks in r.k_start if ks > k_load] + [l["k"] for l in r.loads if l["k"] > k_load],
                     default=NEVER)
        w = np.nonzero(r.rows(k_load, k_next))[0]
        if len(w):
            out["tcp_disturbance_peak_m"] = float(np.linalg.norm(p[w] - p[w[0]], axis=1).max())
    out["joint_torque_max_Nm"] = float(np.abs(joints(c, "tau")).max())
    tail = r.k >= round(0.9 * r.s["duration"] / r.ts)
    f_b, w_b, f_true = vec(c, "F_B"), vec(c, "W_tool_B"), vec(c, "F_true")
    out["sensor_force_final_N"] = float(np.linalg.norm(f_b[tail], axis=1).mean()) if tail.any() else None
    contact = np.linalg.norm(f_true[tail], axis=1) >= CONTACT_N
    loaded = (vec(c, "load_F_W")[tail] != 0).any() or (vec(c, "load_T_W")[tail] != 0).any()
    out["tool_weight_error_N"] = (float(np.linalg.norm(f_b[tail] - w_b[tail], axis=1).mean())
                                  if tail.any() and not contact.any() and not loaded else None)
    goal = np.array([c["goal_x"][-1], c["goal_y"][-1], c["goal_z"][-1]])
    if np.isnan(goal).any():
        out["position_error_final_m"] = out["orientation_error_final_rad"] = None
    else:
        out["position_error_final_m"] = float(np.linalg.norm(p[-1] - goal))
        out["orientation_error_final_rad"] = rotation_angle(
            rpy_matrix(c["tcp_roll"][-1], c["tcp_pitch"][-1], c["tcp_yaw"][-1]),
            rpy_matrix(c["goal_roll"][-1], c["goal_pitch"][-1], c["goal_yaw"][-1]))
    settled = (c["loads_settled"] > 0.5) & (np.linalg.norm(vec(c, "F_true"), axis=1) < CONTACT_N)
    d = joints(c, "tau_ikine")[settled] - joints(c, "tau_load")[settled]
    out["ikine_ft_error_Nm"] = float(np.sqrt((d ** 2).mean(axis=0)).max()) if settled.any() else None


def polyline_distance(path, x):
    a, b = path[:-1], path[1:]
    ab = b - a
    L2 = (ab ** 2).sum(axis=1)
    u = np.where(L2 > 0, ((x - a) * ab).sum(axis=1) / np.where(L2 > 0, L2, 1), 0.0).clip(0, 1)
    if len(path) == 1:
        return float(np.linalg.norm(x - path[0]))
    return float(np.linalg.norm(a + u[:, None] * ab - x, axis=1).min())


def positioning(r, out):
    c = r.c
    p, p_ref = vec(c, "tcp_", "xyz"), vec(c, "tcp_ref_", "xyz")
    q, q_ref = joints(c, "q"), joints(c, "q_ref")
    move_ids = [i for i, ph in enumerate(r.phases) if ph["controller"] == "move"]
    windows, path = [], []
    for n, i in enumerate(move_ids):
        k_end = r.n
        if n + 1 < len(move_ids):
            k_end = r.k_start[move_ids[n + 1]]
        for l in r.loads:
            if l["k"] >= r.k_start[i]:
                k_end = min(k_end, l["k"])
        windows.append((i, r.k_start[i], k_end))
        in_phase = np.nonzero(r.phase == i)[0]
        path.extend(p_ref[in_phase])  # the program, sample by sample
    path = np.array(path)
    ov, sp, jov, settle = [], [], [], [[], [], []]
    contour = 0.0
    for i, k0, k_end in windows:
        w = np.nonzero(r.rows(k0, k_end))[0]
        if not len(w):
            continue
        in_phase = np.nonzero(r.phase == i)[0]
        p0, p1 = p[w[0]], p_ref[in_phase[-1]]
        q0, q1 = q[w[0]], q_ref[in_phase[-1]]
        step = p1 - p0
        times, overs = [], []
        for a in range(3):
            if np.linalg.norm(step) == 0 or abs(step[a]) < 0.05 * np.linalg.norm(step):
                settle[a].append(None)
                continue
            s = abs(step[a])
            overs.append(100 * max(0.0, float(((p[w, a] - p1[a]) * np.sign(step[a])).max())) / s)
            n_in = stays_within(np.abs(p[w, a] - p1[a]), 0.02 * s)
            times.append(None if n_in is None else n_in * r.ts)
            settle[a].append(times[-1])
        ov.append(max(overs) if overs else None)
        sp.append(spread_pct(times))
        qstep = q1 - q0
        prog = q_ref[in_phase]
        jo = None
        for j in range(6):
            if np.linalg.norm(qstep) == 0 or abs(qstep[j]) < 0.05 * np.linalg.norm(qstep):
                continue
            d = 1.0 if qstep[j] > 0 else -1.0
            extreme = max(prog[:, j] * d) * d
            extreme = extreme if (extreme - q1[j]) * d > 0 else q1[j]
            jo = max(jo or 0.0, 100 * max(0.0, float(((q[w, j] - extreme) * d).max())) / abs(qstep[j]))
        jov.append(jo)
        for x in p[w]:
            contour = max(contour, polyline_distance(path, x))
    out["position_overshoot_pct"] = worst(ov)
    out["settling_spread_xyz_pct"] = worst(sp)
    out["joint_overshoot_pct"] = worst(jov)
    out["contour_error_max_m"] = contour if windows else None
    out["settling_time_xyz_s"] = [worst(settle[a]) for a in range(3)] if windows else None


def vector_step(r, y, y_p, y0, y1, k0, k_settle_last, k_last, k_L, k_L_end, base):
    """docs/metrics.md for a regulated vector (rows are selected by sample index)."""
    res = {}
    kk = r.k
    sw = np.nonzero((kk >= k0) & (kk <= k_settle_last))[0]
    step = y1 - y0
    comps = [a for a in range(3) if np.linalg.norm(step) > 0 and abs(step[a]) >= 0.05 * np.linalg.norm(step)]
    overs, times = [], []
    for a in comps:
        s = abs(step[a])
        overs.append(100 * max(0.0, float(((y[sw, a] - y1[a]) * np.sign(step[a])).max())) / s)
        n_in = stays_within(np.abs(y[sw, a] - y1[a]), 0.02 * s) if len(sw) else None
        times.append(n_in)
    res["overshoot"] = max(overs) if overs else None
    never = any(t is None for t in times)
    res["settle"] = None if never or not times else max(times)
    res["spread"] = None if never else spread_pct(times)
    res["sse_abs"] = res["sse_pct"] = None
    if not never and len(sw):
        settle_abs = k0 + (res["settle"] or 0)
        err = np.linalg.norm(y[sw] - y1, axis=1)
        t_last = kk[sw[-1]]
        lo = t_last - 0.1 * (t_last - settle_abs)
        idx = np.arange(len(sw))
        take = (kk[sw] >= lo) | (idx >= len(sw) - 3)
        take &= kk[sw] >= min(settle_abs, kk[sw[max(0, len(sw) - 3)]])
        res["sse_abs"] = float(err[take].mean())
        res["sse_pct"] = 100 * res["sse_abs"] / np.linalg.norm(y1) if np.linalg.norm(y1) > 0 else None
    pw = np.nonzero((kk >= k0) & (kk <= k_last))[0]
    res["rms"] = float(np.sqrt((np.linalg.norm(y[pw] - y_p[pw], axis=1) ** 2).mean())) if len(pw) else None
    res["peak"] = res["recovery"] = None
    if k_L is not None:
        dw = np.nonzero((kk >= k_L) & (kk < k_L_end))[0]
        if len(dw):
            e = np.linalg.norm(y[dw] - y1, axis=1)
            res["peak"] = float(e.max())
            n_in = stays_within(e, 0.02 * base)
            res["recovery"] = None if n_in is None else n_in * r.ts
    reach = np.nonzero((kk >= k0) & (kk <= k_last) & (y_p == y1).all(axis=1))[0]
    res["after"] = None
    if res["settle"] is not None and len(reach):
        res["after"] = max(0.0, float(k0 + res["settle"] - kk[reach[0]])) * r.ts
    if res["settle"] is not None:
        res["settle"] *= r.ts
    return res


def force_phases(r, scen, out):
    c = r.c
    F_r, T_r = vec(c, "F_r"), vec(c, "T_r")
    F_p, T_p = vec(c, "F_p"), vec(c, "T_p")
    F_true, T_true = vec(c, "F_true"), vec(c, "T_true")
    keys = {}
    def add(name, v):
        keys.setdefault(name, []).append(v)
    for i, ph in enumerate(r.phases):
        if ph["controller"] != "force_torque":
            continue
        rows = np.nonzero((r.phase == i) & (c["in_contact"] > 0.5))[0]
        if not len(rows):
            continue
        k0, k_end = int(r.k[rows[0]]), r.phase_end(i)
        if ph.get("motion"):  # the motion's start ends the step's window
            k_end = min(k_end, k0 + round(ph["motion"]["start_after"] / r.ts) + 1)
        released = np.nonzero((r.phase == i) & (c["screw_released"] > 0.5))[0]
        if len(released):  # so does a screw's release
            k_end = min(k_end, int(r.k[released[0]]))
        lifted = np.nonzero((r.phase == i) & (c["lift_off"] > 0.5))[0]
        if len(lifted):  # and a lift-off's start
            k_end = min(k_end, int(r.k[lifted[0]]))
        last = rows[r.k[rows] < k_end][-1]
        approach = "approach" in ph
        F1, T1 = F_p[last], T_p[last]  # the program's final value (the ramp is done)
        if ph["force"]["magnitude"] == 0:
            F1 = np.zeros(3)
        if ph["torque"]["magnitude"] == 0:
            T1 = np.zeros(3)
        def y0_of(sp, y1, first):
            if approach or sp["initial"] == 0:
                return np.zeros(3)
            d = y1 / np.linalg.norm(y1) if np.linalg.norm(y1) > 0 else first / np.linalg.norm(first)
            return sp["initial"] * d
        F0 = y0_of(ph["force"], F1, F_p[rows[0]])
        T0 = y0_of(ph["torque"], T1, T_p[rows[0]])
        k_L, F_L, T_L, k_L_end = None, 0.0, 0.0, k_end
        for l in r.loads:
            if k0 <= l["k"] <= k_end and (k_L is None or l["k"] < k_L):
                k_L, F_L, T_L = l["k"], l["F"], l["T"]
                k_L_end = k_end if l["len"] == NEVER else min(k_end, l["k"] + l["len"])
        if k_L is not None:
            for l in r.loads:
                if l["k"] > k_L:
                    k_L_end = min(k_L_end, l["k"])
        settle_last = (k_L - 1) if k_L is not None else k_end - 1
        F_base = F_L if F_L > 0 else max(np.linalg.norm(F1), 1.0)
        T_base = T_L if T_L > 0 else max(np.linalg.norm(T1), 0.1)
        f = vector_step(r, F_r, F_p, F0, F1, k0, settle_last, k_end - 1, k_L, k_L_end, F_base)
        t = vector_step(r, T_r, T_p, T0, T1, k0, settle_last, k_end - 1, k_L, k_L_end, T_base)
        cf = vector_step(r, F_true, F_p, F0, F1, k0, settle_last, k_end - 1, k_L, k_L_end, F_base)
        ct = vector_step(r, T_true, T_p, T0, T1, k0, settle_last, k_end - 1, k_L, k_L_end, T_base)
        for pre, m in (("force", f), ("torque", t)):
            u = "N" if pre == "force" else "Nm"
            add(f"{pre}_overshoot_pct", m["overshoot"])
            add(f"{pre}_steady_state_error_pct", m["sse_pct"])
            add(f"{pre}_steady_state_error_abs_{u}", m["sse_abs"])
            add(f"{pre}_settling_time_s", m["settle"])
            add(f"{pre}_settle_after_setpoint_s", m["after"])
            add(f"{pre}_error_rms_{u}", m["rms"])
            add(f"{pre}_disturbance_peak_{u}", m["peak"])
            add(f"{pre}_recovery_time_s", m["recovery"])
            add(f"{pre}_axis_settling_spread_pct", m["spread"])
        add("contact_force_disturbance_peak_N", cf["peak"])
        add("contact_force_recovery_time_s", cf["recovery"])
        add("contact_torque_disturbance_peak_Nm", ct["peak"])
        add("contact_torque_recovery_time_s", ct["recovery"])
        for pre, m in (("contact_force", cf), ("contact_torque", ct)):
            add(f"{pre}_overshoot_pct", m["overshoot"])
            add(f"{pre}_steady_state_error_pct", m["sse_pct"])
            add(f"{pre}_settling_time_s", m["settle"])
        ratio = None
        if f["settle"] is not None and t["settle"] is not None and t["settle"] > 0:
            ratio = f["settle"] / t["settle"]
        add("force_torque_settling_ratio", ratio)
        rms = lambda a, b: float(np.sqrt((np.linalg.norm(a[rows] - b[rows], axis=1) ** 2).mean()))
        synthesised = bool(scen.get("fixture"))
        add("feedback_error_sensor_N", None if synthesised else rms(vec(c, "F_sensor"), F_true))
        add("feedback_error_sensor_Nm", None if synthesised else rms(vec(c, "T_sensor"), T_true))
        add("feedback_error_computed_N", rms(vec(c, "F_computed"), F_true))
        add("feedback_error_computed_Nm", rms(vec(c, "T_computed"), T_true))
    names = [
        "force_overshoot_pct", "force_steady_state_error_pct", "force_steady_state_error_abs_N",
        "force_settling_time_s", "force_settle_after_setpoint_s", "force_error_rms_N",
        "force_disturbance_peak_N", "force_recovery_time_s", "force_axis_settling_spread_pct",
        "torque_overshoot_pct", "torque_steady_state_error_pct", "torque_steady_state_error_abs_Nm",
        "torque_settling_time_s", "torque_settle_after_setpoint_s", "torque_error_rms_Nm",
        "torque_disturbance_peak_Nm", "torque_recovery_time_s", "torque_axis_settling_spread_pct",
        "force_torque_settling_ratio", "contact_force_disturbance_peak_N",
        "contact_force_recovery_time_s", "contact_torque_disturbance_peak_Nm",
        "contact_torque_recovery_time_s", "contact_force_overshoot_pct",
        "contact_force_steady_state_error_pct", "contact_force_settling_time_s",
        "contact_torque_overshoot_pct", "contact_torque_steady_state_error_pct",
        "contact_torque_settling_time_s", "feedback_error_sensor_N", "feedback_error_sensor_Nm",
        "feedback_error_computed_N", "feedback_error_computed_Nm"]
    for n in names:
        out[n] = worst(keys.get(n, []))


def motion(r, out):
    """Force control with motion (docs/metrics.md): rows of a force phase with a path program."""
    c = r.c
    names = ["motion_force_error_rms_pct", "motion_force_error_max_pct",
             "contact_motion_force_error_rms_pct", "contact_motion_force_error_max_pct",
             "contact_motion_normal_force_error_rms_pct",
             "contact_motion_normal_force_error_max_pct", "motion_path_error_max_m",
             "motion_path_error_rms_m", "motion_orientation_error_max_rad", "motion_contact_lost_s",
             "motion_friction_force_mean_N", "motion_friction_ratio", "motion_normal_angle_max_rad"]
    for n in names:
        out[n] = None
    if "path_s" not in c:
        return
    Fp = vec(c, "F_p")
    Fmag = np.linalg.norm(Fp, axis=1)
    on = np.isfinite(c["path_s"]) & (Fmag > 0)
    cruise = on & (c["path_cruise"] > 0.5)
    moving = on & (c["path_v"] > 0)
    if cruise.any():
        n_hat = Fp[cruise] / Fmag[cruise, None]
        e = (vec(c, "F_r")[cruise] * n_hat).sum(axis=1) - Fmag[cruise]
        rel = e / Fmag[cruise]
        out["motion_force_error_rms_pct"] = float(100 * math.sqrt((rel ** 2).mean()))
        out["motion_force_error_max_pct"] = float(100 * np.abs(rel).max())
        # The twins: F_true along the axis; the contact's normal force along its own normal.
        rel_t = ((vec(c, "F_true")[cruise] * n_hat).sum(axis=1) - Fmag[cruise]) / Fmag[cruise]
        out["contact_motion_force_error_rms_pct"] = float(100 * math.sqrt((rel_t ** 2).mean()))
        out["contact_motion_force_error_max_pct"] = float(100 * np.abs(rel_t).max())
        fn_c = c["F_contact_n"][cruise]
        n_out = np.stack([c["contact_nx"], c["contact_ny"], c["contact_nz"]], axis=1)[cruise]
        along = -(Fp[cruise] * n_out).sum(axis=1)
        e_n = np.where(fn_c > 0, fn_c - along, -Fmag[cruise])
        rel_n = e_n / Fmag[cruise]
        out["contact_motion_normal_force_error_rms_pct"] = float(100 * math.sqrt((rel_n ** 2).mean()))
        out["contact_motion_normal_force_error_max_pct"] = float(100 * np.abs(rel_n).max())
        out["motion_friction_force_mean_N"] = float(c["F_contact_t"][cruise].mean())
        fn = c["F_contact_n"][cruise].sum()
        out["motion_friction_ratio"] = float(c["F_contact_t"][cruise].sum() / fn) if fn > 0 else None
    if not moving.any():
        return
    # Distances in the plane normal to each sample's force axis, from each TCP sample to the
    # whole polyline of the planned positions (a global search; ftlab searches a window).
    axes = Fp[moving] / Fmag[moving, None]
    tcp = vec(c, "tcp_")[moving]
    ref = np.stack([c["tcp_ref_x"], c["tcp_ref_y"], c["tcp_ref_z"]], axis=1)[moving]
    d = np.array([polyline_distance(ref - np.outer(ref @ a, a), x - (x @ a) * a)
                  for x, a in zip(tcp, axes)])
    out["motion_path_error_max_m"] = float(d.max())
    out["motion_path_error_rms_m"] = float(math.sqrt((d ** 2).mean()))
    ang = 0.0
    for i in np.nonzero(moving)[0]:
        if np.isnan(c["tcp_ref_roll"][i]):
            continue
        ang = max(ang, rotation_angle(rpy_matrix(c["tcp_roll"][i], c["tcp_pitch"][i], c["tcp_yaw"][i]),
                                      rpy_matrix(c["tcp_ref_roll"][i], c["tcp_ref_pitch"][i],
                                                 c["tcp_ref_yaw"][i])))
    out["motion_orientation_error_max_rad"] = ang
    out["motion_contact_lost_s"] = float(((c["F_contact_n"] < CONTACT_N) & moving).sum() * r.ts)
    touching = moving & (c["F_contact_n"] >= CONTACT_N)
    if touching.any():
        n_true = np.stack([c["contact_nx"], c["contact_ny"], c["contact_nz"]], axis=1)[touching]
        cos = -(Fp[touching] / Fmag[touching, None] * n_true).sum(axis=1)
        out["motion_normal_angle_max_rad"] = float(np.arccos(np.clip(cos, -1, 1)).max())


def screw(r, out):
    """Screwing (docs/metrics.md): rows of a force phase with a counted hinge."""
    c = r.c
    names = ["screw_turns", "screw_torque_error_rms_pct", "screw_torque_error_max_pct",
             "screw_force_error_rms_pct"]
    for n in names:
        out[n] = None
    on = np.isfinite(c["screw_q"])
    if not on.any():
        return
    q = c["screw_q"][on]
    out["screw_turns"] = float(abs(q[-1] - q[0]) / (2 * math.pi))
    Tp, Fp = vec(c, "T_p"), vec(c, "F_p")
    T, F = np.linalg.norm(Tp, axis=1), np.linalg.norm(Fp, axis=1)
    T_mag = np.array([r.phases[p]["torque"]["magnitude"] if p >= 0 else 0.0 for p in r.phase])
    turning = on & (c["screw_released"] < 0.5) & (T == T_mag) & (T > 0) & (np.abs(c["screw_qd"]) >= 0.1)
    if not turning.any():
        return
    e_t = ((vec(c, "T_r")[turning] * Tp[turning]).sum(axis=1) / T[turning] - T[turning]) / T[turning]
    e_f = ((vec(c, "F_r")[turning] * Fp[turning]).sum(axis=1) / F[turning] - F[turning]) / F[turning]
    out["screw_torque_error_rms_pct"] = float(100 * math.sqrt((e_t ** 2).mean()))
    out["screw_torque_error_max_pct"] = float(100 * np.abs(e_t).max())
    out["screw_force_error_rms_pct"] = float(100 * math.sqrt((e_f ** 2).mean()))


def lift_off(r, out):
    """Leaving the surface (docs/metrics.md): from the first row with lift_off > 0, over the rows
    of force phases."""
    c = r.c
    for n in ["lift_off_release_time_s", "lift_off_slip_max_m", "lift_off_clearance_m"]:
        out[n] = None
    force_rows = np.array([p >= 0 and r.phases[p]["controller"] == "force_torque" for p in r.phase])
    lifting = np.nonzero(force_rows & (c["lift_off"] > 0.5))[0]
    if not len(lifting):
        return
    i0 = lifting[0]
    rows = np.nonzero(force_rows & (np.arange(len(r.phase)) >= i0))[0]
    Fp = vec(c, "F_p")[i0]
    n = -Fp / np.linalg.norm(Fp)
    d = vec(c, "tcp_")[rows] - vec(c, "tcp_")[i0]
    contact = c["F_contact_n"][rows] >= 0.1
    along = d @ n
    tangential = np.linalg.norm(d - np.outer(along, n), axis=1)
    out["lift_off_slip_max_m"] = float(tangential[contact].max()) if contact.any() else 0.0
    out["lift_off_clearance_m"] = float(along[-1])
    if contact[-1]:
        return  # never released: null (and a failure)
    last = np.nonzero(contact)[0]
    out["lift_off_release_time_s"] = (
        float((r.k[rows[last[-1]]] + 1 - r.k[i0]) * r.ts) if len(last) else 0.0)


def recompute(run_dir):
    cols, scen, _ = load(run_dir)
    r = Run(cols, scen)
    out = {}
    run_level(r, out)
    positioning(r, out)
    force_phases(r, scen, out)
    motion(r, out)
    screw(r, out)
    lift_off(r, out)
    return out


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, list) or isinstance(b, list):
        return isinstance(a, list) and isinstance(b, list) and len(a) == len(b) and all(
            close(x, y) for x, y in zip(a, b))
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-12


def check(run_dir):
    cols, _, reported = load(run_dir)
    mine = recompute(run_dir)
    bad, n = [], 0
    for name, value in reported.items():
        if name.startswith("motor_") or name in ("moves", "force_phases"):
            continue
        n += 1
        if name not in mine:
            bad.append(f"{name}: not recomputed")
        elif not close(mine[name], value):
            bad.append(f"{name}: metrics.json {value}, recomputed {mine[name]}")
    for name, col in (("motor_current_peak_A", "i"), ("motor_voltage_peak_V", "u")):
        peaks = reported.get(name)
        if peaks is None:
            continue
        for j, peak in enumerate(peaks):
            logged = float(np.nanmax(np.abs(cols[f"{col}{j + 1}"])))
            if peak < logged * (1 - 1e-12):
                bad.append(f"{name}[{j}]: {peak} below the logged {logged}")
    for b in bad:
        print(f"{run_dir}: MISMATCH {b}")
    print(f"{run_dir}: {n - len(bad)} of {n} metrics recomputed equal")
    return not bad


def main(argv):
    if argv and argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    ok = True
    if argv and argv[0] == "--ftlab":
        ftlab, scenarios = argv[1], argv[2:]
        with tempfile.TemporaryDirectory() as tmp:
            for s in scenarios:
                out = os.path.join(tmp, os.path.splitext(os.path.basename(s))[0])
                subprocess.run([ftlab, "run", s, "--out", out], check=True, stdout=subprocess.DEVNULL)
                ok = check(out) and ok
    else:
        for d in argv:
            ok = check(d) and ok
    print(f"{'all' if ok else 'NOT all'} metrics recomputed from the time series")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
