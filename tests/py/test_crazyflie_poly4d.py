"""Poly4D packing, the trajectory-memory budget, embedded holds and refitting."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from windres.crazyflie import poly4d
from windres.crazyflie.export import plan_trajectories
from windres.crazyflie.refit import refit
from windres.errors import InputError
from windres.timed_plan import Piece, TimedPlan


def _random_piece(rng, duration=0.5):
    return Piece(duration, rng.normal(size=(4, 8)))


def _chain(n, duration=0.2):
    """n cubic pieces tracing a circle (continuous position and velocity)."""
    out = []
    for j in range(n):
        t = j * duration
        c = np.zeros((4, 8))
        c[0, :4] = [np.cos(t), -np.sin(t), -np.cos(t) / 2, np.sin(t) / 6]
        c[1, :4] = [np.sin(t), np.cos(t), -np.sin(t) / 2, -np.cos(t) / 6]
        c[2, 0] = 1.0
        out.append(Piece(duration, c))
    return out


def _plan(pieces_per_drone, start_times=None):
    n = len(pieces_per_drone)
    starts = np.array([poly4d.evaluate(ps, 0.0)[:3] for ps in pieces_per_drone])
    goals = np.array([poly4d.evaluate(ps, 1e9)[:3] for ps in pieces_per_drone])
    times = np.zeros(n) if start_times is None else np.asarray(start_times, float)
    return TimedPlan(starts, goals, times, pieces_per_drone)


def test_piece_layout_is_8_floats_per_axis_then_duration():
    c = np.arange(32, dtype=float).reshape(4, 8)
    raw = poly4d.pack_piece(Piece(1.5, c))
    assert len(raw) == poly4d.PIECE_BYTES == 132
    values = struct.unpack("<33f", raw)
    assert values[:8] == tuple(range(8))  # x^0..x^7
    assert values[24:32] == tuple(range(24, 32))  # yaw^0..yaw^7
    assert values[32] == 1.5
    assert poly4d.MAX_PIECES == 31 and poly4d.MEMORY_BYTES == 4096


def test_pack_unpack_round_trip_is_float32_exact():
    rng = np.random.default_rng(0)
    pieces = [_random_piece(rng) for _ in range(5)]
    back = poly4d.unpack_pieces(poly4d.pack_pieces(pieces))
    assert len(back) == 5
    for a, b in zip(pieces, back):
        np.testing.assert_array_equal(b.coeffs, a.coeffs.astype(np.float32).astype(float))
        assert b.duration == float(np.float32(a.duration))
    assert poly4d.pack_pieces(back) == poly4d.pack_pieces(pieces)


def test_evaluate_agrees_with_timed_plan_positions():
    pieces = _chain(4)
    plan = _plan([pieces], start_times=[0.7])
    for t in np.linspace(0, 2, 23):
        want = plan.positions([t])[0, 0]
        got = poly4d.evaluate(pieces, t - 0.7)[:3] if t >= 0.7 else plan.starts[0]
        np.testing.assert_allclose(got, want, atol=1e-12)


def test_31_pieces_fit_and_32_are_refused_with_drone_and_numbers():
    ok = _plan([_chain(31), _chain(32)])
    with pytest.raises(InputError) as exc:
        plan_trajectories(ok)
    msg = str(exc.value)
    assert msg.startswith("drone 1:") and "32 pieces (4224 bytes)" in msg and "4096 bytes" in msg
    trajs, reports = plan_trajectories(_plan([_chain(31)]))
    assert trajs[0].n_bytes == 31 * 132 <= 4096 and reports[0].max_error == 0.0


def test_embedded_hold_costs_one_piece_and_holds_the_start():
    plan = _plan([_chain(3), _chain(31)], start_times=[1.25, 0.0])
    traj = poly4d.drone_trajectory(plan, 0, embed_hold=True)
    assert traj.start_time == 0.0 and len(traj.pieces) == 4
    assert traj.pieces[0].duration == 1.25
    np.testing.assert_allclose(poly4d.evaluate(traj.pieces, 0.6)[:3], plan.starts[0])
    for t in (1.3, 1.6, 1.85):
        np.testing.assert_allclose(poly4d.evaluate(traj.pieces, t)[:3], plan.positions([t])[0, 0], atol=1e-12)
    # drone 1 starts at 0: no hold needed, so 31 pieces still fit
    plan_trajectories(plan, embed_hold=True)
    late = _plan([_chain(31)], start_times=[2.0])
    with pytest.raises(InputError, match="embedded start hold takes one piece"):
        plan_trajectories(late, embed_hold=True)


def test_refit_merges_pieces_with_a_bounded_reported_error():
    pieces = _chain(45)
    plan = _plan([pieces], start_times=[0.5])
    trajs, reports = plan_trajectories(plan, allow_refit=True, tolerance=0.005)
    assert len(trajs[0].pieces) == 31 and reports[0].n_pieces_in == 45
    assert 0 < reports[0].max_error <= 0.005
    total = sum(p.duration for p in pieces)
    assert sum(p.duration for p in trajs[0].pieces) == pytest.approx(total)
    ts = np.linspace(0, total, 500)
    err = max(np.linalg.norm(poly4d.evaluate(pieces, t)[:3] - poly4d.evaluate(trajs[0].pieces, t)[:3]) for t in ts)
    assert err <= reports[0].max_error + 1e-9
    # the refit is continuous in position and velocity at its own breakpoints
    new = trajs[0].pieces
    for a, b in zip(new[:-1], new[1:]):
        end = np.polynomial.polynomial.polyval(a.duration, a.coeffs.T)
        np.testing.assert_allclose(end, b.coeffs[:, 0], atol=1e-9)


def test_refit_refuses_when_the_error_would_exceed_the_tolerance():
    rng = np.random.default_rng(1)
    wild = [_random_piece(rng, 0.3) for _ in range(40)]  # discontinuous noise cannot be merged
    with pytest.raises(InputError, match=r"drone 0: 40 pieces .* off by up to"):
        plan_trajectories(_plan([wild]), allow_refit=True, tolerance=0.01)


def test_refit_of_a_smooth_polynomial_is_exact():
    c = np.zeros((4, 8))
    c[0, :4] = [0.0, 0.2, 0.1, -0.01]
    pieces = [Piece(4.0, c)]
    result = refit(pieces, 3)
    assert result.max_error < 1e-9
