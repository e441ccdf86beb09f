"""Which goal each drone flies to: the bottleneck assignment of straight-line flight times (default),
the Hungarian assignment of squared distances (CAPT's), or the identity (fixed roles)."""

from __future__ import annotations

import numpy as np

from windres import _core
from windres.errors import InputError
from windres.options import ASSIGNMENTS

# Candidate goals per drone first tried by the bottleneck search (sparse; widened when needed).
NEAREST_GOALS = 32
# Up to this many drones the tie-break is exact: a dense least-squares assignment, whose time grows
# about tenfold from 1,000 to 2,000 drones (docs/planner.md, "Assignment"); above, goal exchanges.
DENSE_TIE_BREAK_MAX = 1000
# Candidate goals per drone for the exchanges (each drone's nearest goals).
EXCHANGE_CANDIDATES = 64
# Drone-goal pairs tested against the bottleneck's Hall witness before it counts as proved only
# over the candidates; they are queried in parts of PAIRS_PER_QUERY (about 100 MB each).
CERTIFY_PAIR_BUDGET = 50_000_000
PAIRS_PER_QUERY = 2_000_000


def assign_goals(starts: np.ndarray, goals: np.ndarray, assign: str, limits=None) -> np.ndarray:
    """Goal row for each drone. `limits` (the profile's) are needed for 'bottleneck'."""
    if assign == "identity":
        return np.arange(len(starts))
    if assign == "hungarian":
        from scipy.optimize import linear_sum_assignment

        cost = ((starts[:, None, :] - goals[None, :, :]) ** 2).sum(axis=2)
        rows, cols = linear_sum_assignment(cost)
        out = np.empty(len(starts), dtype=int)
        out[rows] = cols
        return out
    if assign == "bottleneck":
        if limits is None:
            raise InputError("the bottleneck assignment needs the profile's limits")
        return bottleneck_assignment(starts, goals, limits)
    raise InputError(f"assignment must be one of {', '.join(ASSIGNMENTS)}, got {assign!r}")


def flight_times(starts: np.ndarray, goals: np.ndarray, rows: np.ndarray, cols: np.ndarray, limits) -> np.ndarray:
    """Straight-line flight time of drone rows[k] to goal cols[k] under the limits (s)."""
    return np.asarray(_core.straight_line_durations(starts[rows], goals[cols], limits), dtype=float)


def bottleneck_assignment(
    starts: np.ndarray,
    goals: np.ndarray,
    limits,
    dense_tie_break_max: int = DENSE_TIE_BREAK_MAX,
    certify_budget: int = CERTIFY_PAIR_BUDGET,
    tie_break: bool = True,
) -> np.ndarray:
    """Least makespan of straight flights (the slowest flight, T), ties broken by the least sum of
    squared distances among flights within T (CAPT's objective: it uncrosses paths, so straight
    flights order; under separate horizontal and vertical limits many matchings tie on the squared
    flight times, and the one scipy picked on the show bench's 1,000 drones had no ordering).
    Edges are sparse: each drone's nearest goals and each goal's nearest drones, completed among the
    unmatched until a perfect matching exists. The least threshold T over them (core's
    bottleneck_matching) is then proved for the dense problem: its Hall witness (drones, or goals,
    that reach too few of the other side with faster edges) is tested against every flight faster
    than T (a radius query: a flight of time T spans at most T times the top speed); a faster flight
    it lacks is added and T found again, until none is left or the pairs to test exceed
    `certify_budget` (then T is the optimum over the candidates). The tie-break is exact up to
    `dense_tie_break_max` drones; above, pairwise goal exchanges over each drone's nearest goals
    from the bottleneck matching (docs/planner.md, "Assignment"). `tie_break=False`: the bottleneck
    search's own matching, another assignment within T for the planner to try."""
    from scipy.spatial import cKDTree

    start_tree, goal_tree = cKDTree(starts), cKDTree(goals)
    top_speed = float(np.hypot(limits.v_horizontal, limits.v_vertical))
    edges, matching = _complete_candidates(starts, goals, start_tree, goal_tree, limits)
    matching = _proved_bottleneck(
        starts, goals, start_tree, goal_tree, edges, matching, limits, top_speed, certify_budget
    )
    if not tie_break:
        return np.asarray(matching.col_of_row, dtype=int)
    if len(starts) <= dense_tie_break_max:
        return _least_squares_within(starts, goals, matching.threshold, limits)
    per_row = min(EXCHANGE_CANDIDATES, len(goals))
    _, near = goal_tree.query(starts, k=per_row)
    candidates = np.asarray(near, dtype=np.int32).reshape(-1)
    col_of_row = _core.exchange_goals(
        starts, goals, matching.col_of_row, candidates, per_row, limits, matching.threshold
    )
    return np.asarray(col_of_row, dtype=int)


def _least_squares_within(starts, goals, bound, limits) -> np.ndarray:
    """The least sum of squared distances over the matchings whose flights all take <= bound."""
    return _least_squares_among(starts, goals, _flight_time_matrix(starts, goals, limits) <= bound + 1e-12)


def _flight_time_matrix(starts, goals, limits) -> np.ndarray:
    """(n, n): every drone's straight flight time to every goal (s; dense)."""
    n = len(starts)
    rows, cols = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    return flight_times(starts, goals, rows, cols, limits).reshape(n, n)


def _least_squares_among(starts, goals, allowed) -> np.ndarray:
    """The least sum of squared distances over the matchings of `allowed` (n, n) drone-goal pairs."""
    from scipy.optimize import linear_sum_assignment

    cost = ((starts[:, None, :] - goals[None, :, :]) ** 2).sum(axis=2)
    rows, cols = linear_sum_assignment(np.where(allowed, cost, np.inf))
    out = np.empty(len(starts), dtype=int)
    out[rows] = cols
    return out


def _nearest_edges(sources, targets, target_tree, k):
    """(source, target) index pairs: each source's k nearest targets."""
    k = min(k, len(targets))
    _, near = target_tree.query(sources, k=k)
    return np.repeat(np.arange(len(sources)), k), np.asarray(near).reshape(len(sources), k).reshape(-1)


def _complete_candidates(starts, goals, start_tree, goal_tree, limits):
    """Edges drone -> goal (rows, cols, flight times) and their bottleneck matching: each side's
    nearest of the other, then, while a maximum matching of them leaves drones unmatched, each
    unmatched drone's nearest unmatched goals and back; every round matches at least one more, so
    the edges hold a perfect matching."""
    from scipy.spatial import cKDTree

    n = len(starts)
    to_goal, from_goal = _nearest_edges(starts, goals, goal_tree, NEAREST_GOALS)
    to_start, from_start = _nearest_edges(goals, starts, start_tree, NEAREST_GOALS)
    rows, cols = _unique_edges(np.concatenate([to_goal, from_start]), np.concatenate([from_goal, to_start]), n)
    times = flight_times(starts, goals, rows, cols, limits)
    col_of_row = np.zeros(0, dtype=np.int32)
    while True:
        col_of_row = np.asarray(_core.maximum_matching(n, rows, cols, times, initial=col_of_row), dtype=np.int32)
        if col_of_row.min(initial=0) >= 0:
            return (rows, cols, times), _core.bottleneck_matching(n, rows, cols, times, col_of_row)
        free_rows = np.flatnonzero(col_of_row < 0)
        free_cols = np.setdiff1d(np.arange(n), col_of_row[col_of_row >= 0])
        r1, c1 = _nearest_edges(starts[free_rows], goals[free_cols], cKDTree(goals[free_cols]), NEAREST_GOALS)
        c2, r2 = _nearest_edges(goals[free_cols], starts[free_rows], cKDTree(starts[free_rows]), NEAREST_GOALS)
        new_rows = free_rows[np.concatenate([r1, r2])]
        new_cols = free_cols[np.concatenate([c1, c2])]
        rows, cols, times = _merged(
            edges=(rows, cols, times), new=(new_rows, new_cols), starts=starts, goals=goals, limits=limits
        )


def _unique_codes(codes):
    """Sorted distinct values (np.unique's hashing is slow on millions of int64)."""
    codes = np.sort(codes)
    return codes[np.r_[True, codes[1:] != codes[:-1]]] if len(codes) else codes


def _unique_edges(rows, cols, n):
    codes = _unique_codes(rows.astype(np.int64) * n + cols)
    return codes // n, codes % n


def _merged(edges, new, starts, goals, limits):
    """The edges (sorted by row, then column) with the new (rows, cols) added once each, flight times
    computed for the new ones only."""
    n = len(starts)
    rows, cols, times = edges
    codes = rows * n + cols
    added = _unique_codes(new[0].astype(np.int64) * n + new[1])
    at = np.searchsorted(codes, added)
    fresh = (at == len(codes)) | (codes[np.minimum(at, len(codes) - 1)] != added)
    added, at = added[fresh], at[fresh]
    codes = np.insert(codes, at, added)
    times = np.insert(times, at, flight_times(starts, goals, added // n, added % n, limits))
    return codes // n, codes % n, times


def _proved_bottleneck(starts, goals, start_tree, goal_tree, edges, matching, limits, top_speed, budget):
    """The candidates' bottleneck matching, with the dense problem's faster edges added from its
    Hall witness until the witness holds for every flight (or `budget` pairs were tested)."""
    n = len(starts)
    tested = 0
    while True:
        bound = matching.threshold
        witness = np.asarray(matching.witness, dtype=np.int64)
        if len(witness) == 0:
            return matching
        # The witness's side queries the other side's tree; edges are kept as (drone, goal).
        here, tree = (goals, start_tree) if matching.witness_is_columns else (starts, goal_tree)
        radius = bound * top_speed + 1e-9
        counts = tree.query_ball_point(here[witness], r=radius, return_length=True)
        tested += int(counts.sum())
        if tested > budget:
            return matching
        reached = np.asarray(matching.reached, dtype=np.int64)
        found = [
            _faster_outside(
                part, here, tree, radius, reached, matching.witness_is_columns, starts, goals, limits, bound
            )
            for part in _chunks(witness, counts, PAIRS_PER_QUERY)
        ]
        drone = np.concatenate([f[0] for f in found])
        goal = np.concatenate([f[1] for f in found])
        if len(drone) == 0:
            return matching
        edges = _merged(edges=edges, new=(drone, goal), starts=starts, goals=goals, limits=limits)
        matching = _core.bottleneck_matching(n, *edges, np.asarray(matching.col_of_row, dtype=np.int32))


def _chunks(vertices, counts, pairs):
    """Consecutive parts of `vertices` whose counts add up to about `pairs` each."""
    cuts = np.searchsorted(np.cumsum(counts), np.arange(pairs, int(np.sum(counts)), pairs), side="right")
    return [part for part in np.split(vertices, np.unique(cuts)) if len(part)]


def _faster_outside(witness, here, tree, radius, reached, witness_is_columns, starts, goals, limits, bound):
    """Edges (drones, goals) from the witness to the other side outside `reached`, faster than bound."""
    near = tree.query_ball_point(here[witness], r=radius)
    mine = np.repeat(witness, [len(p) for p in near])
    other = np.concatenate([np.asarray(p, dtype=np.int64) for p in near])
    outside = ~np.isin(other, reached)
    mine, other = mine[outside], other[outside]
    drone, goal = (other, mine) if witness_is_columns else (mine, other)
    faster = flight_times(starts, goals, drone, goal, limits) < bound
    return drone[faster], goal[faster]


def stacked_aware_assignment(starts, goals, limits, upper_starts, upper_goals, hold: float) -> np.ndarray:
    """Another assignment for dense formations: the least makespan of straight flights where a
    drone leaving an upper start of a stacked pair (it leaves last) or flying to an upper goal (it
    arrives first) counts `hold` seconds longer, ties broken by the least sum of squared distances;
    `upper_starts`, `upper_goals`: (n,) bool. Upper goals go to drones whose flights leave time
    to rest on them while the drones beneath arrive (dense; for the planner's last resort)."""
    n = len(starts)
    times = _flight_time_matrix(starts, goals, limits)
    times += hold * (np.asarray(upper_starts, float)[:, None] + np.asarray(upper_goals, float)[None, :])
    rows, cols = (a.ravel().astype(np.int32) for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    threshold = _core.bottleneck_matching(n, rows, cols, times.ravel()).threshold  # every pair an edge
    return _least_squares_among(starts, goals, times <= threshold)
