"""Formation generators: built-in scenarios (demo, experiments) and random formations for tests and
benchmarks, all with a minimum spacing so no two hovering safety buffers overlap."""
from __future__ import annotations

import numpy as np


def ground_grid(n: int, spacing: float = 0.5, z: float = 0.5, origin=(0.0, 0.0)) -> np.ndarray:
    """n drones on a square-ish grid in a horizontal plane (a take-off pad layout)."""
    cols = int(np.ceil(np.sqrt(n)))
    idx = np.arange(n)
    return np.c_[origin[0] + spacing * (idx % cols), origin[1] + spacing * (idx // cols), np.full(n, z)]


def ring(n: int, radius: float, centre=(0.0, 0.0, 1.5)) -> np.ndarray:
    ang = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.c_[centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang), np.full(n, centre[2])]


def demo_scenario() -> tuple[np.ndarray, np.ndarray, tuple]:
    """20 Crazyflies take off from a 5 x 4 pad grid (0.5 m apart, 0.3 m high) in the middle of a
    5 m x 5 m x 3 m room and form a ring of radius 2 m at 1.5 m, each drone taking the slot three
    places further round than the nearest one (a spiral effect; roles are fixed, so the assignment
    is the identity). Flown all at once the paths cross: drones collide and fly through each
    other's downwash."""
    from scipy.optimize import linear_sum_assignment

    starts = ground_grid(20, spacing=0.5, z=0.3, origin=(1.5, 1.75))
    slots = ring(20, 2.0, centre=(2.5, 2.5, 1.5))
    cost = ((starts[:, None, :] - slots[None, :, :]) ** 2).sum(axis=2)
    rows, nearest = linear_sum_assignment(cost)
    goals = slots[(nearest[np.argsort(rows)] + 3) % len(slots)]
    arena = (0.0, 0.0, 0.0, 5.0, 5.0, 3.0)
    return starts, goals, arena


def random_formation(n: int, rng: np.random.Generator, low, high, min_gap: float = 0.35, max_tries: int = 200000) -> np.ndarray:
    """n points uniformly in the box [low, high] at least min_gap apart (dart throwing on a cell hash)."""
    low = np.asarray(low, float)
    high = np.asarray(high, float)
    pts: list[np.ndarray] = []
    cells: dict[tuple, list[int]] = {}
    tries = 0
    while len(pts) < n:
        tries += 1
        if tries > max_tries:
            raise ValueError(f"could not place {n} drones {min_gap} m apart in the box {low} - {high}")
        p = low + rng.random(3) * (high - low)
        key = tuple((p // min_gap).astype(int))
        ok = True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cells.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if np.linalg.norm(pts[j] - p) < min_gap:
                            ok = False
                            break
        if ok:
            cells.setdefault(key, []).append(len(pts))
            pts.append(p)
    return np.array(pts)
