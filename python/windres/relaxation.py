"""Compatibility per pair (mode 'auto'): full compatibility for every pair whose own start and goal
poses allow it; a pair where one drone hovers inside the other's wind buffer at the start or at the
goal can never be fully compatible (they hover so from the first instant or to the last), nor can a
pair whose poses are clear at rest but so close that whichever drone leaves first (arrives second)
enters the other's wind buffer, since any motion grows the buffers, nor, in practice, a pair whose
poses leave less than POSE_ROOM between the lower drone and the upper one's wind buffer (no flight
arrives or leaves that exactly); that pair alone is held to partial compatibility."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from windres import _core

# Less room than this (m) between a hovering drone's safety buffer and the wind buffer of a drone
# above it, upwards or towards its axis, is less than a flight can keep: the smooth programme keeps
# half of what poses leave beyond its cylinders as their margin, and with a tenth of a millimetre
# (the dense 100-drone bench's seed 11) no horizon converges, with a millimetre (seed 8) only a
# slower assignment does.
POSE_ROOM = 0.01


class BoundPair(NamedTuple):
    """Two poses (lower, upper) that no schedule keeps fully compatible; `stranded`: clear at rest,
    but neither drone can leave first (at the starts) or arrive second (at the goals); `tight`:
    clear at rest by less than POSE_ROOM."""

    lower: int
    upper: int
    stranded: bool = False
    tight: bool = False


@dataclass(frozen=True)
class RelaxedPair:
    """Drones `lower` and `upper`: `lower` hovers inside `upper`'s wind buffer at `where`, or
    (`stranded`) neither can leave its start first / arrive at its goal second without entering the
    other's wind buffer."""

    lower: int
    upper: int
    where: str  # "start" or "goal"
    stranded: bool = False
    tight: bool = False

    @property
    def drones(self) -> tuple[int, int]:
        return (min(self.lower, self.upper), max(self.lower, self.upper))

    @property
    def reason(self) -> str:
        if self.tight:
            return (
                f"drone {self.lower} hovers within {100 * POSE_ROOM:.0f} cm of drone {self.upper}'s wind buffer at "
                f"the {self.where}, less room than a flight can keep"
            )
        if not self.stranded:
            return f"drone {self.lower} hovers inside drone {self.upper}'s wind buffer at the {self.where}"
        which = "leaves its start first" if self.where == "start" else "arrives at its goal second"
        return (
            f"drones {self.lower} and {self.upper} hover so close at the {self.where} that whichever "
            f"{which} enters the other's wind buffer"
        )

    def to_json(self) -> dict:
        return {"drones": list(self.drones), "reason": self.reason}


def wind_bound_pairs(points: np.ndarray, clearance, where: str, tight: bool = False) -> list[BoundPair]:
    """Pairs of poses (lower, upper) that clash under full compatibility at rest (their safety
    buffers are apart, as Problem checks, so the clash is the lower one inside the upper one's wind
    buffer), and the stranded pairs: clear at rest, but at `where` = "start" neither drone can
    leave first, at "goal" neither can arrive second (StaticClearance's slow short flights); with
    `tight`, also the pairs clear at rest by less than POSE_ROOM."""
    from scipy.spatial import cKDTree

    radius = float(np.hypot(clearance.hover_reach_xy, clearance.hover_reach_z))
    near = sorted(cKDTree(points).query_pairs(float(np.hypot(clearance.approach_reach_xy, clearance.approach_reach_z))))
    out, rest = [], []
    for i, j in near:
        lower, upper = (i, j) if points[i, 2] <= points[j, 2] else (j, i)
        dist = float(np.linalg.norm(points[i] - points[j]))
        if dist <= radius and clearance.hover_clash(points[i], points[j], _core.Compatibility.FULL):
            out.append(BoundPair(lower, upper))
        else:
            rest.append((lower, upper))
    if rest:
        pairs = np.array(rest, dtype=np.int32)
        stranded = clearance.stranded_pairs(points, pairs, arriving=where == "goal")
        out += [BoundPair(int(lo), int(up), True) for (lo, up), s in zip(pairs, stranded) if s]
        if tight:
            free = [(int(lo), int(up)) for (lo, up), s in zip(pairs, stranded) if not s]
            out += [BoundPair(lo, up, tight=True) for lo, up in free if _tight(points[lo], points[up], clearance)]
    return sorted(out)


def _tight(lower: np.ndarray, upper: np.ndarray, clearance) -> bool:
    """Whether the lower pose POSE_ROOM higher, or POSE_ROOM nearer the upper one's axis, is in the
    upper drone's wind buffer (a clash under full compatibility that partial compatibility, the
    safety buffers alone, does not see)."""
    towards = upper[:2] - lower[:2]
    across = float(np.linalg.norm(towards))
    shifts = [np.array([0.0, 0.0, POSE_ROOM])]
    if across > 1e-9:
        shifts.append(np.append(POSE_ROOM * towards / across, 0.0))
    return any(
        clearance.hover_clash(lower + shift, upper, _core.Compatibility.FULL)
        and not clearance.hover_clash(lower + shift, upper, _core.Compatibility.PARTIAL)
        for shift in shifts
    )


def relaxed_pairs(at_start: list, at_goal_rows: list, goal_index: np.ndarray) -> list[RelaxedPair]:
    """Every pair that poses alone keep from full compatibility, with the pose that does (the start
    when both do): `at_start` are wind-bound drone pairs, `at_goal_rows` wind-bound goal rows, and
    drone i flies to goal row goal_index[i]."""
    drone_at = {int(row): i for i, row in enumerate(goal_index)}
    found: dict[tuple[int, int], RelaxedPair] = {}
    for lower, upper, stranded, tight in at_start:
        pair = RelaxedPair(lower, upper, "start", stranded, tight)
        found.setdefault(pair.drones, pair)
    for lower, upper, stranded, tight in at_goal_rows:
        if lower in drone_at and upper in drone_at:
            pair = RelaxedPair(drone_at[lower], drone_at[upper], "goal", stranded, tight)
            found.setdefault(pair.drones, pair)
    return [found[k] for k in sorted(found)]
