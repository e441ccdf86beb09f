"""Compatibility per pair (mode 'auto'): full compatibility for every pair whose own start and goal
poses allow it; a pair where one drone hovers inside the other's wind buffer at the start or at the
goal can never be fully compatible (they hover so from the first instant or to the last), so that
pair alone is held to partial compatibility."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres import _core


@dataclass(frozen=True)
class RelaxedPair:
    """Drones `lower` and `upper`: `lower` hovers inside `upper`'s wind buffer at `where`."""

    lower: int
    upper: int
    where: str  # "start" or "goal"

    @property
    def drones(self) -> tuple[int, int]:
        return (min(self.lower, self.upper), max(self.lower, self.upper))

    @property
    def reason(self) -> str:
        return f"drone {self.lower} hovers inside drone {self.upper}'s wind buffer at the {self.where}"

    def to_json(self) -> dict:
        return {"drones": list(self.drones), "reason": self.reason}


def wind_bound_pairs(points: np.ndarray, clearance) -> list[tuple[int, int]]:
    """Pairs of poses (lower, upper) that clash under full compatibility (their safety buffers are
    apart, as Problem checks, so the clash is the lower one inside the upper one's wind buffer)."""
    from scipy.spatial import cKDTree

    radius = float(np.hypot(clearance.hover_reach_xy, clearance.hover_reach_z))
    out = []
    for i, j in sorted(cKDTree(points).query_pairs(radius)):
        if clearance.hover_clash(points[i], points[j], _core.Compatibility.FULL):
            lower, upper = (i, j) if points[i, 2] <= points[j, 2] else (j, i)
            out.append((lower, upper))
    return out


def relaxed_pairs(at_start: list, at_goal_rows: list, goal_index: np.ndarray) -> list[RelaxedPair]:
    """Every pair that poses alone keep from full compatibility, with the pose that does (the start
    when both do): `at_start` are wind-bound drone pairs, `at_goal_rows` wind-bound goal rows, and
    drone i flies to goal row goal_index[i]."""
    drone_at = {int(row): i for i, row in enumerate(goal_index)}
    found: dict[tuple[int, int], RelaxedPair] = {}
    for lower, upper in at_start:
        found.setdefault(RelaxedPair(lower, upper, "start").drones, RelaxedPair(lower, upper, "start"))
    for lower, upper in at_goal_rows:
        if lower in drone_at and upper in drone_at:
            pair = RelaxedPair(drone_at[lower], drone_at[upper], "goal")
            found.setdefault(pair.drones, pair)
    return [found[k] for k in sorted(found)]
