"""Validation refuses what cannot be flown as written: each case of a hand-edited 20-drone plan is
refused with its own message, by windres.validate, on load, through `windres validate` (exit 1 or 2,
one line for errors) and by `export` / `fly` (nothing written, nothing sent)."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

import windres
from windres.cli import main
from windres.crazyflie import crazyswarm_csv
from windres.errors import InputError
from windres.plan_checks import check_plan
from windres.profiles import build_profile
from windres.timed_plan import Piece, TimedPlan


def _formation():
    """20 drones, a 4 x 5 grid at 1 m, flown to a grid rotated by a quarter turn and raised 0.4 m."""
    xy = np.array([[x, y] for x in range(4) for y in range(5)], float) * 0.8
    starts = np.column_stack([xy, np.full(20, 1.0)])
    goals = np.column_stack([xy[:, 1] + 0.4, -xy[:, 0] + 3.0, np.full(20, 1.4)])
    return starts, goals


@pytest.fixture(scope="module")
def plan() -> TimedPlan:
    starts, goals = _formation()
    p = windres.plan(windres.Problem(starts, goals, arena="-2,-2,0,5,6,3"))
    assert windres.validate(p).valid
    return p


def _moving(plan) -> int:
    """The first drone that flies more than one piece (so joints exist)."""
    return next(i for i in range(plan.n) if len(plan.pieces[i]) >= 2)


def _time_scaled(pieces, factor):
    """The same path flown `factor` times as long (coefficient k scales by factor^-k)."""
    powers = np.arange(8)
    return [Piece(p.duration * factor, p.coeffs / factor**powers) for p in pieces]


# ---- the cases, one message each -----------------------------------------------------
def _no_pieces(plan, i):
    plan.pieces[i] = []


def _overflow(plan, i):
    plan.pieces[i][0].coeffs[0, 7] = 1e308  # its velocity, 7e308 tau^6, overflows


def _flown_in_0_2_s(plan, i):
    plan.pieces[i] = _time_scaled(plan.pieces[i], 0.2 / plan.durations[i])


def _first_piece_moved_3_cm(plan, i):
    plan.pieces[i][0].coeffs[0, 0] += 0.03


def _two_straight_pieces_at_full_speed(plan, i):
    a, b = plan.starts[i], plan.goals[i]
    half = float(np.linalg.norm(b - a)) / 2  # at 1 m/s: half the way in `half` seconds
    mid = (a + b) / 2
    pieces = []
    for p0 in (a, mid):
        c = np.zeros((4, 8))
        c[:3, 0] = p0
        c[:3, 1] = (b - a) / (2 * half)
        pieces.append(Piece(half, c))
    plan.pieces[i] = pieces


CASES = [
    (_no_pieces, "has no pieces to fly there"),
    (_overflow, "is not finite"),
    (_flown_in_0_2_s, "exceeds the profile's"),
    (_first_piece_moved_3_cm, "0.03 m from the drone's start"),
    (_two_straight_pieces_at_full_speed, "velocity jumps by 1 m/s from hover at the start of piece 0"),
]


@pytest.mark.parametrize("mutate, message", CASES, ids=[c[0].__name__.strip("_") for c in CASES])
def test_each_case_is_refused_by_validate_with_its_own_message(plan, mutate, message):
    bad = copy.deepcopy(plan)
    i = _moving(bad)
    mutate(bad, i)
    report = windres.validate(bad)
    assert not report.valid
    assert any(message in str(f) and f.drone == i for f in report.feasibility), report.feasibility
    others = [c[1] for c in CASES if c[1] != message]
    assert not any(m in str(f) for f in report.feasibility for m in others if m != "exceeds the profile's"), (
        "each case has its own message"
    )


def test_the_time_scaled_drone_is_reported_with_where_and_by_how_much(plan):
    bad = copy.deepcopy(plan)
    i = _moving(bad)
    _flown_in_0_2_s(bad, i)
    limits = [f for f in windres.validate(bad).feasibility if f.check == "limits"]
    speed = next(f for f in limits if "horizontal speed" in str(f))
    assert speed.drone == i and speed.value > 5 * speed.allowed  # about ten times the limit
    assert f"piece {speed.piece}" in str(speed) and "t = " in str(speed) and " % " in str(speed)
    assert any("acceleration" in str(f) and f.value > 50 * f.allowed for f in limits)


def test_the_planned_plan_passes_every_check(plan):
    assert check_plan(plan, build_profile(plan.profile).limits, memory_bytes=4096) == []


def _save(plan, path):
    plan.save(path)
    return str(path)


def _json_with(plan, tmp_path, edit):
    obj = plan.to_json()
    edit(obj)
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(obj))
    return str(path)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda o: o["drones"][3].update(id=2), "drones at positions 2 and 3 both have id 2; ids must be unique"),
        (lambda o: o["drones"][3].update(id=20), "drone at position 3 has id 20; ids must be 0..19"),
        (lambda o: (o["drones"][3].update(id=4), o["drones"][4].update(id=3)), "list the drones in id order 0..19"),
        (lambda o: o["drones"][5].update(pieces=[]), "drone 5: its goal is"),
        (
            lambda o: o["drones"][5]["pieces"][0]["x"].__setitem__(0, o["drones"][5]["start"][0] + 0.03),
            "drone 5 piece 0: begins at",
        ),
    ],
)
def test_load_refuses_an_inconsistent_file_in_one_line(plan, tmp_path, capsys, edit, message):
    path = _json_with(plan, tmp_path, edit)
    with pytest.raises(InputError, match="edited.json"):
        TimedPlan.load(path)
    assert main(["validate", path]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "Traceback" not in err


def test_validate_cli_separates_safety_from_feasibility(plan, tmp_path, capsys):
    assert main(["validate", _save(plan, tmp_path / "ok.json")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("VALID") and "\nsafety: ok" in out and "\nfeasibility: ok" in out
    bad = copy.deepcopy(plan)
    _two_straight_pieces_at_full_speed(bad, _moving(bad))
    assert main(["validate", _save(bad, tmp_path / "jump.json")]) == 1
    out = capsys.readouterr().out
    assert out.startswith("INVALID")
    safety, feasibility = out.split("\nsafety: ")[1].split("\nfeasibility: ")
    assert "velocity jumps" not in safety and "continuity:" in feasibility and "velocity jumps by 1 m/s" in feasibility


def test_positions_outside_the_arena_are_refused(plan):
    bad = copy.deepcopy(plan)
    bad.arena = {"min": [-2, -2, 0], "max": [5, 6, 1.2]}  # the goals are at 1.4 m
    found = [f for f in windres.validate(bad).feasibility if f.check == "arena"]
    assert found and "outside the arena" in str(found[0]) and found[0].value == pytest.approx(0.2, abs=1e-6)


def test_memory_is_checked_for_fly(plan, tmp_path, capsys):
    big = copy.deepcopy(plan)
    i = _moving(big)
    p = big.pieces[i][0]
    taus = np.linspace(0, p.duration, 33)[1:-1]  # split the first piece into 32 equal pieces: same flight
    big.pieces[i] = _split(p, taus) + big.pieces[i][1:]
    assert windres.validate(big).valid
    path = _save(big, tmp_path / "big.json")
    assert main(["validate", path]) == 0
    capsys.readouterr()
    assert main(["validate", path, "--for-fly"]) == 1
    out = capsys.readouterr().out
    assert f"drone {i}: {len(big.pieces[i])} pieces" in out and "trajectory memory" in out


def _split(piece, taus):
    """`piece` cut at local times `taus` into consecutive pieces (each re-expanded about its start)."""
    out, edges = [], [0.0, *taus, piece.duration]
    for a, b in zip(edges[:-1], edges[1:]):
        shifted = np.zeros_like(piece.coeffs)
        for axis in range(4):
            poly = np.polynomial.Polynomial(piece.coeffs[axis])
            shifted[axis] = np.pad(poly(np.polynomial.Polynomial([a, 1.0])).coef, (0, 8))[:8]
        out.append(Piece(b - a, shifted))
    return out


# ---- export and fly: the gate ------------------------------------------------------------------
@pytest.mark.parametrize("mutate, message", CASES, ids=[c[0].__name__.strip("_") for c in CASES])
def test_export_refuses_every_case_and_writes_nothing(plan, tmp_path, capsys, mutate, message):
    bad = copy.deepcopy(plan)
    mutate(bad, _moving(bad))
    path = _save(bad, tmp_path / "bad.json")
    for fmt in ("crazyswarm", "poly4d"):
        assert main(["export", path, str(tmp_path / "out"), "--format", fmt]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err and "Traceback" not in err
        assert not (tmp_path / "out").exists()


def test_fly_refuses_before_reading_the_swarm(plan, tmp_path, capsys):
    bad = copy.deepcopy(plan)
    _flown_in_0_2_s(bad, _moving(bad))
    path = _save(bad, tmp_path / "bad.json")
    log = tmp_path / "events.jsonl"
    assert main(["fly", path, "--swarm", str(tmp_path / "no-such-swarm.yaml"), "--log", str(log)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "refusing to fly it" in err and "exceeds the profile's" in err
    assert not log.exists()


def test_export_and_fly_refuse_limits_off_for_a_windres_plan(plan, tmp_path, capsys):
    path = _save(plan, tmp_path / "p.json")
    assert main(["export", path, str(tmp_path / "out"), "--limits", "off"]) == 2
    assert "--limits off is only for imported trajectories" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
    assert main(["fly", path, "--swarm", str(tmp_path / "s.yaml"), "--limits", "off"]) == 2
    assert "--limits off is only for imported trajectories" in capsys.readouterr().err


# ---- imported trajectories: reported beyond the limits, accepted geometry-only with a warning -----
def _fast_import(tmp_path):
    """An imported two-drone show (made elsewhere: no paths, method "imported") whose drone 0 flies
    its line in a fifth of the planned time; the drones fly 2 m apart, so only the limits fail."""
    show = windres.plan(windres.Problem([[0, 0, 1], [0, 2, 1]], [[1.5, 0, 1.2], [1.5, 2, 1.2]]))
    show.pieces[0] = _time_scaled(show.pieces[0], 0.2)
    d = tmp_path / "show"
    d.mkdir()
    for k in range(show.n):
        crazyswarm_csv.write_csv(d / f"cf{k:02d}.csv", show.pieces[k])
    return d, 0


def test_an_imported_fast_show_is_reported_and_flies_only_with_limits_off(plan, tmp_path, capsys):
    d, i = _fast_import(tmp_path)
    assert main(["import", str(d), "-o", str(tmp_path / "show.json")]) == 0
    assert "limit excesses" in capsys.readouterr().out
    path = str(tmp_path / "show.json")
    assert main(["validate", path]) == 1
    out = capsys.readouterr().out
    assert f"drone {i} piece" in out and "exceeds the profile's" in out and "--limits off" in out
    assert main(["validate", path, "--limits", "off"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("VALID") and "limits not checked" in out
    assert main(["export", path, str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "refusing to export it" in err and "--limits off" in err and not (tmp_path / "out").exists()
    assert main(["export", path, str(tmp_path / "out"), "--limits", "off"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("windres export: warning:") and f"drone {i} piece" in err
    assert len(list((tmp_path / "out").glob("*.csv"))) == 2


def test_limits_off_never_lets_broken_geometry_through(plan, tmp_path, capsys):
    d, i = _fast_import(tmp_path)
    main(["import", str(d), "-o", str(tmp_path / "show.json")])
    show = TimedPlan.load(tmp_path / "show.json")
    _two_straight_pieces_at_full_speed(show, (i + 1) % show.n)
    path = _save(show, tmp_path / "broken.json")
    capsys.readouterr()
    assert main(["export", path, str(tmp_path / "out"), "--limits", "off"]) == 2
    assert "velocity jumps" in capsys.readouterr().err and not (tmp_path / "out").exists()
