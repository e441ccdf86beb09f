"""windres.plan / validate: real outcomes on real scenarios."""

from __future__ import annotations

import numpy as np
import pytest

import windres
from windres.formations import demo_scenario, ground_grid, ring


def sampled_safety_overlaps(plan, step=0.001):
    """Independent check: sample every `step` seconds and test the exact safety buffers pairwise."""
    from windres import _core

    profile = windres.load_profile(plan.profile)
    times = np.arange(0.0, plan.makespan + step, step)
    pos = plan.positions(times)
    vel = plan.velocities(times)
    r2 = 2 * profile.safety_radius + 0.6  # broad phase: buffers never reach further than this
    bad = []
    for k in range(len(times)):
        p = pos[k]
        d = np.linalg.norm(p[:, None, :] - p[None, :, :], axis=2)
        for i, j in zip(*np.nonzero(np.triu(d < r2, 1))):
            a = _core.BufferShape.safety(profile, p[i], vel[k, i])
            b = _core.BufferShape.safety(profile, p[j], vel[k, j])
            if a.overlaps(b):
                bad.append((times[k], i, j))
    return bad


def test_demo_plan_is_valid_and_not_trivial():
    s, g, arena = demo_scenario()
    problem = windres.Problem(s, g, arena=arena)
    straight = windres.plan(problem, assign="identity", smooth=False)
    paper = windres.plan(problem, assign="identity", detours=False)  # start times only, as the paper plans
    assert paper.extra["planner"]["smooth"] is None and paper.makespan == pytest.approx(straight.makespan)
    for plan in (straight, windres.plan(problem, assign="identity")):
        assert windres.validate(plan).valid
        assert windres.validate(plan, "partial").valid
        assert windres.validate(plan, "full", sample_dt=0.002).valid
        assert plan.makespan >= plan.extra["planner"]["lower_bound"] - 1e-9
        assert not sampled_safety_overlaps(plan, step=0.002)
    # Straight flights need delays; the default plan flies smooth trajectories because they end sooner.
    assert np.count_nonzero(straight.start_times) >= 3
    assert plan.extra["planner"]["smooth"]["straight_makespan"] == pytest.approx(straight.makespan)
    assert plan.makespan < straight.makespan
    bound = plan.extra["planner"]["lower_bound"]
    assert all(factor * bound < straight.makespan for factor, _ in plan.extra["planner"]["smooth"]["tried"])
    sync = windres.TimedPlan(
        straight.starts, straight.goals, np.zeros(plan.n), straight.pieces, profile=plan.profile, grid=plan.grid
    )
    assert sampled_safety_overlaps(sync, step=0.01), "the demo must be a scenario where a synchronised start collides"


def test_exact_refinement_shortens_the_demo_and_stays_valid():
    s, g, arena = demo_scenario()
    problem = windres.Problem(s, g, arena=arena)
    # The delays of straight flights are compared: no smooth trajectories in their place.
    exact = windres.plan(problem, assign="identity", smooth=False)
    assert windres.validate(exact, "full", sample_dt=0.001).valid
    # With tile-only delays (the paper) the grid's false positives make this show unplannable at
    # 10 cm cells; with 5 cm cells it plans, but never shorter than the refined plan.
    with pytest.raises(RuntimeError, match="no valid ordering"):
        windres.plan(problem, assign="identity", exact_interval=0.0)
    fine = windres.plan(problem, assign="identity", exact_interval=0.0, cell=0.05, smooth=False)
    assert windres.validate(fine, exact_interval=0.0).valid
    assert exact.makespan <= fine.makespan + 1e-9


def test_synchronous_crossing_collides_and_windres_fixes_it():
    # Pairs of drones cross in an X at the same height: flown all at once, each pair collides.
    starts, goals = [], []
    for k in range(3):
        y = 3.0 * k
        starts += [[0, y, 1.0], [2, y, 1.0]]
        goals += [[2, y + 2, 1.0], [0, y + 2, 1.0]]
    starts, goals = np.array(starts), np.array(goals)
    problem = windres.Problem(starts, goals)
    plan = windres.plan(problem, assign="identity", mode="partial", smooth=False)  # straight, delayed
    sync = windres.TimedPlan(
        plan.starts, plan.goals, np.zeros(problem.n), plan.pieces, profile=plan.profile, grid=plan.grid
    )
    assert sampled_safety_overlaps(sync, step=0.01), "the test scenario must really collide when synchronised"
    assert not windres.validate(sync, "partial").valid
    assert windres.validate(plan, "partial").valid
    assert not sampled_safety_overlaps(plan, step=0.001)
    assert np.count_nonzero(plan.start_times) > 0


def test_plan_keeps_start_rows_and_assigns_each_goal_once():
    s, g, arena = demo_scenario()
    plan = windres.plan(windres.Problem(s, g, arena=arena))
    np.testing.assert_allclose(plan.starts, s)
    assert sorted(plan.goal_index.tolist()) == list(range(len(g)))
    np.testing.assert_allclose(plan.goals, g[plan.goal_index])
    np.testing.assert_allclose(plan.positions([plan.makespan + 1])[0], plan.goals, atol=1e-9)
    np.testing.assert_allclose(plan.positions([0.0])[0], plan.starts, atol=1e-9)


def test_hungarian_minimises_sum_of_squares():
    rng = np.random.default_rng(0)
    s = ground_grid(9, spacing=0.5, z=0.5)
    g = ring(9, 1.5, centre=(0.5, 0.5, 1.5))[rng.permutation(9)]
    a = windres.plan(windres.Problem(s, g), mode="partial", assign="hungarian")
    b = windres.plan(windres.Problem(s, g), mode="partial", assign="identity")
    cost = lambda p: float(((p.goals - p.starts) ** 2).sum())  # noqa: E731
    assert cost(a) < cost(b)
    np.testing.assert_allclose(b.goals, g)


def test_same_seed_same_plan_and_seed_matters_only_through_search():
    s, g, arena = demo_scenario()
    p = windres.Problem(s, g, arena=arena)
    a, b = windres.plan(p, seed=3), windres.plan(p, seed=3)
    np.testing.assert_array_equal(a.start_times, b.start_times)
    assert a.to_json()["drones"] == b.to_json()["drones"]


def test_head_on_swap_without_detours_is_refused_naming_the_pair():
    problem = windres.Problem([[0, 0, 1], [3, 0, 1]], [[3, 0, 1], [0, 0, 1]])
    with pytest.raises(RuntimeError, match="drones 0 and 1"):
        windres.plan(problem, assign="identity", mode="partial", detours=False)


def test_full_mode_is_never_faster_than_partial():
    s, g, arena = demo_scenario()
    p = windres.Problem(s, g, arena=arena)
    # For one assignment (the demo's roles) full compatibility only adds constraints.
    assert (
        windres.plan(p, mode="full", assign="identity").makespan
        >= windres.plan(p, mode="partial", assign="identity").makespan - 1e-9
    )


def test_save_load_round_trip(tmp_path):
    s, g, arena = demo_scenario()
    plan = windres.plan(windres.Problem(s, g, arena=arena))
    path = tmp_path / "plan.json"
    plan.save(path)
    back = windres.TimedPlan.load(path)
    np.testing.assert_allclose(back.start_times, plan.start_times)
    times = np.linspace(0, plan.makespan, 77)
    np.testing.assert_allclose(back.positions(times), plan.positions(times))
    assert back.makespan == pytest.approx(plan.makespan)
    assert windres.validate(back).valid


def test_plan_file_is_readable_without_windres(tmp_path):
    """Evaluate the JSON's polynomials by hand, as a third-party reader would."""
    import json

    s, g, arena = demo_scenario()
    plan = windres.plan(windres.Problem(s, g, arena=arena))
    plan.save(tmp_path / "p.json")
    obj = json.loads((tmp_path / "p.json").read_text())
    assert obj["format"] == "windres.plan" and obj["version"] == 1
    d = obj["drones"][7]
    t = d["start_time"] + 0.6 * d["duration"]
    tau = t - d["start_time"]
    for piece in d["pieces"]:
        if tau <= piece["duration"]:
            x = sum(c * tau**k for k, c in enumerate(piece["x"]))
            z = sum(c * tau**k for k, c in enumerate(piece["z"]))
            break
        tau -= piece["duration"]
    expected = plan.positions([t])[0, 7]
    assert x == pytest.approx(expected[0]) and z == pytest.approx(expected[2])


def test_continuous_validation_agrees_on_real_collisions():
    starts = np.array([[0, 0, 1.0], [2, 0.05, 1.0]])
    goals = np.array([[2, 0.4, 1.0], [0, 0.45, 1.0]])
    plan = windres.plan(windres.Problem(starts, goals), assign="identity", mode="partial", smooth=False)
    sync = windres.TimedPlan(plan.starts, plan.goals, np.zeros(2), plan.pieces, profile=plan.profile, grid=plan.grid)
    exact = windres.validate(sync, "partial", sample_dt=0.001)
    assert exact.method == "continuous"
    assert not exact.valid and exact.violations[0].drones == (0, 1)
    assert windres.validate(plan, "partial", sample_dt=0.001).valid


def test_goal_swapping_shortens_a_scrambled_assignment():
    from windres.formations import random_formation

    rng = np.random.default_rng(5)
    s = random_formation(24, rng, (0, 0, 0.5), (5, 5, 3), 0.35)
    g = random_formation(24, rng, (0, 0, 0.5), (5, 5, 3), 0.35)
    problem = windres.Problem(s, g)
    fixed = windres.plan(problem, assign="identity", mode="partial")
    swapped = windres.plan(problem, method="swap", assign="identity", mode="partial")
    assert swapped.makespan < fixed.makespan
    assert swapped.extra["planner"]["swaps_kept"] > 0
    assert sorted(swapped.goal_index.tolist()) == list(range(24))
    np.testing.assert_allclose(swapped.goals, g[swapped.goal_index])
    assert windres.validate(swapped, "partial", sample_dt=0.002).valid
