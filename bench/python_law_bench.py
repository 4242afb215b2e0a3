#!/usr/bin/python3
"""The Python binding's own cost per control-law call, measured in one run beside C++.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_law_bench.py [--repeat N] [--duration S]

Runs scenarios/hold.yaml (controller at every 0.5 ms physics step, so one law call per step)
under three laws, alternating, N times each, and takes each one's fastest stepping loop:
  - builtin:  ftlab's joint_pd law (C++);
  - cpp:      a C++ law library that returns a constant TCP wrench (build/laws/
              libftlab_bench_const.so, bench/const_law.cc);
  - python:   the same constant law in Python (update returns a prebuilt ftlab.wrench).
It prints (python - cpp) / calls, the binding's cost per call (goal: <= 5 us), and the ratio
of the loops. Then a sweep of 4 variants under the Python law with 1 job, 2 threads and 2 processes: on
threads the GIL is released around the physics, but each law call takes it, so the threads
queue for it; ftlab.sweep therefore forks processes when a Python law is registered (the
speed-ups printed; the tables are identical).
"""
import argparse
import os
import sys
import time

import ftlab

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
HOLD = os.path.join(SRC, "scenarios", "hold.yaml")


class ConstantLaw:
    def __init__(self, params, dt):
        self.out = ftlab.wrench([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])

    def update(self, inp):
        return self.out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--duration", type=float, default=4.0)
    a = ap.parse_args(argv)
    ftlab.register_law("py_constant", ConstantLaw, tasks=["joint_pd"], params=[])
    base = {"duration": a.duration, "physics.timestep": 0.0005,
            "physics.controller_period": 0.0005, "loads": []}
    laws = {
        "builtin": {},
        "cpp": {"phases.0.law": {"name": "constant", "library": "ftlab_bench_const"}},
        "python": {"phases.0.law": {"name": "py_constant"}},
    }
    best = {k: float("inf") for k in laws}
    calls = None
    for _ in range(a.repeat):
        for name, extra in laws.items():
            r = ftlab.run(HOLD, set={**base, **extra})
            if r.status not in ("ok", "expect_failed"):
                print(f"{name}: {r.status}: {r.diagnostic}", file=sys.stderr)
                return 1
            best[name] = min(best[name], r.loop_time_s)
            calls = len(r.timeseries["t"])
    per_call_us = (best["python"] - best["cpp"]) / calls * 1e6
    print(f"law calls per run: {calls} (one per physics step)")
    for name in laws:
        print(f"  {name:8s} loop {best[name] * 1e3:8.2f} ms  {best[name] / calls * 1e6:6.2f} us/step")
    print(f"python law over C++ law: {per_call_us:.2f} us per call (goal <= 5 us); "
          f"loop ratio python/cpp {best['python'] / best['cpp']:.3f}, "
          f"cpp/builtin {best['cpp'] / best['builtin']:.3f}")

    vary = {"phases.0.kp": [[3000, 3000, 3000, 300, 300, 300], [2000, 2000, 2000, 200, 200, 200],
                            [1500, 1500, 1500, 150, 150, 150], [1000, 1000, 1000, 100, 100, 100]]}
    sets = {**base, **laws["python"], "duration": a.duration * 4}
    wall = {}
    for label, jobs, processes in (("1 job", 1, False), ("2 threads", 2, False),
                                   ("2 processes", 2, True)):
        t0 = time.perf_counter()
        out = ftlab.sweep(HOLD, vary, set=sets, jobs=jobs, processes=processes)
        wall[label] = time.perf_counter() - t0
        bad = [r for r in out["rows"] if r["exit_code"] not in (0, 1)]
        if bad:
            print("sweep failed:", bad[0]["message"], file=sys.stderr)
            return 1
        wall[label, "csv"] = out["csv"]
    same = wall["1 job", "csv"] == wall["2 threads", "csv"] == wall["2 processes", "csv"]
    print(f"sweep of 4 Python-law runs ({sets['duration']:g} s each) on {os.cpu_count()} cores: "
          + ", ".join(f"{k} {wall[k]:.2f} s" for k in ("1 job", "2 threads", "2 processes"))
          + f"; speed-up threads {wall['1 job'] / wall['2 threads']:.2f}x, processes "
          f"{wall['1 job'] / wall['2 processes']:.2f}x; tables identical: {same}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
