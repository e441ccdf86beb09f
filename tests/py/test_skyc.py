"""Skybrush .skyc export and import: exact Bezier conversion of low-degree pieces, cubic splitting
of high-degree ones within 1 mm, hand-written shows (curved segments, takeoffTime, referenced
trajectories) checked for downwash, and one-line errors that write nothing."""

from __future__ import annotations

import json
import zipfile
from math import comb

import numpy as np
import pytest

import windres
from windres.cli import main
from windres.showformats.bezier import bezier_to_power, piece_to_bezier, power_to_bezier
from windres.showformats.skyc import export_skyc, read_skyc
from windres.timed_plan import Piece, TimedPlan

MM = 1e-3


def _bernstein(points, s):
    """Reference Bezier evaluation straight from the Bernstein polynomials."""
    points = np.asarray(points, float)
    n = len(points) - 1
    return sum(comb(n, i) * (1 - s)[:, None] ** (n - i) * s[:, None] ** i * points[i] for i in range(n + 1))


def _planned(tmp_path):
    """A windres plan with a delayed drone and two detours (quadratic trapezoid pieces; the
    sequential construction's, not smooth trajectories, which all start at once)."""
    starts = np.array([[0, 0, 1], [2, 0, 1], [1, -1, 1], [1, 1, 1.5], [3, 3, 1]], float)
    goals = np.array([[2, 0, 1], [0, 0, 1], [1, 1, 1], [1, -1, 1.5], [3, 3, 1]], float)
    plan = windres.plan(windres.Problem(starts, goals), assign="identity", smooth=False)
    assert np.any(plan.start_times > 0) and plan.paths and plan.durations[4] == 0
    path = tmp_path / "plan.json"
    plan.save(path)
    return plan, path


def _smooth_degree7_plan():
    """Continuous degree-7 pieces (as a Crazyswarm CSV import may hold), two drones."""
    rng = np.random.default_rng(7)
    pieces, starts, goals = [], [], []
    for i in range(2):
        at, ps = np.array([0.0, 2.0 * i, 1.0]), []
        for _ in range(3):
            c = np.zeros((4, 8))
            c[:3] = rng.normal(size=(3, 8)) * 0.4
            c[:3, 0] = at
            duration = float(rng.uniform(0.8, 2.0))
            ps.append(Piece(duration, c))
            at = np.polynomial.polynomial.polyval(duration, c[:3].T)
        pieces.append(ps)
        starts.append(ps[0].coeffs[:3, 0])
        goals.append(at)
    return TimedPlan(
        np.array(starts),
        np.array(goals),
        np.array([0.0, 0.75]),
        pieces,
        profile={"limits": {"v_horizontal": 1.0, "v_vertical": 0.5}, "safety": {"radius": 0.1}},
    )


def _dense(plan, other):
    t = np.linspace(-0.5, max(plan.makespan, other.makespan) + 0.5, 4001)
    return float(np.max(np.linalg.norm(plan.positions(t) - other.positions(t), axis=2)))


def _write_show(path, show, members=None):
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("show.json", show if isinstance(show, str) else json.dumps(show))
        for name, obj in (members or {}).items():
            zf.writestr(name, json.dumps(obj))
    return path


def _show(*trajectories):
    return {
        "version": 1,
        "environment": {"type": "indoor"},
        "swarm": {
            "drones": [
                {"type": "generic", "settings": {"name": f"d{i}", "trajectory": t}} for i, t in enumerate(trajectories)
            ]
        },
    }


# ---- conversion ---------------------------------------------------------------------------------
@pytest.mark.parametrize("degree", [1, 2, 3])
def test_power_and_bezier_bases_are_inverse_and_agree_with_bernstein(degree):
    rng = np.random.default_rng(degree)
    power = rng.normal(size=(degree + 1, 3))
    points = power_to_bezier(power, degree)
    np.testing.assert_allclose(bezier_to_power(points), power, atol=1e-12)
    s = np.linspace(0, 1, 50)
    np.testing.assert_allclose(_bernstein(points, s), np.polynomial.polynomial.polyval(s, power).T, atol=1e-12)


def test_quadratic_piece_is_one_exact_quadratic_segment():
    c = np.zeros((4, 8))
    c[:3, 0], c[:3, 1], c[:3, 2] = [1, 2, 3], [0.5, 0, -0.2], [0.25, 0.1, 0]
    segs = piece_to_bezier(Piece(2.0, c))
    assert len(segs) == 1 and segs[0].degree == 2
    tau = np.linspace(0, 2, 33)
    np.testing.assert_allclose(
        _bernstein(segs[0].points, tau / 2), np.polynomial.polynomial.polyval(tau, c[:3].T).T, atol=1e-12
    )


def test_degree7_pieces_split_into_cubics_within_a_millimetre():
    plan = _smooth_degree7_plan()
    for piece in plan.pieces[0]:
        segs = piece_to_bezier(piece)
        assert len(segs) > 1 and all(s.degree == 3 for s in segs)
        tau = np.linspace(0, piece.duration, 2001)
        exact = np.polynomial.polynomial.polyval(tau, piece.coeffs[:3].T).T
        bounds = np.cumsum([0.0] + [s.duration for s in segs])
        k = np.minimum(np.searchsorted(bounds, tau, side="right") - 1, len(segs) - 1)
        approx = np.array(
            [_bernstein(segs[j].points, np.array([(t - bounds[j]) / segs[j].duration]))[0] for t, j in zip(tau, k)]
        )
        assert np.max(np.linalg.norm(approx - exact, axis=1)) < MM


# ---- round trips --------------------------------------------------------------------------------
def test_planned_show_round_trips_within_a_millimetre_and_validates_alike(tmp_path):
    plan, path = _planned(tmp_path)
    assert main(["export", str(path), "--format", "skyc", str(tmp_path / "show.skyc")]) == 0
    assert main(["import", str(tmp_path / "show.skyc"), "-o", str(tmp_path / "back.json")]) == 0
    back = TimedPlan.load(tmp_path / "back.json")
    assert back.n == plan.n
    assert _dense(plan, back) < MM
    np.testing.assert_allclose(back.start_times[plan.durations > 0], plan.start_times[plan.durations > 0], atol=1e-9)
    original, imported = windres.validate(plan, "full"), windres.validate(back, "full")
    assert imported.violations == [] and imported.wind_entries == [] == original.violations
    assert imported.valid == original.valid


def test_degree7_plan_round_trips_within_a_millimetre(tmp_path):
    plan = _smooth_degree7_plan()  # beyond any profile's limits: written by the library, not the gated CLI
    report = export_skyc(plan, tmp_path / "s.skyc")
    assert report.split_pieces == 6 and 0 < report.max_split_error < MM
    back = read_skyc(tmp_path / "s.skyc")
    assert _dense(plan, back) < MM
    assert back.start_times[1] == pytest.approx(0.75)


def test_exported_show_json_follows_the_format(tmp_path):
    plan, _ = _planned(tmp_path)
    report = export_skyc(plan, tmp_path / "s.skyc", title="swap", environment="outdoor")
    show = json.loads(zipfile.ZipFile(tmp_path / "s.skyc").read("show.json"))
    assert show["version"] == 1 and show["environment"]["type"] == "outdoor" and show["meta"]["title"] == "swap"
    v = show["settings"]["validation"]
    limits = plan.profile["limits"]
    assert v["maxVelocityXY"] == limits["v_horizontal"] and v["maxVelocityZ"] == limits["v_vertical"]
    assert v["minDistance"] == pytest.approx(2 * plan.profile["safety"]["radius"])
    highest = plan.positions(np.linspace(0, plan.makespan, 2001))[:, :, 2].max()
    assert v["maxAltitude"] == pytest.approx(highest, abs=1e-6)  # flights from rest: control points on the way
    drones = show["swarm"]["drones"]
    assert len(drones) == plan.n == report.drones
    for i, d in enumerate(drones):
        traj = d["settings"]["trajectory"]
        assert traj["version"] == 1
        assert traj["points"][0][0] == 0 and traj["points"][0][1] == pytest.approx(plan.starts[i])
        assert traj["points"][-1][0] == pytest.approx(plan.makespan)
        assert all(len(p) == 3 and len(p[2]) <= 2 for p in traj["points"])
        times = [p[0] for p in traj["points"]]
        assert times == sorted(times)


# ---- hand-written shows ----------------------------------------------------------------------------
def test_hand_written_curved_show_imports_exactly_and_validation_reports_its_downwash(tmp_path):
    # drone 0 hovers at 1.6 m; drone 1 takes off at show time 2 s and, along a cubic then a quadratic
    # curve, passes 0.3 m under it: inside its wind buffer, clear of its safety buffer.
    above = {"version": 1, "points": [[0, [0.0, 0.0, 1.6], []], [10, [0.0, 0.0, 1.6], []]]}
    curved = {
        "version": 1,
        "takeoffTime": 2.0,
        "points": [
            [0, [-1.5, 0.0, 1.0]],
            [1, [-1.5, 0.0, 1.0], []],
            [4, [0.0, 0.0, 1.3], [[-1.0, 0.4, 1.0], [-0.5, 0.0, 1.3]]],
            [7, [1.5, 0.0, 1.0], [[1.2, -0.3, 1.3]]],
        ],
    }
    show = _show(above, {"$ref": "drones/d1.json"})
    path = _write_show(tmp_path / "hand.skyc", show, {"drones/d1.json": curved})
    assert main(["import", str(path), "-o", str(tmp_path / "hand.json")]) == 0
    plan = TimedPlan.load(tmp_path / "hand.json")
    assert plan.start_times[1] == pytest.approx(3.0)  # the hover up to point 1 becomes the wait
    assert plan.durations[1] == pytest.approx(6.0) and plan.durations[0] == 0
    s = np.linspace(0, 1, 101)
    cubic = _bernstein([[-1.5, 0, 1.0], [-1.0, 0.4, 1.0], [-0.5, 0, 1.3], [0, 0, 1.3]], s)
    quad = _bernstein([[0, 0, 1.3], [1.2, -0.3, 1.3], [1.5, 0, 1.0]], s)
    np.testing.assert_allclose(plan.positions(3.0 + 3 * s)[:, 1], cubic, atol=1e-9)
    np.testing.assert_allclose(plan.positions(6.0 + 3 * s)[:, 1], quad, atol=1e-9)
    report = windres.validate(plan, "full")
    assert [v.kind for v in report.violations] and {v.kind for v in report.violations} == {"wind"}
    assert report.violations[0].drones == (1, 0)
    assert 3.0 < report.violations[0].time < 9.0


def test_inline_trajectories_and_zip_rooted_refs_import(tmp_path):
    t0 = {"version": 1, "points": [[0, [0, 0, 1]], [2, [1, 0, 1], []]]}
    show = _show(t0, {"$ref": "zip:t/one.json"})
    path = _write_show(tmp_path / "a.skyc", show, {"t/one.json": {"version": 1, "points": [[0.5, [3, 0, 1]]]}})
    plan = read_skyc(path)
    assert plan.n == 2 and plan.durations[1] == 0
    np.testing.assert_allclose(plan.positions([1.0])[0, 0], [0.5, 0, 1])
    np.testing.assert_allclose(plan.goals[1], [3, 0, 1])


def _one_line_error(capsys, args, expected):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err, err


@pytest.mark.parametrize(
    "content, expected",
    [
        ("not a zip", "not a ZIP archive"),
        (None, "no show.json"),
        ("{oops", "show.json is not valid JSON"),
        (json.dumps({"version": 2, "swarm": {"drones": []}}), "unsupported show version 2"),
        (json.dumps({"version": 1, "swarm": {"drones": []}}), "has no drones"),
        (
            json.dumps(_show({"version": 1, "points": [[0, [0, 0, 1]], [1, [1, 0, 1], [[0, 0, 0]] * 3]]})),
            "3 control points is not supported",
        ),
        (
            json.dumps(_show({"version": 1, "points": [[0, [0, 0, 1]], [1, [1, 0, 1]], [1, [5, 0, 1]]]})),
            "jumps 4.000 m",
        ),
        (json.dumps(_show({"version": 1, "points": [[2, [0, 0, 1]], [1, [1, 0, 1]]]})), "before the previous point"),
        (json.dumps(_show({"$ref": "missing.json"})), "not in the archive"),
        (json.dumps(_show({"version": 1, "points": [[0, [0, "a", 1]]]})), "is not a finite number"),
        (json.dumps(_show({"version": 1, "takeoffTime": -5, "points": [[0, [0, 0, 1]]]})), "windres needs times >= 0"),
    ],
)
def test_bad_shows_get_one_line_and_nothing_is_written(tmp_path, capsys, content, expected):
    path = tmp_path / "bad.skyc"
    if content == "not a zip":
        path.write_text("hello")
    elif content is None:
        with zipfile.ZipFile(path, "w") as zf:
            zf.writestr("other.json", "{}")
    else:
        _write_show(path, content)
    _one_line_error(capsys, ["import", str(path), "-o", str(tmp_path / "out.json")], expected)
    assert not (tmp_path / "out.json").exists()


def test_export_refuses_to_overwrite_and_varying_yaw(tmp_path, capsys):
    plan, path = _planned(tmp_path)
    (tmp_path / "show.skyc").write_text("mine")
    _one_line_error(capsys, ["export", str(path), "--format", "skyc", str(tmp_path / "show.skyc")], "already exists")
    assert (tmp_path / "show.skyc").read_text() == "mine"
    moving = next(i for i in range(plan.n) if plan.pieces[i])
    plan.pieces[moving][0].coeffs[3, 1] = 0.3
    plan.save(path)
    _one_line_error(capsys, ["export", str(path), "--format", "skyc", str(tmp_path / "new.skyc")], "yaw changes")
    assert not (tmp_path / "new.skyc").exists()


def test_import_refuses_crazyswarm_options_and_existing_output(tmp_path, capsys):
    _, path = _planned(tmp_path)
    export_skyc(TimedPlan.load(path), tmp_path / "s.skyc")
    _one_line_error(
        capsys,
        ["import", str(tmp_path / "s.skyc"), "-o", str(tmp_path / "o.json"), "--start-time", "a=1"],
        "--start-time applies",
    )
    (tmp_path / "o.json").write_text("keep")
    _one_line_error(capsys, ["import", str(tmp_path / "s.skyc"), "-o", str(tmp_path / "o.json")], "already exists")
    assert (tmp_path / "o.json").read_text() == "keep"


def test_imported_show_simulates(tmp_path, run_cli):
    _, path = _planned(tmp_path)
    assert main(["export", str(path), "--format", "skyc", str(tmp_path / "s.skyc")]) == 0
    assert main(["import", str(tmp_path / "s.skyc"), "-o", str(tmp_path / "b.json")]) == 0
    code, out, err = run_cli("simulate", tmp_path / "b.json", "-o", tmp_path / "run.csv")
    assert code == 0, err
    assert "collisions    0" in out
