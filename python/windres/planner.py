"""windres.plan: assignment, straight-line motions, pairwise delays and schedule search (Algorithm 1)."""
from __future__ import annotations

import time

import numpy as np

from windres import _core
from windres.errors import InputError
from windres.problem import Problem
from windres.timed_plan import Piece, TimedPlan

METHODS = ("schedule", "swap")
ASSIGNMENTS = ("hungarian", "identity")
MODES = ("full", "partial")


def assign_goals(starts: np.ndarray, goals: np.ndarray, assign: str) -> np.ndarray:
    """Goal row for each drone: min sum of squared distances (Hungarian; CAPT's assignment) or identity."""
    if assign == "identity":
        return np.arange(len(starts))
    if assign == "hungarian":
        from scipy.optimize import linear_sum_assignment

        cost = ((starts[:, None, :] - goals[None, :, :]) ** 2).sum(axis=2)
        rows, cols = linear_sum_assignment(cost)
        out = np.empty(len(starts), dtype=int)
        out[rows] = cols
        return out
    raise InputError(f"assignment must be one of {', '.join(ASSIGNMENTS)}, got {assign!r}")


def compatibility(mode: str):
    if mode not in MODES:
        raise InputError(f"mode must be 'full' or 'partial', got {mode!r}")
    return _core.Compatibility.FULL if mode == "full" else _core.Compatibility.PARTIAL


def grid_spec(cell: float, dt: float):
    for name, v in (("cell", cell), ("dt", dt)):
        if not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
            raise InputError(f"{name} must be a positive number of {'metres' if name == 'cell' else 'seconds'}, got {v!r}")
    return _core.GridSpec(float(cell), float(dt))


def pieces_of(motion) -> list[Piece]:
    return [Piece(float(d), np.array(c, dtype=float)) for d, c in motion.to_polynomial().pieces]


def plan(
    problem: Problem,
    method: str = "schedule",
    seed: int = 0,
    *,
    mode: str = "full",
    assign: str = "hungarian",
    cell: float = 0.1,
    dt: float = 0.1,
    k_max: int = 200,
    restarts: int = 8,
    swap_k_max: int = 40,
    independent_pairs: bool = True,
    exact_interval: float = 0.02,
    predict: bool = False,
    predictor=None,
    threads: int = 0,
) -> TimedPlan:
    """A valid timed formation plan that only delays the start times of straight-line flights.

    method: 'schedule' (Algorithm 1 on the assignment) or 'swap' (Algorithm 2: goal swapping from
        the assignment, rescheduling after each swap; drones must be interchangeable).
    mode: 'full' (no safety buffer ever enters another drone's wind buffer) or 'partial'.
    assign: 'hungarian' (drones are interchangeable) or 'identity' (drone i to goal i).
    exact_interval: refine the reservation grid's pairwise delays with exact geometry over time
        intervals of this length (s); 0 keeps the paper's tile-only delays.
    predict: partial mode only: reserve drones that enter another's wind buffer along their
        predicted deviated trajectories (windres.predict; `predictor` defaults to the shipped
        model trained on rest-to-rest flights), rescheduling until no new drone enters a wind buffer.
    Raises InputError for bad options and RuntimeError naming the blocking drones when no valid
    ordering exists.
    """
    if method not in METHODS:
        raise InputError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    for name, v in (("k_max", k_max), ("restarts", restarts), ("swap_k_max", swap_k_max)):
        if not isinstance(v, (int, np.integer)) or v < 1:
            raise InputError(f"{name} must be a positive integer, got {v!r}")
    if not (isinstance(exact_interval, (int, float)) and np.isfinite(exact_interval) and exact_interval >= 0):
        raise InputError(f"exact_interval must be a number of seconds >= 0, got {exact_interval!r}")
    compat = compatibility(mode)
    if predict and mode != "partial":
        raise InputError("predict needs mode='partial': in full mode no drone ever enters another's wind buffer")
    grid = grid_spec(cell, dt)
    goal_index = assign_goals(problem.starts, problem.goals, assign)
    goals = problem.goals[goal_index]

    t0 = time.perf_counter()
    formation = _core.Formation(problem.profile, problem.starts, goals, grid, threads)
    t1 = time.perf_counter()
    options = _core.ScheduleOptions(k_max, restarts, int(seed), independent_pairs, float(exact_interval))
    swaps = None
    if method == "swap":
        swaps = _core.optimize_by_goal_swapping(formation, problem.goals, [int(g) for g in goal_index], compat,
                                                _core.GoalSwapOptions(swap_k_max, 40, int(seed), options))
        schedule = swaps.schedule
        goal_index = np.asarray(swaps.assignment, dtype=int)
        goals = problem.goals[goal_index]
    else:
        schedule = formation.schedule(compat, options)
    t2 = time.perf_counter()

    pieces = [pieces_of(formation.motion(i)) for i in range(problem.n)]
    result = _timed_plan(problem, goals, schedule, pieces, grid, exact_interval, mode, method, assign, seed, goal_index)
    if predict:
        schedule = _reserve_predicted_deviations(formation, result, schedule, compat, options, predictor, seed)
    t3 = time.perf_counter()
    result.extra["planner"] = {
        "lower_bound": schedule.lower_bound,
        "evaluations": schedule.evaluations,
        "k_max": k_max,
        "restarts": restarts,
        "independent_pairs": independent_pairs,
        "seconds_footprints": t1 - t0,
        "seconds_delays_and_search": t2 - t1,
        "seconds_prediction": t3 - t2,
    }
    if swaps is not None:
        result.extra["planner"].update(
            swaps_tried=swaps.swaps_tried, swaps_kept=swaps.swaps_kept, makespan_before_swaps=swaps.initial_makespan
        )
    return result


def _timed_plan(problem, goals, schedule, pieces, grid, exact_interval, mode, method, assign, seed, goal_index) -> TimedPlan:
    start_times = np.asarray(schedule.start_steps, dtype=float) * grid.dt
    return TimedPlan(
        starts=problem.starts.copy(),
        goals=goals.copy(),
        start_times=start_times,
        pieces=pieces,
        profile=problem.profile_data,
        grid={"cell": grid.cell, "dt": grid.dt, "exact_interval": float(exact_interval)},
        arena=problem.arena.to_json() if problem.arena else None,
        mode=mode,
        method=method,
        assign=assign,
        seed=int(seed),
        goal_index=goal_index,
    )


MAX_PREDICTION_ROUNDS = 4


def _reserve_predicted_deviations(formation, plan, schedule, compat, options, predictor, seed):
    """Paper Sec. VI: reserve the drones that enter a wind buffer along their predicted deviated
    trajectories and reschedule, until the set of such drones stops growing. Updates `plan`."""
    from windres import deviation_planning as dev
    from windres.validation import validate

    if predictor is None:
        from windres.predict import DeviationPredictor

        # windres plans are rest-to-rest flights: the model trained on such flights fits them best.
        predictor = DeviationPredictor.load_default(motion="mixed")
    deviated: set[int] = set()
    rounds = 0
    for rounds in range(1, MAX_PREDICTION_ROUNDS + 1):
        entering = dev.entering_drones(validate(plan, "partial"))
        if not entering - deviated:
            break
        deviated |= entering
        times, predicted = dev.predicted_positions(plan, predictor, seed=seed)
        reserved = {}
        for i in sorted(deviated):
            flight = dev.deviated_flight(plan, i, times, predicted)
            formation.set_sampled_trajectory(i, flight, dev.SAMPLE_DT)
            reserved[i] = (dev.SAMPLE_DT, flight)
        schedule = formation.schedule(compat, options)
        plan.start_times = np.asarray(schedule.start_steps, dtype=float) * plan.grid["dt"]
        plan.reserved = reserved
    plan.extra["prediction"] = {
        "deviated_drones": sorted(deviated),
        "rounds": rounds,
        "max_deviation": {
            str(i): float(np.max(np.linalg.norm(pos - plan.positions(plan.start_times[i] + np.arange(len(pos)) * dt)[:, i, :], axis=1)))
            for i, (dt, pos) in plan.reserved.items()
        },
    }
    return schedule
