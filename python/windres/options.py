"""The planning and validation options' vocabulary, and their checks.

Every option a user gives is checked here, once, where it enters windres (windres.plan,
windres.validate, a plan file's grid); the layers below trust what they are handed.
"""

from __future__ import annotations

import numbers

import numpy as np

from windres import _core
from windres.errors import InputError

MODES = ("auto", "full", "partial")
METHODS = ("auto", "schedule", "swap")
ASSIGNMENTS = ("bottleneck", "hungarian", "identity")
# method='auto' swaps goals (Algorithm 2) for interchangeable drones up to this many
# (bench/results/complete_planner_swap.txt; larger shows were not measured with it).
AUTO_SWAP_MAX = 1000


def compatibility(mode: str):
    """The base compatibility of a mode ('auto' is full with its wind-bound pairs relaxed)."""
    check_choice("mode", mode, MODES)
    return _core.Compatibility.PARTIAL if mode == "partial" else _core.Compatibility.FULL


def method_for(method: str, assign: str, n: int) -> str:
    """What method='auto' means for n drones under this assignment (docs/planner.md, "Goal
    swapping by default"); any other method as given."""
    if method != "auto":
        return method
    return "swap" if assign != "identity" and n <= AUTO_SWAP_MAX else "schedule"


def check_choice(name: str, value, choices: tuple[str, ...]) -> None:
    if value not in choices:
        raise InputError(f"{name} must be one of {', '.join(choices)}, got {value!r}")


def _is_number(value) -> bool:
    return isinstance(value, numbers.Real) and bool(np.isfinite(value))


def check_grid(cell: float | None, dt: float | None) -> None:
    """The reservation grid's cell (m) and time step (s) as given to the planner; None: adapted."""
    for name, value in (("cell", cell), ("dt", dt)):
        if value is not None:
            _check_grid_value(name, value)


def grid_spec(cell: float, dt: float):
    """The core's grid of `cell` metres and `dt` seconds per time step (a plan file's, say), checked."""
    _check_grid_value("cell", cell)
    _check_grid_value("dt", dt)
    return _core.GridSpec(float(cell), float(dt))


def _check_grid_value(name: str, value) -> None:
    if not (_is_number(value) and value > 0):
        unit = "metres" if name == "cell" else "seconds"
        raise InputError(f"{name} must be a positive number of {unit}, got {value!r}")


def check_exact_interval(exact_interval) -> None:
    if not (_is_number(exact_interval) and exact_interval >= 0):
        raise InputError(f"exact_interval must be a number of seconds >= 0, got {exact_interval!r}")


def check_sample_dt(sample_dt) -> None:
    if not (_is_number(sample_dt) and sample_dt > 0):
        raise InputError(f"sample_dt must be a positive number of seconds, got {sample_dt!r}")


def check_plan_options(
    *, method, mode, assign, cell, dt, seed, k_max, restarts, swap_k_max, exact_interval, predict
) -> None:
    """Every option of windres.plan, before any work is done."""
    check_choice("method", method, METHODS)
    check_choice("mode", mode, MODES)
    check_choice("assignment", assign, ASSIGNMENTS)
    check_grid(cell, dt)
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    for name, value in (("k_max", k_max), ("restarts", restarts), ("swap_k_max", swap_k_max)):
        if not isinstance(value, (int, np.integer)) or value < 1:
            raise InputError(f"{name} must be a positive integer, got {value!r}")
    check_exact_interval(exact_interval)
    if predict and mode != "partial":
        raise InputError("predict needs mode='partial': in full mode no drone ever enters another's wind buffer")
