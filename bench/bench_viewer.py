"""The viewer at 1,000 drones: page size and how long headless Chromium takes to open it, against a
10-drone page (same embedded plotly.js) as the baseline, plus the time to build each page.

    .venv/bin/python bench/bench_viewer.py [--drones 1000] [--rounds 3] [--check]

The synthetic show: drones on a cubic lattice (1 m apart) fly straight to a shuffled lattice, with
random start delays, as the planner's trapezoid pieces. --check also runs the validation that marks
wind entries (slow at 1,000 drones). Writes bench/results/viewer.txt.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "python"))

from windres import _core  # noqa: E402
from windres.profiles import build_profile, profile_dict  # noqa: E402
from windres.timed_plan import Piece, TimedPlan  # noqa: E402
from windres.viewer.page import write_html  # noqa: E402
from windres.viewer.scene import scene_from_plan  # noqa: E402


def lattice_show(n: int, seed: int = 0) -> TimedPlan:
    side = int(np.ceil(n ** (1 / 3)))
    grid = np.array([(x, y, 1.0 + z) for z in range(side) for y in range(side) for x in range(side)], float)[:n]
    rng = np.random.default_rng(seed)
    goals = grid[rng.permutation(n)]
    data = profile_dict("crazyflie21")
    limits = build_profile(data, "crazyflie21").limits
    pieces = []
    for s, g in zip(grid, goals):
        motion = _core.StraightLineMotion(s, g, limits)
        pieces.append([Piece(float(d), np.array(c, float)) for d, c in motion.to_polynomial().pieces])
    return TimedPlan(grid, goals, rng.uniform(0, 5, n), pieces, profile=data)


def open_seconds(chromium: str, page: Path, shot: Path) -> float:
    start = time.perf_counter()
    subprocess.run(
        [
            chromium,
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--hide-scrollbars",
            "--window-size=1200,800",
            "--virtual-time-budget=60000",
            f"--screenshot={shot}",
            f"file://{page}#frame=40",
        ],
        check=True,
        capture_output=True,
        timeout=600,
    )
    return time.perf_counter() - start


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drones", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    chromium = next((c for c in ("chromium", "chromium-browser", "google-chrome") if shutil.which(c)), None)
    lines = [
        f"bench_viewer.py: {args.drones} drones vs 10 (baseline), {args.rounds} rounds, cpu count {os.cpu_count()}"
    ]
    with tempfile.TemporaryDirectory() as tmp:
        pages = {}
        for n in (10, args.drones):
            plan = lattice_show(n)
            start = time.perf_counter()
            scene = scene_from_plan(plan, check=args.check, title=f"{n} drones")
            size = write_html(scene, Path(tmp) / f"v{n}.html")
            built = time.perf_counter() - start
            pages[n] = Path(tmp) / f"v{n}.html"
            lines.append(
                f"  {n:5d} drones: {len(scene.times)} frames, page {size / 1e6:.2f} MB, built in {built:.2f} s"
            )
        if chromium:
            times = {n: [] for n in pages}
            for _ in range(args.rounds):
                for n, page in pages.items():  # alternate, so slow spells of the machine hit both
                    times[n].append(open_seconds(chromium, page, Path(tmp) / f"shot{n}.png"))
            for n in pages:
                lines.append(
                    f"  {n:5d} drones: headless Chromium open + render + screenshot, median "
                    f"{statistics.median(times[n]):.2f} s (runs {', '.join(f'{t:.2f}' for t in times[n])})"
                )
            extra = statistics.median(times[args.drones]) - statistics.median(times[10])
            lines.append(f"  load time of the {args.drones}-drone page beyond the baseline: {extra:.2f} s")
        else:
            lines.append("  Chromium not found: load times not measured")
    print("\n".join(lines))
    (HERE / "results" / "viewer.txt").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
