"""windres.validate: reserve every drone's footprint at its start time and report incompatible pairs."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from windres import _core
from windres.planner import compatibility, grid_spec
from windres.profiles import build_profile
from windres.timed_plan import TimedPlan


@dataclass
class Violation:
    drones: tuple[int, int]  # (entering drone, wind owner) for wind violations
    time: float
    place: tuple[float, float, float]
    kind: str  # "safety" (safety buffers overlap) or "wind" (a safety buffer inside another's wind buffer)

    def __str__(self) -> str:
        x, y, z = self.place
        if self.kind == "wind":
            what = f"drone {self.drones[0]} enters the wind buffer of drone {self.drones[1]}"
        else:
            what = f"safety buffers of drones {self.drones[0]} and {self.drones[1]} overlap"
        return f"{what} at t = {self.time:.2f} s near ({x:.2f}, {y:.2f}, {z:.2f})"


@dataclass
class ValidationReport:
    valid: bool
    mode: str
    violations: list[Violation] = field(default_factory=list)
    wind_entries: list[Violation] = field(default_factory=list)
    reservations: int = 0
    cells: int = 0

    @property
    def first_violation(self) -> Violation | None:
        return self.violations[0] if self.violations else None


def _convert(v, kind_of) -> Violation:
    return Violation((v.drone_a, v.drone_b), float(v.time), tuple(float(c) for c in v.place), kind_of(v))


def formation_of(plan: TimedPlan):
    profile = build_profile(plan.profile, "plan profile")
    grid = grid_spec(float(plan.grid["cell"]), float(plan.grid["dt"]))
    return _core.Formation(profile, np.asarray(plan.starts, float), np.asarray(plan.goals, float), grid, 0)


def validate(plan: TimedPlan, mode: str | None = None) -> ValidationReport:
    """Partial or full compatibility of every pair of drones of the plan (default: the plan's mode)."""
    mode = mode or plan.mode
    compat = compatibility(mode)
    report = formation_of(plan).validate(list(map(float, plan.start_times)), compat)
    kind = lambda v: "wind" if v.wind else "safety"  # noqa: E731
    return ValidationReport(
        valid=bool(report.valid),
        mode=mode,
        violations=[_convert(v, kind) for v in report.violations],
        wind_entries=[_convert(v, kind) for v in report.wind_entries],
        reservations=int(report.reservations),
        cells=int(report.cells),
    )
