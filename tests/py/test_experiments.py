"""windres experiment: scenarios, methods in the simulator, aggregation, the CLI verb."""

import math

import numpy as np
import pytest

from windres.cli import main
from windres.errors import InputError
from windres.experiments import (
    METHOD_KEYS,
    format_table,
    make_scenario,
    markdown_table,
    read_results,
    run_experiment,
    summarize,
    write_results,
)

TIMING = {"plan_seconds", "sim_seconds"}


@pytest.fixture(scope="module")
def tiny():
    return run_experiment(1, drones=[4], trials=2, seed=0, workers=1, progress=False)


def test_scenarios_are_seeded_spaced_and_inside_the_room():
    a = make_scenario(1, 12, 0, seed=5)
    b = make_scenario(1, 12, 0, seed=5)
    c = make_scenario(1, 12, 1, seed=5)
    assert np.array_equal(a.starts, b.starts) and np.array_equal(a.goals, b.goals)
    assert not np.allclose(a.starts, c.starts)
    for pts in (a.starts, a.goals):
        d = np.linalg.norm(pts[:, None] - pts[None], axis=2) + np.eye(len(pts)) * 9
        assert d.min() >= 0.35
        assert pts.min() >= 0.3 - 1e-12 and np.all(pts <= np.array([5, 5, 3]) - 0.3 + 1e-12)
    room = make_scenario(2, 6, 0, seed=0)
    assert room.starts.shape == (6, 3) and np.all(room.goals <= np.array([3, 3, 2]) - 0.3 + 1e-12)


def test_clear_poses_keep_hovering_drones_out_of_each_others_wind():
    from windres.experiments.scenarios import hover_clearance

    r_h, r_v = hover_clearance()
    assert 0.15 < r_h < 0.4 and 0.5 < r_v < 1.2
    sc = make_scenario(1, 20, 0, seed=2, poses="clear")
    assert sc.poses == "clear"
    for pts in (sc.starts, sc.goals):
        d = pts[:, None] - pts[None]
        dh = np.hypot(d[..., 0], d[..., 1])
        close = (dh < r_h) & (np.abs(d[..., 2]) < r_v)
        np.fill_diagonal(close, False)
        assert not close.any()
        assert (np.linalg.norm(d, axis=2) + np.eye(20) * 9).min() >= 0.35
    rows = run_experiment(1, drones=[10], trials=2, seed=4, workers=1, methods="wr", progress=False, poses="clear")
    flown = [r for r in rows if not r["plan_error"]]
    assert flown and all(r["collisions"] == 0 and r["reached"] for r in flown)


def test_tiny_experiment_has_every_method_and_plans_fly_safely(tiny):
    assert [(r["trial"], r["method"]) for r in tiny] == [(t, m) for t in range(2) for m in METHOD_KEYS]
    for r in tiny:
        assert r["n"] == 4 and r["experiment"] == 1
        if r["method"] in ("wr", "wr-gw") and not r["plan_error"]:
            # full compatibility: no wind entry, so the plan follower arrives when the plan says
            assert r["reached"] and abs(r["makespan"] - r["plan_makespan"]) < 0.1
        if not r["planned"]:
            assert math.isnan(r["plan_makespan"]) and r["collisions"] >= 0
    full = [r for r in tiny if r["method"] == "wr" and not r["plan_error"]]
    assert full and all(r["collisions"] == 0 and r["success"] for r in full)
    strict = [r for r in full if r["relaxed_pairs"] == 0]  # auto mode: full compatibility for every pair
    assert strict and all(r["wind_time"] == 0 for r in strict)  # no drone sits in another's wind buffer
    assert all(r["max_deviation"] < 0.05 for r in strict)  # and none is pushed off its nominal trajectory


def test_full_mode_plans_have_no_collisions_in_the_simulator():
    rows = run_experiment(1, drones=[8], trials=3, seed=11, workers=1, methods="wr,wr-gw", progress=False)
    flown = [r for r in rows if not r["plan_error"]]
    assert len(flown) >= 3
    assert all(r["collisions"] == 0 and r["reached"] for r in flown)


def test_parallel_workers_give_the_same_rows(tiny):
    rows = run_experiment(1, drones=[4], trials=2, seed=0, workers=2, progress=False)
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMING} for r in rs]  # noqa: E731
    assert repr(strip(rows)) == repr(strip(tiny))


def test_ray_tasks_give_the_same_rows(tiny):
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        rows = run_experiment(1, drones=[4], trials=2, seed=0, progress=False, use_ray=True)
    finally:
        ray.shutdown()
    strip = lambda rs: [{k: v for k, v in r.items() if k not in TIMING} for r in rs]  # noqa: E731
    assert repr(strip(rows)) == repr(strip(tiny))


def test_dense_scenarios_that_needed_more_than_start_times_now_plan():
    # Experiment 1 at 20 drones: the straight-line planner refused some of these in full mode.
    rows = run_experiment(1, drones=[20], trials=2, seed=0, workers=1, methods="wr", progress=False)
    assert all(not r["plan_error"] for r in rows), [r["plan_error"] for r in rows]
    assert all(r["collisions"] == 0 and r["reached"] for r in rows)


def test_failed_plan_is_recorded_not_raised(monkeypatch):
    import windres

    def no_plan(*args, **kwargs):
        raise RuntimeError("no valid ordering exists: drones 0 and 1 block each other")

    monkeypatch.setattr(windres, "plan", no_plan)
    rows = run_experiment(2, drones=[3], trials=1, seed=0, workers=1, methods="wr-ewf,im", progress=False)
    wr, im = rows
    assert wr["plan_error"].startswith("no valid ordering") and not wr["success"] and math.isnan(wr["makespan"])
    assert im["method"] == "im" and math.isfinite(im["sim_seconds"])


def test_partial_mode_with_the_deviation_predictor():
    pytest.importorskip("torch")
    from windres import _core

    if not hasattr(_core.Formation, "set_sampled_trajectory"):
        pytest.skip("the built core predates planning with predicted deviations")
    rows = run_experiment(2, drones=[6], trials=1, seed=0, workers=1, methods="wr-ewf,wr-ewf-pred", progress=False)
    nominal, pred = rows
    assert pred["method"] == "wr-ewf-pred" and not pred["plan_error"] and pred["predicted_drones"] >= 0
    assert pred["reached"] and pred["collisions"] == 0 and nominal["collisions"] == 0


def _row(n, trial, method, makespan, collisions=0, deadlock=False):
    reached = math.isfinite(makespan)
    return {
        "experiment": 1,
        "n": n,
        "trial": trial,
        "scenario_seed": trial,
        "method": method,
        "label": method,
        "planned": method == "wr",
        "plan_error": "",
        "plan_makespan": makespan - 0.1 if method == "wr" else math.nan,
        "makespan": makespan,
        "reached": reached,
        "deadlock": deadlock,
        "timed_out": False,
        "collisions": collisions,
        "min_separation": 0.3,
        "wind_time": 1.0,
        "plan_seconds": 0.5,
        "sim_seconds": 0.1,
        "swaps_kept": math.nan,
        "success": reached and collisions == 0,
    }


def test_aggregation_of_a_hand_made_table(tmp_path):
    rows = [
        _row(5, 0, "wr", 4.0),
        _row(5, 1, "wr", 6.0),
        _row(5, 2, "wr", 8.0),
        _row(5, 0, "im", 5.0, collisions=2),
        _row(5, 1, "im", math.nan, deadlock=True),
        _row(5, 2, "im", 9.0),
        _row(10, 0, "wr", 7.0),
        _row(10, 0, "im", math.nan, deadlock=True),
    ]
    path = tmp_path / "results.csv"
    write_results(path, rows)
    back = read_results(path)
    assert back[1]["makespan"] == 6.0 and back[4]["deadlock"] and math.isnan(back[4]["makespan"])
    s = {(x["n"], x["method"]): x for x in summarize(back)}
    wr, im = s[(5, "wr")], s[(5, "im")]
    # scenarios 0 and 2 were completed by both methods
    assert wr["common_scenarios"] == 2 and wr["makespan_mean"] == pytest.approx(6.0)
    assert wr["makespan_std"] == pytest.approx(np.std([4.0, 8.0], ddof=1))
    assert wr["plan_makespan_mean"] == pytest.approx(5.9)
    assert im["makespan_mean"] == pytest.approx(7.0) and wr["own_makespan_mean"] == pytest.approx(6.0)
    assert wr["success_rate"] == 1.0 and im["success_rate"] == pytest.approx(1 / 3)
    assert im["reached_rate"] == pytest.approx(2 / 3) and im["deadlock_rate"] == pytest.approx(1 / 3)
    assert im["mean_collisions"] == pytest.approx(2 / 3) and im["runs_with_collisions"] == 1
    assert s[(10, "wr")]["common_scenarios"] == 0 and math.isnan(s[(10, "wr")]["makespan_mean"])
    assert s[(10, "wr")]["own_makespan_mean"] == 7.0
    assert "6.00 ± 2.83 (2)" in format_table(summarize(back))
    # paired with the reference (the first method when wr-ewf-gw is absent): 5/4 and 9/8
    assert im["reference"] == "wr" and im["paired_scenarios"] == 2 and im["paired_ratio"] == pytest.approx(1.1875)
    assert wr["paired_ratio"] == pytest.approx(1.0) and wr["mean_sim_minus_plan"] == pytest.approx(0.1)
    md = markdown_table(summarize(back)).splitlines()
    assert len(md) == 2 + 4 and md[2].startswith("| 5 | wr | 6.00 ± 2.83 (2) | 6.00 ± 2.00 | 1.00 (3) | 100% |")


def test_cli_writes_results_summary_and_figure(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "run"
    assert (
        main(
            [
                "experiment",
                "--experiment",
                "2",
                "--drones",
                "3",
                "--trials",
                "1",
                "--workers",
                "1",
                "--no-progress",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "Experiment 2" in text and "wr-ewf-gw" in text and "apf" in text
    lines = (out / "results.csv").read_text().splitlines()
    assert lines[0].startswith("experiment,poses,n,trial") and len(lines) == 1 + len(METHOD_KEYS)
    assert len((out / "summary.csv").read_text().splitlines()) == 1 + len(METHOD_KEYS)
    assert (out / "makespan.png").read_bytes()[:4] == b"\x89PNG"
    # a non-empty folder is refused unless --force
    assert main(["experiment", "--experiment", "2", "--drones", "3", "--trials", "1", "-o", str(out)]) == 2
    assert "not empty; pass --force" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, message",
    [
        (["--experiment", "3"], "experiment must be 1 or 2"),
        (["--drones", "5,x"], "drones must be comma-separated integers"),
        (["--drones", "1"], "between 2 and"),
        (["--trials", "0"], "--trials must be an integer >= 1"),
        (["--workers", "two"], "--workers must be an integer >= 1"),
        (["--seed", "-1"], "--seed must be an integer >= 0"),
        (["--methods", "wr,rrt"], "methods must be a comma-separated list"),
        (["--poses", "tight"], "--poses must be one of spaced, clear"),
        (["--experiment", "2", "--drones", "400"], "cannot hold 400 drones"),
    ],
)
def test_bad_options_are_refused_in_one_line(tmp_path, capsys, args, message):
    assert main(["experiment", *args, "--no-progress", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_api_refuses_bad_options():
    with pytest.raises(InputError, match="workers"):
        run_experiment(1, drones=[4], trials=1, workers=0, progress=False)
    with pytest.raises(InputError, match="trials"):
        run_experiment(1, drones=[4], trials=-2, progress=False)
