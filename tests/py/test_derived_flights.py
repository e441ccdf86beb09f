"""windres.validate reuses the planner's footprints only for the unchanged plan it made; every other plan
(loaded, copied, edited) is derived again, with the same verdict."""

import copy

import numpy as np
import pytest
from conftest import ground_grid_to_sphere

import windres
from windres import derived_flights
from windres.formations import ground_grid
from windres.timed_plan import TimedPlan


@pytest.fixture(scope="module")
def show_plan():
    starts, goals = ground_grid_to_sphere(40, lowest=4.0)
    return windres.plan(windres.Problem(starts, goals), mode="partial")


def summary(report):
    return (
        report.valid,
        [(v.drones, v.time, v.place, v.kind) for v in report.violations],
        [(v.drones, v.time, v.place, v.kind) for v in report.wind_entries],
        [(v.drones, v.time, v.place, v.kind) for v in report.unconfirmed],
        report.reservations,
        report.cells,
    )


def test_a_fresh_plan_holds_its_flights_and_a_loaded_one_does_not(show_plan, tmp_path):
    assert derived_flights.held(show_plan) is not None
    show_plan.save(tmp_path / "plan.json")
    loaded = TimedPlan.load(tmp_path / "plan.json")
    assert derived_flights.held(loaded) is None
    assert derived_flights.held(copy.deepcopy(show_plan)) is None


def test_held_and_derived_flights_give_the_same_report(show_plan, tmp_path):
    show_plan.save(tmp_path / "plan.json")
    held = windres.validate(show_plan)
    assert held.valid
    assert summary(held) == summary(windres.validate(TimedPlan.load(tmp_path / "plan.json")))


def test_changed_start_times_are_checked_on_the_held_flights(show_plan):
    edited = show_plan
    saved = edited.start_times.copy()
    try:
        edited.start_times = np.zeros(edited.n)  # everybody at once: the plan's delays are gone
        assert derived_flights.held(edited) is not None  # start times are validation's input, not the flights'
        held = windres.validate(edited)
        derived = windres.validate(copy.deepcopy(edited))  # a copy holds nothing: derived again
    finally:
        edited.start_times = saved
    assert summary(held) == summary(derived)
    assert not held.valid


def test_an_edited_goal_is_derived_again():
    starts = ground_grid(9, spacing=1.0, z=0.0)
    plan = windres.plan(windres.Problem(starts, starts + [0.0, 0.0, 2.0]), mode="partial")
    assert derived_flights.held(plan) is not None
    plan.goals = plan.goals.copy()
    plan.goals[0, 2] += 0.5  # the pieces no longer reach it: derived again, and refused as infeasible
    assert derived_flights.held(plan) is None
    assert not windres.validate(plan).valid


def test_flights_of_other_goals_are_not_held():
    starts = ground_grid(4, spacing=1.0, z=0.0)
    plan = windres.plan(windres.Problem(starts, starts + [0.0, 0.0, 2.0]), mode="partial")
    other = windres.plan(windres.Problem(starts, starts + [0.0, 0.0, 3.0]), mode="partial")
    assert not derived_flights.hold(plan, derived_flights.held(other))
