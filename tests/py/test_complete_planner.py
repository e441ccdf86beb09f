"""The complete planner: compatibility per pair (auto mode), detours and parking where start times
cannot help, the bottleneck assignment; every plan re-checked by the sampling validator."""

from __future__ import annotations

import json
import re
from itertools import permutations
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import ground_grid_to_sphere, write_csv

import windres
from windres import _core
from windres.assignment import assign_goals, bottleneck_assignment, flight_times, stacked_aware_assignment
from windres.detours import clearance_of
from windres.formations import random_formation
from windres.options import grid_spec

ROOM = (0, 0, 0, 5, 5, 3)


def line_swap(n=10):
    line = np.array([[0.5 + 0.4 * i, 2.0, 1.5] for i in range(n)])
    return line, line[::-1].copy()


def cycle():
    tri = np.array([[1.0, 1.0, 1.5], [2.0, 1.0, 1.5], [1.5, 1.8, 1.5]])
    return tri, tri[[1, 2, 0]]


def parked_on_path():
    # Drone 1 stays where it is, on drone 0's straight line.
    return np.array([[1.0, 2.0, 1.5], [2.0, 2.0, 1.5]]), np.array([[3.0, 2.0, 1.5], [2.0, 2.0, 1.5]])


def stacked():
    # Three drones 0.5 m above each other: each hovers in the wind of the one above, at the start and the goal.
    s = np.array([[1.0, 1.0, 1.0], [1.0, 1.0, 1.5], [1.0, 1.0, 2.0]])
    return s, s + [2.0, 2.0, 0.0]


def room_scene(seed: int):
    """bench_complete_planner.py's random room transition of this seed: 5-40 drones, 0.35 m apart."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 41))
    low, high = (0.0, 0.0, 0.3), (5.0, 5.0, 3.0)
    return random_formation(n, rng, low, high, 0.35), random_formation(n, rng, low, high, 0.35)


def dense_scene(seed: int):
    """bench_complete_planner.py's random 100-drone transition of this seed in the 4.8 x 4.8 x 2.4 m box."""
    rng = np.random.default_rng(1000 + seed)
    low, high = (0.2, 0.2, 0.3), (4.8, 4.8, 2.4)
    return random_formation(100, rng, low, high, 0.35), random_formation(100, rng, low, high, 0.35)


def assert_flyable(plan, sample_dt=0.002):
    """Valid on the grid and under exact geometry sampled every sample_dt, in the plan's own mode."""
    assert windres.validate(plan).valid
    exact = windres.validate(plan, sample_dt=sample_dt)
    assert exact.valid, exact.first_violation
    np.testing.assert_allclose(plan.positions([plan.makespan + 0.5])[0], plan.goals, atol=1e-9)
    np.testing.assert_allclose(plan.positions([0.0])[0], plan.starts, atol=1e-9)


@pytest.mark.parametrize("scene", [line_swap, cycle, parked_on_path])
def test_transitions_start_times_cannot_solve_fly_smooth_trajectories(scene):
    s, g = scene()
    problem = windres.Problem(s, g, arena=ROOM)
    with pytest.raises(RuntimeError, match="no valid ordering exists: .*drones .*allow detours"):
        windres.plan(problem, assign="identity", detours=False)
    plan = windres.plan(problem, assign="identity")
    info = plan.extra["planner"]
    assert info["smooth"] is not None, "the scene must need what it tests"
    assert plan.makespan == pytest.approx(info["smooth"]["horizon"])
    assert plan.makespan <= 1.3 * info["lower_bound"] + 1e-9  # the horizons tried go no further for these
    assert_flyable(plan)
    assert all(len(pieces) <= 31 for pieces in plan.pieces)  # the Crazyflie's trajectory memory
    speeds = np.linalg.norm(plan.velocities(np.arange(0, plan.makespan, 0.01))[:, :, :2], axis=2)
    assert speeds.max() <= 1.0 + 1e-6


def test_the_first_valid_horizon_is_refined_from_its_own_trajectories():
    s, g = line_swap()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity")
    info = plan.extra["planner"]
    tried = info["smooth"]["tried"]
    first = next(factor for factor, outcome in tried if outcome == "valid")
    refined = [factor for factor, outcome in tried if outcome == "valid (refined)"]
    assert refined and min(refined) < first, tried
    assert plan.makespan == pytest.approx(min(refined) * info["lower_bound"])
    assert_flyable(plan)


def test_a_smooth_plan_the_millisecond_check_refuses_gives_way_to_the_next_longer_valid_horizon(monkeypatch):
    # The 10 ms check can miss a clash shorter than its period (the dense bench's seed 1 had one);
    # here the shortest valid horizon is made to fail the final check.
    import windres.planner as planner

    real, refused = planner.validate, []

    def validate(plan, **kwargs):
        if kwargs.get("sample_dt") == 0.001 and not refused:
            refused.append(plan.makespan)
            return SimpleNamespace(valid=False)
        return real(plan, **kwargs)

    monkeypatch.setattr(planner, "validate", validate)
    s, g = line_swap()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity")
    tried = plan.extra["planner"]["smooth"]["tried"]
    valid = sorted(factor for factor, outcome in tried if outcome.startswith("valid"))
    assert len(valid) >= 2 and refused == [pytest.approx(valid[0] * plan.extra["planner"]["lower_bound"])]
    assert [valid[0], "exact check failed at 1 ms"] in tried
    assert plan.makespan == pytest.approx(valid[1] * plan.extra["planner"]["lower_bound"])
    assert_flyable(plan, sample_dt=0.001)


@pytest.mark.parametrize("scene, needs", [(line_swap, "parked"), (cycle, "parked"), (parked_on_path, "detoured")])
def test_the_sequential_construction_detours_and_parks(scene, needs):
    s, g = scene()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity", smooth=False)
    assert plan.extra["planner"]["smooth"] is None
    assert plan.extra["planner"][f"{needs}_drones"], "the scene must need what it tests"
    assert_flyable(plan)
    for i in plan.paths:  # detoured drones rest at every waypoint and fly within the profile's limits
        assert len(plan.pieces[i]) <= 31
    speeds = np.linalg.norm(plan.velocities(np.arange(0, plan.makespan, 0.01))[:, :, :2], axis=2)
    assert speeds.max() <= 1.0 + 1e-6


@pytest.mark.parametrize("smooth", [True, False])
def test_detoured_plan_flies_in_the_simulator_without_collision(smooth):
    s, g = line_swap()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity", smooth=smooth)
    run = windres.simulate(plan)
    assert run.collision_count == 0
    assert run.min_separation > 2 * windres.load_profile("crazyflie21").safety_radius


def side_by_side_goals():
    # Goals 0.22 m apart at one height: clear at rest, but whichever drone arrives second enters the
    # other's wind buffer (any motion grows the buffers).
    return np.array([[1.0, 1.0, 1.0], [4.0, 4.0, 1.0]]), np.array([[2.5, 2.5, 1.0], [2.72, 2.5, 1.0]])


@pytest.mark.parametrize(
    "scene, refusal, relaxed, reason",
    [
        (
            stacked,
            r"drone 0 hovers inside drone 1's wind buffer at the start",
            [[0, 1], [1, 2]],
            "wind buffer at the start",
        ),
        (
            side_by_side_goals,
            r"drones 0 and 1 hover so close at the goal row that whichever arrives at its goal second enters the "
            r"other's wind buffer",
            [[0, 1]],
            "arrives at its goal second",
        ),
    ],
)
def test_poses_no_schedule_keeps_apart_relax_only_their_pairs_in_auto_mode_and_full_mode_refuses(
    scene, refusal, relaxed, reason
):
    s, g = scene()
    problem = windres.Problem(s, g, arena=ROOM)
    with pytest.raises(
        RuntimeError, match=r"full compatibility is impossible for drones 0 and 1: " + refusal + r" .*use --mode auto"
    ):
        windres.plan(problem, assign="identity", mode="full")
    plan = windres.plan(problem, assign="identity")
    assert [r["drones"] for r in plan.relaxed] == relaxed
    assert reason in plan.relaxed[0]["reason"]
    report = windres.validate(plan)
    assert report.valid and report.relaxed == plan.relaxed
    assert_flyable(plan)
    if scene is stacked:
        assert not windres.validate(plan, "full").valid  # the relaxed pairs do meet wind buffers


def _stacked_goals_with_room(room: float):
    """Two drones flying to goals one above the other, the lower one `room` (m) below the upper
    one's wind buffer at rest (by exact geometry)."""
    s = np.array([[1.0, 1.0, 1.0], [4.0, 4.0, 2.0]])
    problem = windres.Problem(s, s + [[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]], arena=ROOM)
    clearance = clearance_of(problem.profile, grid_spec(0.1, 0.1), 0.02)
    lower = np.array([2.5, 2.5, 1.0])
    inside, outside = 0.0, 2.0  # heights of the upper drone above the lower one
    for _ in range(40):
        middle = 0.5 * (inside + outside)
        clash = clearance.hover_clash(lower, lower + [0.0, 0.0, middle], _core.Compatibility.FULL)
        inside, outside = (middle, outside) if clash else (inside, middle)
    return s, np.array([lower, lower + [0.0, 0.0, outside + room]]), clearance


def test_auto_mode_relaxes_a_pair_its_poses_leave_under_a_centimetre_of_room_and_full_mode_does_not():
    from windres.relaxation import POSE_ROOM, wind_bound_pairs

    s, g, clearance = _stacked_goals_with_room(0.3 * POSE_ROOM)
    assert wind_bound_pairs(g, clearance, "goal") == []  # clear at rest: full mode holds it to full
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity")
    assert [r["drones"] for r in plan.relaxed] == [[0, 1]]
    assert "drone 0 hovers within 1 cm of drone 1's wind buffer at the goal" in plan.relaxed[0]["reason"]
    assert windres.validate(plan).valid
    s, g, _ = _stacked_goals_with_room(3 * POSE_ROOM)
    assert windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity").relaxed == []


def test_the_upper_of_a_close_goal_pair_arrives_first():
    # The upper goal 0.76 m above and 0.2 m beside the lower one: the upper drone cannot arrive beside
    # the lower one without blowing on it; the lower one can arrive under the upper one. The lower
    # drone's flight is the shorter, so without the order it would arrive first.
    s = np.array([[2.5, 1.0, 1.0], [2.7, 4.5, 2.5]])
    g = np.array([[2.5, 2.5, 1.0], [2.7, 2.5, 1.76]])
    problem = windres.Problem(s, g, arena=ROOM)
    clearance = clearance_of(problem.profile, grid_spec(0.1, 0.1), 0.02)
    full = _core.Compatibility.FULL
    assert not clearance.arrival_clear(g[1], g[0], full) and clearance.arrival_clear(g[0], g[1], full)
    plan = windres.plan(problem, assign="identity")
    assert plan.relaxed == []
    assert_flyable(plan)
    times = np.arange(0.0, plan.makespan + 0.01, 0.01)
    arrived = np.linalg.norm(plan.positions(times) - g, axis=2) < 1e-6
    first_arrival = [times[np.argmax(arrived[:, i])] for i in range(2)]
    assert first_arrival[1] < first_arrival[0]


def test_close_goal_pairs_no_longer_leave_the_construction_without_an_order():
    # A random scene (bench/bench_complete_planner.py, fixed roles, seed 43) that the construction
    # refused while it did not know which of two close goals must be taken first.
    plan = windres.plan(windres.Problem(*room_scene(43), arena=ROOM), assign="identity", smooth=False)
    assert plan.extra["planner"]["detoured_drones"], "the scene must need what it tests"
    assert_flyable(plan)


def test_when_the_tie_broken_assignments_leave_no_room_the_untied_bottleneck_matching_plans(monkeypatch):
    # bench/bench_complete_planner.py, interchangeable drones, seed 183: the bottleneck assignment's
    # tie-break and the Hungarian assignment leave three drones no clear path to their goals, where
    # auto mode does not relax the pairs its poses leave under a centimetre of room (as it did not
    # before relaxation.POSE_ROOM; relaxing those gives the tie-broken assignment room).
    from windres import relaxation

    monkeypatch.setattr(relaxation, "POSE_ROOM", 0.0)
    rng = np.random.default_rng(183)
    n = int(rng.integers(5, 41))
    s, g = (random_formation(n, rng, (0.0, 0.0, 0.3), (5.0, 5.0, 3.0), 0.35) for _ in range(2))
    problem = windres.Problem(s, g, arena=ROOM)
    tied = bottleneck_assignment(s, g, problem.profile.limits)
    with pytest.raises(RuntimeError, match="no room for the detours"):
        windres.plan(windres.Problem(s, g[tied], arena=ROOM), assign="identity", smooth=False)
    plan = windres.plan(problem, smooth=False)
    assert plan.extra["planner"]["assignment_used"] == "bottleneck"
    assert_flyable(plan)


def test_when_every_assignment_within_the_bound_leaves_no_room_the_stacked_aware_one_is_tried(
    monkeypatch, tmp_path, capsys
):
    # The dense 100-drone bench's seed 11 before relaxation.POSE_ROOM (minutes to plan): the
    # tie-broken, Hungarian and untied assignments closed goals in; here those three are made to
    # fail the same way.
    import windres.planner as planner

    s, g = parked_on_path()
    tried = []
    real = planner._attempt

    def attempt(context, index, name, straight=None):
        tried.append(name)
        if name != "stacked-aware":
            raise RuntimeError("no room for the detours: drone 1 finds no clear path to its goal")
        return real(context, index, name, straight)

    s, g = np.vstack([s, [[4.5, 4.5, 1.0]]]), np.vstack([g, [[4.5, 4.0, 1.0]]])  # a third drone, far away
    limits = windres.load_profile("crazyflie21").limits
    within = [bottleneck_assignment(s, g, limits, tie_break=t).tolist() for t in (True, False)]
    other = next(
        np.array(p)
        for p in permutations(range(3))
        if list(p) not in within + [assign_goals(s, g, "hungarian").tolist()]
    )
    monkeypatch.setattr(planner, "_attempt", attempt)
    monkeypatch.setattr(planner, "_stacked_aware", lambda c: other)
    plan = windres.plan(windres.Problem(s, g, arena=ROOM))
    assert tried[-1] == "stacked-aware" and "bottleneck" in tried
    assert plan.extra["planner"]["assignment_used"] == "stacked-aware"
    assert_flyable(plan)
    # The command line says which assignment was flown when it is not the one asked for.
    from windres.cli import main

    write_csv(tmp_path / "s.csv", s)
    write_csv(tmp_path / "g.csv", g)
    code = main(["plan", str(tmp_path / "s.csv"), str(tmp_path / "g.csv"), "-o", str(tmp_path / "p.json")])
    out = capsys.readouterr().out
    assert code == 0 and "(auto compatibility, bottleneck assignment, the stacked-aware one flown:" in out, out


def test_the_stacked_aware_assignment_is_the_least_makespan_of_held_flights():
    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(5)
    n = 6
    s, g = rng.uniform(0, 5, (n, 3)), rng.uniform(0, 5, (n, 3))
    upper_starts, upper_goals = rng.random(n) < 0.4, rng.random(n) < 0.4
    rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    held = flight_times(s, g, rows.ravel(), cols.ravel(), limits).reshape(n, n)
    held += 0.5 * (upper_starts[:, None] + upper_goals[None, :])
    best = min(max(held[i, p[i]] for i in range(n)) for p in permutations(range(n)))
    got = stacked_aware_assignment(s, g, limits, upper_starts, upper_goals, 0.5)
    assert sorted(got) == list(range(n))
    assert held[np.arange(n), got].max() == pytest.approx(best)
    plain = bottleneck_assignment(s, g, limits)
    assert held[np.arange(n), plain].max() >= best  # the plain one does not see the holds


def _upper_goal_to_the_slowest_flight():
    """Goal 0 is 0.80 m above goal 1 (stacked: its drone must arrive first and hold). Drone 2's
    4.0 s flight is the bottleneck; within it the least squared distances give goal 0 to drone 0,
    whose 3.8 s flight leaves it no time to hold, and goal 1 to drone 1 beside it."""
    starts = np.array([[0.2, 1.0, 1.6], [3.5, 1.02, 0.8], [0.5, 4.5, 1.2]])
    goals = np.array([[3.0, 1.0, 1.6], [3.0, 1.02, 0.8], [3.5, 4.5, 1.2]])
    return windres.Problem(starts, goals, arena=ROOM)


def test_smooth_trajectories_first_fly_the_assignment_that_leaves_upper_goals_time_to_hold():
    import windres.planner as planner

    problem = _upper_goal_to_the_slowest_flight()
    plain = bottleneck_assignment(problem.starts, problem.goals, problem.profile.limits)
    np.testing.assert_array_equal(plain, [0, 1, 2])
    context = SimpleNamespace(problem=problem, base=_core.Compatibility.FULL, pose_pairs=([], []))
    tried = list(planner._smooth_goals(context, plain, "bottleneck"))
    assert [name for name, _ in tried] == ["stacked-aware", "bottleneck"]
    np.testing.assert_array_equal(tried[0][1], [1, 0, 2])  # the upper goal to the drone beside it
    assert [name for name, _ in planner._smooth_goals(context, plain, "identity")] == ["identity"]
    partial = SimpleNamespace(problem=problem, base=_core.Compatibility.PARTIAL, pose_pairs=([], []))
    assert [name for name, _ in planner._smooth_goals(partial, plain, "bottleneck")] == ["bottleneck"]
    apart = windres.Problem(problem.starts, problem.goals + [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    unstacked = SimpleNamespace(problem=apart, base=_core.Compatibility.FULL, pose_pairs=([], []))
    assert [name for name, _ in planner._smooth_goals(unstacked, plain, "bottleneck")] == ["bottleneck"]


def test_each_stacked_aware_hold_gives_smooth_trajectories_its_own_goals_before_the_bottleneck_ones():
    import windres.planner as planner

    starts, goals = dense_scene(1)
    problem = windres.Problem(starts, goals)
    plain = bottleneck_assignment(starts, goals, problem.profile.limits)
    context = SimpleNamespace(problem=problem, base=_core.Compatibility.FULL, pose_pairs=([], []))
    tried = list(planner._smooth_goals(context, plain, "bottleneck"))
    assert [name for name, _ in tried] == ["stacked-aware"] * len(planner.STACKED_SMOOTH_HOLDS) + ["bottleneck"]
    uppers = planner._stacked_uppers(context)
    for (_, index), hold in zip(tried, planner.STACKED_SMOOTH_HOLDS):
        expected = stacked_aware_assignment(starts, goals, problem.profile.limits, *uppers, hold)
        np.testing.assert_array_equal(index, expected)
    assert not np.array_equal(tried[0][1], tried[1][1])  # the holds give this scene two assignments


def test_a_dense_hundred_drones_fly_shorter_to_the_stacked_aware_goals(monkeypatch):
    """bench_complete_planner.py's dense 100-drone scene 4: smooth trajectories to the bottleneck
    goals end 1.17x the bottleneck bound, those to the stacked-aware goals 1.04x."""
    import windres.planner as planner

    problem = windres.Problem(*dense_scene(4))
    plan = windres.plan(problem)
    assert plan.extra["planner"]["assignment_used"] == "stacked-aware"
    assert windres.validate(plan, sample_dt=0.005).valid
    monkeypatch.setattr(planner, "_smooth_goals", lambda c, index, assign: iter([(assign, index)]))
    bottleneck = windres.plan(problem)
    assert bottleneck.extra["planner"]["assignment_used"] == "bottleneck"
    assert plan.makespan < bottleneck.makespan


def test_a_stacked_aware_smooth_plan_that_ends_late_is_compared_with_the_bottleneck_goals(monkeypatch):
    """bench_complete_planner.py's room scene 153 (30 interchangeable drones): smooth trajectories
    to the stacked-aware goals end 1.28x the bottleneck bound, to the bottleneck goals 1.04x."""
    import windres.planner as planner

    problem = windres.Problem(*room_scene(153), arena=ROOM)
    plan = windres.plan(problem)
    info = plan.extra["planner"]
    assert info["assignment_used"] == "bottleneck" and info["smooth"] is not None
    assert plan.makespan <= 1.10 * info["lower_bound"]
    assert_flyable(plan, sample_dt=0.001)
    monkeypatch.setattr(planner, "STACKED_KEEP_WITHIN", np.inf)  # keep whatever the stacked-aware goals give
    stacked = windres.plan(problem)
    assert stacked.extra["planner"]["assignment_used"] == "stacked-aware"
    assert plan.makespan < stacked.makespan


def _pose_clear(problem, goals):
    from windres.detours import room_of
    from windres.grid_resolution import resolve
    from windres.pose_clear_detours import plan_pose_clear

    res = resolve(problem.starts, goals, problem.profile.limits, None, None)
    grid = grid_spec(res.cell, res.dt)
    formation = _core.Formation(problem.profile, problem.starts, goals, grid, 1)
    modes = _core.PairModes(_core.Compatibility.FULL)
    options = _core.ScheduleOptions(40, 5, 0, True, 0.02)
    clearance = clearance_of(problem.profile, grid, 0.02)
    flights = plan_pose_clear(
        problem, goals, formation, modes, options, clearance, room_of(problem), formation.check_interval(0.02)
    )
    return flights, formation, modes


def test_drones_on_cycles_are_those_that_must_fly_before_each_other():
    from windres.pose_clear_detours import drones_on_cycles

    s, g = parked_on_path()
    s = np.vstack([s, [[4.5, 4.5, 1.0]]])  # a third drone far away, on no cycle
    g = np.vstack([g, [[4.5, 4.0, 1.0]]])
    problem = windres.Problem(s, g, arena=ROOM)
    formation = _core.Formation(problem.profile, s, g, grid_spec(0.1, 0.1), 1)
    delays = formation.delays(_core.PairModes(_core.Compatibility.FULL), 0.02)
    assert drones_on_cycles(delays).tolist() == [0, 1]


def test_pose_clear_detours_take_only_the_drones_on_cycles_round_the_others_poses():
    s, g = parked_on_path()
    problem = windres.Problem(s, g, arena=ROOM)
    flights, formation, modes = _pose_clear(problem, g)
    assert flights is not None and flights.kind == "pose-clear"
    assert flights.detoured == [0]  # drone 1 does not move; drone 0 goes round it
    assert formation.validate(np.asarray(flights.start_steps) * formation.grid.dt, modes.base, 0.02).valid
    waypoints, holds = flights.paths[0]
    assert np.allclose(waypoints[0], s[0]) and np.allclose(waypoints[-1], g[0]) and len(waypoints) > 2


def test_pose_clear_detours_give_up_and_restore_the_straight_lines_when_no_detour_is_clear():
    # A head-on swap in a corridor as narrow as the drones: no standard detour fits.
    s = np.array([[0.5, 0.5, 1.0], [2.5, 0.5, 1.0]])
    problem = windres.Problem(s, s[::-1].copy(), arena=(0, 0.45, 0.95, 3, 0.55, 1.05))
    flights, formation, _ = _pose_clear(problem, problem.goals)
    assert flights is None
    np.testing.assert_allclose(formation.durations, _core.straight_line_durations(s, s[::-1], problem.profile.limits))


def test_auto_mode_holds_unrelaxed_pairs_to_full_compatibility():
    # A plan whose wind entries are between unrelaxed pairs is refused in auto mode, accepted in partial.
    s = np.array([[0.0, 1.0, 1.5], [1.5, 0.0, 2.0]])
    g = np.array([[3.0, 1.0, 1.5], [1.5, 2.5, 2.0]])
    plan = windres.plan(windres.Problem(s, g), assign="identity", mode="partial")
    entries = windres.validate(plan, "partial").wind_entries
    if not entries:
        plan.start_times = np.array([0.0, 1.2])  # both cross (1.5, 1) at about the same time
    assert windres.validate(plan, "partial").wind_entries
    plan.mode, plan.relaxed = "auto", []
    report = windres.validate(plan)
    assert not report.valid and report.first_violation.kind == "wind"
    plan.relaxed = [{"drones": [0, 1], "reason": "test"}]
    assert windres.validate(plan).valid


def test_truly_impossible_transition_names_the_drones_and_the_room():
    # Two drones swap the ends of an arena no wider than their own buffers: no way round, no parking.
    s = np.array([[0.5, 0.5, 1.0], [2.5, 0.5, 1.0]])
    problem = windres.Problem(s, s[::-1].copy(), arena=(0, 0.45, 0.95, 3, 0.55, 1.05))
    with pytest.raises(RuntimeError, match=r"no room for the detours: drone \d.*larger arena"):
        windres.plan(problem, assign="identity")


@pytest.mark.parametrize("assign", ["identity", "bottleneck"])
def test_random_transitions_in_the_paper_room_always_plan_and_validate(assign):
    rng = np.random.default_rng(7 if assign == "identity" else 8)
    for _ in range(6):
        n = int(rng.integers(5, 41))
        s = random_formation(n, rng, (0, 0, 0.3), (5, 5, 3), 0.35)
        g = random_formation(n, rng, (0, 0, 0.3), (5, 5, 3), 0.35)
        plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign=assign)
        assert_flyable(plan, sample_dt=0.005)


def test_goal_swapping_and_detours_in_auto_mode():
    s, g = line_swap(6)
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), method="swap")
    assert_flyable(plan)
    assert sorted(plan.goal_index.tolist()) == list(range(6))


def test_smooth_plan_survives_save_and_load(tmp_path):
    s, g = cycle()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity")
    plan.save(tmp_path / "plan.json")
    again = windres.TimedPlan.load(tmp_path / "plan.json")
    times = np.arange(0, plan.makespan + 0.5, 0.05)
    np.testing.assert_allclose(again.positions(times), plan.positions(times), atol=1e-12)
    report = windres.validate(again)
    assert report.valid and report.method == "continuous"  # not straight lines: sampled exact geometry


def test_detoured_plan_survives_save_and_load(tmp_path):
    s, g = cycle()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity", smooth=False)
    plan.save(tmp_path / "plan.json")
    again = windres.TimedPlan.load(tmp_path / "plan.json")
    assert set(again.paths) == set(plan.paths)
    np.testing.assert_allclose(
        again.positions(np.arange(0, plan.makespan, 0.05)), plan.positions(np.arange(0, plan.makespan, 0.05))
    )
    report = windres.validate(again)
    assert report.valid and report.method == "grid"  # paths are re-reserved, not sampled
    obj = json.loads((tmp_path / "plan.json").read_text())
    obj["drones"][next(iter(plan.paths))]["path"]["waypoints"][0] = [9, 9, 9]
    (tmp_path / "bad.json").write_text(json.dumps(obj))
    with pytest.raises(windres.InputError, match="path must begin at the drone's start"):
        windres.TimedPlan.load(tmp_path / "bad.json")


def test_bottleneck_assignment_is_the_dense_optimum():
    from scipy.optimize import linear_sum_assignment

    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(3)
    for n in (4, 12, 40):
        s, g = rng.uniform(0, 5, (n, 3)), rng.uniform(0, 5, (n, 3))
        rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        t = flight_times(s, g, rows.ravel(), cols.ravel(), limits).reshape(n, n)
        # Reference: the least threshold admitting a full matching, then the least sum of squared
        # distances within it.
        squared = ((s[:, None] - g[None]) ** 2).sum(axis=2)
        for bound in np.unique(t):
            cost = np.where(t <= bound, squared, 1e9)
            r, c = linear_sum_assignment(cost)
            if cost[r, c].max() < 1e9:
                break
        got = bottleneck_assignment(s, g, limits)
        assert sorted(got) == list(range(n))
        assert t[np.arange(n), got].max() == pytest.approx(bound)
        assert squared[np.arange(n), got].sum() == pytest.approx(squared[r, c].sum())
        # Vertical flights are slower: the bottleneck never loses to the distance-based Hungarian.
        hungarian = assign_goals(s, g, "hungarian")
        assert t[np.arange(n), got].max() <= t[np.arange(n), hungarian].max() + 1e-12


def test_flight_times_match_the_motion_model():
    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(0)
    s, g = rng.uniform(0, 3, (20, 3)), rng.uniform(0, 3, (20, 3))
    t = flight_times(s, g, np.arange(20), np.arange(20), limits)
    assert t == pytest.approx([_core.StraightLineMotion(a, b, limits).duration for a, b in zip(s, g)])


def test_cli_reports_detours_and_relaxed_pairs(tmp_path, run_cli):
    s, g = stacked()
    write_csv(tmp_path / "s.csv", s)
    write_csv(tmp_path / "g.csv", g)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--assign", "identity")
    assert code == 0, err
    assert "auto compatibility" in out and "2 pairs held to partial compatibility" in out
    assert "drones 0 and 1: drone 0 hovers inside drone 1's wind buffer at the start" in out
    code, out, err = run_cli("validate", "plan.json")
    assert code == 0 and out.startswith("VALID (auto compatibility)") and "drones 1 and 2" in out
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "full.json", "--mode", "full", "--assign", "identity")
    assert code == 2 and not (tmp_path / "full.json").exists()
    assert err.count("\n") == 1 and "use --mode auto" in err
    ls, lg = line_swap(6)
    write_csv(tmp_path / "ls.csv", ls)
    write_csv(tmp_path / "lg.csv", lg)
    code, out, err = run_cli("plan", "ls.csv", "lg.csv", "-o", "swap.json", "--assign", "identity", "--no-detours")
    assert code == 2 and "allow detours" in err and not (tmp_path / "swap.json").exists()
    code, out, err = run_cli("plan", "ls.csv", "lg.csv", "-o", "swap.json", "--assign", "identity")
    assert code == 0 and "smooth trajectories over one" in out and " detoured" in out, out
    assert re.search(r"horizon \(refined from \d+\.\d\d s; start times could not order", out), out
    code, out, err = run_cli("plan", "ls.csv", "lg.csv", "-o", "rest.json", "--assign", "identity", "--no-smooth")
    assert code == 0 and " detoured" in out and " parked on the way" in out and "smooth" not in out


@pytest.mark.parametrize("smooth", [True, False])
def test_detoured_plan_exports_within_the_crazyflie_memory(tmp_path, smooth):
    from windres.crazyflie import poly4d
    from windres.crazyflie.export import plan_trajectories

    s, g = line_swap()
    plan = windres.plan(windres.Problem(s, g, arena=ROOM), assign="identity", smooth=smooth)
    trajectories, reports = plan_trajectories(plan)  # refuses any drone over the 4096-byte memory
    assert all(r.n_pieces_out == r.n_pieces_in for r in reports)  # no refit needed
    for i, traj in enumerate(trajectories):
        for t in np.linspace(0.0, plan.durations[i], 25):
            np.testing.assert_allclose(
                poly4d.evaluate(traj.pieces, t)[:3], plan.positions([plan.start_times[i] + t])[0, i], atol=1e-9
            )


def show_1000():
    """bench/bench_scale.py's show at 1,000 drones."""
    return windres.Problem(*ground_grid_to_sphere(1000))


def test_a_show_flies_the_bottleneck_lines_at_the_bound():
    # The tie-break by squared distances uncrosses the paths: straight flights order (by squared
    # flight times 12 drones were on must-fly-before cycles).
    problem = show_1000()
    limits = problem.profile.limits
    best = bottleneck_assignment(problem.starts, problem.goals, limits)
    bound = float(flight_times(problem.starts, problem.goals, np.arange(1000), best, limits).max())
    plan = windres.plan(problem)
    info = plan.extra["planner"]
    assert info["assignment_used"] == "bottleneck" and info["detours"] is None and not info["detoured_drones"]
    assert plan.makespan <= 1.02 * bound
    assert windres.validate(plan).valid


def test_a_show_whose_bottleneck_lines_block_each_other_flies_the_hungarian_lines_at_the_bound(monkeypatch):
    # Ties broken by the least squared flight times instead, as scipy's sparse matching picks among
    # the many that tie on them (windres before the distances): 12 drones of the same show are on
    # must-fly-before cycles; the Hungarian assignment's straight flights end at the bound.
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching

    from windres import assignment

    problem = show_1000()
    limits = problem.profile.limits
    n = problem.n
    best = bottleneck_assignment(problem.starts, problem.goals, limits)
    bound = float(flight_times(problem.starts, problem.goals, np.arange(n), best, limits).max())
    rows, cols = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
    t = flight_times(problem.starts, problem.goals, rows, cols, limits).reshape(n, n)
    within = t <= bound + 1e-12
    graph = csr_matrix((t[within] ** 2 + 1.0, (rows[within.ravel()], cols[within.ravel()])), shape=(n, n))
    r, by_times = min_weight_full_bipartite_matching(graph)
    monkeypatch.setattr(assignment, "bottleneck_assignment", lambda s, g, lim: by_times)
    plan = windres.plan(problem)
    info = plan.extra["planner"]
    assert info["assignment_used"] == "hungarian" and info["detours"] is None and not info["detoured_drones"]
    assert plan.makespan <= 1.02 * bound
    assert windres.validate(plan).valid


def test_a_dense_random_hundred_drones_fly_smooth_trajectories_close_to_the_bound():
    """bench_complete_planner.py's dense 100-drone scene 0: straight lines have no ordering, and
    goal pairs stacked just clear of each other's wind made every smooth horizon fail before (the
    construction then took 2.45x the bound)."""
    starts, goals = dense_scene(0)
    plan = windres.plan(windres.Problem(starts, goals))
    info = plan.extra["planner"]
    assert info["smooth"] is not None
    assert plan.makespan <= 1.35 * info["lower_bound"]
    assert windres.validate(plan, sample_dt=0.005).valid


def test_interchangeable_drones_swap_goals_by_default_and_fixed_roles_keep_theirs(tmp_path, run_cli):
    """bench_complete_planner.py's dense 100-drone scene 2 in partial mode: Algorithm 1 alone ends
    1.27x the bottleneck bound; the default swaps goals and ends within 1.10x."""
    starts, goals = dense_scene(2)
    problem = windres.Problem(starts, goals)
    limits = problem.profile.limits
    best = bottleneck_assignment(starts, goals, limits)
    bound = float(flight_times(starts, goals, np.arange(100), best, limits).max())
    default = windres.plan(problem, mode="partial")
    scheduled = windres.plan(problem, mode="partial", method="schedule", smooth=False)
    assert (default.method, scheduled.method) == ("swap", "schedule")
    assert default.extra["planner"]["swaps_kept"] > 0
    assert scheduled.makespan > 1.2 * bound
    assert default.makespan <= 1.10 * bound
    assert windres.validate(default).valid
    fixed = windres.plan(problem, mode="partial", assign="identity", smooth=False)
    assert fixed.method == "schedule"
    np.testing.assert_array_equal(fixed.goal_index, np.arange(100))
    write_csv(tmp_path / "s.csv", starts)
    write_csv(tmp_path / "g.csv", goals)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--mode", "partial")
    assert code == 0, err
    assert f"goal swapping (Algorithm 2): {default.extra['planner']['swaps_kept']} of" in out
    assert windres.TimedPlan.load(tmp_path / "plan.json").method == "swap"


def test_an_unknown_method_is_refused_with_the_choices():
    problem = windres.Problem(np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 1.0]]))
    with pytest.raises(windres.InputError, match="method must be one of auto, schedule, swap"):
        windres.plan(problem, method="fastest")


def test_where_the_bottleneck_lines_need_smooth_trajectories_shorter_hungarian_lines_are_kept(monkeypatch):
    """bench_complete_planner.py's room scene 43: the bottleneck assignment's straight flights have
    no ordering and fly smooth trajectories (3.63 s; 1.3x their bound before auto mode relaxed the
    pairs its poses leave under a centimetre); the Hungarian assignment's straight flights order
    and end sooner (3.61 s)."""
    problem = windres.Problem(*room_scene(43), arena=ROOM)
    plan = windres.plan(problem)
    info = plan.extra["planner"]
    assert info["assignment_used"] == "hungarian" and info["smooth"] is None and not info["detoured_drones"]
    assert windres.validate(plan, sample_dt=0.005).valid
    import windres.planner as planner

    monkeypatch.setattr(planner, "_shorter_straight", lambda c, smooth, index: smooth)
    smooth = windres.plan(problem)
    assert smooth.extra["planner"]["smooth"] is not None
    assert plan.makespan < smooth.makespan


def test_smooth_trajectories_to_the_bottleneck_goals_replace_swapped_straight_flights_that_end_late():
    """bench_complete_planner.py's room seed 121 (14 interchangeable drones): goal swapping orders
    the straight flights by trading their delays for a slower flight, 1.34x the bottleneck bound;
    smooth trajectories to the bottleneck assignment's goals end within 1.05x."""
    starts, goals = room_scene(121)
    problem = windres.Problem(starts, goals, arena=(0, 0, 0, 5, 5, 3))
    limits = problem.profile.limits
    best = bottleneck_assignment(starts, goals, limits)
    bound = float(flight_times(starts, goals, np.arange(len(starts)), best, limits).max())
    straight = windres.plan(problem, smooth=False)
    assert straight.extra["planner"]["swaps_kept"] > 0 and straight.makespan > 1.3 * bound
    plan = windres.plan(problem)
    assert plan.extra["planner"]["smooth"]["straight_makespan"] == pytest.approx(straight.makespan)
    np.testing.assert_array_equal(plan.goal_index, best)
    assert plan.makespan <= 1.05 * bound and "swaps_tried" not in plan.extra["planner"]
    assert windres.validate(plan, sample_dt=0.002).valid
