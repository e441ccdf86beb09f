"""The swarm file of `windres fly` and the safety rules (pure logic, no radios)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from windres.crazyflie.safety import SafetyLimits, SafetyMonitor
from windres.crazyflie.swarm_file import load_swarm, write_swarm
from windres.errors import InputError

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "swarm.yaml"


def test_example_swarm_file_loads():
    if not EXAMPLE.exists():
        pytest.skip("docs are not part of an installed package")
    s = load_swarm(EXAMPLE)
    assert s.uris[0] == "radio://0/80/2M/E7E7E7E701" and s.uris[3] == "radio://0/80/2M/E7E7E7E704"
    assert s.uris[5] == "udp://127.0.0.1:19855" and len(s.uris) == 6
    assert s.cache == Path.home() / ".cache" / "windres" / "cflib"
    s.check_plan(6)


def test_relative_cache_is_relative_to_the_swarm_file(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("cache: toc\ndrones:\n  1: udp://127.0.0.1:2\n  0: udp://127.0.0.1:1\n")
    s = load_swarm(p)
    assert s.cache == (tmp_path / "toc").resolve() and list(s.uris) == [0, 1]


def test_write_then_load(tmp_path):
    write_swarm(tmp_path / "w.yaml", ["udp://127.0.0.1:5", "udp://127.0.0.1:6"])
    assert load_swarm(tmp_path / "w.yaml").uris == {0: "udp://127.0.0.1:5", 1: "udp://127.0.0.1:6"}


@pytest.mark.parametrize(
    "text, message",
    [
        ("drones: [a, b]\n", "expected a mapping with 'drones:"),
        ("drones:\n  x: radio://0/80/2M\n", "drone id 'x' is not a non-negative integer"),
        ("drones:\n  -1: radio://0/80/2M\n", "drone id -1 is not a non-negative integer"),
        ("drones:\n  0: hello\n", "drone 0: 'hello' is not a Crazyflie URI"),
        ("drones:\n  0: {url: radio://0}\n", "drone 0: None is not a Crazyflie URI"),
        ("drones:\n  0: radio://0/80/2M/E7\n  1: radio://0/80/2M/E7\n", "drones 0 and 1 share the URI"),
        ("drones: {0: radio://0\n", "not valid YAML"),
        ("cache: [1]\ndrones:\n  0: radio://0\n", "'cache' must be a directory path"),
    ],
)
def test_bad_swarm_files_are_named(tmp_path, text, message):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(InputError) as exc:
        load_swarm(p)
    assert str(exc.value).startswith(str(p)) and message in str(exc.value)


def test_swarm_must_match_the_plan(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("drones:\n  0: udp://127.0.0.1:1\n  7: udp://127.0.0.1:2\n")
    s = load_swarm(p)
    with pytest.raises(InputError, match="unknown drone id 7 \\(the plan has drones 0..2\\)"):
        s.check_plan(3)
    p.write_text("drones:\n  0: udp://127.0.0.1:1\n")
    with pytest.raises(InputError, match="plan drone 1 has no URI"):
        load_swarm(p).check_plan(2)


# ---- safety rules -----------------------------------------------------------------------------
def test_link_timeout_and_explicit_loss():
    m = SafetyMonitor([0, 1, 2], SafetyLimits(link_timeout=0.5))
    for d in (0, 1, 2):
        m.sample(d, 10.0, (0, 0, 1), 4.0)
    assert m.check(10.4) == []
    m.sample(0, 10.45, (0, 0, 1), 4.0)
    m.link_lost(2, "cflib: connection refused")
    v = m.check(10.6)
    assert [(x.drone, x.rule) for x in v] == [(1, "link"), (2, "link")]
    assert "no telemetry for 0.60 s" in v[0].message and "connection refused" in v[1].message
    # a drone that never answered is lost once the timeout has passed since monitoring began
    m2 = SafetyMonitor([0], SafetyLimits(link_timeout=0.5))
    assert m2.check(5.3, since=5.0) == [] and m2.check(5.6, since=5.0)[0].rule == "link"


def test_deviation_and_battery_rules():
    lim = SafetyLimits(max_deviation=0.3, min_battery_flight=3.2, low_battery_samples=3)
    m = SafetyMonitor([0, 1], lim)
    m.sample(0, 1.0, (0, 0, 1), 4.0)
    m.sample(1, 1.0, (1, 0.0, 1), 4.0)
    expected = {0: np.array([0, 0, 1.0]), 1: np.array([1, 0.35, 1.0])}
    v = m.check(1.0, expected)
    assert [(x.drone, x.rule) for x in v] == [(1, "deviation")] and v[0].details["deviation"] == pytest.approx(0.35)
    for k in range(2):  # a brief sag is tolerated ...
        m.sample(0, 1.1 + k * 0.05, (0, 0, 1), 3.0)
    assert m.check(1.2) == []
    m.sample(0, 1.2, (0, 0, 1), 3.0)  # ... a sustained one is not
    assert [(x.drone, x.rule) for x in m.check(1.25)] == [(0, "battery")]
    m.sample(0, 1.3, (0, 0, 1), 3.9)
    assert m.check(1.3) == []
    # a stale position is not compared with the plan (a silent link is the link rule's business)
    m.sample(1, 1.3, (1, 0.0, 1), 4.0)
    assert m.check(1.5, expected) and m.check(1.7, {1: np.array([5.0, 0, 1])}) == []


def test_preflight_problems():
    m = SafetyMonitor([0], SafetyLimits())
    assert m.preflight(0, (0, 0, 1)) == ["no position estimate received"]
    m.sample(0, 0.0, (0.05, 0.0, 0.02), 4.1, 1e-4)
    assert m.preflight(0, (0, 0, 1)) == []
    m.sample(0, 0.1, (1.0, 0.0, 0.5), 3.5, 0.01)
    problems = m.preflight(0, (0, 0, 1))
    assert len(problems) == 4
    assert "battery 3.50 V" in problems[0] and "not converged" in problems[1]
    assert "1.00 m from its plan start" in problems[2] and "not on the ground" in problems[3]


def test_plan_is_evaluated_at_each_drones_own_sample_time():
    m = SafetyMonitor([0, 1], SafetyLimits(max_deviation=0.1))
    m.sample(0, 2.00, (0.0, 0, 1), 4.0)
    m.sample(1, 2.04, (0.2, 0, 1), 4.0)
    seen = {}

    def plan_at(times):  # a plan moving at 5 m/s along x for both drones
        seen.update(times)
        return {d: np.array([5.0 * (t - 2.0), 0, 1]) for d, t in times.items()}

    assert m.check(2.05, expected_at=plan_at) == []  # 0.2 m at 2.04 s is on plan, not 0.25 m late
    assert seen == {0: 2.00, 1: 2.04}
    assert m.snapshot(1).max_deviation == pytest.approx(0.0)
