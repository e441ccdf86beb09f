"""Smooth trajectories by sequential convex programming: the separation model covers the buffers,
solutions keep the profile's limits and end at rest on their goals, and an impossible horizon is
reported as such."""

from __future__ import annotations

import numpy as np
import pytest

import windres
from windres.smooth_trajectories import MAX_PIECES, SmoothTrajectories, separations

PROFILE = windres.load_profile("crazyflie21")
ROOM = (np.array([0.0, 0.0, 0.0]), np.array([5.0, 5.0, 3.0]))


def test_separation_cylinders_cover_the_buffers_at_rest_and_at_speed():
    partial, full = separations(PROFILE)
    safety = PROFILE.safety_shape
    assert partial.at(0.0) == pytest.approx((2 * safety.max_radius, safety.z_max - safety.z_min))
    for speed in (0.0, 0.5, 1.0):
        wind = PROFILE.wind_shape(speed)
        radius, half = full.at(speed)
        assert radius >= safety.max_radius + wind.max_radius - 1e-9
        assert half >= -wind.z_min + safety.z_max - 1e-9


def test_head_on_pair_passes_within_limits_and_ends_at_rest_on_its_goals():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    goals = starts[::-1].copy()
    programme = SmoothTrajectories(PROFILE, starts, goals, 3.6, full=True, room=ROOM)
    plan = programme.solve()
    assert plan is not None and plan.pieces <= MAX_PIECES
    np.testing.assert_allclose(plan.positions[:, 0], starts, atol=1e-9)
    np.testing.assert_allclose(plan.positions[:, -1], goals, atol=1e-6)
    np.testing.assert_allclose(plan.velocities[:, [0, -1]], 0.0, atol=1e-6)
    lim = PROFILE.limits
    assert np.linalg.norm(plan.velocities[..., :2], axis=-1).max() <= lim.v_horizontal * (1 + 1e-6)
    assert np.abs(plan.accelerations[..., 2]).max() <= lim.a_vertical * (1 + 1e-6)
    times = np.linspace(0, plan.horizon, 400)
    h = plan.horizon / plan.pieces
    k = np.minimum((times / h).astype(int), plan.pieces - 1)
    tau = (times - k * h)[None, :, None]
    pos = plan.positions[:, k] + plan.velocities[:, k] * tau + 0.5 * plan.accelerations[:, k] * tau**2
    gap = np.linalg.norm(pos[0, :, :2] - pos[1, :, :2], axis=1)
    assert gap.min() >= 2 * PROFILE.safety_radius  # they passed each other, not through


def test_a_horizon_too_short_for_the_limits_gives_no_plan():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    # 2 m at 1 m/s and 1 m/s^2 takes 3 s: no trajectory fits 2 s, whatever the other drone does.
    assert SmoothTrajectories(PROFILE, starts, starts[::-1].copy(), 2.0, full=True, room=ROOM).solve() is None
