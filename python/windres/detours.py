"""Detours where start times cannot help (docs/planner.md, "Detours"): the sequential construction
of the C++ core (an order of flights, each clear of the other drones where they hover, with
detours and parking spots where needed), scheduled like straight lines, then joined back into one
flight per drone."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres import _core
from windres.errors import InputError

# The static checks use intervals at least this long, each a whole number of the refinement's: a
# longer interval's swept buffers contain those of the shorter intervals inside it, so a flight clear
# here is clear for the refinement too. The construction is greedy, and each resolution leads it to
# a different order: it runs at 50 ms first (fewer tests), and at the refinement's 20 ms when it
# runs out of orders there (with 50 ms a slow last approach beside a close goal looks blocked where
# the refinement finds it clear: fixed-role seeds 43 and 76 of bench/bench_complete_planner.py; 20 ms
# alone loses seed 171).
STATIC_CHECK_INTERVALS = (0.05, 0.02)
# Paths tried on the critical flights after the construction (each costs one rescheduling).
SHORTENING_TRIALS = 16
# Without an arena, detours stay within the poses' bounding box grown by this much sideways and
# upwards, and never go below the lowest pose (the floor is not known).
ROOM_MARGIN = 1.0


@dataclass
class DetouredFlights:
    """One entry per real drone: its path (None for the straight line) and its start step."""

    paths: dict  # drone -> (waypoints (K, 3), holds (K,)) for drones not flown straight
    start_steps: np.ndarray
    schedule: object  # the legs' Schedule (lower_bound, evaluations, ...)
    detoured: list
    parked: list
    kind: str = "construction"  # or "pose-clear" (windres.pose_clear_detours)


def room_of(problem) -> tuple[np.ndarray, np.ndarray]:
    if problem.arena is not None:
        return np.array(problem.arena.low, float), np.array(problem.arena.high, float)
    points = np.vstack([problem.starts, problem.goals])
    low, high = points.min(axis=0), points.max(axis=0)
    return low - np.array([ROOM_MARGIN, ROOM_MARGIN, 0.0]), high + ROOM_MARGIN


def clearance_of(profile, grid, exact_interval: float, at_least: float = STATIC_CHECK_INTERVALS[-1]):
    """Static checks over intervals that nest the refinement's: the refinement cuts a grid step into
    `fine` intervals; the static check into the largest divisor of `fine` that keeps its intervals
    at least `at_least` long (at least one per step)."""
    fine = max(1, int(np.ceil(grid.dt / float(exact_interval) - 1e-9)))
    most = max(1, int(grid.dt / at_least + 1e-9))
    per_step = max(q for q in range(1, fine + 1) if fine % q == 0 and q <= most)
    return _core.StaticClearance(profile, grid.dt / per_step, grid.dt)


def plan_detoured(
    problem, goals: np.ndarray, grid, modes, options, exact_interval: float, threads: int
) -> DetouredFlights:
    """Legs for every drone, scheduled with the same delays and Algorithm 1 as straight lines."""
    if exact_interval <= 0:
        raise InputError("detours need the exact refinement (exact_interval > 0)")
    low, high = room_of(problem)
    sequence = _sequence(problem, goals, grid, modes, exact_interval, low, high)
    legs = [_LegView(leg.drone, [np.asarray(w, float) for w in leg.waypoints]) for leg in sequence.legs]
    # Drones already on their goals fly no leg, but they hover in everyone's way: they stay in the
    # legs' formation so that every rescheduling sees them.
    moving = {leg.drone for leg in legs}
    legs += [_LegView(i, [goals[i], goals[i]]) for i in range(problem.n) if i not in moving]
    formation = _core.Formation(
        problem.profile,
        np.array([leg.waypoints[0] for leg in legs]),
        np.array([leg.waypoints[-1] for leg in legs]),
        grid,
        threads,
    )
    sample_dt = formation.check_interval(exact_interval)
    for k, leg in enumerate(legs):
        if len(leg.waypoints) > 2:
            leg.path = _core.WaypointPath.step_aligned(leg.waypoints, problem.profile.limits, grid.dt)
            formation.set_path(k, leg.path, sample_dt)
    legs_of: dict[int, list[int]] = {}
    for k, leg in enumerate(legs):
        legs_of.setdefault(leg.drone, []).append(k)
    for ks in legs_of.values():
        for a, b in zip(ks, ks[1:]):
            formation.chain(a, b)
    leg_modes = _core.PairModes(modes.base, [(a, b) for i, j in modes.relaxed for a in legs_of[i] for b in legs_of[j]])
    schedule = formation.schedule(leg_modes, options)
    shortening = _Shortening(formation, legs, leg_modes, options, problem.profile.limits, (low, high), sample_dt)
    schedule = shortening.run(schedule, SHORTENING_TRIALS)
    return _join_legs(problem, legs, legs_of, formation, schedule, grid)


def _sequence(problem, goals, grid, modes, exact_interval, low, high):
    """The construction's legs at the first static-check resolution that finds an order."""
    for k, interval in enumerate(STATIC_CHECK_INTERVALS):
        clearance = clearance_of(problem.profile, grid, exact_interval, interval)
        try:
            return _core.sequential_legs(clearance, problem.starts, goals, modes, low, high)
        except RuntimeError:
            if k == len(STATIC_CHECK_INTERVALS) - 1:
                raise


class _Shortening:
    """The construction only guarantees that a schedule exists. Measured on the schedule, the flight
    that finishes last, or one whose delay holds it back, may do better on its straight line or on a
    quicker detour that the construction's order ruled out: try those, keep what shortens the
    makespan (and still schedules), until a pass improves nothing or the trials are spent."""

    def __init__(self, formation, legs, modes, options, limits, room, sample_dt):
        self.formation, self.legs, self.modes, self.options = formation, legs, modes, options
        self.limits, self.room, self.sample_dt = limits, room, sample_dt

    def run(self, schedule, trials: int):
        tried: set = set()
        while trials > 0:
            improved = False
            for k in self._critical_legs(schedule):
                for waypoints in self._alternatives(k):
                    key = (k, tuple(np.round(np.ravel(waypoints), 6)))
                    if key in tried or trials <= 0:
                        continue
                    tried.add(key)
                    trials -= 1
                    better = self._try(k, waypoints, schedule.makespan)
                    if better is not None:
                        schedule, improved = better, True
                        break
                if improved:
                    break
            if not improved:
                break
        return schedule

    def _critical_legs(self, schedule) -> list[int]:
        """The leg that finishes last, then the legs whose delays set its start."""
        steps = np.asarray(schedule.start_steps, dtype=np.int64)
        finish = steps * self.formation.grid.dt + np.asarray(self.formation.durations)
        last = int(np.argmax(finish))
        delays = self.formation.delays(self.modes, self.options.exact_interval).to_numpy()
        holding = [
            j
            for j in range(len(steps))
            if j != last and delays[j, last] > 0 and steps[j] + delays[j, last] == steps[last]
        ]
        return [last] + holding

    def _alternatives(self, k: int) -> list:
        a, b = np.asarray(self.legs[k].waypoints[0]), np.asarray(self.legs[k].waypoints[-1])
        now = self.formation.durations[k]
        low, high = self.room
        out = [[a, b]] if len(self.legs[k].waypoints) > 2 else []
        for w in _core.standard_detours(a, b, self.limits):
            inside = all(np.all(p >= low - 1e-9) and np.all(p <= high + 1e-9) for p in w)
            if inside and _core.WaypointPath.step_aligned(w, self.limits, self.formation.grid.dt).duration < now - 1e-9:
                out.append(w)
        return out

    def _fly(self, k: int, waypoints) -> None:
        waypoints = [np.asarray(w, float) for w in waypoints]
        path = None
        if len(waypoints) == 2:
            self.formation.set_goal(k, waypoints[-1])
        else:
            path = _core.WaypointPath.step_aligned(waypoints, self.limits, self.formation.grid.dt)
            self.formation.set_path(k, path, self.sample_dt)
        self.legs[k] = _LegView(self.legs[k].drone, waypoints, path)

    def _try(self, k: int, waypoints, makespan: float):
        before = self.legs[k]
        self._fly(k, waypoints)
        try:
            schedule = self.formation.schedule(self.modes, self.options)
            if schedule.makespan < makespan - 1e-9:
                return schedule
        except RuntimeError:
            pass
        self._fly(k, before.waypoints)
        return None


@dataclass
class _LegView:
    drone: int
    waypoints: list
    path: object = None  # the step-aligned WaypointPath of a detoured leg


def _join_legs(problem, legs, legs_of, formation, schedule, grid) -> DetouredFlights:
    steps = np.asarray(schedule.start_steps, dtype=np.int64)
    durations = np.asarray(formation.durations, dtype=float)
    paths, start_steps = {}, np.zeros(problem.n, dtype=np.int64)
    for drone, ks in legs_of.items():
        start_steps[drone] = steps[ks[0]]
        waypoints = [np.asarray(legs[ks[0]].waypoints[0], float)]
        holds = [0.0]
        for a, k in enumerate(ks):
            if a > 0:  # hover at the junction until the next leg leaves
                holds[-1] = float(steps[k] * grid.dt - (steps[ks[a - 1]] * grid.dt + durations[ks[a - 1]]))
            leg_holds = list(legs[k].path.holds) if legs[k].path is not None else [0.0, 0.0]
            for w, h in zip(legs[k].waypoints[1:], leg_holds[1:]):
                waypoints.append(np.asarray(w, float))
                holds.append(float(h))
        if len(waypoints) > 2:
            paths[drone] = (np.array(waypoints), np.maximum(np.array(holds), 0.0))
    detoured = sorted(d for d, ks in legs_of.items() if any(len(legs[k].waypoints) > 2 for k in ks))
    parked = sorted(d for d, ks in legs_of.items() if len(ks) > 1)
    return DetouredFlights(paths, start_steps, schedule, detoured, parked)
