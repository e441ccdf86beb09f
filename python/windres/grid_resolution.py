"""The reservation grid's default cell and step, adapted to the formations.

The grid is the planner's broad phase: every delay it finds is refined with exact geometry, and
validation is exact too, so a coarser grid costs no safety, only more pairs to refine. A 0.1 m /
0.1 s grid suits an indoor swarm a few decimetres apart; a show 1 m apart reserves tens of times
more runs at that resolution than it needs (docs/planner.md, "Grid resolution").

Rule: cell = a fifth of the least spacing between two drones of the start or the goal formation,
rounded down to 5 cm, within [0.1 m, 1 m]; step = the time to cross one cell at the profile's top
speed, rounded down to 0.05 s, within [0.1 s, 1 s]. Formations 0.5 m apart or closer keep 0.1 m /
0.1 s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from windres.formations import closest_distance

CELL_RANGE = (0.1, 1.0)
STEP_RANGE = (0.1, 1.0)
SPACING_PER_CELL = 5.0


@dataclass(frozen=True)
class Resolution:
    cell: float
    dt: float
    spacing: float  # least distance between two drones of either formation (m); inf for one drone
    adapted: bool  # False when the user gave cell and dt

    def describe(self) -> str:
        grid = f"{self.cell:g} m cells, {self.dt:g} s steps"
        if not self.adapted:
            return grid
        return f"{grid} (adapted: drones {self.spacing:.2f} m apart at the closest)"


# Spacings read back from a CSV with 6 decimals come out a few micrometres short of the designed one:
# within this fraction of a quantum they still round to it (1 m apart -> 0.2 m cells, not 0.15 m).
ROUNDING_SLACK = 1e-4


def _round_down(value: float, quantum: float, bounds: tuple[float, float]) -> float:
    stepped = math.floor(value / quantum + ROUNDING_SLACK) * quantum
    return round(min(max(stepped, bounds[0]), bounds[1]), 10)


def resolve(starts: np.ndarray, goals: np.ndarray, limits, cell: float | None, dt: float | None) -> Resolution:
    """The grid to plan on: the user's cell and dt where given (checked: windres.options), the adapted ones
    otherwise."""
    spacing = min(closest_distance(starts), closest_distance(goals))
    auto_cell = _round_down(spacing / SPACING_PER_CELL, 0.05, CELL_RANGE) if math.isfinite(spacing) else CELL_RANGE[0]
    chosen_cell = auto_cell if cell is None else cell
    top_speed = max(limits.v_horizontal, limits.v_vertical)
    auto_dt = _round_down(float(chosen_cell) / top_speed, 0.05, STEP_RANGE)
    return Resolution(
        cell=chosen_cell, dt=auto_dt if dt is None else dt, spacing=spacing, adapted=cell is None or dt is None
    )
