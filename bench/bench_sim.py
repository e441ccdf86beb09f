"""Simulator speed: simulated seconds per wall-clock second with wind on, for n = 10, 100, 300,
1000 drones: the column grid with its reused candidate lists (SimConfig.neighbor_skin, default
0.1 m) with one thread and with the machine's threads, and the all-pairs reference (one thread),
measured in the same run, taking turns; then a check of how much the machine's two cores slow each
other when both are busy (which bounds what threads can gain).

Scenes (constant density), all drones flying a straight line 1.5 m sideways and 0.3 m up at the
same time, a smooth 10 s move (20 s at n = 10; sampled references, 100 Hz), trajectories recorded
every step as in a normal run; the all-pairs reference flies a prefix of it:
- lattice: 0.6 m apart horizontally and 0.4 m vertically (stacked layers: many drones in reach of
  a jet, 1.7 of them inside a jet's slab per drone);
- show: a light-show sheet, one vertical plane, 0.5 m apart (like a picture formation: each drone
  has the five above it in reach, 5.7 jets evaluated per drone, the heavier scene).

    PYTHONPATH=python .venv/bin/python bench/bench_sim.py [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

from windres import _core
from windres.sim import default_config, sim_drone


def sheet(n: int, spacing=0.5) -> np.ndarray:
    side = int(np.ceil(np.sqrt(n)))
    pts = [(spacing * (k % side), 0.0, 1.0 + spacing * (k // side)) for k in range(n)]
    return np.array(pts, dtype=float)


def lattice(n: int, spacing=0.6, layer=0.4) -> np.ndarray:
    layers = max(1, round(n ** (1 / 3)))
    per = int(np.ceil(n / layers))
    side = int(np.ceil(np.sqrt(per)))
    pts = [(spacing * (k % side), spacing * ((k // side) % side), 1.0 + layer * (k // (side * side))) for k in range(n)]
    return np.array(pts[:n], dtype=float)


def references(n: int, seconds: float, dt=0.01, scene: str = "lattice") -> np.ndarray:
    start = lattice(n) if scene == "lattice" else sheet(n)
    goal = start + [1.5, 0.0, 0.3]
    T = int(round(seconds / dt)) + 1
    s = np.clip(np.arange(T) * dt / (0.8 * seconds), 0, 1)
    s = s * s * (3 - 2 * s)  # smooth start and stop
    return start[None] + s[:, None, None] * (goal - start)[None]


def run_once(refs: np.ndarray, seconds: float, mode: str, threads: int):
    cfg = default_config(neighbors=mode, threads=threads)
    cfg.max_time = seconds
    cfg.stop_when_done = False
    return _core.sim_run_references(sim_drone("crazyflie21"), refs, 0.01, [], cfg)


def measure(refs: np.ndarray, configs: dict, repeats: int) -> dict:
    """Best simulated-s per wall-s of the simulation loop (it excludes converting the references
    and the result, which a long in-memory run or the CLI amortises) for each configuration
    (name -> (seconds, neighbours, threads)), the configurations taking turns so that load from
    elsewhere on the machine hits them alike. Returns name -> (rate, last result)."""
    best = {name: (0.0, None) for name in configs}
    for _ in range(repeats):
        for name, (seconds, mode, threads) in configs.items():
            res = run_once(refs, seconds, mode, threads)
            best[name] = (max(best[name][0], seconds / res.wall_seconds), res)
    return best


def _alone(args) -> float:
    """Worker of the machine check: best rate of a one-thread n = 100 run, repeated."""
    seconds, repeats = args
    refs = references(100, seconds, scene="show")
    rates = [seconds / run_once(refs, seconds, "grid", 1).wall_seconds for _ in range(repeats)]
    return float(np.median(rates))


def machine_check(seconds: float, repeats: int) -> None:
    """How much two busy cores slow each other: the same one-thread simulation alone, then in two
    processes at once. On a VM whose two vCPUs share a physical core (or its caches and power
    budget) threads cannot gain more than the side-by-side total."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        pool.map(_alone, [(0.2, 1)] * 2)  # import and warm up both workers
        alone = pool.apply(_alone, ((seconds, repeats),))
        both = pool.map(_alone, [(seconds, repeats)] * 2)
    print(
        f"machine check (show, n = 100, 1 thread, median of {repeats}): alone {alone:.0f}x; two processes at once "
        f"{both[0]:.0f}x and {both[1]:.0f}x, together {sum(both) / alone:.2f} times one alone"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    ap.add_argument("--scene", choices=("lattice", "show", "both"), default="both")
    args = ap.parse_args()
    # (n, simulated seconds = length of the move, all-pairs seconds (a prefix), repeats)
    cases = [(10, 20.0, 20.0, 5), (100, 10.0, 5.0, 6), (300, 10.0, 0.5, 3), (1000, 10.0, 0.2, 2)]
    if args.quick:
        cases = [(10, 5.0, 5.0, 2), (100, 2.0, 1.0, 2), (300, 0.5, 0.2, 1), (1000, 0.3, 0.1, 1)]
    many = _core.sim_threads_for(0, 100000)  # what automatic gives a large swarm: the hardware threads, up to 8
    share_from = next((n for n in range(1, 100000) if _core.sim_threads_for(0, n) > 1), None)
    print("simulated seconds per wall-clock second of the simulation loop, wind on, best of the repeats; grid: column")
    print(
        f"grid neighbours with 1 thread and with {many} (the automatic setting uses {many} from "
        f"{share_from} drones on, 1 below); pairs: the all-pairs reference, 1 thread"
    )
    print("steps/build: steps per rebuild of the grid and candidate lists (grid, 1 thread)")
    print(
        f"{'scene':>8} {'n':>5} {'grid 1':>8} {f'grid {many}':>8} {'pairs 1':>8} {f'{many}/1':>7} {'grid/pairs':>11} "
        f"{'steps/build':>12} {'max |diff| m':>13}"
    )
    scenes = ("lattice", "show") if args.scene == "both" else (args.scene,)
    for scene, (n, sim_s, ref_s, repeats) in [(sc, c) for sc in scenes for c in cases]:
        refs = references(n, sim_s, scene=scene)
        best = measure(
            refs, {"one": (sim_s, "grid", 1), "many": (sim_s, "grid", many), "pairs": (ref_s, "all_pairs", 1)}, repeats
        )
        # every configuration gives the same trajectories (compare the common prefix)
        ref = np.asarray(best["one"][1].positions)
        diff = 0.0
        for name in ("many", "pairs"):
            other = np.asarray(best[name][1].positions)
            k = min(len(ref), len(other))
            diff = max(diff, float(np.abs(ref[:k] - other[:k]).max()))
        g1, gm, p1 = best["one"][0], best["many"][0], best["pairs"][0]
        one = best["one"][1]
        per_build = one.steps / max(1, one.neighbor_builds)
        print(
            f"{scene:>8} {n:>5} {g1:>8.0f} {gm:>8.0f} {p1:>8.0f} {gm / g1:>6.2f}x {g1 / p1:>10.1f}x {per_build:>12.1f} "
            f"{diff:>13.1e}"
        )
    print("target: >= 1000 simulated seconds per wall second at n = 100 (grid, wind on)")
    machine_check(2.0 if args.quick else 5.0, 3 if args.quick else 8)


if __name__ == "__main__":
    main()
