"""windres: wind-aware formation transition planning for drone swarms.

Plan a transition between two formations so that no drone collides and the makespan is short,
while accounting for the downwash each drone blows onto the drones near it (docs/architecture.md).
"""

from windres.errors import InputError
from windres.planner import plan
from windres.problem import Arena, Problem
from windres.profiles import load_profile
from windres.timed_plan import Piece, TimedPlan
from windres.validation import ValidationReport, Violation, validate

__version__ = "0.1.0"  # the only place the version is written (pyproject.toml reads it from here)

__all__ = [
    "Arena",
    "InputError",
    "Piece",
    "Problem",
    "TimedPlan",
    "ValidationReport",
    "Violation",
    "load_profile",
    "plan",
    "simulate",
    "validate",
]


def __getattr__(name):
    # The simulator is imported on first use so that `import windres` stays fast.
    if name == "simulate":
        from windres.sim import simulate

        return simulate
    raise AttributeError(f"module 'windres' has no attribute {name!r}")
