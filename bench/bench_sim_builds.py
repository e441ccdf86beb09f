"""Two builds of windres side by side: the simulation speed of bench_sim.py's scenes (n = 100, wind
on, grid neighbours) with each build, the builds taking turns in fresh processes so that the
machine's slow and fast spells hit both alike. Prints each build's best and median rate and the
ratio of the medians.

    .venv/bin/python bench/bench_sim_builds.py OLD_DIR NEW_DIR [--threads 1 2] [--rounds 6]

OLD_DIR and NEW_DIR are directories that hold a `windres` package each (e.g. a copy of python/windres
with the extension module of that build: scripts/dev-build copies it there).
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def worker(scene: str, threads: int, repeats: int) -> None:
    """Runs in the child process: prints one rate per repeat."""
    sys.path.insert(0, HERE)
    import bench_sim

    refs = bench_sim.references(100, 10.0, scene=scene)
    for _ in range(repeats):
        res = bench_sim.run_once(refs, 10.0, "grid", threads)
        print(f"{10.0 / res.wall_seconds:.3f}")


def rates(package_dir: str, scene: str, threads: int, repeats: int) -> list[float]:
    env = dict(os.environ, PYTHONPATH=os.path.abspath(package_dir))
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker", scene, str(threads), str(repeats)],
                         env=env, capture_output=True, text=True, check=True).stdout
    return [float(x) for x in out.split()]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=6, help="turns per build (4 runs each)")
    args = ap.parse_args()
    for d in (args.old, args.new):
        if not os.path.isdir(os.path.join(d, "windres")):
            sys.exit(f"error: {d} holds no windres package")
    print(f"n = 100, 10 s move, wind on, grid; {args.rounds} turns of 4 runs per build; simulated s per wall s")
    print(f"{'scene':>8} {'threads':>7} {'old best':>9} {'old median':>11} " f"{'new best':>9} {'new median':>11} {'new/old':>8}")
    for scene in ("lattice", "show"):
        for threads in args.threads:
            got = {"old": [], "new": []}
            for _ in range(args.rounds):
                for name in ("old", "new"):
                    got[name] += rates(getattr(args, name), scene, threads, 4)
            o, n = got["old"], got["new"]
            print(f"{scene:>8} {threads:>7} {max(o):9.0f} {statistics.median(o):11.0f} {max(n):9.0f} "
                  f"{statistics.median(n):11.0f} {statistics.median(n) / statistics.median(o):7.2f}x")


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--worker":
        worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    else:
        main()
