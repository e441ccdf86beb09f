"""windres simulate: plan and baseline modes, outputs, one-line errors."""

import json

import numpy as np
import pytest

from windres.cli import main


def write(path, rows):
    path.write_text("x,y,z\n" + "\n".join(",".join(str(v) for v in r) for r in rows) + "\n")
    return str(path)


def test_baseline_run_writes_csv_and_json(tmp_path, capsys):
    s = write(tmp_path / "s.csv", [[0, 0, 1], [1, 0, 1]])
    g = write(tmp_path / "g.csv", [[0.5, 2, 1.2], [1.5, 2, 1.2]])
    out = tmp_path / "run.csv"
    assert main(["simulate", "--controller", "bvc", s, g, "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "makespan" in text and "collisions    0" in text
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape[1] == 8 and set(data[:, 1]) == {0.0, 1.0}
    meta = json.loads((tmp_path / "run.json").read_text())
    assert meta["controller"] == "bvc" and meta["reached"] and meta["collision_count"] == 0


def test_deadlock_is_reported_and_fails_only_with_strict(tmp_path, capsys):
    s = write(tmp_path / "s.csv", [[0, 0, 1], [2, 0, 1]])
    g = write(tmp_path / "g.csv", [[2, 0, 1], [0, 0, 1]])
    assert main(["simulate", "--controller", "im", s, g, "-o", str(tmp_path / "r.csv"), "--wind", "off"]) == 0
    assert "DEADLOCK" in capsys.readouterr().out
    assert (
        main(["simulate", "--controller", "im", s, g, "-o", str(tmp_path / "r2.csv"), "--wind", "off", "--strict"]) == 1
    )
    meta = json.loads((tmp_path / "r2.json").read_text())
    assert meta["deadlock"] and not meta["reached"]


def test_plan_mode(tmp_path, capsys):
    s = write(tmp_path / "s.csv", [[0, 0, 1], [1, 0, 1], [0, 1, 1]])
    g = write(tmp_path / "g.csv", [[0.5, 2, 1.2], [1.5, 2, 1.2], [0.5, 3, 1.2]])
    plan = tmp_path / "plan.json"
    assert main(["plan", s, g, "-o", str(plan)]) == 0
    assert main(["simulate", str(plan), "--wind", "off", "-o", str(tmp_path / "p.csv")]) == 0
    meta = json.loads((tmp_path / "p.json").read_text())
    assert meta["collision_count"] == 0 and abs(meta["makespan"] - meta["plan_makespan"]) < 0.05


@pytest.mark.parametrize(
    "argv, message",
    [
        (["simulate", "--controller", "im", "{s}", "-o", "{o}"], "takes START.csv GOAL.csv"),
        (["simulate", "--controller", "apf", "{s}", "{s}", "-o", "{o}", "--option", "nope"], "KEY=NUMBER"),
        (["simulate", "--controller", "apf", "{s}", "{s}", "-o", "{o}", "--option", "nope=1"], "unknown option"),
        (["simulate", "{tmp}/missing.json", "-o", "{o}"], "missing.json"),
        (["simulate", "--controller", "apf", "{s}", "{s}", "-o", "{o}", "--threads", "-2"], "threads must be"),
    ],
)
def test_bad_input_is_one_line(tmp_path, capsys, argv, message):
    s = write(tmp_path / "s.csv", [[0, 0, 1]])
    argv = [a.format(s=s, o=str(tmp_path / "o.csv"), tmp=tmp_path) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
