#!/usr/bin/env python3
"""Figures of an ftlab study folder (written by `ftlab study`).

    scripts/plot_study.py STUDY_DIR

Reads STUDY_DIR/study.json (the study's operations, axes and figures) and STUDY_DIR/study.csv
(one row per variant) and writes each figure to the file study.json names (figures/<op>_<k>.png):
one row of panels per metric, one column per value of the figure's `by` axis (e.g. sensor and
computed feedback side by side, on one colour scale per metric). A `polar` figure puts its
`radius` axis (e.g. the vector's inclination from the surface normal, deg) on the radius and its
`angle` axis (the azimuth, deg) on the angle; a `map` figure puts `x` and `y` on a grid; a
`lines` figure draws each metric over `x`, one line per `by` value (a paired axis: over its
first element; a logarithmic x when it spans 20x or more). Variants
that failed to run or where the metric is null are hatched grey; the worst value of each panel is
marked with a red cross. Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib;
run with /usr/bin/python3 where another python3 comes first on PATH).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def same(a, b):
    if a == b:
        return True
    try:
        return float(a) == float(b)
    except ValueError:
        return False


def edges(values, wrap=None):
    """Cell edges around sorted values: midpoints, half a step beyond the ends (not below 0 for
    a radius; a full circle for an angle that wraps)."""
    v = np.array(values, dtype=float)
    if len(v) == 1:
        step = wrap / 1 if wrap else 1.0
        return np.array([v[0] - step / 2, v[0] + step / 2])
    mid = (v[1:] + v[:-1]) / 2
    first = v[0] - (mid[0] - v[0])
    last = v[-1] + (v[-1] - mid[-1])
    if wrap is None:
        first = max(first, 0.0) if v[0] >= 0 else first
    return np.concatenate([[first], mid, [last]])


def metric_value(row, name):
    try:
        x = float(row.get(name, ""))
    except ValueError:
        return math.nan
    return x if math.isfinite(x) else math.nan


def failed(row):
    code = int(row["exit_code"])
    return code >= 2 or (code != 0 and row.get("message", "") != "")


def coord(v):
    """A figure coordinate: the number, or a paired axis's first element ("[0.01, 4]")."""
    v = v.strip()
    if v.startswith("["):
        v = v[1:].split(",")[0].split("]")[0]
    return float(v)


def lines_figure(op, fig, keep, out_path):
    """One panel per metric: the metric over x, one line per value of `by`."""
    axes = {a["key"]: a for a in op["axes"]}
    xs = sorted({coord(v) for v in axes[fig["x"]]["values"]})
    bys = axes[fig["by"]]["values"] if fig["by"] else [None]
    metrics = fig["metrics"]
    f, panels = plt.subplots(len(metrics), 1, figsize=(6.5, 2.6 * len(metrics)), squeeze=False)
    if fig.get("title"):
        f.suptitle(fig["title"], fontsize=11)
    log_x = xs[0] > 0 and xs[-1] / xs[0] >= 20
    for m_i, m in enumerate(metrics):
        ax = panels[m_i][0]
        for b in bys:
            pts = []
            for r in keep:
                if b is not None and not same(r[fig["by"]], b):
                    continue
                y = math.nan if failed(r) else metric_value(r, m)
                pts.append((coord(r[fig["x"]]), y))
            pts.sort()
            label = None if b is None else f"{axes[fig['by']]['label']} = {b}"
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
            for x, y in pts:
                if not math.isfinite(y):
                    ax.axvline(x, color="grey", ls=":", lw=1)  # null or failed: marked, not drawn
        if log_x:
            ax.set_xscale("log")
        ax.set_ylabel(m, fontsize=7)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if bys[0] is not None:
            ax.legend(fontsize=7)
    panels[-1][0].set_xlabel(axes[fig["x"]]["label"] + "  (dotted: null or failed)", fontsize=8)
    f.tight_layout(rect=(0, 0, 1, 0.96))
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    f.savefig(out_path, dpi=90)
    plt.close(f)


def figure(op, fig, rows, out_path):
    axes = {a["key"]: a for a in op["axes"]}
    keep = []
    for r in rows:
        if r["operation"] != op["name"]:
            continue
        if any(not any(same(r[k], v) for v in vs) for k, vs in fig["where"].items()):
            continue
        keep.append(r)
    if fig["kind"] == "lines":
        lines_figure(op, fig, keep, out_path)
        return
    xs = sorted({coord(v) for v in axes[fig["x"]]["values"]})
    ys = sorted({coord(v) for v in axes[fig["y"]]["values"]})
    bys = axes[fig["by"]]["values"] if fig["by"] else [None]
    polar = fig["kind"] == "polar"
    metrics = fig["metrics"]
    fig_w = 3.6 * len(bys) + 1.2
    fig_h = 3.3 * len(metrics)
    f = plt.figure(figsize=(fig_w, fig_h))
    if fig.get("title"):
        f.suptitle(fig["title"], fontsize=11)
    for m_i, m in enumerate(metrics):
        grids = []
        for b in bys:
            g = np.full((len(ys), len(xs)), np.nan)
            bad = np.zeros((len(ys), len(xs)), dtype=bool)
            for r in keep:
                if b is not None and not same(r[fig["by"]], b):
                    continue
                i = ys.index(coord(r[fig["y"]]))
                j = xs.index(coord(r[fig["x"]]))
                if failed(r):
                    bad[i, j] = True
                else:
                    g[i, j] = metric_value(r, m)
            grids.append((g, bad))
        finite = np.concatenate([g[np.isfinite(g)] for g, _ in grids]) if grids else np.array([])
        vmin = float(finite.min()) if finite.size else 0.0
        vmax = float(finite.max()) if finite.size else 1.0
        if vmax <= vmin:
            vmax = vmin + (abs(vmin) * 1e-3 or 1e-12)
        for b_i, (b, (g, bad)) in enumerate(zip(bys, grids)):
            ax = f.add_subplot(len(metrics), len(bys), m_i * len(bys) + b_i + 1,
                               projection="polar" if polar else None)
            if polar:
                th = np.radians(edges(ys, wrap=360.0))
                rr = edges(xs)
                T, R = np.meshgrid(th, rr, indexing="ij")
            else:
                T, R = np.meshgrid(edges(ys), edges(xs), indexing="ij")
            mesh = ax.pcolormesh(R if not polar else T, T if not polar else R,
                                 np.ma.masked_invalid(g), vmin=vmin, vmax=vmax, cmap="viridis",
                                 shading="flat")
            missing = np.ma.masked_where(np.isfinite(g), np.ones_like(g))
            ax.pcolor(R if not polar else T, T if not polar else R, missing, hatch="///",
                      cmap="Greys", vmin=0, vmax=3, shading="flat")
            if np.isfinite(g).any():
                i, j = np.unravel_index(np.nanargmax(g), g.shape)
                xv, yv = xs[j], ys[i]
                if polar:
                    ax.plot([math.radians(yv)], [xv], "x", color="red", ms=9, mew=2)
                else:
                    ax.plot([xv], [yv], "x", color="red", ms=9, mew=2)
            title = m if b is None else f"{m}\n{axes[fig['by']]['label']} = {b}"
            ax.set_title(title, fontsize=8)
            if polar:
                ax.set_theta_zero_location("E")
                ax.tick_params(labelsize=7)
            else:
                ax.set_xlabel(axes[fig["x"]]["label"], fontsize=8)
                ax.set_ylabel(axes[fig["y"]]["label"], fontsize=8)
            cb = f.colorbar(mesh, ax=ax, shrink=0.75, pad=0.12)
            cb.ax.tick_params(labelsize=7)
    if polar:
        f.text(0.01, 0.005, f"radius: {axes[fig['x']]['label']}; angle: {axes[fig['y']]['label']}; "
               "hatched: failed or null; x: worst", fontsize=8)
    f.tight_layout(rect=(0, 0.02, 1, 0.97))
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    f.savefig(out_path, dpi=90)
    plt.close(f)


def main(argv):
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    d = argv[1]
    with open(os.path.join(d, "study.json")) as fh:
        spec = json.load(fh)
    with open(os.path.join(d, "study.csv"), newline="") as fh:
        rows = list(csv.DictReader(fh))
    for op in spec["operations"]:
        for fig in op["figures"]:
            figure(op, fig, rows, os.path.join(d, fig["file"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
