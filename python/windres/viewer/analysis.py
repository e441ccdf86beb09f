"""What the viewer highlights: each drone's state over time and the closest approaches."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

WAITING, FLYING, ARRIVED = 0, 1, 2
STATE_NAMES = ("waiting", "flying", "arrived")
MOVED = 0.01  # m: a simulated drone counts as moving once this far from its first (or last) position
MAX_APPROACH_SAMPLES = 400  # instants searched for closest approaches (bounds the cost at 1,000 drones)


@dataclass(frozen=True)
class Approach:
    drones: tuple[int, int]
    time: float
    distance: float  # m, centre to centre
    places: np.ndarray  # (2, 3): where the two drones are then


def plan_states(times: np.ndarray, start_times: np.ndarray, durations: np.ndarray) -> np.ndarray:
    """(F, n) states of a plan: waiting before its start time, flying until it lands on its goal."""
    t = np.asarray(times, dtype=float)[:, None]
    states = np.full((len(t), len(start_times)), FLYING, dtype=np.int8)
    states[t < start_times[None, :]] = WAITING
    states[t >= (start_times + durations)[None, :]] = ARRIVED
    return states


def motion_states(positions: np.ndarray) -> np.ndarray:
    """(F, n) states of a flown run without its plan: waiting until a drone leaves its first
    position, arrived once it stays near its last one."""
    left = np.linalg.norm(positions - positions[:1], axis=2) > MOVED
    away = np.linalg.norm(positions - positions[-1:], axis=2) > MOVED
    started = np.maximum.accumulate(left, axis=0)
    still_to_go = np.maximum.accumulate(away[::-1], axis=0)[::-1]
    states = np.full(positions.shape[:2], FLYING, dtype=np.int8)
    states[~started] = WAITING
    states[started & ~still_to_go] = ARRIVED
    return states


def closest_approaches(times: np.ndarray, positions: np.ndarray, count: int = 5) -> list[Approach]:
    """The `count` pairs that come closest (centre distance), each at its closest instant, searched
    at up to MAX_APPROACH_SAMPLES instants; nearest neighbours by k-d tree, so 1,000 drones are cheap."""
    from scipy.spatial import cKDTree

    n = positions.shape[1]
    if n < 2 or count <= 0:
        return []
    picks = np.unique(np.linspace(0, len(times) - 1, min(len(times), MAX_APPROACH_SAMPLES)).round().astype(int))
    best: dict[tuple[int, int], tuple[float, int]] = {}
    for f in picks:
        dist, idx = cKDTree(positions[f]).query(positions[f], k=2)
        for i, (d, j) in enumerate(zip(dist[:, 1], idx[:, 1])):
            pair = (min(i, int(j)), max(i, int(j)))
            if pair not in best or d < best[pair][0]:
                best[pair] = (float(d), int(f))
    ranked = sorted(best.items(), key=lambda kv: kv[1][0])[:count]
    return [Approach(pair, float(times[f]), d, positions[f, list(pair)]) for pair, (d, f) in ranked]
