#!/usr/bin/env python3
"""Plots of an ftlab run in the style of the seed's Figs. 3-6.

    scripts/plot_run.py RUN_DIR        # a run folder (timeseries.csv, metrics.json)
    scripts/plot_run.py SWEEP_DIR      # a sweep folder (sweep.csv): its error table

Writes PNG files to RUN_DIR/plots/: position.png (TCP X/Y/Z with the plan and an inset of the
approach in mm; RPY angles, unwrapped), joints.png, force.png and torque.png (components with
setpoints, t_L marked) and moduli.png (|F|, |T| and their dynamic errors |dF|, |dT|: the seed's
Fig. 6). Samples where an external load acts are shaded (in force.png and torque.png its
magnitude on a second axis), and the touch is marked. Needs numpy and matplotlib
(Debian: python3-numpy python3-matplotlib; run with /usr/bin/python3 where another python3 comes
first on PATH).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [r for r in reader]
    cols = {}
    for i, name in enumerate(header):
        key = name.split("[")[0]
        vals = []
        for r in rows:
            try:
                vals.append(float(r[i]))
            except ValueError:
                vals.append(math.nan)
        cols[key] = vals
    return cols


def has(cols, key):
    return key in cols and any(not math.isnan(v) for v in cols[key])


def mark_loads(ax, t_loads):
    for t in t_loads:
        ax.axvline(t, color="0.4", linestyle=":", linewidth=1)
        ax.text(t, ax.get_ylim()[1], " t_L", va="top", fontsize=8, color="0.3")


def save(fig, out_dir, name):
    fig.tight_layout()
    path = os.path.join(out_dir, name)
    fig.savefig(path + ".partial.png", dpi=110)
    os.replace(path + ".partial.png", path)
    plt.close(fig)
    return path


def unwrap(angles):
    """Angles (rad) without the jumps of 2*pi at +-180 deg (a roll near 180 deg stays readable)."""
    out, offset, prev = [], 0.0, None
    for a in angles:
        if prev is not None and not math.isnan(a) and not math.isnan(prev):
            if a - prev > math.pi:
                offset -= 2 * math.pi
            elif a - prev < -math.pi:
                offset += 2 * math.pi
        out.append(a + offset)
        prev = a
    return out


def touch_time(cols):
    """The time of the first sample in contact (None without a touch)."""
    for ti, c in zip(cols["t"], cols.get("in_contact", [])):
        if c == 1:
            return ti
    return None


def mark_events(ax, cols, t_touch, magnitude=True):
    """Shades the samples where an external load acts (with `magnitude`, plots it on a second
    axis) and marks the touch."""
    t = cols["t"]
    if has(cols, "load_F_Wx"):
        f = [math.sqrt(sum(cols["load_F_W" + a][i] ** 2 for a in "xyz")) for i in range(len(t))]
        tq = [math.sqrt(sum(cols["load_T_W" + a][i] ** 2 for a in "xyz")) for i in range(len(t))]
        if max(f + tq, default=0) > 0:
            active = [fi > 0 or ti > 0 for fi, ti in zip(f, tq)]
            ax.fill_between(t, 0, 1, where=active, transform=ax.get_xaxis_transform(),
                            color="0.85", alpha=0.5, linewidth=0, label="load active")
            if not magnitude:
                f, tq = [0.0], [0.0]
            a2 = ax.twinx() if magnitude else None
            if max(f) > 0:
                a2.plot(t, f, color="0.4", linewidth=0.8, linestyle=":", label="|F_L| [N]")
            if max(tq) > 0:
                a2.plot(t, tq, color="0.6", linewidth=0.8, linestyle="-.", label="|T_L| [N*m]")
            if a2 is not None:
                a2.set_ylabel("load", fontsize=8)
                a2.legend(loc="lower right", fontsize=7)
    if t_touch is not None:
        ax.axvline(t_touch, color="k", linestyle=":", linewidth=1)
        ax.annotate("touch", (t_touch, 1.0), xycoords=("data", "axes fraction"), fontsize=7,
                    ha="left", va="top")


def plot_run(run_dir, out=None):
    cols = read_csv(os.path.join(run_dir, "timeseries.csv"))
    metrics = {}
    mpath = os.path.join(run_dir, "metrics.json")
    if os.path.exists(mpath):
        with open(mpath) as f:
            metrics = json.load(f).get("metrics", {})
    t_loads = [p["t_load_s"] for p in metrics.get("force_phases", []) if p.get("t_load_s") is not None]
    out = out or os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    t = cols["t"]
    written = []

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for axis, color in zip("xyz", ("C0", "C1", "C2")):
        a1.plot(t, cols["tcp_" + axis], color=color, label=axis.upper())
        if has(cols, "tcp_ref_" + axis):
            a1.plot(t, cols["tcp_ref_" + axis], color=color, linestyle="--", linewidth=1)
    a1.set_ylabel("TCP position [m]")
    a1.legend(loc="best", fontsize=8)
    a1.set_title("Tool position (dashed: planned) and orientation")
    t_touch = touch_time(cols)
    mark_events(a1, cols, t_touch, magnitude=False)
    if t_touch is not None:
        # The approach is millimetres on a metre scale: an inset in mm from the start.
        k = next(i for i, ti in enumerate(t) if ti >= t_touch)
        end = min(len(t), k + max(5, k // 4))
        ins = a1.inset_axes([0.07, 0.6, 0.38, 0.3])
        for axis, color in zip("xyz", ("C0", "C1", "C2")):
            x0 = cols["tcp_" + axis][0]
            ins.plot(t[:end], [1e3 * (v - x0) for v in cols["tcp_" + axis][:end]], color=color)
        ins.axvline(t_touch, color="k", linestyle=":", linewidth=1)
        ins.set_title("approach [mm from start]", fontsize=7)
        ins.tick_params(labelsize=6)
    for name in ("roll", "pitch", "yaw"):
        a2.plot(t, [math.degrees(v) for v in unwrap(cols["tcp_" + name])], label=name)
    a2.set_ylabel("RPY [deg] (unwrapped)")
    a2.set_xlabel("t [s]")
    a2.legend(loc="best", fontsize=8)
    written.append(save(fig, out, "position.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(1, 7):
        ax.plot(t, [math.degrees(v) for v in cols["q%d" % i]], label="q%d" % i)
        if has(cols, "q_ref%d" % i):
            ax.plot(t, [math.degrees(v) for v in cols["q_ref%d" % i]], linestyle="--", linewidth=0.8, color="0.5")
    ax.set_ylabel("joint position [deg]")
    ax.set_xlabel("t [s]")
    ax.set_title("Joint positions (dashed: program q_p)")
    ax.legend(loc="best", fontsize=8, ncol=3)
    written.append(save(fig, out, "joints.png"))

    if has(cols, "F_rx"):
        for kind, unit, name in (("F", "N", "force"), ("T", "N*m", "torque")):
            fig, ax = plt.subplots(figsize=(8, 4))
            for axis, color in zip("xyz", ("C0", "C1", "C2")):
                ax.plot(t, cols[kind + "_r" + axis], color=color, label=kind + "_r" + axis)
                ax.plot(t, cols[kind + "_p" + axis], color=color, linestyle="--", linewidth=1,
                        label=kind + "_p" + axis)
            ax.set_ylabel("%s [%s]" % (name, unit))
            ax.set_xlabel("t [s]")
            ax.set_title("%s components (dashed: setpoints)" % name.capitalize())
            ax.legend(loc="best", fontsize=8, ncol=2)
            mark_loads(ax, t_loads)
            mark_events(ax, cols, t_touch)
            written.append(save(fig, out, name + ".png"))
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
        a1.plot(t, cols["F_mod"], label="|F|")
        a1.plot(t, cols["dF_mod"], label="|dF|")
        a1.set_ylabel("[N]")
        a1.legend(loc="best", fontsize=8)
        a1.set_title("Moduli of the force and torque vectors and their dynamic errors")
        mark_loads(a1, t_loads)
        a2.plot(t, cols["T_mod"], label="|T|")
        a2.plot(t, cols["dT_mod"], label="|dT|")
        a2.set_ylabel("[N*m]")
        a2.set_xlabel("t [s]")
        a2.legend(loc="best", fontsize=8)
        mark_loads(a2, t_loads)
        written.append(save(fig, out, "moduli.png"))
    return written


def plot_sweep(sweep_dir, out=None):
    with open(os.path.join(sweep_dir, "sweep.csv"), newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        fields = reader.fieldnames
    axis_cols = fields[: fields.index("exit_code")]
    labels = [", ".join(r[c] for c in axis_cols) for r in rows]
    wanted = [c for c in fields if c.endswith(("overshoot_pct", "steady_state_error_pct",
                                              "settling_time_s", "disturbance_peak_N",
                                              "disturbance_peak_Nm"))]
    wanted = [c for c in wanted if any(r[c] for r in rows)]
    out = out or os.path.join(sweep_dir, "plots")
    os.makedirs(out, exist_ok=True)
    n = max(1, len(wanted))
    fig, axes = plt.subplots(n, 1, figsize=(8, 1.8 * n + 1), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], wanted):
        vals = [float(r[c]) if r[c] else math.nan for r in rows]
        ax.plot(range(len(rows)), vals, marker="o")
        ax.set_ylabel(c, fontsize=7)
    axes[-1, 0].set_xticks(range(len(rows)))
    axes[-1, 0].set_xticklabels(labels, rotation=30, fontsize=7)
    axes[0, 0].set_title("Dynamic-error metrics per variant (" + ", ".join(axis_cols) + ")")
    return [save(fig, out, "sweep.png")]


def replace_plots(d, plot):
    """Plots into a published run folder as ftlab render does (docs/guide/outputs.md): under the
    folder's lock, into a temporary folder beside plots/, swapped in whole, and the manifest's
    entries for plots/ recomputed."""
    import ctypes
    import fcntl
    import hashlib
    import shutil
    import time

    d = os.path.normpath(d)
    lock_path = os.path.join(os.path.dirname(d) or ".", "." + os.path.basename(d) + ".lock")
    lock = os.open(lock_path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = os.pread(lock, 512, 0).decode(errors="replace").strip()
        raise OSError("output folder '%s' is in use by another ftlab (%s)" % (d, holder))
    fresh = os.path.join(d, ".plots.%d.partial" % os.getpid())
    final = os.path.join(d, "plots")
    try:
        written = [p.replace(fresh, final) for p in plot(d, fresh)]
        libc = ctypes.CDLL(None, use_errno=True)
        at_fdcwd, rename_exchange = -100, 2
        if os.path.isdir(final) and libc.renameat2(at_fdcwd, fresh.encode(), at_fdcwd,
                                                   final.encode(), rename_exchange) == 0:
            shutil.rmtree(fresh)  # now the old plots
        else:
            shutil.rmtree(final, ignore_errors=True)
            os.rename(fresh, final)
    finally:
        shutil.rmtree(fresh, ignore_errors=True)
    with open(os.path.join(d, "manifest.json")) as f:
        manifest = json.load(f)
    files = [e for e in manifest["files"] if not e["path"].startswith("plots/")]
    for name in sorted(os.listdir(final)):
        with open(os.path.join(final, name), "rb") as f:
            data = f.read()
        files.append({"path": "plots/" + name, "sha256": hashlib.sha256(data).hexdigest(),
                      "size": len(data)})
    manifest["files"] = sorted(files, key=lambda e: e["path"])
    manifest["updated"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    tmp = os.path.join(d, "manifest.json.%d.partial" % os.getpid())
    with open(tmp, "w") as f:
        f.write(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    os.rename(tmp, os.path.join(d, "manifest.json"))
    os.close(lock)
    return written


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    d = sys.argv[1]
    if d in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    try:
        plot = plot_sweep if os.path.exists(os.path.join(d, "sweep.csv")) else plot_run
        if os.path.exists(os.path.join(d, "manifest.json")):
            written = replace_plots(d, plot)  # a published folder: under its lock
        else:
            written = plot(d)  # a staging folder (ftlab run --plots) or an older folder
    except (OSError, KeyError, ValueError) as e:
        print("plot_run.py: %s: %s" % (d, e), file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
