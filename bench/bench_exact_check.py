"""The exact check (windres.validate at sample_dt, _core.validate_continuous) on one thread and on
the hardware threads, side by side, on the plans of bench_complete_planner.py's dense 100-drone
transitions (smooth trajectories in auto mode, the check the planner runs on every smooth plan).

    .venv/bin/python bench/bench_exact_check.py [--scenes 0 1 2] [--sample-dt 0.01] [--repeats 3]
"""

from __future__ import annotations

import argparse
import functools
import os
import time

import numpy as np
from bench_complete_planner import dense_scene

import windres
from windres import _core
from windres.validation import trajectories_of


def dense_plan(seed: int):
    return windres.plan(windres.Problem(*dense_scene(seed)))


def best_seconds(check, repeats: int) -> tuple[float, object]:
    best, report = np.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        report = check()
        best = min(best, time.perf_counter() - t0)
    return best, report


def _clashes(report) -> list:
    return [(v.drone_a, v.drone_b, v.time, v.wind) for v in report.violations + report.wind_entries]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--sample-dt", type=float, default=0.01)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    profile = windres.load_profile("crazyflie21")
    print(f"exact check at {args.sample_dt} s, full compatibility, best of {args.repeats}; {os.cpu_count()} CPUs")
    print(f"{'scene':>5} {'makespan s':>10} {'1 thread s':>10} {'all s':>8} {'ratio':>6} {'same':>5}")
    for seed in args.scenes:
        plan = dense_plan(seed)
        flights, starts = trajectories_of(plan), list(map(float, plan.start_times))
        reports = {}
        seconds = {}
        for name, threads in (("one", 1), ("all", 0)):
            check = functools.partial(
                _core.validate_continuous, profile, flights, starts, args.sample_dt, _core.Compatibility.FULL, True
            )
            seconds[name], reports[name] = best_seconds(functools.partial(check, threads), args.repeats)
        same = _clashes(reports["one"]) == _clashes(reports["all"])
        print(
            f"{seed:>5} {plan.makespan:>10.2f} {seconds['one']:>10.3f} {seconds['all']:>8.3f} "
            f"{seconds['one'] / seconds['all']:>5.2f}x {'yes' if same else 'NO':>5}"
        )


if __name__ == "__main__":
    main()
