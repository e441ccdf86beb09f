"""Threads in the simulator through the Python API: the same run for every thread count (with the
profile's wind shape, so the wind-buffer metric too), and bad thread counts refused by name."""

import copy

import numpy as np
import pytest

import windres
from windres import sim
from windres.errors import InputError


def crossing_swarm(n=80, seed=5):
    rng = np.random.default_rng(seed)
    starts = np.column_stack([rng.uniform(0, 3, n), rng.uniform(0, 3, n), rng.uniform(0.5, 2.0, n)])
    goals = starts[rng.permutation(n)]
    return starts, goals


@pytest.mark.parametrize("controller", ["apf", "im"])
def test_run_is_the_same_for_every_thread_count(controller):
    starts, goals = crossing_swarm()
    runs = [
        sim.simulate(starts, goals, controller=controller, max_time=4.0, noise_std=0.1, seed=2, threads=t)
        for t in (1, 2, 3)
    ]
    assert runs[0].wind_time.sum() > 0  # drones did fly through each other's wind buffers
    for other in runs[1:]:
        np.testing.assert_array_equal(other.positions, runs[0].positions)
        np.testing.assert_array_equal(other.velocities, runs[0].velocities)
        np.testing.assert_array_equal(other.wind_time, runs[0].wind_time)
        assert other.collisions == runs[0].collisions
        assert other.min_separation == runs[0].min_separation


def test_plan_follower_run_is_the_same_for_every_thread_count():
    from windres.formations import demo_scenario

    starts, goals, arena = demo_scenario()
    problem = windres.Problem(starts, goals, profile="crazyflie21", arena=arena)
    timed = windres.plan(problem, assign="identity", smooth=False)  # straight flights, delayed
    naive = copy.deepcopy(timed)
    naive.start_times[:] = 0.0  # all at once: close passes to book
    for p in (timed, naive):
        one = sim.simulate(p, wind=True, noise_std=0.05, seed=1, threads=1)
        for t in (2, 4):
            other = sim.simulate(p, wind=True, noise_std=0.05, seed=1, threads=t)
            np.testing.assert_array_equal(other.positions, one.positions)
            np.testing.assert_array_equal(other.wind_time, one.wind_time)
            assert other.collisions == one.collisions
            assert other.min_separation == one.min_separation
    assert one.min_separation < 0.3  # the naive plan did bring drones close


def test_fly_references_uses_the_process_default_threads():
    starts, goals = crossing_swarm(70)
    s = np.linspace(0, 1, 201)[:, None, None]
    refs = starts[None] + s * (goals - starts)[None]
    try:
        sim.set_default_threads(1)
        one = sim.fly_references(refs, 0.01)
        sim.set_default_threads(2)
        two = sim.fly_references(refs, 0.01)
    finally:
        sim.set_default_threads(0)
    np.testing.assert_array_equal(one, two)
    assert np.abs(one - refs).max() > 1e-3  # the wind moved them


@pytest.mark.parametrize("bad", [-1, 1.5, "2", True])
def test_bad_thread_counts_are_refused(bad):
    starts, goals = crossing_swarm(4)
    with pytest.raises(InputError, match="threads must be a whole number >= 0"):
        sim.simulate(starts, goals, controller="apf", max_time=1.0, threads=bad)
    with pytest.raises(InputError, match="threads"):
        sim.set_default_threads(bad)
