"""Plan follower and the reactive baselines through windres.sim.simulate."""

import copy

import numpy as np
import pytest

import windres
from windres import sim
from windres.errors import InputError

STARTS = np.array([[0, 0, 1.0], [1.5, 0, 1.0], [0.75, -0.5, 1.0], [0, 0.75, 1.3]])
GOALS = np.array([[1.5, 1.5, 1.0], [0, 1.5, 1.0], [0.75, 2.0, 1.0], [1.5, 0.75, 1.3]])


@pytest.fixture(scope="module")
def crossing_plan():
    return windres.plan(windres.Problem(STARTS, GOALS), assign="identity", mode="partial", smooth=False)


def test_plan_follower_on_a_valid_plan_has_no_collisions_without_wind(crossing_plan):
    res = sim.simulate(crossing_plan, wind=False)
    assert res.collision_count == 0
    assert res.reached and not res.timed_out and not res.deadlock
    assert res.makespan == pytest.approx(crossing_plan.makespan, abs=0.05)
    # it really flew the plan: positions match the plan's polynomials
    times = res.times[res.times <= crossing_plan.makespan]
    assert np.abs(res.positions[: len(times)] - crossing_plan.positions(times)).max() < 0.01


def test_the_same_flights_without_the_schedule_collide(crossing_plan):
    naive = copy.deepcopy(crossing_plan)
    naive.start_times[:] = 0.0
    res = sim.simulate(naive, wind=False)
    assert res.collision_count >= 1
    assert res.min_separation < 2 * 0.065


def test_plan_follower_hovers_until_its_start_time(crossing_plan):
    res = sim.simulate(crossing_plan, wind=False)
    late = int(np.argmax(crossing_plan.start_times))
    t0 = crossing_plan.start_times[late]
    assert t0 > 0
    before = res.times < t0 - 1e-9
    assert np.abs(res.positions[before, late] - crossing_plan.starts[late]).max() < 1e-9


def test_plan_with_wind_reports_wind_time_and_stays_collision_free(crossing_plan):
    res = sim.simulate(crossing_plan, wind=True)
    assert res.collision_count == 0
    assert res.wind_time.shape == (4,)


def test_baselines_reach_goals_in_an_easy_scene():
    s = np.array([[0, 0, 1.0], [1, 0, 1.0], [0, 1, 1.0]])
    g = s + [0.5, 2.0, 0.2]
    for ctrl in ("im", "bvc", "apf"):
        res = sim.simulate(s, g, controller=ctrl)
        assert res.reached, ctrl
        assert res.collision_count == 0 and not res.deadlock, ctrl
        assert np.linalg.norm(res.positions[-1] - g, axis=1).max() < 0.1


def test_head_on_scene_counts_deadlocks_and_collisions():
    s = np.array([[0, 0, 1.0], [2, 0, 1.0]])
    g = s[::-1].copy()
    im = sim.simulate(s, g, controller="im", wind=False)
    assert im.deadlock and not im.reached and im.collision_count == 0
    bvc = sim.simulate(s, g, controller="bvc", wind=False, options={"sidestep_threshold": 0})
    assert bvc.deadlock and bvc.collision_count == 0
    apf_slow = sim.simulate(s, g, controller="apf", wind=False, options={"max_speed": 0.3})  # symmetric minimum
    assert apf_slow.deadlock and apf_slow.collision_count == 0
    apf_blind = sim.simulate(s, g, controller="apf", wind=False, options={"k_repulse": 0.0})
    assert apf_blind.collision_count == 1 and apf_blind.collisions[0].i == 0 and apf_blind.collisions[0].j == 1
    assert apf_blind.reached  # they fly through each other


def test_results_save_as_csv_and_json(tmp_path, crossing_plan):
    import json

    res = sim.simulate(crossing_plan)
    res.to_csv(tmp_path / "run.csv")
    res.to_json(tmp_path / "run.json")
    data = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    assert data.shape == (len(res.times) * 4, 8)
    meta = json.loads((tmp_path / "run.json").read_text())
    assert meta["collision_count"] == 0 and meta["makespan"] == pytest.approx(res.makespan)
    assert "makespan" in res.summary()


def test_bad_input_is_an_input_error():
    with pytest.raises(InputError):
        sim.simulate(np.zeros((2, 3)), np.zeros((3, 3)), controller="im")
    with pytest.raises(InputError):
        sim.simulate(np.zeros((2, 3)), np.zeros((2, 3)), controller="orca")
    with pytest.raises(ValueError):
        sim.simulate(np.zeros((1, 3)) + 1, np.ones((1, 3)), controller="apf", options={"k_repulse": -1})


def test_scripted_drone_replays_and_pushes_a_baseline_drone():
    # drone 1 replays a pass over drone 0 (which holds its goal with APF); drone 0 sinks, drone 1
    # follows its samples exactly
    t = np.arange(0, 3.0, 0.01)
    path = np.stack([-1.0 + t * (2.0 / 3.0), 0 * t, 1.3 + 0 * t], axis=1)
    starts = np.array([[0, 0, 1.0], path[0]])
    goals = np.array([[0, 0, 1.0], path[-1]])
    res = sim.simulate(
        starts,
        goals,
        controller="apf",
        scripted={1: path},
        options={"k_repulse": 0.0},
        max_time=3.0,
        stop_when_done=False,
    )
    k = min(len(res.times), len(path))
    assert np.abs(res.positions[:k, 1] - path[:k]).max() < 1e-9
    assert 1.0 - res.positions[:, 0, 2].min() > 0.01
    calm = sim.simulate(
        starts,
        goals,
        controller="apf",
        scripted={1: path},
        options={"k_repulse": 0.0},
        wind=False,
        max_time=3.0,
        stop_when_done=False,
    )
    assert abs(1.0 - calm.positions[:, 0, 2].min()) < 1e-9


def test_simulate_references_with_scripted_mask():
    refs = np.repeat(np.array([[[0, 0, 1.0], [0, 0, 0.7]]]), 200, axis=0)
    res = sim.simulate_references(refs, 0.01, scripted=[0])
    assert np.abs(res.positions[:, 0] - refs[0, 0]).max() < 1e-12
    assert res.positions[:, 1, 2].min() < 0.69
    with pytest.raises(InputError):
        sim.simulate_references(refs, 0.01, scripted=[5])
