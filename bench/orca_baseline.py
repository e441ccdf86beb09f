"""ORCA (RVO2, the `pyrvo` package; bench-only) flying a planar transition, for the side-by-side in
bench_complete_planner.py: same drones at one height, agent radius = the safety radius, top speed
= the horizontal limit. ORCA agents change velocity instantly; `accel_limit` instead lets the
preferred velocity change no faster than the profile's horizontal acceleration, for a like-for-like
figure (ORCA may still pick a velocity away from the preferred one at once)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class OrcaRun:
    completed: bool
    makespan: float  # s until every agent is within `tolerance` of its goal
    min_distance: float  # closest centre distance of any two agents (m)
    radius: float

    @property
    def collisions(self) -> bool:
        return self.min_distance < 2 * self.radius - 1e-9


def fly_orca(
    starts,
    goals,
    radius: float,
    max_speed: float,
    accel_limit: float | None = None,
    dt: float = 0.02,
    max_time: float = 120.0,
    tolerance: float = 0.01,
) -> OrcaRun:
    import pyrvo

    starts, goals = np.asarray(starts, float)[:, :2], np.asarray(goals, float)[:, :2]
    sim = pyrvo.RVOSimulator()
    sim.set_time_step(dt)
    # neighbour distance, max neighbours, time horizons (agents, obstacles), radius, max speed
    sim.set_agent_defaults(2.0, 20, 2.0, 2.0, radius, max_speed)
    for p in starts:
        sim.add_agent((float(p[0]), float(p[1])))
    n = len(starts)
    pref = np.zeros((n, 2))
    min_distance, t = np.inf, 0.0
    while t < max_time:
        pos = np.array([[sim.get_agent_position(i).x, sim.get_agent_position(i).y] for i in range(n)])
        d = np.linalg.norm(pos[:, None] - pos[None], axis=2) + np.eye(n) * 1e9
        min_distance = min(min_distance, float(d.min()))
        to_goal = goals - pos
        dist = np.linalg.norm(to_goal, axis=1)
        if np.all(dist < tolerance):
            return OrcaRun(True, t, min_distance, radius)
        want = to_goal / np.maximum(dist, 1e-12)[:, None] * np.minimum(max_speed, dist / dt)[:, None]
        if accel_limit is not None:  # the preferred velocity may change by at most a * dt per step
            change = want - pref
            norm = np.linalg.norm(change, axis=1)
            want = pref + change * np.minimum(1.0, accel_limit * dt / np.maximum(norm, 1e-12))[:, None]
        pref = want
        for i in range(n):
            sim.set_agent_pref_velocity(i, (float(want[i, 0]), float(want[i, 1])))
        sim.do_step()
        t += dt
    return OrcaRun(False, t, min_distance, radius)
