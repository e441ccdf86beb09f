"""Planning with predicted deviations: drones entering a wind buffer are reserved along their
predicted (deviated) flights, and the schedule accounts for where the wind pushes them."""

from __future__ import annotations

import numpy as np
import pytest

import windres
from windres.errors import InputError


class SinkingPredictor:
    """Stands in for the neural model: every drone flies its intended path, except `drone`, which
    sinks `depth` metres while flying (the deviation a downwash causes)."""

    dt = 0.1
    observe_steps = 6
    horizon_steps = 45
    uses_intended = True

    def __init__(self, drone: int, depth: float):
        self.drone, self.depth = drone, depth

    def predict(self, observed, intended, seed=0):
        out = np.array(intended, dtype=float)
        out[:, self.drone, 2] -= self.depth
        return out


def crossing_under():
    # Drone 0 flies under drone 1 (0.5 m lower, crossing its path: a wind entry). Drone 2 crosses
    # drone 0's path 0.35 m below it, later: clear of the nominal flight, not of a sunk one.
    starts = np.array([[0.0, 1.0, 1.5], [1.0, 0.0, 2.0], [1.5, 2.2, 1.15]])
    goals = np.array([[3.0, 1.0, 1.5], [1.0, 2.5, 2.0], [1.5, -0.2, 1.15]])
    return windres.Problem(starts, goals)


def test_predict_needs_partial_mode():
    with pytest.raises(InputError, match="predict needs mode='partial'"):
        windres.plan(crossing_under(), assign="identity", mode="full", predict=True, predictor=SinkingPredictor(0, 0.3))


def test_deviated_drone_is_reserved_along_its_predicted_flight():
    problem = crossing_under()
    nominal = windres.plan(problem, assign="identity", mode="partial")
    assert any(v.drones == (0, 1) for v in windres.validate(nominal, "partial").wind_entries)
    deviated = windres.plan(
        problem, assign="identity", mode="partial", predict=True, predictor=SinkingPredictor(0, 0.3)
    )
    assert 0 in deviated.reserved
    sample_dt, flight = deviated.reserved[0]
    nominal_flight = deviated.positions(deviated.start_times[0] + np.arange(len(flight)) * sample_dt)[:, 0, :]
    sink = nominal_flight[:, 2] - flight[:, 2]
    assert sink.max() == pytest.approx(0.3, abs=1e-6)  # sunk mid-flight,
    assert abs(sink[-1]) < 1e-9  # back on its goal at arrival
    assert windres.validate(deviated).valid


def test_sinking_drone_is_kept_out_of_the_lower_drones_way():
    problem = crossing_under()
    nominal = windres.plan(problem, assign="identity", mode="partial")
    deviated = windres.plan(
        problem, assign="identity", mode="partial", predict=True, predictor=SinkingPredictor(0, 0.3)
    )
    # Flown along the sunk path with the nominal schedule, drone 0 would hit drone 2 ...
    check = windres.TimedPlan(
        nominal.starts,
        nominal.goals,
        nominal.start_times,
        nominal.pieces,
        profile=nominal.profile,
        grid=nominal.grid,
        mode="partial",
        reserved=deviated.reserved,
    )
    assert not windres.validate(check, "partial").valid
    # ... the deviation-aware schedule separates them in time.
    assert windres.validate(deviated, "partial").valid
    assert deviated.start_times.tolist() != nominal.start_times.tolist()


def test_reserved_trajectories_survive_save_and_load(tmp_path):
    deviated = windres.plan(
        crossing_under(), assign="identity", mode="partial", predict=True, predictor=SinkingPredictor(0, 0.3)
    )
    deviated.save(tmp_path / "p.json")
    back = windres.TimedPlan.load(tmp_path / "p.json")
    assert set(back.reserved) == set(deviated.reserved)
    np.testing.assert_allclose(back.reserved[0][1], deviated.reserved[0][1])
    assert windres.validate(back).valid == windres.validate(deviated).valid


def test_shipped_model_plans_the_demo():
    pytest.importorskip("torch")
    from windres.formations import demo_scenario

    s, g, arena = demo_scenario()
    plan = windres.plan(windres.Problem(s, g, arena=arena), assign="identity", mode="partial", predict=True)
    assert plan.extra["prediction"]["deviated_drones"]
    assert windres.validate(plan).valid


def test_detoured_plan_reserves_predicted_deviations_too():
    # Drone 1 stays on drone 0's line, so drone 0 detours; drone 2 crosses above. Drone 0's
    # predicted sink is reserved along its detour, and the plan validates with it.
    s = np.array([[1.0, 2.0, 1.5], [2.0, 2.0, 1.5], [2.0, 1.0, 1.8]])
    g = np.array([[3.0, 2.0, 1.5], [2.0, 2.0, 1.5], [2.0, 3.0, 1.8]])
    problem = windres.Problem(s, g, arena=(0, 0, 0, 5, 5, 3))
    plan = windres.plan(problem, assign="identity", mode="partial", predict=True, predictor=SinkingPredictor(0, 0.1))
    assert 0 in plan.paths and 0 in plan.reserved
    assert plan.extra["prediction"]["max_deviation"]["0"] == pytest.approx(0.1)
    assert windres.validate(plan).valid


def test_parked_plan_keeps_its_schedule_when_predictions_allow_none():
    # A head-on swap parks a drone; rescheduling whole drones cannot keep the parking, so the
    # nominal schedule stays, and the plan says why.
    starts = np.array([[1.0, 2.0, 1.5], [3.0, 2.0, 1.5]])
    problem = windres.Problem(starts, starts[::-1].copy(), arena=(0, 0, 0, 5, 5, 3))
    plan = windres.plan(problem, assign="identity", mode="partial", predict=True, predictor=SinkingPredictor(0, 0.3))
    assert plan.extra["planner"]["parked_drones"]
    assert plan.extra["prediction"]["kept_nominal"].startswith("no schedule honours the predictions")
    assert not plan.reserved and windres.validate(plan).valid
