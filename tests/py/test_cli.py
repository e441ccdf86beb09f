"""The CLI: plan/validate/demo work, and every bad input exits non-zero with one clear line."""

from __future__ import annotations

import json

import pytest
from conftest import write_csv

GOOD_START = [[0, 0, 1], [1, 0, 1], [2, 0, 1]]
GOOD_GOAL = [[0, 2, 1.5], [1, 2, 1.5], [2, 2, 1.5]]


def assert_one_line_error(code, out, err, needle):
    assert code != 0
    assert "Traceback" not in err and "Traceback" not in out
    lines = [line for line in err.strip().splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert needle in lines[0], lines[0]


def test_plan_then_validate(tmp_path, run_cli):
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", GOOD_GOAL)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json")
    assert code == 0, err
    assert "makespan" in out
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert plan["format"] == "windres.plan" and len(plan["drones"]) == 3
    code, out, err = run_cli("validate", "plan.json")
    assert code == 0 and out.startswith("VALID"), out + err


def test_validate_reports_an_invalid_plan(tmp_path, run_cli):
    import windres

    plan = windres.plan(
        windres.Problem([[0, 0, 1], [2, 0, 1]], [[2, 2, 1], [0, 2, 1]]), assign="identity", mode="partial", smooth=False
    )
    plan.start_times[:] = 0.0  # the X crossing flown at once collides
    plan.save(tmp_path / "bad.json")
    code, out, err = run_cli("validate", "bad.json", "--mode", "partial")
    assert code == 1
    assert out.startswith("INVALID") and "drones 0 and 1" in out


def test_demo_runs(run_cli):
    code, out, err = run_cli("demo")
    assert code == 0, err
    assert "windres (auto)" in out and "valid" in out
    assert "synchronous start" in out and "COLLIDES" in out


def test_plan_says_when_smooth_trajectories_beat_ordered_straight_flights(tmp_path, run_cli):
    from windres.formations import demo_scenario

    starts, goals, arena = demo_scenario()
    write_csv(tmp_path / "s.csv", starts)
    write_csv(tmp_path / "g.csv", goals)
    box = ",".join(f"{v:g}" for v in arena)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--assign", "identity", "--arena", box)
    assert code == 0, err
    assert "smooth trajectories over one" in out and "straight flights with start times took" in out
    assert "could not order" not in out


@pytest.mark.parametrize(
    "start,goal,needle",
    [
        ("x,y,z\n0,0,1\nnan,1,1\n", "x,y,z\n0,2,1\n1,2,1\n", "line 3: x = nan is not finite"),
        ("x,y,z\n0,0,1\n1,inf,1\n", "x,y,z\n0,2,1\n1,2,1\n", "line 3: y = inf is not finite"),
        ("x,y,z\n0,0,1\n1,0,1\n", "x,y,z\n0,2,1\n", "2 start poses but 1 goal poses"),
        ("x,y,z\n", "x,y,z\n", "no drones"),
        ("x,y,z\n0,0,1\n0.05,0,1\n", "x,y,z\n0,2,1\n1,2,1\n", "start formation: drones 0 and 1 are 0.050 m apart"),
        ("x,y,z\n0,0,1\n1,0,1\n", "x,y,z\n0,2,1\n0,2.1,1\n", "goal formation: drones 0 and 1"),
        ("x,y,z\n0,0,1\n1,zero,1\n", "x,y,z\n0,2,1\n1,2,1\n", "line 3: not a number"),
        ("a,b,c\n0,0,1\n", "x,y,z\n0,2,1\n", "line 1: expected the header x,y,z"),
        ("x,y,z\n0,0\n", "x,y,z\n0,2,1\n", "line 2: expected 3 values"),
    ],
)
def test_bad_csv_inputs(tmp_path, run_cli, start, goal, needle):
    (tmp_path / "s.csv").write_text(start)
    (tmp_path / "g.csv").write_text(goal)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json")
    assert_one_line_error(code, out, err, needle)
    assert not (tmp_path / "plan.json").exists()


def test_pose_outside_arena(tmp_path, run_cli):
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", [[0, 2, 1.5], [1, 2, 1.5], [2, 2, 3.5]])
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--arena=-1,-1,0,5,5,3")
    assert_one_line_error(code, out, err, "goal pose of drone 2 at (2.000, 2.000, 3.500) is outside the arena")
    assert not (tmp_path / "plan.json").exists()


@pytest.mark.parametrize(
    "profile_text,needle",
    [
        ("limits: [unclosed\n", "not valid YAML"),
        ("name: x\n", "missing key 'limits.v_horizontal'"),
    ],
)
def test_bad_profile(tmp_path, run_cli, profile_text, needle):
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", GOOD_GOAL)
    (tmp_path / "p.yaml").write_text(profile_text)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--profile", "p.yaml")
    assert_one_line_error(code, out, err, needle)


def test_profile_with_negative_limit(tmp_path, run_cli):
    import yaml

    from windres.profiles import built_in_path

    data = yaml.safe_load(built_in_path("crazyflie21").read_text())
    data["limits"]["v_horizontal"] = -1.0
    (tmp_path / "p.yaml").write_text(yaml.safe_dump(data))
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", GOOD_GOAL)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--profile", "p.yaml")
    assert_one_line_error(code, out, err, "v_horizontal must be positive")


def test_does_not_overwrite_without_force(tmp_path, run_cli):
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", GOOD_GOAL)
    (tmp_path / "plan.json").write_text("precious")
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json")
    assert_one_line_error(code, out, err, "already exists")
    assert (tmp_path / "plan.json").read_text() == "precious"
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--force")
    assert code == 0, err


def test_blocking_pair_without_detours_is_one_line(tmp_path, run_cli):
    write_csv(tmp_path / "s.csv", [[0, 0, 1], [3, 0, 1]])
    write_csv(tmp_path / "g.csv", [[3, 0, 1], [0, 0, 1]])
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--assign", "identity", "--no-detours")
    assert_one_line_error(code, out, err, "drones 0 and 1")
    assert not (tmp_path / "plan.json").exists()


@pytest.mark.parametrize(
    "content,needle", [("{not json", "not valid JSON"), ('{"format": "other"}', "not a windres plan")]
)
def test_validate_bad_file(tmp_path, run_cli, content, needle):
    (tmp_path / "p.json").write_text(content)
    code, out, err = run_cli("validate", "p.json")
    assert_one_line_error(code, out, err, needle)


def test_usage_error_is_one_line(run_cli):
    code, out, err = run_cli("plan", "only_one.csv")
    assert_one_line_error(code, out, err, "required")


def test_missing_file(tmp_path, run_cli):
    code, out, err = run_cli("validate", "nope.json")
    assert_one_line_error(code, out, err, "nope.json")


def test_bad_option_values(tmp_path, run_cli):
    write_csv(tmp_path / "s.csv", GOOD_START)
    write_csv(tmp_path / "g.csv", GOOD_GOAL)
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--cell", "-0.1")
    assert_one_line_error(code, out, err, "cell must be a positive number")
    code, out, err = run_cli("plan", "s.csv", "g.csv", "-o", "plan.json", "--seed", "-3")
    assert_one_line_error(code, out, err, "seed must be a non-negative integer")
