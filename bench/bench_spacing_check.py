"""The formations' spacing check (windres.Problem refuses overlapping safety cylinders): the k-d tree
of windres.problem.closest_overlap next to a scan of every pair, on bench_scale.py's show.

    .venv/bin/python bench/bench_spacing_check.py [--n 16000]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
import bench_scale  # noqa: E402

from windres.problem import closest_overlap  # noqa: E402


def first_overlap_by_scan(points, across, up):
    """The check as it was: every drone against every later one."""
    for i in range(len(points) - 1):
        d = points[i + 1 :] - points[i]
        close = (np.hypot(d[:, 0], d[:, 1]) < across) & (np.abs(d[:, 2]) < up)
        if np.any(close):
            return i, i + 1 + int(np.argmax(close))
    return -1, -1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=16000)
    n = ap.parse_args().n
    starts, goals = bench_scale.show(n)
    seconds = {}
    for name, check in (("k-d tree", closest_overlap), ("scan", first_overlap_by_scan)):
        t0 = time.perf_counter()
        found = [check(points, 0.2, 0.12) for points in (starts, goals)]
        seconds[name] = time.perf_counter() - t0
        print(f"{name:9s} n = {n}: {seconds[name]:.3f} s for starts and goals, first overlaps {found}")
    print(f"k-d tree / scan: {seconds['scan'] / seconds['k-d tree']:.0f}x faster")


if __name__ == "__main__":
    main()
