"""windres.plan: assignment, straight-line motions, pairwise delays and schedule search (Algorithm 1)."""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass

import numpy as np

from windres import _core, derived_flights
from windres.assignment import assign_goals, bottleneck_assignment, stacked_aware_assignment
from windres.detours import clearance_of, plan_detoured, room_of
from windres.grid_resolution import resolve
from windres.options import (
    ASSIGNMENTS,
    METHODS,
    MODES,
    check_plan_options,
    compatibility,
    grid_spec,
    method_for,
)
from windres.pose_clear_detours import plan_pose_clear
from windres.problem import Problem
from windres.relaxation import RelaxedPair, relaxed_pairs, wind_bound_pairs
from windres.smooth_detours import plan_smooth
from windres.timed_plan import TimedPlan, pieces_of
from windres.validation import planned_flights, validate

# The option vocabulary lives in windres.options; its names stay importable from here.
__all__ = ["ASSIGNMENTS", "METHODS", "MODES", "assign_goals", "compatibility", "grid_spec", "plan"]

PLAN_STAGES = ("assigning goals", "footprints, delays, schedule")
# Smooth trajectories solve one convex programme per drone per sweep: tens of seconds at 100 drones
# (bench/results/complete_planner.txt); larger transitions go to the pose-clear detours directly.
SMOOTH_MAX_DRONES = 150
# Up to this many drones the sequential construction also runs after the pose-clear detours (a
# second or two there) and the shorter plan is kept; above, only where the pose-clear ones fail.
COMPARE_MAX_DRONES = 100
# The Hungarian alternative is a dense assignment (n x n costs; 117 s at 5,000 drones, 0.6 s at 1,000).
HUNGARIAN_ALTERNATIVE_MAX = 2000
# Above SMOOTH_MAX_DRONES, a straight plan this close to the bottleneck bound is kept before detours.
NEAR_BOUND = 0.02
# Straight flights that order but end later than this many times their slowest flight are flown
# as smooth trajectories where those end sooner (the refinement of smooth horizons stops near 1.04x).
SMOOTH_IF_ABOVE = 1.05
# The smooth programme flies the upper drone of a stacked pair to its goal first and holds it there
# while the one beneath arrives; a bottleneck assignment that gives an upper goal to a drone with
# one of the slowest flights leaves it no time to, and the programme stalls on that pair (the
# pair short on most dense horizons that gave no plan, bench/results/smooth_horizons_dense15.txt).
# So where no ordering exists, smooth trajectories fly the stacked-aware assignment with these
# holds (s) first, in turn (with STACKED_KEEP_WITHIN: 30 dense 100-drone scenes 1.204x -> 1.166x
# the bottleneck bound with 0.35 s alone, at more planning time,
# bench/results/complete_planner_dense30_stacked.txt). Which hold gives the shorter plan varies
# from scene to scene (0.25 s alone: eleven of thirty shorter, eight longer), so the second is
# tried under the first one's plan: 1.133x -> 1.120x, none longer, 1.34x the planning time
# (bench/results/complete_planner_dense30_two_holds.txt).
STACKED_SMOOTH_HOLDS = (0.35, 0.25)
# A smooth plan to the stacked-aware goals that ends later than this many times the bottleneck
# goals' slowest straight flight is compared with smooth trajectories to those goals, tried under
# it (the 200-scene room bench's seed 153: 1.28x the bound to the stacked-aware goals, 1.04x to
# the bottleneck ones). 1.05 rather than 1.10 since iterates a little short of clear go to the
# exact check: thirty dense scenes 1.137x -> 1.133x, three shorter and none longer, the 200 room
# scenes two shorter (bench/results/complete_planner_dense30_keep_within.txt); 1.0 gave the same plans.
STACKED_KEEP_WITHIN = 1.05


def plan(
    problem: Problem,
    method: str = "auto",
    seed: int = 0,
    *,
    mode: str = "auto",
    assign: str = "bottleneck",
    cell: float | None = None,
    dt: float | None = None,
    k_max: int = 200,
    restarts: int = 8,
    swap_k_max: int = 40,
    independent_pairs: bool = True,
    exact_interval: float = 0.02,
    predict: bool = False,
    predictor=None,
    threads: int = 0,
    detours: bool = True,
    smooth: bool = True,
    progress=None,
) -> TimedPlan:
    """A valid timed formation plan: straight-line flights with adjusted start times, and detours
    for the drones that start times alone cannot separate.

    method: 'schedule' (Algorithm 1 on the assignment), 'swap' (Algorithm 2: goal swapping from
        the assignment, rescheduling after each swap; drones must be interchangeable) or 'auto'
        (swap for interchangeable drones, assign other than 'identity', up to options.AUTO_SWAP_MAX
        drones; else schedule). The plan records the method used.
    mode: 'auto' (full compatibility for every pair whose own poses allow it, partial for the pairs
        where one drone hovers inside the other's wind buffer at the start or the goal), 'full'
        (no safety buffer ever enters another drone's wind buffer) or 'partial' (safety buffers only).
    assign: 'bottleneck' (least makespan of straight flights; drones are interchangeable),
        'hungarian' (least sum of squared distances, CAPT's) or 'identity' (drone i to goal i).
    cell, dt: the reservation grid's cell (m) and step (s); None adapts them to the formations'
        spacing (windres.grid_resolution: 0.1 m / 0.1 s for drones 0.5 m apart or closer).
    exact_interval: refine the reservation grid's pairwise delays with exact geometry over time
        intervals of this length (s); 0 keeps the paper's tile-only delays (and allows no detours).
    predict: partial mode only: reserve drones that enter another's wind buffer along their
        predicted deviated trajectories (windres.predict; `predictor` defaults to the shipped
        model trained on rest-to-rest flights), rescheduling until no new drone enters a wind buffer.
    detours: when no ordering of straight lines exists, fly smooth trajectories or detour and park
        the drones that need it (docs/planner.md, "Detours"); False refuses such problems as the
        paper's planner does, and every drone flies its straight line.
    smooth: try smooth trajectories for every drone over one horizon (docs/planner.md, "Smooth
        trajectories") before the sequential construction's rest-to-rest detours, and in place of
        straight flights that order but end more than SMOOTH_IF_ABOVE times their slowest flight
        where they end sooner; False, or with predict (predictions are honoured by rescheduling
        start times): straight flights where they order, the construction where they do not.
    progress: called with the name of each stage as it begins (PLAN_STAGES), e.g. for a progress bar,
        and within the planning stage with each step that may take long ("smooth trajectories,
        1.30x bound", "rest-to-rest detours", "the hungarian assignment").
    Raises InputError for bad options, and RuntimeError naming the drones when no plan exists (full
    mode with wind-bound poses, or no room for detours).
    """
    check_plan_options(
        method=method,
        mode=mode,
        assign=assign,
        cell=cell,
        dt=dt,
        seed=seed,
        k_max=k_max,
        restarts=restarts,
        swap_k_max=swap_k_max,
        exact_interval=exact_interval,
        predict=predict,
    )
    method = method_for(method, assign, problem.n)
    resolution = resolve(problem.starts, problem.goals, problem.profile.limits, cell, dt)
    grid = grid_spec(resolution.cell, resolution.dt)
    # the finest of the construction's checks: the pairs relaxed as stranded are those it cannot order
    clearance = (
        clearance_of(problem.profile, grid, exact_interval)
        if exact_interval > 0
        else _core.StaticClearance(problem.profile, float(grid.dt), float(grid.dt))
    )
    at_start, at_goal = _pose_bound_pairs(problem, mode, clearance)
    bound = _core.PoseBoundPairs(compatibility(mode), _two(at_start), _two(at_goal))
    stage_begins = progress or (lambda stage: None)  # also told the steps of the planning stage
    stage_begins(PLAN_STAGES[0])
    t_assign = time.perf_counter()
    goal_index = assign_goals(problem.starts, problem.goals, assign, problem.profile.limits)
    seconds_assignment = time.perf_counter() - t_assign
    options = _core.ScheduleOptions(k_max, restarts, int(seed), independent_pairs, float(exact_interval))

    stage_begins(PLAN_STAGES[1])
    t0 = time.perf_counter()

    def smooth_plan_valid(index, pieces, sample_dt) -> bool:
        trial = _timed_plan(problem, problem.goals[index], grid, exact_interval, mode, method, assign, seed, index)
        trial.pieces = pieces
        trial.relaxed = [p.to_json() for p in relaxed_pairs(at_start, at_goal, index)]
        return validate(trial, sample_dt=sample_dt).valid

    context = _AttemptContext(
        problem,
        grid,
        bound,
        options,
        method,
        swap_k_max,
        seed,
        detours,
        exact_interval,
        threads,
        # predictions are honoured by rescheduling start times, which smooth plans have not
        smooth_plan_valid if smooth and not predict else None,
        clearance,
        compatibility(mode),
        (_two(at_start), _two(at_goal)),
        stage_begins,
    )
    attempt = _assigned_attempt(context, goal_index, assign)
    formation, schedule, goal_index, swaps, detoured = (
        attempt.formation,
        attempt.schedule,
        attempt.goal_index,
        attempt.swaps,
        attempt.detoured,
    )
    t2 = time.perf_counter()

    goals = problem.goals[goal_index]
    result = _timed_plan(problem, goals, grid, exact_interval, mode, method, assign, seed, goal_index)
    if attempt.smooth is not None:
        result.pieces = attempt.smooth.pieces
    elif detoured is None:
        result.pieces = [pieces_of(formation.motion(i)) for i in range(problem.n)]
        result.start_times = np.asarray(schedule.start_steps, dtype=float) * grid.dt
    else:
        _apply_detours(result, problem, detoured, grid)
    result.relaxed = [p.to_json() for p in relaxed_pairs(at_start, at_goal, goal_index)]
    if predict:
        schedule = _predict_or_keep(formation, result, schedule, options, predictor, seed, detoured)
    if attempt.smooth is None and detoured is None:
        derived_flights.hold(result, formation)  # windres.validate reuses its footprints while the plan is unchanged
    t3 = time.perf_counter()
    result.extra["planner"] = {
        "lower_bound": _slowest_flight(problem, goal_index),
        "evaluations": schedule.evaluations if schedule is not None else 0,
        "k_max": k_max,
        "restarts": restarts,
        "independent_pairs": independent_pairs,
        "detoured_drones": _detoured_drones(attempt),
        "parked_drones": [] if detoured is None else detoured.parked,
        "detours": None if detoured is None else detoured.kind,
        "smooth": None
        if attempt.smooth is None
        else {
            "horizon": attempt.smooth.horizon,
            "tried": [list(t) for t in attempt.smooth.tried],
            "straight_makespan": attempt.smooth.straight_makespan,
        },
        "assignment_used": attempt.assign,
        "grid": resolution.describe(),
        "seconds_assignment": seconds_assignment,
        "seconds_planning": t2 - t0,
        "seconds_prediction": t3 - t2,
    }
    if swaps is not None:
        result.extra["planner"].update(
            swaps_tried=swaps.swaps_tried, swaps_kept=swaps.swaps_kept, makespan_before_swaps=swaps.initial_makespan
        )
    return result


@dataclass
class _Attempt:
    """One assignment planned: straight flights with start times, or where those fail smooth
    trajectories, or the sequential construction's detours."""

    formation: object
    schedule: object
    goal_index: np.ndarray
    assign: str
    swaps: object = None
    detoured: object = None
    smooth: object = None

    @property
    def makespan(self) -> float:
        return self.smooth.makespan if self.smooth is not None else self.schedule.makespan


def _detoured_drones(attempt: _Attempt) -> list:
    if attempt.smooth is not None:
        return attempt.smooth.detoured
    return [] if attempt.detoured is None else attempt.detoured.detoured


@dataclass
class _AttemptContext:
    """What every attempt at an assignment plans with."""

    problem: Problem
    grid: object
    bound: object  # PoseBoundPairs
    options: object  # ScheduleOptions
    method: str
    swap_k_max: int
    seed: int
    detours: bool
    exact_interval: float
    threads: int
    smooth_valid: object  # (goal_index, pieces, sample_dt) -> bool, or None: no smooth trajectories
    clearance: object  # StaticClearance of the construction's finest check (detours need exact_interval > 0)
    base: object  # Compatibility of the mode
    pose_pairs: tuple  # (lower, upper) pairs relaxed at the starts (drones) and at the goals (goal rows)
    step: object  # told each step of the planning stage that may take long, for a progress bar


def _assigned_attempt(context: _AttemptContext, goal_index, assign) -> _Attempt:
    """The plan of the requested assignment; for the bottleneck assignment, when it needs the
    construction's detours, also the Hungarian one's, and when it flies smooth trajectories, the
    Hungarian one's straight flights, keeping the shorter (measured, bench/results/complete_planner.txt:
    where straight flights block each other, the assignment of least distances often needs fewer
    detours, and may plan where the other finds no room). When both leave no room for the detours,
    `_last_resort`'s assignments."""
    problem = context.problem
    hungarian = functools.cache(lambda: assign_goals(problem.starts, problem.goals, "hungarian"))
    tried = {}  # assignment name -> its straight flights, where already tried
    if assign == "bottleneck" and context.detours and SMOOTH_MAX_DRONES < problem.n <= HUNGARIAN_ALTERNATIVE_MAX:
        near = _straight_near_the_bound(context, goal_index, hungarian, tried)
        if near is not None:
            return near
    attempts, errors = [], []
    candidates = [(assign, goal_index)]
    for name, index in candidates:
        if name != assign:
            context.step(f"the {name} assignment")
        try:
            attempts.append(_attempt(context, index, name, tried.get(name)))
        except RuntimeError as exc:
            if not (str(exc).startswith("no room for the detours") and assign == "bottleneck"):
                raise
            errors.append(exc)
        if (
            name == "bottleneck"
            and problem.n <= HUNGARIAN_ALTERNATIVE_MAX
            and (not attempts or attempts[-1].detoured is not None)
        ):
            if not np.array_equal(hungarian(), index):
                candidates.append(("hungarian", hungarian()))
    last_resort = not attempts and assign == "bottleneck"
    if last_resort:
        attempts += _last_resort(context, [index for _, index in candidates])
    if not attempts:
        raise errors[0]
    best = min(attempts, key=lambda a: a.makespan)
    hungarian_planned = any(name == "hungarian" for name, _ in candidates)
    # the bottleneck assignment's smooth trajectories: to its goals, or to the stacked-aware ones
    # that its smooth attempt tries first (not the last resort's stacked-aware assignment)
    smooth_bottleneck = best.smooth is not None and (
        best.assign == "bottleneck" or (best.assign == "stacked-aware" and not last_resort)
    )
    if smooth_bottleneck and not hungarian_planned:
        return _shorter_straight(context, best, hungarian())
    return best


def _last_resort(c: _AttemptContext, tried: list) -> list:
    """Where the assignments `tried` leave no room for the detours, the first of these that plans:
    the bottleneck search's matching before its tie-break, a third assignment within the bound (the
    200-scene bench's seed 183: the first two leave three drones no clear path, it plans); then an
    assignment that gives the upper poses of stacked pairs to drones whose flights leave time to
    rest on them (the dense 100-drone bench's seed 11 before auto mode relaxed the pairs with under a
    centimetre of room: every other assignment closed five goals in;
    a dense assignment, up to HUNGARIAN_ALTERNATIVE_MAX drones)."""
    problem = c.problem
    limits = problem.profile.limits
    last = [("bottleneck", lambda: bottleneck_assignment(problem.starts, problem.goals, limits, tie_break=False))]
    if problem.n <= HUNGARIAN_ALTERNATIVE_MAX:
        last.append(("stacked-aware", lambda: _stacked_aware(c)))
    for name, make in last:
        index = make()
        if any(np.array_equal(index, other) for other in tried):
            continue
        tried.append(index)
        c.step(f"the {name} assignment")
        try:
            return [_attempt(c, index, name)]
        except RuntimeError as exc:
            if not str(exc).startswith("no room for the detours"):
                raise
    return []


def _stacked_aware(c: _AttemptContext) -> np.ndarray:
    """assignment.stacked_aware_assignment with the smooth programme's stacking rule and hold; the
    pairs relaxed at each end are not stacked (no hold in partial mode)."""
    from windres.smooth_trajectories import POSE_HOLD

    problem = c.problem
    hold = 0.0 if c.base == _core.Compatibility.PARTIAL else POSE_HOLD
    return stacked_aware_assignment(problem.starts, problem.goals, problem.profile.limits, *_stacked_uppers(c), hold)


def _stacked_uppers(c: _AttemptContext) -> list:
    """(n,) bool per end: the start poses (drones) and the goal poses (goal rows) that are the upper
    one of a pair stacked by the smooth programme's rule, where the mode does not relax the pair."""
    from windres.smooth_trajectories import PAIR_MARGIN, separations, stacked_pairs

    problem = c.problem
    _, full = separations(problem.profile)
    uppers = []
    for poses, pairs in zip((problem.starts, problem.goals), c.pose_pairs):
        excluded = np.zeros((problem.n, problem.n), bool)
        for lower, upper in pairs:
            excluded[lower, upper] = excluded[upper, lower] = True
        uppers.append(stacked_pairs(poses, full, PAIR_MARGIN, excluded).any(axis=1))
    return uppers


def _smooth_goals(c: _AttemptContext, goal_index, assign):
    """(assignment name, goal index) that smooth trajectories are tried to in turn: for the
    bottleneck assignment of poses with stacked pairs (not in partial mode), the stacked-aware one
    with each of STACKED_SMOOTH_HOLDS first (each assignment once); then `goal_index` itself."""
    uppers = _stacked_uppers(c) if assign == "bottleneck" and c.base != _core.Compatibility.PARTIAL else []
    if any(u.any() for u in uppers):
        problem = c.problem
        seen = [goal_index]
        for hold in STACKED_SMOOTH_HOLDS:
            index = stacked_aware_assignment(problem.starts, problem.goals, problem.profile.limits, *uppers, hold)
            if not any(np.array_equal(index, other) for other in seen):
                seen.append(index)
                yield "stacked-aware", index
    yield assign, goal_index


def _shorter_straight(c: _AttemptContext, smooth: _Attempt, index) -> _Attempt:
    """The smooth plan, or the Hungarian assignment's straight flights where they order and end
    sooner (the 200-scene bench's seed 43: smooth at 1.30x the bound, those flights at 1.11x).
    Smooth plans have at most SMOOTH_MAX_DRONES drones, so the dense assignment stays small."""
    if np.array_equal(index, smooth.goal_index):
        return smooth
    straight = _straight_flights(c, index, "hungarian")
    if straight.attempt is not None and straight.attempt.makespan < smooth.makespan:
        return straight.attempt
    return smooth


def _straight_near_the_bound(c: _AttemptContext, goal_index, hungarian, tried: dict) -> _Attempt | None:
    """Above SMOOTH_MAX_DRONES detours are rest to rest: straight flights of the bottleneck
    assignment, or else of the Hungarian one when they end within NEAR_BOUND of the bottleneck
    bound (no detoured plan can be much shorter; the show bench's 1,000 drones: at the bound), or
    None to plan as usual. Each assignment's straight flights are left in `tried`, by name."""
    problem = c.problem
    bound = _slowest_flight(problem, goal_index)
    for name in ("bottleneck", "hungarian"):
        index = goal_index if name == "bottleneck" else hungarian()
        tried[name] = _straight_flights(c, index, name)
        attempt = tried[name].attempt
        if attempt is not None and (name == "bottleneck" or attempt.makespan <= (1.0 + NEAR_BOUND) * bound):
            return attempt
    return None


@dataclass
class _Straight:
    """An assignment's straight flights: its formation, and their schedule, or why none exists."""

    formation: object
    attempt: _Attempt | None
    no_ordering: str = ""  # the search's "no valid ordering" message where attempt is None


def _straight_flights(c: _AttemptContext, goal_index, assign) -> _Straight:
    formation = _core.Formation(c.problem.profile, c.problem.starts, c.problem.goals[goal_index], c.grid, c.threads)
    try:
        return _Straight(formation, _straight_attempt(c, formation, goal_index, assign))
    except RuntimeError as exc:
        if not str(exc).startswith("no valid ordering"):
            raise
        return _Straight(formation, None, str(exc))


def _attempt(c: _AttemptContext, goal_index, assign, straight: _Straight | None = None) -> _Attempt:
    """Straight flights with start times (`straight`: already tried), or smooth trajectories where
    those end late and the smooth ones sooner; where no ordering exists, smooth trajectories or
    the sequential construction's detours."""
    straight = straight or _straight_flights(c, goal_index, assign)
    if straight.attempt is not None:
        return _smooth_if_shorter(c, straight.attempt, goal_index)
    if not c.detours:
        raise RuntimeError(f"{straight.no_ordering}, or allow detours (detours are off)")
    if c.exact_interval <= 0:
        raise RuntimeError(
            f"{straight.no_ordering}; detours need the exact refinement (exact_interval > 0): on tiles alone a "
            "clear detour can still look blocked"
        )
    return _detoured_attempt(c, straight.formation, goal_index, assign)


def _smooth_if_shorter(c: _AttemptContext, straight: _Attempt, goal_index) -> _Attempt:
    """`straight` (flights that order, perhaps after goal swapping from `goal_index`), or smooth
    trajectories where the straight flights end later than SMOOTH_IF_ABOVE times the slowest
    straight flight and the smooth ones end sooner (crossing flights that the delays fly one after
    another, typical of fixed roles; goal swapping that trades delays for a slower flight;
    bench/results/complete_planner_smooth_shorter.txt). The smooth ones fly to `goal_index`, or to
    the swapped goals where their slowest flight is faster: smooth trajectories end near it."""
    problem = c.problem
    if not c.detours or c.smooth_valid is None or problem.n > SMOOTH_MAX_DRONES:
        return straight  # without detours every drone flies its straight line (the paper's planner)
    index, bound = goal_index, _slowest_flight(problem, goal_index)
    swapped = _slowest_flight(problem, straight.goal_index)
    if swapped < bound:
        index, bound = straight.goal_index, swapped
    if straight.makespan <= SMOOTH_IF_ABOVE * bound:
        return straight
    smooth = _smooth_to(c, index, shorter_than=straight.makespan)
    if smooth is None or smooth.makespan >= straight.makespan:
        return straight
    smooth.straight_makespan = straight.makespan
    swaps = straight.swaps if index is straight.goal_index else None
    return _Attempt(straight.formation, None, index, straight.assign, swaps=swaps, smooth=smooth)


def _smooth_to(c: _AttemptContext, goal_index, shorter_than: float = np.inf):
    """Smooth trajectories to the goals of `goal_index` (each pair in its own mode), under
    `shorter_than` s, or None (smooth_detours.plan_smooth)."""
    problem = c.problem
    modes = c.bound.modes_for([int(g) for g in goal_index])
    check = lambda pieces, sample_dt: c.smooth_valid(goal_index, pieces, sample_dt)  # noqa: E731
    room = room_of(problem)
    return plan_smooth(problem, problem.goals[goal_index], modes, room, c.seed, check, shorter_than, c.step)


def _slowest_flight(problem: Problem, goal_index) -> float:
    return float(
        np.max(_core.straight_line_durations(problem.starts, problem.goals[goal_index], problem.profile.limits))
    )


def _straight_attempt(c: _AttemptContext, formation, goal_index, assign) -> _Attempt:
    rows = [int(g) for g in goal_index]
    if c.method == "swap":
        swap_options = _core.GoalSwapOptions(c.swap_k_max, 40, int(c.seed), c.options)
        swaps = _core.optimize_by_goal_swapping(formation, c.problem.goals, rows, c.bound, swap_options)
        return _Attempt(formation, swaps.schedule, np.asarray(swaps.assignment, dtype=int), assign, swaps=swaps)
    return _Attempt(formation, formation.schedule(c.bound.modes_for(rows), c.options), goal_index, assign)


def _detoured_attempt(c: _AttemptContext, formation, goal_index, assign) -> _Attempt:
    """Smooth trajectories (up to SMOOTH_MAX_DRONES), else the pose-clear detours and, up to
    COMPARE_MAX_DRONES or where those fail, the sequential construction: the shorter plan."""
    problem = c.problem
    if c.smooth_valid is not None and problem.n <= SMOOTH_MAX_DRONES:
        smooth = _smooth_attempt(c, formation, goal_index, assign)
        if smooth is not None:
            return smooth
    goals = problem.goals[goal_index]
    modes = c.bound.modes_for([int(g) for g in goal_index])
    sample_dt = formation.check_interval(c.exact_interval)
    c.step("rest-to-rest detours")
    candidates = []
    posed = plan_pose_clear(problem, goals, formation, modes, c.options, c.clearance, room_of(problem), sample_dt)
    if posed is not None:
        candidates.append(posed)
    if posed is None or problem.n <= COMPARE_MAX_DRONES:
        try:
            candidates.append(
                plan_detoured(problem, goals, c.grid, modes, c.options, float(c.exact_interval), c.threads)
            )
        except RuntimeError:
            if not candidates:
                raise
    best = min(candidates, key=lambda d: d.schedule.makespan)
    return _Attempt(formation, best.schedule, goal_index, assign, detoured=best)


def _smooth_attempt(c: _AttemptContext, formation, goal_index, assign) -> _Attempt | None:
    """Smooth trajectories to the goals `_smooth_goals` gives, in turn, until a plan ends within
    STACKED_KEEP_WITHIN of `goal_index`'s slowest straight flight; each later one is tried only
    under the plan in hand, and the shortest kept (None: no plan)."""
    best, good = None, STACKED_KEEP_WITHIN * _slowest_flight(c.problem, goal_index)
    for name, index in _smooth_goals(c, goal_index, assign):
        smooth = _smooth_to(c, index, np.inf if best is None else best.smooth.makespan)
        if smooth is not None and (best is None or smooth.makespan < best.smooth.makespan):
            best = _Attempt(formation, None, index, name, smooth=smooth)
        if best is not None and best.smooth.makespan <= good:
            break
    return best


def _pose_bound_pairs(problem: Problem, mode: str, clearance) -> tuple[list, list]:
    """The pairs auto mode relaxes: wind-bound drone pairs at the starts and goal rows at the goals
    (none in partial mode, which needs no relaxing; full mode refuses them)."""
    if mode == "partial":
        return [], []
    tight = mode == "auto"  # full mode plans what the poses allow, however tight
    at_start = wind_bound_pairs(problem.starts, clearance, "start", tight)
    at_goal = wind_bound_pairs(problem.goals, clearance, "goal", tight)
    if mode == "full" and (at_start or at_goal):
        where, (lower, upper, stranded, _) = ("start", at_start[0]) if at_start else ("goal row", at_goal[0])
        points = problem.starts if at_start else problem.goals
        count = len(at_start) + len(at_goal)
        raise RuntimeError(
            f"full compatibility is impossible for drones {lower} and {upper}: "
            f"{RelaxedPair(lower, upper, where, stranded).reason} "
            f"({_xyz(points[lower])} under {_xyz(points[upper])})"
            + (f" and {count - 1} more pairs like it" if count > 1 else "")
            + "; use --mode auto (mode='auto') to hold only such pairs to partial compatibility"
        )
    return at_start, at_goal


def _two(pairs: list) -> list[tuple[int, int]]:
    return [(p.lower, p.upper) for p in pairs]


def _xyz(p) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in p) + ")"


def _apply_detours(result: TimedPlan, problem: Problem, detoured, grid) -> None:
    result.start_times = detoured.start_steps.astype(float) * grid.dt
    result.paths = {i: (w, h) for i, (w, h) in detoured.paths.items()}
    result.pieces = []
    for i in range(problem.n):
        if i in detoured.paths:
            waypoints, holds = detoured.paths[i]
            path = _core.WaypointPath(list(waypoints), problem.profile.limits, list(holds))
            result.pieces.append(pieces_of(path))
        else:
            motion = _core.StraightLineMotion(problem.starts[i], result.goals[i], problem.profile.limits)
            result.pieces.append(pieces_of(motion))


def _predict_or_keep(formation, result, schedule, options, predictor, seed, detoured):
    """Reserve predicted deviations; a detoured plan is rescheduled as whole drones along their
    joined paths, and keeps its nominal schedule (said in extra["prediction"]) if none exists."""
    compat = _core.Compatibility.PARTIAL
    if detoured is None:
        return _reserve_predicted_deviations(formation, result, schedule, compat, options, predictor, seed)
    nominal = (result.start_times.copy(), dict(result.reserved))
    try:
        return _reserve_predicted_deviations(
            planned_flights(result), result, schedule, compat, options, predictor, seed
        )
    except RuntimeError as exc:
        result.start_times, result.reserved = nominal
        result.extra["prediction"] = {
            "deviated_drones": [],
            "kept_nominal": f"no schedule honours the predictions ({exc})",
        }
        return schedule


def _timed_plan(problem, goals, grid, exact_interval, mode, method, assign, seed, goal_index) -> TimedPlan:
    return TimedPlan(
        starts=problem.starts.copy(),
        goals=goals.copy(),
        start_times=np.zeros(problem.n),
        pieces=[],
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

    if predictor is None:
        from windres.predict import DeviationPredictor

        # windres plans are rest-to-rest flights: the model trained on such flights fits them best.
        predictor = DeviationPredictor.load_default(motion="mixed")
    deviated: set[int] = set()
    rounds = 0
    for rounds in range(1, MAX_PREDICTION_ROUNDS + 1):  # noqa: B007 - read after the loop
        entering = dev.entering_drones(validate(plan, "partial"))
        if not entering - deviated:
            break
        deviated |= entering
        times, predicted = dev.predicted_positions(plan, predictor, seed=seed)
        reserved = {}
        for i in sorted(deviated):
            flight = dev.deviated_flight(plan, i, times, predicted)
            if len(flight) < 2:  # a drone that never leaves: only flights are predicted (docs/planner.md)
                continue
            formation.set_sampled_trajectory(i, flight, dev.SAMPLE_DT)
            reserved[i] = (dev.SAMPLE_DT, flight)
        schedule = formation.schedule(compat, options)
        plan.start_times = np.asarray(schedule.start_steps, dtype=float) * plan.grid["dt"]
        plan.reserved = reserved
    plan.extra["prediction"] = {
        "deviated_drones": sorted(deviated),
        "rounds": rounds,
        "max_deviation": {
            str(i): float(
                np.max(
                    np.linalg.norm(
                        pos - plan.positions(plan.start_times[i] + np.arange(len(pos)) * sample_dt)[:, i, :], axis=1
                    )
                )
            )
            for i, (sample_dt, pos) in plan.reserved.items()
        },
    }
    return schedule
