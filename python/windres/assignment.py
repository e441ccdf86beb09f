"""Which goal each drone flies to: the bottleneck assignment of straight-line flight times (default),
the Hungarian assignment of squared distances (CAPT's), or the identity (fixed roles)."""
from __future__ import annotations

import numpy as np

from windres import _core
from windres.errors import InputError
from windres.options import ASSIGNMENTS

# Candidate goals per drone first tried by the bottleneck search (sparse; widened when needed).
NEAREST_GOALS = 32
# Edges within the candidates' bottleneck taken in full for the exact optimum (about 100 MB).
EXACT_EDGE_BUDGET = 4_000_000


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


def bottleneck_assignment(starts: np.ndarray, goals: np.ndarray, limits,
                          exact_edge_budget: int = EXACT_EDGE_BUDGET) -> np.ndarray:
    """Least makespan of straight flights (the slowest flight), ties broken by the least sum of
    squared flight times. Edges are sparse: each drone's nearest goals and each goal's nearest
    drones, widened until a perfect matching exists. Its bottleneck bounds the optimum; where the
    edges no slower than that bound number at most `exact_edge_budget` (found by a radius query,
    since a flight of time T spans at most T times the top speed), the matching is taken over all of
    them, so the result is exactly the dense problem's. Beyond (a show whose every flight is shorter
    than the slowest one, e.g. 16,000 drones from a ground grid to a sphere), it is the optimum over
    the nearest candidates (docs/planner.md, "Assignment")."""
    from scipy.spatial import cKDTree

    n = len(starts)
    start_tree, goal_tree = cKDTree(starts), cKDTree(goals)
    rows, cols, times, bound = _nearest_candidates(starts, goals, start_tree, goal_tree, limits)
    top_speed = float(np.hypot(limits.v_horizontal, limits.v_vertical))
    radius = bound * top_speed + 1e-9
    if int(goal_tree.count_neighbors(start_tree, radius)) <= exact_edge_budget:
        pairs = goal_tree.query_ball_point(starts, r=radius)
        rows = np.repeat(np.arange(n), [len(p) for p in pairs])
        cols = np.concatenate([np.asarray(p, dtype=int) for p in pairs])
        times = flight_times(starts, goals, rows, cols, limits)
        keep = times <= bound + 1e-12
        rows, cols, times = rows[keep], cols[keep], times[keep]
        bound = _threshold(rows, cols, times, n)
    keep = times <= bound + 1e-12
    return _least_squares_matching(rows[keep], cols[keep], times[keep], n)


def _nearest_candidates(starts, goals, start_tree, goal_tree, limits):
    """Edges drone -> goal among each side's k nearest of the other, k doubled until they hold a
    perfect matching; with their flight times and that matching's least bottleneck."""
    n = len(starts)
    k = min(n, NEAREST_GOALS)
    while True:
        _, near_goals = goal_tree.query(starts, k=k)
        _, near_starts = start_tree.query(goals, k=k)
        rows = np.concatenate([np.repeat(np.arange(n), k), np.asarray(near_starts).reshape(-1)])
        cols = np.concatenate([np.asarray(near_goals).reshape(-1), np.repeat(np.arange(n), k)])
        edges = np.unique(rows.astype(np.int64) * n + cols)
        rows, cols = edges // n, edges % n
        times = flight_times(starts, goals, rows, cols, limits)
        bound = _threshold(rows, cols, times, n)
        if bound is not None or k == n:
            return rows, cols, times, bound
        k = min(n, 2 * k)


def _has_perfect_matching(rows, cols, n) -> bool:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import maximum_bipartite_matching

    graph = csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
    return bool(np.all(maximum_bipartite_matching(graph, perm_type="column") >= 0))


def _threshold(rows, cols, times, n):
    """The least time T such that the edges no slower than T hold a perfect matching, or None.
    Every drone and every goal needs one edge, so the slowest of their fastest edges bounds T from
    below; on show formations it is T itself, and one matching proves it."""
    fastest_of_row, fastest_of_col = np.full(n, np.inf), np.full(n, np.inf)
    np.minimum.at(fastest_of_row, rows, times)
    np.minimum.at(fastest_of_col, cols, times)
    floor = max(fastest_of_row.max(), fastest_of_col.max())
    if not np.isfinite(floor):
        return None
    at_floor = times <= floor
    if _has_perfect_matching(rows[at_floor], cols[at_floor], n):
        return float(floor)
    if not _has_perfect_matching(rows, cols, n):
        return None
    values = np.unique(times[times > floor])
    lo, hi = 0, len(values) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        keep = times <= values[mid]
        if _has_perfect_matching(rows[keep], cols[keep], n):
            hi = mid
        else:
            lo = mid + 1
    return float(values[lo])


def _least_squares_matching(rows, cols, times, n) -> np.ndarray:
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching

    # +1 keeps zero-time edges (a drone already on its goal) stored; every matching has n edges,
    # so the shift does not change which one is least.
    graph = csr_matrix((times**2 + 1.0, (rows, cols)), shape=(n, n))
    r, c = min_weight_full_bipartite_matching(graph)
    out = np.empty(n, dtype=int)
    out[r] = c
    return out
