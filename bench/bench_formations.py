"""Show formations at 1,000, 5,000 and 16,000 drones, 1 m apart: the time to generate each shape
(including its k-d tree spacing check), against a brute-force check of all pairs (scipy pdist) of
the same points as the baseline (skipped at 16,000: 128 million distances, 1 GB); and the sphere's
radius with the pole offsets windres uses against the standard half-step Fibonacci lattice.

    .venv/bin/python bench/bench_formations.py [--rounds 3]

Writes bench/results/formations.txt.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "python"))

from windres import formations  # noqa: E402

SIZES = (1000, 5000, 16000)
BRUTE_FORCE_LIMIT = 5000


def disc_png(folder: Path) -> Path:
    import matplotlib.image as mpimg

    y, x = np.mgrid[0:400, 0:400]
    path = folder / "disc.png"
    mpimg.imsave(path, np.where((x - 199.5) ** 2 + (y - 199.5) ** 2 <= 190**2, 0.0, 1.0), cmap="gray")
    return path


def shapes(n: int, png: Path) -> dict:
    return {
        "ground grid": lambda: formations.ground_grid(n, spacing=1.0),
        "sphere (n)": lambda: formations.sphere(n, spacing=1.0),
        "sphere (radius)": lambda: formations.sphere(spacing=1.0, radius=math.sqrt(n / 10.9)),
        "ring": lambda: formations.ring(n, spacing=1.0),
        "cylinder": lambda: formations.cylinder(n, spacing=1.0),
        "text": lambda: formations.text("WINDRES 2025", spacing=1.0, n=n),
        "image": lambda: formations.image(png, spacing=1.0, n=n),
    }


def timed(fn, rounds: int):
    times, result = [], None
    for _ in range(rounds):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def brute_force_check(points: np.ndarray) -> float:
    from scipy.spatial.distance import pdist

    return float(pdist(points).min())


def half_step_radius(n: int) -> float:
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(np.clip(1.0 - z * z, 0.0, None))
    phi = i * (math.pi * (3.0 - math.sqrt(5.0)))
    return 1.0 / formations.closest_distance(np.c_[r * np.cos(phi), r * np.sin(phi), z])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    lines = [
        f"show formations, 1 m spacing, median of {args.rounds} rounds (ms): generate (with its k-d tree check),",
        "the k-d tree check alone, and the baseline check of all pairs (scipy pdist)",
        f"{'shape':<16} {'n':>6} {'drones':>7} {'generate':>9} {'k-d check':>10} {'all pairs':>10} {'closest':>8}",
    ]
    brute_force_check(np.random.default_rng(0).random((10, 3)))  # imports before the first timing
    with tempfile.TemporaryDirectory() as tmp:
        png = disc_png(Path(tmp))
        for n in SIZES:
            for name, fn in shapes(n, png).items():
                seconds, points = timed(fn, args.rounds)
                tree, closest = timed(lambda: formations.closest_distance(points), args.rounds)  # noqa: B023
                brute = (
                    f"{timed(lambda: brute_force_check(points), 1)[0] * 1000:10.1f}"  # noqa: B023
                    if len(points) <= BRUTE_FORCE_LIMIT
                    else f"{'-':>10}"
                )
                lines.append(
                    f"{name:<16} {n:>6} {len(points):>7} {seconds * 1000:9.1f} {tree * 1000:10.1f} {brute} "
                    f"{closest:8.4f}"
                )
    lines.append("")
    lines.append("sphere radius for 1 m spacing (m): windres lattice vs half-step Fibonacci lattice")
    for n in SIZES:
        ours = np.linalg.norm(formations.sphere(n, spacing=1.0), axis=1).max()
        lines.append(f"  n = {n:>6}: {ours:7.2f} vs {half_step_radius(n):7.2f}")
    text = "\n".join(lines)
    print(text)
    out = HERE / "results" / "formations.txt"
    out.write_text(text + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
