"""Physics of the simulator through the Python API: hover, limits, downwash direction,
fly_references contract, hover_wind_speeds."""

import numpy as np
import pytest

from windres import sim
from windres.errors import InputError


def hover_refs(points, T=300):
    return np.repeat(np.asarray(points, float)[None], T, axis=0)


def test_hover_is_stable_without_wind():
    refs = hover_refs([[0, 0, 1.0], [0.02, 0, 0.7], [3, 3, 1]])
    out = sim.fly_references(refs, 0.01, wind=False)
    assert out.shape == refs.shape
    assert np.max(np.abs(out - refs)) < 1e-9


def test_drone_below_sinks_and_drone_above_does_not():
    refs = hover_refs([[0, 0, 1.0], [0, 0, 0.7]], T=200)
    out = sim.fly_references(refs, 0.01)
    below_sink = refs[:, 1, 2] - out[:, 1, 2]
    above_sink = refs[:, 0, 2] - out[:, 0, 2]
    assert below_sink.max() > 0.02  # pushed down by the upper drone's jet
    assert np.abs(above_sink).max() < 1e-3  # inflow above a rotor is negligible
    assert np.abs(out[:, :, :2] - refs[:, :, :2]).max() < 1e-9  # a vertical jet on axis pushes straight down


def test_sink_is_larger_closer_below():
    peaks = []
    for gap in (0.3, 0.6, 1.0, 3.5):
        refs = hover_refs([[0, 0, 4.5], [0, 0, 4.5 - gap]], T=150)
        out = sim.fly_references(refs, 0.01)
        peaks.append(float((refs[:, 1, 2] - out[:, 1, 2]).max()))
    assert peaks[0] > peaks[1] > peaks[2] > 0
    assert peaks[3] == 0.0  # beyond the jet's truncated reach (air slower than the cutoff speed)


def test_limits_are_never_exceeded_without_wind():
    prof = sim.sim_drone("crazyflie21")
    lim = prof.limits
    # a reference that asks for far more than the limits: jump 2 m sideways and 1 m up
    refs = hover_refs([[0, 0, 1.0]], T=600)
    refs[50:, 0] = [2.0, 0.0, 2.0]
    dt = 0.01
    out = sim.fly_references(refs, dt, wind=False)
    v = np.diff(out[:, 0], axis=0) / dt
    a = np.diff(v, axis=0) / dt
    assert np.linalg.norm(v[:, :2], axis=1).max() <= lim.v_horizontal + 1e-6
    assert np.abs(v[:, 2]).max() <= lim.v_vertical + 1e-6
    assert np.linalg.norm(a[:, :2], axis=1).max() <= lim.a_horizontal + 1e-6
    assert np.abs(a[:, 2]).max() <= lim.a_vertical + 1e-6
    assert np.linalg.norm(out[-1, 0] - [2, 0, 2]) < 0.02  # and it gets there


def test_fly_references_tracks_a_moving_reference_and_is_deterministic():
    T, dt = 400, 0.01
    t = np.arange(T) * dt
    refs = np.zeros((T, 2, 3))
    refs[:, 0] = np.stack([0.3 * t, 0 * t, 1 + 0 * t], 1)
    refs[:, 1] = np.stack([1.2 - 0.3 * t, 0 * t + 0.02, 0.75 + 0 * t], 1)
    out = sim.fly_references(refs, dt)
    assert np.allclose(out[0], refs[0])  # starts at the first sample
    err = np.linalg.norm(out - refs, axis=2)
    assert err[-50:].max() < 0.05  # tracking catches up after the start from rest
    assert (refs[:, 1, 2] - out[:, 1, 2]).max() > 0.01  # the lower drone dips when they pass
    assert np.array_equal(out, sim.fly_references(refs, dt))
    noisy1 = sim.fly_references(refs, dt, noise_std=0.5, seed=3)
    noisy2 = sim.fly_references(refs, dt, noise_std=0.5, seed=3)
    noisy3 = sim.fly_references(refs, dt, noise_std=0.5, seed=4)
    assert np.array_equal(noisy1, noisy2) and not np.array_equal(noisy1, noisy3)


def test_fly_references_with_coarse_samples_returns_the_sample_times():
    refs = hover_refs([[0, 0, 1.0], [0, 0, 0.6]], T=30)
    out = sim.fly_references(refs, 0.05)  # substeps internally
    assert out.shape == (30, 2, 3)
    fine = sim.fly_references(np.repeat(refs, 5, axis=0)[: 29 * 5 + 1], 0.01)
    assert np.allclose(out[:, 1, 2], fine[::5, 1, 2], atol=0.01)


def test_fly_references_rejects_bad_input():
    with pytest.raises(InputError):
        sim.fly_references(np.zeros((10, 3)), 0.01)
    with pytest.raises(InputError):
        sim.fly_references(np.zeros((10, 1, 3)), 0.0)


def test_hover_wind_speeds_shape_and_physics():
    heights = np.array([-1.5, -1.0, -0.5, -0.3, 0.0, 0.1])
    radii = np.array([0.0, 0.1, 0.3])
    w = sim.hover_wind_speeds("crazyflie21", heights, radii)
    assert w.shape == (6, 3)
    assert np.all(np.diff(w[:4, 0]) > 0)  # faster closer below the drone
    assert np.all(np.diff(w[:4], axis=1) <= 0)  # slower away from the axis
    assert w[5, 0] < 0.1 * w[3, 0]  # little air above the drone


def test_neighbour_skin_changes_the_rebuilds_not_the_run():
    rng = np.random.default_rng(8)
    starts = np.column_stack([rng.uniform(0, 3, 60), rng.uniform(0, 3, 60), rng.uniform(0.5, 2.0, 60)])
    goals = starts[rng.permutation(60)]
    runs = {
        skin: sim.simulate(starts, goals, controller="apf", max_time=3.0, neighbors="grid", neighbor_skin=skin)
        for skin in (0.0, 0.1, 0.4)
    }
    for skin in (0.1, 0.4):
        np.testing.assert_array_equal(runs[skin].positions, runs[0.0].positions)
        np.testing.assert_array_equal(runs[skin].wind_time, runs[0.0].wind_time)
    steps = len(runs[0.0].times) - 1
    assert runs[0.0].neighbor_builds == steps + 1  # no skin: every step and the final state
    assert runs[0.0].neighbor_builds > runs[0.1].neighbor_builds > runs[0.4].neighbor_builds > 0


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf"), "0.1", True])
def test_bad_neighbour_skin_is_refused(bad):
    with pytest.raises(InputError, match="neighbor_skin must be a finite number of metres >= 0"):
        sim.default_config(neighbor_skin=bad)
