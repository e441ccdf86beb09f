"""Problem: a start formation, a goal formation, a drone profile and an arena (paper Sec. III)."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from windres.errors import InputError
from windres.profiles import build_profile, profile_dict


@dataclass(frozen=True)
class Arena:
    """Axis-aligned box every start and goal must lie in (m)."""

    low: tuple[float, float, float]
    high: tuple[float, float, float]

    @staticmethod
    def parse(spec: Any) -> Arena | None:
        if spec is None or isinstance(spec, Arena):
            return spec
        if isinstance(spec, dict):
            values = list(spec.get("min", [])) + list(spec.get("max", []))
        elif isinstance(spec, str):
            values = spec.replace(" ", "").split(",")
        else:
            values = list(np.asarray(spec, dtype=float).ravel())
        try:
            v = [float(x) for x in values]
        except (TypeError, ValueError):
            raise InputError(f"arena must be six numbers xmin,ymin,zmin,xmax,ymax,zmax, got {spec!r}") from None
        if len(v) != 6 or not all(map(math.isfinite, v)) or not all(v[a] < v[a + 3] for a in range(3)):
            raise InputError(
                f"arena must be six finite numbers xmin,ymin,zmin,xmax,ymax,zmax with min < max, got {spec!r}"
            )
        return Arena(tuple(v[:3]), tuple(v[3:]))

    def to_json(self) -> dict:
        return {"min": list(self.low), "max": list(self.high)}


def read_positions_csv(path) -> np.ndarray:
    """Rows of x,y,z (metres) under a header `x,y,z`; errors name the row and the value."""
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: file not found")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if r and not (len(r) == 1 and not r[0].strip())]
    if not rows:
        raise InputError(f"{path}: empty file (expected a header x,y,z and one row per drone)")
    header = [h.strip().lower() for h in rows[0]]
    if header[:3] != ["x", "y", "z"]:
        raise InputError(f"{path}: line 1: expected the header x,y,z, got {','.join(rows[0])!r}")
    out = []
    for line, row in enumerate(rows[1:], start=2):
        if len(row) < 3:
            raise InputError(f"{path}: line {line}: expected 3 values x,y,z, got {len(row)}")
        try:
            xyz = [float(v) for v in row[:3]]
        except ValueError:
            raise InputError(f"{path}: line {line}: not a number in {','.join(row)!r}") from None
        for axis, v in zip("xyz", xyz):
            if not math.isfinite(v):
                raise InputError(f"{path}: line {line}: {axis} = {v} is not finite")
        out.append(xyz)
    if not out:
        raise InputError(f"{path}: no drones (at least 1 row after the header is needed)")
    return np.array(out, dtype=float)


def write_positions_csv(path, points: np.ndarray) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["x", "y", "z"])
        for p in points:
            w.writerow([f"{v:.6f}" for v in p])


def _as_points(a: Any, what: str) -> np.ndarray:
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be an (n, 3) array of numbers") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"{what} must have shape (n, 3), got {arr.shape}")
    if len(arr) < 1:
        raise InputError(f"{what}: at least 1 drone is needed")
    bad = np.argwhere(~np.isfinite(arr))
    if len(bad):
        i, a_ = bad[0]
        raise InputError(f"{what}: drone {i} has {'xyz'[a_]} = {arr[i, a_]} (not finite)")
    return arr


def _check_spacing(points: np.ndarray, profile, what: str) -> None:
    """Two hovering drones whose safety cylinders overlap can never be separated safely. Names the
    first such pair (lowest drone, then lowest partner); candidates come from a k-d tree (pairs
    within the cylinders' half diagonal), so a 16,000-drone show takes milliseconds, not seconds."""
    i, j = closest_overlap(points, 2 * profile.safety_radius, profile.safety_height)
    if i >= 0:
        r2, h = 2 * profile.safety_radius, profile.safety_height
        dist = float(np.linalg.norm(points[j] - points[i]))
        raise InputError(
            f"{what}: drones {i} and {j} are {dist:.3f} m apart; their safety buffers overlap "
            f"(need {r2:.3f} m horizontally or {h:.3f} m vertically)"
        )


def closest_overlap(points: np.ndarray, across: float, up: float) -> tuple[int, int]:
    """The first pair (i < j, lowest i then lowest j) closer than `across` horizontally and `up`
    vertically, or (-1, -1)."""
    from scipy.spatial import cKDTree

    if len(points) < 2:
        return -1, -1
    pairs = cKDTree(points).query_pairs(math.hypot(across, up), output_type="ndarray")
    if len(pairs) == 0:
        return -1, -1
    d = points[pairs[:, 1]] - points[pairs[:, 0]]
    close = pairs[(np.hypot(d[:, 0], d[:, 1]) < across) & (np.abs(d[:, 2]) < up)]
    if len(close) == 0:
        return -1, -1
    first = np.lexsort((close[:, 1], close[:, 0]))[0]
    return int(close[first, 0]), int(close[first, 1])


class Problem:
    """Start and goal formations for n drones of one profile (docs/architecture.md section 4)."""

    def __init__(self, starts, goals, profile: Any = "crazyflie21", arena: Any = None):
        self.starts = _as_points(starts, "starts")
        self.goals = _as_points(goals, "goals")
        if len(self.starts) != len(self.goals):
            raise InputError(
                f"{len(self.starts)} start poses but {len(self.goals)} goal poses (one goal per drone needed)"
            )
        # Plans embed the profile's mapping, so it is kept next to the C++ object built from it.
        self.profile_data = profile_dict(profile)
        self.profile = build_profile(
            self.profile_data, f"profile {profile}" if isinstance(profile, (str, Path)) else "profile"
        )
        self.arena = Arena.parse(arena)
        if self.arena is not None:
            for what, pts in (("start", self.starts), ("goal", self.goals)):
                low, high = np.array(self.arena.low), np.array(self.arena.high)
                outside = np.any((pts < low) | (pts > high), axis=1)
                if np.any(outside):
                    i = int(np.argmax(outside))
                    raise InputError(
                        f"{what} pose of drone {i} at ({pts[i, 0]:.3f}, {pts[i, 1]:.3f}, {pts[i, 2]:.3f}) "
                        f"is outside the arena "
                        f"[{', '.join(f'{v:g}' for v in self.arena.low)}] "
                        f"- [{', '.join(f'{v:g}' for v in self.arena.high)}]"
                    )
        _check_spacing(self.starts, self.profile, "start formation")
        _check_spacing(self.goals, self.profile, "goal formation")

    @property
    def n(self) -> int:
        return len(self.starts)

    @staticmethod
    def from_csv(start_csv, goal_csv, profile: Any = "crazyflie21", arena: Any = None) -> Problem:
        return Problem(read_positions_csv(start_csv), read_positions_csv(goal_csv), profile=profile, arena=arena)
