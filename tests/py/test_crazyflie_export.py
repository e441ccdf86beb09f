"""`windres export` / `windres import`: Crazyswarm CSV and Poly4D files, lossless round trip, and
clear one-line errors for bad files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from windres.cli import main
from windres.crazyflie import crazyswarm_csv, poly4d
from windres.crazyflie.importer import import_dir
from windres.errors import InputError
from windres.timed_plan import Piece, TimedPlan


def _plan():
    """Four drones 3 m apart (they never meet, whatever their start times), each flying its own
    line, and a drone whose start equals its goal; start times chosen to test exact round trips."""
    import windres

    starts = np.array([[3.0 * i, 0.0, 1.0] for i in range(4)] + [[3.0, 3.0, 1.0]])
    goals = starts + np.array([[0.3, 0.0, 0.0], [1.0, 0.5, 0.2], [0.0, 2.0, 0.0], [0.5, 0.5, 0.5], [0.0, 0.0, 0.0]])
    plan = windres.plan(windres.Problem(starts, goals), assign="identity")
    plan.start_times = np.array([0.0, 0.1234567890123, 2.5, 1e-9, 0.7])
    assert windres.validate(plan).valid and not plan.pieces[4]
    return plan


def test_export_import_round_trip_is_lossless(tmp_path, capsys):
    plan = _plan()
    plan.save(tmp_path / "plan.json")
    assert main(["export", str(tmp_path / "plan.json"), "--format", "crazyswarm", str(tmp_path / "cs")]) == 0
    files = sorted(p.name for p in (tmp_path / "cs").iterdir())
    assert files == [f"drone_{i:03d}.csv" for i in range(5)] + ["start_times.yaml"]
    assert main(["import", str(tmp_path / "cs"), "-o", str(tmp_path / "back.json")]) == 0
    back = TimedPlan.load(tmp_path / "back.json")
    assert back.n == plan.n
    np.testing.assert_array_equal(back.start_times, plan.start_times)  # bit for bit
    for a, b in zip(plan.pieces, back.pieces):
        assert len(a) == len(b)
        for pa, pb in zip(a, b):
            assert pa.duration == pb.duration
            np.testing.assert_array_equal(pa.coeffs, pb.coeffs)
    np.testing.assert_allclose(back.starts, plan.starts, atol=1e-12)
    np.testing.assert_allclose(back.goals, plan.goals, atol=1e-12)
    assert back.makespan == plan.makespan


def test_csv_has_the_published_33_column_header(tmp_path):
    crazyswarm_csv.write_csv(tmp_path / "a.csv", _plan().pieces[0])
    header = (tmp_path / "a.csv").read_text().splitlines()[0].split(",")
    assert len(header) == 33
    assert header[:3] == ["duration", "x^0", "x^1"] and header[8:10] == ["x^7", "y^0"] and header[-1] == "yaw^7"


def test_hand_written_crazyswarm_csv_imports(tmp_path):
    d = tmp_path / "show"
    d.mkdir()
    header = "Duration," + ",".join(f"{a}^{k}" for a in ("x", "y", "z", "yaw") for k in range(8))
    # drone flies +1 m in x over 2 s with a cubic (x = 3/4 t^2 - 1/4 t^3), at z = 1
    row = ["2.0", "0", "0", "0.75", "-0.25", "0", "0", "0", "0"] + ["0.5"] + ["0"] * 7 + ["1"] + ["0"] * 7 + ["0"] * 8
    (d / "cf10.csv").write_text(
        "# hand-written test trajectory\n# columns: duration, x^0..x^7, y^0..y^7, z^0..z^7, yaw^0..yaw^7\n"
        + header
        + "\n"
        + ", ".join(row)
        + "\n\n"
    )
    (d / "cf2.csv").write_text(header + "\n" + ",".join(row) + "\n")
    plan = import_dir(d, {"cf10.csv": 1.5})
    assert plan.n == 2  # natural order: cf2 before cf10
    np.testing.assert_allclose(plan.starts, [[0, 0.5, 1], [0, 0.5, 1]])
    np.testing.assert_allclose(plan.goals, [[1, 0.5, 1], [1, 0.5, 1]])
    np.testing.assert_array_equal(plan.start_times, [0.0, 1.5])
    assert plan.makespan == pytest.approx(3.5)
    np.testing.assert_allclose(plan.positions([2.5])[0, 1], [0.5, 0.5, 1.0])  # halfway, 1 s into its flight


@pytest.mark.parametrize(
    "body, message",
    [
        ("duration,x^0\n1,2\n", "row 1: header must be 33 columns"),
        (
            "1.0," + ",".join(["0"] * 31) + "\n",
            "row 1: expected 33 columns (duration, 8 coefficients each for x, y, z, yaw), got 32",
        ),
        ("# c\n1.0," + ",".join(["0"] * 30) + ",abc,0\n", "row 2, column yaw^6: 'abc' is not a number"),
        ("-1.0," + ",".join(["0"] * 32) + "\n", "row 1: duration -1.0 is negative"),
        ("# only a comment\n", "no trajectory pieces"),
        ("1.0," + ",".join(["0"] * 31) + ",nan\n", "column yaw^7: value 'nan' is not finite"),
    ],
)
def test_malformed_csv_names_file_row_and_value(tmp_path, body, message):
    p = tmp_path / "bad.csv"
    p.write_text(body)
    with pytest.raises(InputError) as exc:
        crazyswarm_csv.read_csv(p)
    assert str(exc.value).startswith(str(p)) and message in str(exc.value)


def test_cli_errors_are_one_line_and_exit_2(tmp_path, capsys):
    d = tmp_path / "show"
    d.mkdir()
    (d / "a.csv").write_text("1,2,3\n")
    assert main(["import", str(d), "-o", str(tmp_path / "p.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a.csv: row 1: expected 33 columns" in err and "Traceback" not in err
    assert main(["import", str(d), "-o", str(tmp_path / "p.json"), "--start-time", "zz.csv=1"]) == 2
    assert "'zz.csv'" in capsys.readouterr().err
    assert main(["import", str(d), "-o", str(tmp_path / "p.json"), "--start-time", "a.csv"]) == 2
    assert "FILE=SECONDS" in capsys.readouterr().err


def test_export_refuses_to_overwrite_files_unless_forced(tmp_path, capsys):
    plan = _plan()
    plan.save(tmp_path / "plan.json")
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("user data")
    assert main(["export", str(tmp_path / "plan.json"), str(out)]) == 2
    assert "already has files" in capsys.readouterr().err
    assert (out / "mine.txt").read_text() == "user data" and len(list(out.iterdir())) == 1
    assert main(["export", str(tmp_path / "plan.json"), str(out), "--force"]) == 0
    # import refuses to overwrite an existing plan file too
    (tmp_path / "keep.json").write_text("{}")
    assert main(["import", str(out), "-o", str(tmp_path / "keep.json")]) == 2
    assert (tmp_path / "keep.json").read_text() == "{}"


def test_poly4d_export_is_the_uploaded_bytes(tmp_path):
    plan = _plan()
    plan.save(tmp_path / "plan.json")
    assert main(["export", str(tmp_path / "plan.json"), "--format", "poly4d", str(tmp_path / "bin")]) == 0
    for i in range(plan.n):
        raw = (tmp_path / "bin" / f"drone_{i:03d}.poly4d").read_bytes()
        expected = plan.pieces[i] or [poly4d.hold_piece(plan.goals[i], 0.0)]
        assert raw == poly4d.pack_pieces(expected)
        assert len(raw) == 132 * len(expected)
    assert main(["export", str(tmp_path / "plan.json"), "--format", "poly4d", "--embed-hold", str(tmp_path / "h")]) == 0
    raw = (tmp_path / "h" / "drone_002.poly4d").read_bytes()
    first = poly4d.unpack_pieces(raw)[0]
    assert first.duration == pytest.approx(2.5) and np.allclose(first.coeffs[:3, 0], plan.starts[2], atol=1e-6)


def test_export_refuses_a_plan_too_big_for_the_memory(tmp_path, capsys):
    from windres.profiles import profile_dict

    c = np.zeros((4, 8))
    c[2, 0] = 1.0  # 40 pieces of hover at 1 m
    plan = TimedPlan(
        np.array([[0.0, 0.0, 1.0]]),
        np.array([[0.0, 0.0, 1.0]]),
        np.zeros(1),
        [[Piece(0.1, c) for _ in range(40)]],
        profile=profile_dict("crazyflie21"),
    )
    plan.save(tmp_path / "big.json")
    assert main(["export", str(tmp_path / "big.json"), str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "drone 0: 40 pieces (5280 bytes)" in err and "--refit" in err
    assert not (tmp_path / "o").exists()  # refused before writing anything
    assert main(["export", str(tmp_path / "big.json"), str(tmp_path / "o"), "--refit"]) == 0
    assert "refit 40 -> 31 pieces" in capsys.readouterr().err
    assert len(crazyswarm_csv.read_csv(tmp_path / "o" / "drone_000.csv")) == 31


def test_imported_plan_file_is_a_valid_windres_plan(tmp_path):
    plan = _plan()
    plan.save(tmp_path / "plan.json")
    main(["export", str(tmp_path / "plan.json"), str(tmp_path / "cs")])
    main(["import", str(tmp_path / "cs"), "-o", str(tmp_path / "b.json")])
    obj = json.loads((tmp_path / "b.json").read_text())
    assert obj["format"] == "windres.plan" and obj["version"] == 1 and obj["method"] == "imported"
    assert obj["source"]["files"][0] == "drone_000.csv"
    assert obj["profile"]["limits"]["v_horizontal"] > 0  # the default profile is embedded


def test_a_planned_show_survives_export_import_and_still_validates(tmp_path, capsys):
    import windres

    starts = np.array([[-1.0, 0.0, 1.0], [0.0, -1.0, 1.0], [2.5, 0.0, 1.2]])
    goals = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [3.5, 1.0, 1.2]])
    plan = windres.plan(windres.Problem(starts, goals), assign="identity", smooth=False)
    assert plan.start_times.max() > 0  # the crossing pair is staggered
    plan.save(tmp_path / "p.json")
    assert main(["export", str(tmp_path / "p.json"), str(tmp_path / "cs")]) == 0
    assert main(["import", str(tmp_path / "cs"), "-o", str(tmp_path / "b.json")]) == 0
    back = TimedPlan.load(tmp_path / "b.json")
    original, imported = windres.validate(plan), windres.validate(back)
    assert imported.valid == original.valid and imported.violations == original.violations
    # without its start times the crossing pair flies at once: validation sees a different, unsafe show
    (tmp_path / "cs" / "start_times.yaml").unlink()
    assert main(["import", str(tmp_path / "cs"), "-o", str(tmp_path / "z.json")]) == 0
    stripped = windres.validate(TimedPlan.load(tmp_path / "z.json"))
    assert not stripped.valid and stripped.violations != original.violations


def test_csv_text_round_trip_is_exact_for_any_finite_values():
    from hypothesis import given, settings
    from hypothesis import strategies as st

    finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
    piece = st.tuples(
        st.floats(min_value=0, max_value=1e6, allow_nan=False), st.lists(finite, min_size=32, max_size=32)
    )

    @settings(max_examples=60, deadline=None)
    @given(st.lists(piece, min_size=1, max_size=4))
    def check(rows):
        import tempfile
        from pathlib import Path

        pieces = [Piece(d, np.array(c).reshape(4, 8)) for d, c in rows]
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "t.csv"
            crazyswarm_csv.write_csv(path, pieces)
            back = crazyswarm_csv.read_csv(path)
        assert [p.duration for p in back] == [p.duration for p in pieces]
        for a, b in zip(pieces, back):
            np.testing.assert_array_equal(a.coeffs, b.coeffs)

    check()
