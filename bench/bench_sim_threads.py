"""Where two threads start to pay: the simulation speed of bench_sim.py's scenes (wind on, grid
neighbours) with one thread and with two, for swarms from 8 to 100 drones, the two settings
taking turns in one process so that the machine's slow and fast spells hit both alike. Prints the
medians of the turns, their ratio, and the load average before and after (two threads measure
only on a machine whose other core is idle: with --quiet-below only runs during which some task
waited for a CPU less than that share of the time count, machine_quiet.py). The automatic setting
(sim::threads_for, kShareStepsFrom) should choose two threads from the smallest n whose ratio
stays above 1. With --realtime (root) each timed simulation runs at real-time priority, ahead of
the other processes (machine_quiet.realtime), for a machine that is never quiet.

    PYTHONPATH=python .venv/bin/python bench/bench_sim_threads.py [--n 8 16 24 32 48 64 100] [--turns 8]
                                                                  [--quiet-below 0.02] [--realtime]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bench_sim  # noqa: E402
import machine_quiet  # noqa: E402

from windres import _core  # noqa: E402


def rates(refs, seconds: float, threads: int, runs: int, limit: float, realtime: bool) -> tuple[list[float], int]:
    """Simulated s per wall s of the simulation loop of the quiet ones among `runs` runs in a row,
    and how many were not quiet."""
    kept, thrown = [], 0
    for _ in range(runs):
        with machine_quiet.realtime(realtime):
            res, waited = machine_quiet.cpu_wait_share(lambda: bench_sim.run_once(refs, seconds, "grid", threads))
        if limit >= 1.0 or waited <= limit:
            kept.append(seconds / res.wall_seconds)
        else:
            thrown += 1
    return kept, thrown


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[8, 16, 24, 32, 48, 64, 100], help="drone counts")
    ap.add_argument("--turns", type=int, default=8, help="turns per setting (runs of about 20 ms each)")
    machine_quiet.add_options(ap)
    args = ap.parse_args()
    share_from = next((n for n in range(1, 100000) if _core.sim_threads_for(0, n) > 1), None)
    print(
        f"load average before: {machine_quiet.load_average()}; automatic setting: 2 threads from {share_from} drones on"
    )
    print("10 s move, wind on, grid; simulated s per wall s, medians of the turns")
    print(f"{'scene':>8} {'n':>5} {'1 thread':>9} {'2 threads':>10} {'2/1':>6} {'kept':>5} {'thrown':>6}")
    for scene in ("lattice", "show"):
        for n in args.n:
            seconds = 10.0
            refs = bench_sim.references(n, seconds, scene=scene)
            rates(refs, seconds, 2, 1, 1.0, False)  # warm up
            runs = max(1, round(2000 / n / 10))  # about 20 ms of simulation per turn at the one-thread speed
            got, thrown = {1: [], 2: []}, 0
            for _ in range(args.turns * 20):  # turns with noisy runs are taken again
                for threads in (1, 2):
                    kept, t = rates(refs, seconds, threads, runs, args.quiet_below, args.realtime)
                    got[threads] += kept
                    thrown += t
                if min(len(got[1]), len(got[2])) >= args.turns * runs:
                    break
            if not got[1] or not got[2]:
                print(f"{scene:>8} {n:>5}  no quiet runs ({thrown} thrown)", flush=True)
                continue
            one, two = statistics.median(got[1]), statistics.median(got[2])
            kept = min(len(got[1]), len(got[2]))
            print(f"{scene:>8} {n:>5} {one:>9.0f} {two:>10.0f} {two / one:>5.2f}x {kept:>5} {thrown:>6}", flush=True)
    print(f"load average after: {machine_quiet.load_average()}")


if __name__ == "__main__":
    main()
