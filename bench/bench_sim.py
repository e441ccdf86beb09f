"""Simulator speed: simulated seconds per wall-clock second with wind on, for n = 10, 100, 1000
drones, neighbour search by the column grid vs the all-pairs reference, measured in the same run.

Scenes (constant density), all drones flying a straight line 1.5 m sideways and 0.3 m up at the
same time (sampled references, 100 Hz), trajectories recorded every step as in a normal run:
- lattice: 0.6 m apart horizontally and 0.4 m vertically (stacked columns, so nearly every drone
  sits in jets: the worst case for the downwash);
- show: a light-show sheet, one vertical plane, 0.5 m apart (each drone has the one above it in
  reach, like a picture formation).

    PYTHONPATH=python .venv/bin/python bench/bench_sim.py [--quick]
"""
from __future__ import annotations

import argparse
import time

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


def measure(refs: np.ndarray, seconds: float, mode: str, repeats: int) -> tuple[float, float, object]:
    """(sim-s per wall-s of the simulation loop, sim-s per CPU-s of the whole call, result), best
    of `repeats` runs of `seconds`. The loop time excludes converting the references and the
    result (what a long in-memory run or the CLI amortises)."""
    cfg = default_config(neighbors=mode)
    cfg.max_time = seconds
    cfg.stop_when_done = False
    drone = sim_drone("crazyflie21")
    best_wall = best_cpu = float("inf")
    res = None
    for _ in range(repeats):
        c0 = time.process_time()
        res = _core.sim_run_references(drone, refs, 0.01, [], cfg)
        best_wall = min(best_wall, res.wall_seconds)
        best_cpu = min(best_cpu, time.process_time() - c0)
    return seconds / best_wall, seconds / max(best_cpu, 1e-9), res


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter runs")
    ap.add_argument("--scene", choices=("lattice", "show", "both"), default="both")
    args = ap.parse_args()
    cases = [(10, 20.0, 20.0, 5), (100, 10.0, 5.0, 3), (1000, 2.0, 0.5, 1)]
    if args.quick:
        cases = [(10, 5.0, 5.0, 2), (100, 2.0, 1.0, 1), (1000, 0.5, 0.2, 1)]
    print("simulated seconds per second, wind on; wall: wall clock of the simulation loop; cpu: process CPU time of the")
    print("whole call incl. reference conversion (the machine is shared: wall suffers from other load)")
    print(f"{'scene':>8} {'n':>5} {'grid wall':>10} {'grid cpu':>10} {'pairs wall':>11} {'pairs cpu':>10} {'grid/pairs':>11} {'max |diff| m':>13}")
    scenes = ("lattice", "show") if args.scene == "both" else (args.scene,)
    for scene, (n, sim_s, ref_s, repeats) in [(sc, c) for sc in scenes for c in cases]:
        refs = references(n, sim_s, scene=scene)
        gw, gc, g = measure(refs, sim_s, "grid", repeats)
        pw, pc, p = measure(refs, ref_s, "all_pairs", repeats)
        # the two neighbour searches give the same trajectories (compare the common prefix)
        k = min(len(g.times), len(p.times))
        diff = float(np.abs(np.asarray(g.positions)[:k] - np.asarray(p.positions)[:k]).max())
        print(f"{scene:>8} {n:>5} {gw:>10.0f} {gc:>10.0f} {pw:>11.0f} {pc:>10.0f} {gc / pc:>10.1f}x {diff:>13.1e}")
    print("target: >= 1000 simulated seconds per wall second at n = 100 (grid, wind on)")


if __name__ == "__main__":
    main()
