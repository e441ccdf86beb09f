"""Smooth detours (docs/planner.md, "Smooth trajectories"): when no ordering of straight flights
exists, every drone flies a smooth trajectory over one common horizon (windres.smooth_trajectories),
the shortest horizon of a few tried that gives trajectories the exact check passes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres import _core
from windres.timed_plan import Piece

# Horizons tried, as multiples of the slowest straight flight: most transitions that start times
# cannot order are flown within 1.15 x (bench/results/complete_planner.txt).
HORIZONS = (1.15, 1.3, 1.6, 2.0)
# After the first valid horizon, shorter ones are tried from its trajectories stretched in time (a
# warm start converges where a cold one at the same horizon stalls), halving the interval between
# the shortest valid horizon and the longest that failed (where none did, the slowest flight at the
# share of the limits the programme keeps), REFINE_STEPS times or until it is under REFINE_TOLERANCE
# of the horizon.
REFINE_STEPS = 3
REFINE_TOLERANCE = 0.02
# Where a plan in hand ends before the first horizon, the one horizon tried first is this share of it.
UNDER_PLAN = 0.98
# A drone that strays further than this from its straight line counts as detoured.
DETOUR_TOLERANCE = 0.05
# Sampling period of the exact check a smooth plan must pass (windres.validate's for such plans).
CHECK_DT = 0.01
# The plan returned also passes it every millisecond (the benches' criterion): a clash shorter than
# CHECK_DT can fall between its samples (the dense 100-drone bench's seed 1: drone 53 in drone 71's
# wind near t = 2.00 s, clear at every 10 ms sample). Where it does not, the next longer valid
# horizon's plan is checked so, and returned if it passes.
FINAL_CHECK_DT = 0.001


@dataclass
class SmoothFlights:
    pieces: list  # per drone: [Piece]
    horizon: float
    detoured: list  # drones straying more than DETOUR_TOLERANCE from their straight lines
    tried: list  # (horizon factor, outcome) per horizon tried
    # Where straight flights ordered too but ended later: their makespan (s); None where they did not order.
    straight_makespan: float | None = None

    @property
    def makespan(self) -> float:
        return self.horizon


def plan_smooth(
    problem, goals, modes, room, seed: int, check, shorter_than: float = np.inf, progress=None
) -> SmoothFlights | None:
    """Smooth trajectories for every drone, or None when no horizon tried gives one the exact
    check passes. `check(pieces, sample_dt)` returns True when the plan with these pieces is valid
    under the exact check at that sampling period; only horizons under `shorter_than` (s) are
    tried; `progress` is told each horizon as it begins."""
    from windres.smooth_trajectories import LIMIT_SHARE, SmoothTrajectories  # the solver, only when needed

    full = modes.base == _core.Compatibility.FULL
    slowest = float(np.max(_core.straight_line_durations(problem.starts, goals, problem.profile.limits)))
    tried = []

    def attempt(factor, warm=None):
        if progress is not None:
            progress(f"smooth trajectories, {factor:.2f}x bound")
        programme = SmoothTrajectories(
            problem.profile, problem.starts, goals, slowest * factor, full, list(modes.relaxed), room, seed, warm=warm
        )
        # The exact check is asked of the programme's iterates within OFFER_SHORT of clear as they
        # come (it takes a fraction of a sweep), so a horizon ends at the first one valid.
        solution = programme.solve(accept=lambda plan: check(_pieces(plan), CHECK_DT))
        if solution is None:
            outcome = "no convergence"
        else:
            pieces = _pieces(solution)
            valid = solution.accepted if solution.accepted is not None else check(pieces, CHECK_DT)
            outcome = "valid" if valid else "exact check failed"
        tried.append((factor, outcome if warm is None else f"{outcome} (refined)"))
        return (solution, pieces) if outcome == "valid" else None

    found, failed = None, 1.0 / LIMIT_SHARE
    # Below a plan in hand (`shorter_than`): the horizons under it, or else one just under it.
    factors = [f for f in HORIZONS if f * slowest < shorter_than] or [UNDER_PLAN * shorter_than / slowest]
    for factor in [f for f in factors if f > failed]:
        found = attempt(factor)
        if found is not None:
            break
        failed = factor
    if found is None:
        return None
    valid, kept = factor, [(factor, found)]
    for _ in range(REFINE_STEPS):
        if valid - failed < REFINE_TOLERANCE * valid:
            break
        middle = 0.5 * (failed + valid)
        shorter = attempt(middle, warm=found[0])
        if shorter is None:
            failed = middle
        else:
            found, valid = shorter, middle
            kept.append((middle, found))
    for factor, (solution, pieces) in reversed(kept):  # the shortest first
        if check(pieces, FINAL_CHECK_DT):
            return SmoothFlights(pieces, solution.horizon, _strayed(solution, problem.starts, goals), tried)
        tried.append((factor, f"exact check failed at {1000 * FINAL_CHECK_DT:g} ms"))
    return None


def _pieces(solution) -> list:
    """Per drone, the smooth plan's pieces."""
    return [[Piece(d, c) for d, c in solution.piece_coefficients(i)] for i in range(len(solution.positions))]


def _strayed(solution, starts, goals) -> list[int]:
    """Drones whose knots leave their straight segment by more than DETOUR_TOLERANCE."""
    d = goals - starts
    rel = solution.positions - starts[:, None, :]
    length2 = np.maximum(np.einsum("na,na->n", d, d), 1e-12)
    along = np.clip(np.einsum("nka,na->nk", rel, d) / length2[:, None], 0.0, 1.0)
    off = np.linalg.norm(rel - along[..., None] * d[:, None, :], axis=2)
    return [int(i) for i in np.nonzero(off.max(axis=1) > DETOUR_TOLERANCE)[0]]
