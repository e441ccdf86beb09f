"""Smooth trajectories by sequential convex programming: the separation model covers the buffers,
solutions keep the profile's limits and end at rest on their goals, and an impossible horizon is
reported as such."""

from __future__ import annotations

import numpy as np
import pytest

import windres
from windres import smooth_trajectories
from windres.formations import random_formation
from windres.smooth_trajectories import MAX_PIECES, NEAR, SmoothTrajectories, separations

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


def test_a_warm_start_stretches_a_plan_to_another_horizon():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    goals = starts[::-1].copy()
    first = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve()
    warm = SmoothTrajectories(PROFILE, starts, goals, 3.6, full=True, room=ROOM, warm=first)
    assert warm.kin.K == first.pieces  # the same pieces, each shorter
    np.testing.assert_allclose(warm.initial(), first.accelerations * (4.0 / 3.6) ** 2)
    shorter = warm.solve()
    assert shorter is not None and shorter.horizon == pytest.approx(3.6)
    np.testing.assert_allclose(shorter.positions[:, -1], goals, atol=1e-6)


def test_a_horizon_too_short_for_the_limits_gives_no_plan():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    # 2 m at 1 m/s and 1 m/s^2 takes 3 s: no trajectory fits 2 s, whatever the other drone does.
    assert SmoothTrajectories(PROFILE, starts, starts[::-1].copy(), 2.0, full=True, room=ROOM).solve() is None


def _held(programme, positions, velocities):
    """Every sample of the programme at these positions and velocities (no stopping segments)."""
    samples = len(programme.kin.times)
    pos = np.broadcast_to(np.asarray(positions, float), (samples, programme.n, 3)).copy()
    vel = np.broadcast_to(np.asarray(velocities, float), (samples, programme.n, 3)).copy()
    return pos, vel, np.zeros((samples, programme.n))


def test_beneath_a_hovering_drone_the_separation_does_not_grow_with_the_lower_ones_speed():
    starts = np.array([[1.0, 2.5, 0.8], [3.0, 2.5, 1.8]])
    programme = SmoothTrajectories(PROFILE, starts, starts[::-1].copy(), 4.0, full=True, room=ROOM)
    _, full = separations(PROFILE)
    below = [[1.0, 2.5, 0.8], [1.0, 2.5, 1.8]]  # drone 0 one metre below drone 1
    hovering = programme.pairs.gaps(0, *_held(programme, below, [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]), [1])
    moving = programme.pairs.gaps(0, *_held(programme, below, [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]), [1])
    assert hovering[0, 0] == pytest.approx(1.0 - full.at(0.0)[1])  # the upper one's wind at rest
    assert moving[0, 0] == pytest.approx(1.0 - full.at(1.0)[1])
    level = [[1.0, 2.5, 0.8], [3.0, 2.5, 0.8]]
    gap = programme.pairs.gaps(0, *_held(programme, level, [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]), [1])
    assert gap[0, 0] == pytest.approx(2.0 - full.at(1.0)[0])  # level: either may be in the other's wind


def test_a_pair_closer_than_near_gets_a_row_per_end_of_the_moving_drones_stopping_segment():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    programme = SmoothTrajectories(PROFILE, starts, starts[::-1].copy(), 4.0, full=True, room=ROOM)
    _, full = separations(PROFILE)
    apart = full.at(0.0)[0] + 0.1  # within NEAR of the cylinder at rest
    pos, vel, kappa = _held(programme, [[1.0, 2.5, 1.5], [1.0 + apart, 2.5, 1.5]], [[0.5, 0, 0], [0, 0, 0]])
    kappa[:, 0] = 0.2  # drone 0 stops 0.1 m ahead, towards drone 1
    samples, weights, kappas, lows = programme.pairs.rows(0, pos, vel, kappa)
    at_rest = programme.pairs.rows(0, pos, np.zeros_like(vel), kappa)
    assert len(at_rest[0]) == len(kappa)  # one row per sample where the pair is within NEAR
    assert len(samples) == 2 * len(kappa) and sorted(kappas[len(kappa) :]) == [0.2] * len(kappa)
    np.testing.assert_allclose(weights, [[-1.0, 0.0, 0.0]] * len(samples))  # horizontal, away from drone 1
    # -x >= radius - x1 + margin: drone 0 (and its stopping point) stays that far short of drone 1.
    np.testing.assert_allclose(lows, full.at(0.5)[0] - (1.0 + apart) + programme.margin)
    shortfall = programme.pairs.shortfalls(pos, vel, kappa)
    assert shortfall[0, 0] == pytest.approx(full.at(0.5)[0] - (apart - 0.1))  # its stopping point is short


def test_the_pair_geometry_refuses_arrays_of_another_shape():
    starts = np.array([[1.0, 2.5, 1.5], [3.0, 2.5, 1.5]])
    programme = SmoothTrajectories(PROFILE, starts, starts[::-1].copy(), 4.0, full=True, room=ROOM)
    pos, vel, kappa = _held(programme, starts, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"positions must have shape \(\d+, 2, 3\)"):
        programme.pairs.rows(0, pos[:, :1], vel, kappa)


def test_the_drones_left_out_of_a_pair_check_clear_every_sample_by_more_than_near():
    # A dense random formation at the programme's first iterate: every pair the gap computation leaves out keeps a
    # gap beyond NEAR plus the margin at every sample, so it would have given no row.
    rng = np.random.default_rng(4)
    starts = random_formation(40, rng, (0.2, 0.2, 0.3), (3.0, 3.0, 2.4), 0.35)
    goals = random_formation(40, rng, (0.2, 0.2, 0.3), (3.0, 3.0, 2.4), 0.35)
    programme = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM)
    a = programme.initial()
    pos, vel = programme.states(a)
    kappa = programme._stopping_scale(vel)
    left_out = 0
    for i in range(programme.n):
        others = np.array([j for j in range(programme.n) if j != i])
        gaps = programme.pairs.gaps(i, pos, vel, kappa, others)
        kept = programme.pairs.near_drones(i, pos, vel, kappa)
        for column in np.flatnonzero(~np.isin(others, kept)):
            left_out += 1
            assert gaps[:, column].min() >= NEAR + programme.margin, (i, others[column])
    assert left_out > 0.2 * programme.n * (programme.n - 1)  # the check does leave pairs out


def test_the_upper_drone_of_stacked_goals_rests_on_its_goal_before_the_lower_one_arrives():
    # Goals 0.80 m apart, one above the other: clear at rest (the wind column reaches 0.785 m), not
    # once the upper drone moves; the upper one must arrive first.
    goals = np.array([[2.5, 2.5, 0.8], [2.5, 2.52, 1.6]])
    starts = np.array([[1.0, 2.5, 0.8], [4.0, 2.5, 1.6]])
    programme = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM)
    assert programme.holds[0] == (0.0, 0.0)
    assert programme.holds[1] == (0.0, pytest.approx(0.5))
    plan = programme.solve()
    assert plan is not None
    h = plan.horizon / plan.pieces
    resting = [k for k in range(plan.pieces + 1) if (plan.pieces - k) * h <= 0.5 + 1e-9]
    np.testing.assert_allclose(plan.positions[1, resting], np.repeat(goals[1:], len(resting), axis=0), atol=1e-6)
    np.testing.assert_allclose(plan.velocities[1, resting], 0.0, atol=1e-6)


def test_a_hold_never_leaves_a_drone_less_time_than_its_own_flight():
    goals = np.array([[2.5, 2.5, 0.8], [2.5, 2.52, 1.6]])
    starts = np.array([[1.0, 2.5, 0.8], [0.5, 2.5, 1.6]])  # the upper drone's flight: 2 m
    flight = float(windres._core.straight_line_durations(starts, goals, PROFILE.limits)[1])
    programme = SmoothTrajectories(PROFILE, starts, goals, flight / 0.98 + 0.2, full=True, room=ROOM)
    assert 0.0 < programme.holds[1][1] < 0.5
    assert programme.horizon - programme.holds[1][1] >= 1.02 * flight / 0.98 - 1e-9


def test_a_horizon_stalls_when_its_worst_shortfall_stops_shrinking_also_once_it_is_clear():
    programme = SmoothTrajectories(PROFILE, np.zeros((1, 3)), np.ones((1, 3)), 4.0, full=True)
    assert not programme._stalled([0.05, 0.04, 0.03, 0.02, 0.01])
    assert programme._stalled([0.0008, 0.0007, 0.0007, 0.0007, 0.0007])
    assert programme._stalled([-0.0176, -0.0174, -0.0174, -0.0175, -0.0174])  # never ended before


def _twelve_crossing(seed: int = 8):
    rng = np.random.default_rng(seed)
    low, high = (0.5, 0.5, 1.0), (3.5, 3.5, 2.0)
    return random_formation(12, rng, low, high, 0.4), random_formation(12, rng, low, high, 0.4)


def test_an_iterate_the_exact_check_accepts_ends_the_horizon():
    starts, goals = _twelve_crossing()
    asked = []
    accepted = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve(
        accept=lambda plan: asked.append(plan.sweeps) or True
    )
    assert asked == [2] and accepted.accepted and accepted.sweeps == 2
    plain = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve()
    assert not plain.accepted and plain.sweeps == 3  # sweeps on until every pair clears by ACCEPT of the margin


def test_an_iterate_a_little_short_of_clear_is_offered_to_the_exact_check(monkeypatch):
    starts, goals = _twelve_crossing()  # worst shortfall 14.65 cm after the first sweep, clear after the second

    def asked_at(offer_short):
        monkeypatch.setattr(smooth_trajectories, "OFFER_SHORT", offer_short)
        asked = []
        SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve(
            accept=lambda plan: asked.append(plan.sweeps) or True
        )
        return asked

    assert asked_at(0.15) == [1]  # within OFFER_SHORT: the exact check decides
    assert asked_at(0.14) == [2]  # further short: not asked


def test_iterates_the_check_refuses_leave_the_outcome_as_without_it():
    starts, goals = _twelve_crossing()
    refused = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve(accept=lambda plan: False)
    plain = SmoothTrajectories(PROFILE, starts, goals, 4.0, full=True, room=ROOM).solve()
    assert not refused.accepted and refused.sweeps == plain.sweeps
    np.testing.assert_array_equal(refused.accelerations, plain.accelerations)
