"""CLI behaviour of the Crazyflie verbs that needs no drone: bad input is one line and exit 2, refused
before any radio traffic; the event log format."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from windres.cli import build_parser, main
from windres.crazyflie.events import EventLog, read_events
from windres.timed_plan import Piece, TimedPlan


def _plan(tmp_path, n_pieces=2, n=2):
    from windres.profiles import profile_dict

    def hover(i):
        c = np.zeros((4, 8))
        c[0, 0], c[2, 0] = i, 1.0
        return c

    plan = TimedPlan(
        np.array([[i, 0, 1.0] for i in range(n)]),
        np.array([[i, 0, 1.0] for i in range(n)]),
        np.zeros(n),
        [[Piece(0.5, hover(i)) for _ in range(n_pieces)] for i in range(n)],
        profile=profile_dict("crazyflie21"),
    )
    plan.save(tmp_path / "plan.json")
    return tmp_path / "plan.json"


def test_verbs_are_registered():
    text = build_parser().format_help()
    for verb in ("export", "import", "fly", "emulate"):
        assert verb in text


def test_fly_refuses_a_swarm_file_that_does_not_match_the_plan(tmp_path, capsys):
    plan = _plan(tmp_path)
    (tmp_path / "s.yaml").write_text("drones:\n  0: udp://127.0.0.1:9\n  5: udp://127.0.0.1:10\n")
    assert main(["fly", str(plan), "--swarm", str(tmp_path / "s.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "unknown drone id 5" in err and "Traceback" not in err


def test_fly_refuses_a_plan_too_big_before_connecting(tmp_path, capsys):
    plan = _plan(tmp_path, n_pieces=32)
    (tmp_path / "s.yaml").write_text("drones:\n  0: udp://127.0.0.1:9\n  1: udp://127.0.0.1:10\n")
    log = tmp_path / "ev.jsonl"
    assert main(["fly", str(plan), "--swarm", str(tmp_path / "s.yaml"), "--log", str(log)]) == 2
    assert "drone 0: 32 pieces (4224 bytes)" in capsys.readouterr().err
    assert not log.exists() or "connecting" not in log.read_text()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--takeoff-time", "0"], "--takeoff-time must be > 0"),
        (["--log-period-ms", "5"], "--log-period-ms must be within 10..2550"),
        (["--start-delay", "-1"], "--start-delay and --settle-time must be >= 0"),
    ],
)
def test_fly_rejects_bad_options(tmp_path, capsys, args, message):
    plan = _plan(tmp_path)
    (tmp_path / "s.yaml").write_text("drones:\n  0: udp://127.0.0.1:9\n  1: udp://127.0.0.1:10\n")
    assert main(["fly", str(plan), "--swarm", str(tmp_path / "s.yaml"), *args]) == 2
    assert message in capsys.readouterr().err


def test_emulate_rejects_bad_counts(tmp_path, capsys):
    assert main(["emulate", "--drones", "0"]) == 2
    assert "--drones must be within 1..256" in capsys.readouterr().err
    plan = _plan(tmp_path)
    assert main(["emulate", "--drones", "3", "--plan", str(plan)]) == 2
    assert "has 2 drones" in capsys.readouterr().err


def test_event_log_lines_carry_their_times(tmp_path):
    clock = iter([10.0, 11.0, 12.5]).__next__
    stream = io.StringIO()
    log = EventLog(tmp_path / "e.jsonl", stream=stream, clock=clock)
    log.record("connected", 3, uri="udp://x")
    log.set_epoch(12.0)
    log.record("link_lost", 2, level="error", reason="gone")
    log.close()
    events = read_events(tmp_path / "e.jsonl")
    assert [e["kind"] for e in events] == ["connected", "link_lost"]
    assert events[0]["t"] == 10.0 and "show_t" not in events[0] and events[0]["uri"] == "udp://x"
    assert events[1]["show_t"] == -1.0 and events[1]["drone"] == 2 and events[1]["level"] == "error"
    assert all(e["wall"].endswith("+00:00") for e in events)
    lines = stream.getvalue().splitlines()
    assert "connected drone 3 uri=udp://x" in lines[0] and "show   -1.000s" in lines[1]
    json.dumps(events)  # plain JSON


def test_sample_clock_uses_the_least_delayed_packet_and_unwraps():
    from windres.crazyflie.clock_sync import TICK_WRAP, SampleClock

    c = SampleClock()
    assert c.to_host(1000, 50.030) == pytest.approx(50.030)  # first guess: no delay
    assert c.to_host(1050, 50.081) == pytest.approx(50.080)  # delayed 1 ms more: mapped by the first
    assert c.to_host(1100, 50.1005) == pytest.approx(50.1005)  # less delayed: offset improves
    assert c.to_host(1150, 50.190) == pytest.approx(50.1505)  # a 40 ms host stall is not a 40 ms shift
    late = c.to_host(TICK_WRAP - 10, 60.0)
    assert c.to_host(40, 61.0) == pytest.approx(late + 0.050)  # continues across the 24-bit wrap
