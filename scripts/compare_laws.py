#!/usr/bin/env python3
"""Side by side: the laws of a sweep over a `law` axis, cell by cell.

    scripts/compare_laws.py SWEEP_CSV [--law-key KEY] [--metric NAME] [--beside NAME] [--ratio R]

SWEEP_CSV is a `ftlab sweep` table with one axis that selects the control law (by default the
column whose name ends in `.law` or `.law.name`). For every combination of the other axes it
prints the metric under each law, the ratio of every other law's value to the first law's, and
whether the first law is at least R times lower (default 2). The metric judged is by default
contact_motion_force_error_rms_pct: the ground truth's (what the workpiece takes), never the
signal a law regulates alone; beside it, not judged, each law's value of the feedback's twin
(the metric without `contact_`, or --beside NAME; --beside none leaves it out).
A variant that failed (exit code 2 or 3: bad input, diverged) or has no value shows why; a run
that only missed an `expect:` bound (exit code 1) still has its metrics and is compared.
A cell where a law lost the contact (`motion_contact_lost_s` > 0: the contact chattered, and
its force error measures the bouncing, not a regulator) is marked "lost" and not judged.
The last line counts the cells where the claim holds, fails, or cannot be judged. Standard
library only (Debian's /usr/bin/python3 or any other).
"""
import argparse
import csv
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep_csv")
    ap.add_argument("--law-key", help="the sweep column that selects the law")
    ap.add_argument("--metric", default="contact_motion_force_error_rms_pct")
    ap.add_argument("--beside", help="a metric shown beside, not judged (default: the feedback "
                                     "twin of a contact_ metric; 'none': no column)")
    ap.add_argument("--ratio", type=float, default=2.0,
                    help="the claim: the first law's value is at least this many times lower")
    a = ap.parse_args()
    with open(a.sweep_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{a.sweep_csv}: no variants")
    header = list(rows[0].keys())
    axes = header[:header.index("exit_code")]
    law_key = a.law_key or next((k for k in axes if k.endswith(".law") or k.endswith(".law.name")),
                                None)
    if law_key not in axes:
        sys.exit(f"{a.sweep_csv}: no law axis (columns {', '.join(axes)}); name it with --law-key")
    if a.metric not in header:
        sys.exit(f"{a.sweep_csv}: no metric column '{a.metric}'")
    beside = a.beside
    if beside is None and a.metric.startswith("contact_") and a.metric[8:] in header:
        beside = a.metric[8:]
    if beside == "none":
        beside = None
    if beside is not None and beside not in header:
        sys.exit(f"{a.sweep_csv}: no metric column '{beside}' (--beside)")
    others = [k for k in axes if k != law_key]
    laws = []
    for r in rows:
        if r[law_key] not in laws:
            laws.append(r[law_key])
    if len(laws) < 2:
        sys.exit(f"{a.sweep_csv}: the law axis '{law_key}' has one value only")
    cells = {}
    for r in rows:
        cells.setdefault(tuple(r[k] for k in others), {})[r[law_key]] = r

    def value(r, metric):
        if r is None:
            return None, "missing"
        if r["exit_code"] in ("2", "3"):
            return None, (r.get("message") or "exit " + r["exit_code"])[:60]
        v = r.get(metric, "")
        return (float(v), "") if v not in ("", None) else (None, "null")

    short = [k.split(".")[-1] for k in others]
    print(f"# {a.metric}: {laws[0]} against " + ", ".join(laws[1:]) +
          (f" (beside, not judged: {beside})" if beside else ""))
    extra = [f"{l} ({beside})" for l in laws] if beside else []
    print(" | ".join(short + laws + [f"{l} / {laws[0]}" for l in laws[1:]] + extra +
                     [f">= {a.ratio:g}x"]))
    holds = fails = unjudged = 0
    for key, by_law in cells.items():
        vals = [value(by_law.get(l), a.metric) for l in laws]
        out = list(key) + [f"{v:.4g}" if v is not None else why for v, why in vals]
        ratios = []
        for v, _ in vals[1:]:
            base = vals[0][0]
            ratios.append(v / base if v is not None and base not in (None, 0.0) else None)
        out += [f"{x:.3g}" if x is not None else "-" for x in ratios]
        if beside:
            for l in laws:
                v, why = value(by_law.get(l), beside)
                out.append(f"{v:.4g}" if v is not None else why)
        lost = [l for l in laws if by_law.get(l) and
                float(by_law[l].get("motion_contact_lost_s") or 0) > 0]
        if lost:
            verdict, unjudged = "lost: " + ", ".join(lost), unjudged + 1
        elif any(x is None for x in ratios):
            verdict, unjudged = "n/a", unjudged + 1
        elif min(ratios) >= a.ratio:
            verdict, holds = "yes", holds + 1
        else:
            verdict, fails = "no", fails + 1
        print(" | ".join(out + [verdict]))
    print(f"# the first law at least {a.ratio:g}x lower: {holds} cells hold, {fails} fail, "
          f"{unjudged} cannot be judged (contact lost, a failed variant or no value)")


if __name__ == "__main__":
    main()
