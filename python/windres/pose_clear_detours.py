"""Pose-clear detours (docs/planner.md, "Pose-clear detours"): when no ordering of straight flights
exists, only the drones on must-fly-before cycles leave their straight lines, each for a standard
detour clear of every other drone's start and goal; everything is then scheduled with the same
delays and Algorithm 1.

Why it breaks the cycles: drone i must fly before j when j's flight meets i waiting at its start or
i's flight meets j on its goal. A path clear of every other drone's start and goal puts no such
demand on anyone, so the drones' remaining demands come from the straight flights left; the rounds
detour the drones still on cycles until none is left. Unlike the sequential construction, which
flies one drone at a time around the others, this scales with the drones on cycles (a dozen of
1,000 on the record-show bench's ground grid to sphere)."""

from __future__ import annotations

import numpy as np

from windres import _core
from windres.detours import DetouredFlights

# Rounds of detouring the drones still on cycles (each costs one look at the delays).
MAX_ROUNDS = 6
# Poses farther than this from a flight's line cannot meet it (m, beyond the clearance's reach).
SEARCH_MARGIN = 0.5


def drones_on_cycles(delays) -> np.ndarray:
    """Drones in a strongly connected component (of two or more) of the must-fly-before graph."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    n = delays.size
    pairs = delays.must_precede_pairs()
    if len(pairs) == 0:
        return np.zeros(0, dtype=int)
    graph = csr_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=True, connection="strong")
    return np.flatnonzero(np.bincount(label)[label] > 1)


class _PoseIndex:
    """Every drone's start and goal, for the poses near a flight."""

    def __init__(self, starts, goals, clearance, modes):
        from scipy.spatial import cKDTree

        self.points = np.vstack([starts, goals])
        self.owner = np.concatenate([np.arange(len(starts))] * 2)
        self.tree = cKDTree(self.points)
        self.reach = float(np.hypot(clearance.reach_xy, clearance.reach_z)) + SEARCH_MARGIN
        self.clearance = clearance
        self.modes = modes

    def around(self, d: int, a: np.ndarray, b: np.ndarray):
        """The other drones' poses that d's flight a -> b could meet, but those its own endpoints
        already clash with (no path avoids them), with their pair modes."""
        near = self.tree.query_ball_point((a + b) / 2, np.linalg.norm(b - a) / 2 + self.reach)
        points, modes = [], []
        for k in near:
            e = int(self.owner[k])
            if e == d:
                continue
            q, m = self.points[k], self.modes.of(d, e)
            if self.clearance.hover_clash(a, q, m) or self.clearance.hover_clash(b, q, m):
                continue
            points.append(q)
            modes.append(m)
        return np.array(points, dtype=float).reshape(-1, 3), modes


def plan_pose_clear(problem, goals, formation, modes, options, clearance, room, sample_dt) -> DetouredFlights | None:
    """Detour the drones on cycles until a schedule exists; None (and `formation` back on straight
    lines) when some drone on a cycle finds no pose-clear detour."""
    index = _PoseIndex(problem.starts, goals, clearance, modes)
    limits, dt = problem.profile.limits, formation.grid.dt
    low, high = (np.asarray(v, float) for v in room)
    tried, paths = set(), {}
    for _ in range(MAX_ROUNDS):
        cycle = [int(d) for d in drones_on_cycles(formation.delays(modes, options.exact_interval))]
        if not cycle:
            return _flights(problem, formation, formation.schedule(modes, options), paths)
        fresh = [d for d in cycle if d not in tried]
        if not fresh:
            break
        for d in fresh:
            tried.add(d)
            a, b = problem.starts[d], goals[d]
            hovers, hover_modes = index.around(d, a, b)
            waypoints = _core.find_path(clearance, a, b, hovers, hover_modes, low, high, False)
            if waypoints is not None and len(waypoints) > 2:
                path = _core.WaypointPath.step_aligned([np.asarray(w) for w in waypoints], limits, dt)
                formation.set_path(d, path, sample_dt)
                paths[d] = path
    for d in paths:  # give the formation back as it came
        formation.set_goal(d, goals[d])
    return None


def _flights(problem, formation, schedule, paths: dict) -> DetouredFlights:
    flights = {d: (np.array(p.waypoints, dtype=float), np.array(p.holds, dtype=float)) for d, p in paths.items()}
    steps = np.asarray(schedule.start_steps, dtype=np.int64)
    return DetouredFlights(flights, steps, schedule, sorted(paths), [], kind="pose-clear")
