"""End to end: `windres fly` (a separate process, real cflib over its UDP link) against emulated
Crazyflies on 127.0.0.1. Every run has a watchdog: a hang fails the test instead of blocking CI."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import Polynomial

pytest.importorskip("cflib")

from windres.crazyflie import poly4d  # noqa: E402
from windres.crazyflie.emulator import EmulatorSwarm  # noqa: E402
from windres.crazyflie.swarm_file import write_swarm  # noqa: E402
from windres.timed_plan import Piece, TimedPlan  # noqa: E402

import windres.crazyflie  # noqa: E402

PACKAGE_ROOT = Path(windres.crazyflie.__file__).resolve().parents[2]  # the windres this test imported
START_TOLERANCE_S = 0.020  # the runtime's behaviour requirement: start commands within 20 ms
FAST = ["--takeoff-time", "0.6", "--goto-time", "0.6", "--land-time", "0.6", "--settle-time", "0.3",
        "--start-delay", "0.5"]


# ---- plans (generated, no fixture files) ------------------------------------------------------
def _line_pieces(s, g, duration, n_split=2):
    """Rest-to-rest straight flight (7th-order blend) split into n_split Poly4D pieces."""
    d = np.asarray(g, float) - np.asarray(s, float)
    base = np.zeros((4, 8))
    base[:3, 0] = s
    for k, c in ((4, 35), (5, -84), (6, 70), (7, -20)):
        base[:3, k] = c * d / duration**k
    h = duration / n_split
    out = []
    for j in range(n_split):
        c = np.zeros((4, 8))
        for a in range(4):
            q = Polynomial(base[a])(Polynomial([j * h, 1.0])).coef
            c[a, : len(q)] = q
        out.append(Piece(h, c))
    return out


def _formation(n):
    starts = np.array([[0.6 * i, 0.0, 1.0] for i in range(n)])
    goals = np.array([[0.6 * (n - 1 - i), 1.2, 1.3] for i in range(n)])
    return starts, goals


def make_plan(n: int) -> TimedPlan:
    """A plan from windres's planner when it is available, else staggered straight lines."""
    starts, goals = _formation(n)
    try:
        import windres

        if hasattr(windres, "plan") and hasattr(windres, "Problem"):
            return windres.plan(windres.Problem(starts, goals))
    except ImportError:
        pass
    times = np.array([0.35 * i for i in range(n)])
    return TimedPlan(starts, goals, times, [_line_pieces(s, g, 2.0) for s, g in zip(starts, goals)])


# ---- harness ----------------------------------------------------------------------------------
class Flight:
    """Emulators for a plan + a `windres fly` process; `run()` returns its exit code."""

    def __init__(self, tmp_path: Path, plan: TimedPlan):
        self.plan = plan
        self.dir = tmp_path
        self.plan_path = tmp_path / "plan.json"
        plan.save(self.plan_path)
        ground = plan.starts.copy()
        ground[:, 2] = 0.0
        self.emu = EmulatorSwarm(ground).start()
        self.swarm_path = tmp_path / "swarm.yaml"
        write_swarm(self.swarm_path, self.emu.uris, cache=str(tmp_path / "toc-cache"))
        self.log_path = tmp_path / "events.jsonl"
        self.proc: subprocess.Popen | None = None
        self.stderr = ""

    def start(self, *extra: str) -> None:
        cmd = [sys.executable, "-c", "import sys; from windres.cli import main; sys.exit(main(sys.argv[1:]))",
               "fly", str(self.plan_path), "--swarm", str(self.swarm_path), "--log", str(self.log_path), *FAST, *extra]
        env = {**os.environ, "PYTHONPATH": str(PACKAGE_ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
        self.proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def wait(self, timeout: float = 90.0) -> int:
        try:
            out, err = self.proc.communicate(timeout=timeout)  # the watchdog
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, err = self.proc.communicate()
            pytest.fail(f"windres fly hung for {timeout} s; stderr tail:\n{err[-3000:]}")
        self.stderr = err
        return self.proc.returncode

    def run(self, *extra: str, timeout: float = 90.0) -> int:
        self.start(*extra)
        return self.wait(timeout)

    def events(self) -> list[dict]:
        return [json.loads(line) for line in self.log_path.read_text().splitlines()]

    def t0(self) -> float:
        return next(e for e in self.events() if e["kind"] == "show_clock")["t0_monotonic"]

    def close(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()
        self.emu.stop()


@pytest.fixture
def flight_factory(tmp_path):
    flights = []

    def make(n):
        f = Flight(tmp_path, make_plan(n))
        flights.append(f)
        return f

    yield make
    for f in flights:
        f.close()


def _when(predicate, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.01)


# ---- tests --------------------------------------------------------------------------------------
def test_six_drones_fly_the_plan_end_to_end(flight_factory):
    f = flight_factory(6)
    plan = f.plan
    code = f.run()
    assert code == 0, f.stderr[-3000:]
    t0 = f.t0()
    offsets = []
    for i, drone in enumerate(f.emu.drones):
        # the uploaded bytes decode back to the plan's pieces (as float32, the firmware's type)
        n = len(plan.pieces[i])
        defined = drone.events("define_trajectory")
        assert [(e.details["offset"], e.details["n_pieces"]) for e in defined] == [(0, n)]
        assert drone.memory()[: n * poly4d.PIECE_BYTES] == poly4d.pack_pieces(plan.pieces[i])
        decoded = poly4d.unpack_pieces(drone.memory(), 0, n)
        for got, want in zip(decoded, plan.pieces[i]):
            assert got.duration == pytest.approx(want.duration, rel=1e-6)
            np.testing.assert_allclose(got.coeffs, want.coeffs, rtol=1e-6, atol=1e-6)
        # one start command per drone, within 20 ms of its planned start on the show clock
        starts = drone.events("start_trajectory")
        assert len(starts) == 1 and starts[0].details["ok"]
        offset = starts[0].t - (t0 + plan.start_times[i])
        offsets.append(offset)
        assert -0.002 <= offset <= START_TOLERANCE_S, f"drone {i} start command {offset * 1000:.1f} ms off"
        # it reached its goal (where it was when told to land), then landed there
        lands = drone.events("land")
        assert len(lands) == 1
        np.testing.assert_allclose(lands[0].details["position"], plan.goals[i], atol=0.01)
        final = drone.position()
        np.testing.assert_allclose(final[:2], plan.goals[i][:2], atol=0.01)
        assert final[2] == pytest.approx(0.0, abs=1e-6)
        assert not drone.physics.armed
    kinds = [e["kind"] for e in f.events()]
    for step in ("connected", "preflight_ok", "uploaded", "armed", "takeoff", "at_start_poses", "show_clock",
                 "start_trajectory", "show_complete", "land", "landed", "done"):
        assert step in kinds, step
    assert all("t" in e and "wall" in e for e in f.events())
    print(f"start command offsets (ms): {[round(o * 1000, 2) for o in offsets]}")


def test_dropped_link_mid_flight_lands_all_others(flight_factory):
    f = flight_factory(6)
    victim = 2
    dropped_at = []

    def saboteur():
        d = f.emu.drones[victim]
        try:
            _when(lambda: d.events("start_trajectory"), 60, "drone 2 to start")
        except AssertionError:
            return
        time.sleep(0.3)
        dropped_at.append(time.monotonic())
        d.drop_link()

    threading.Thread(target=saboteur, daemon=True).start()
    code = f.run()
    assert code == 3, f.stderr[-3000:]
    assert dropped_at, "the link was never dropped"
    events = f.events()
    lost = [e for e in events if e["kind"] == "link_lost"]
    assert lost and lost[0]["drone"] == victim and "show_t" in lost[0]
    abort = next(e for e in events if e["kind"] == "abort")
    assert abort["drone"] == victim and abort["rule"] == "link"
    assert abort["t"] - dropped_at[0] < 1.5  # detected promptly (the link timeout is 1 s at most)
    for i, drone in enumerate(f.emu.drones):
        if i == victim:
            assert not drone.events("land")  # unreachable: it keeps flying its trajectory
            continue
        lands = drone.events("land")
        assert len(lands) == 1 and lands[0].t > dropped_at[0]
        assert drone.position()[2] == pytest.approx(0.0, abs=1e-6)
    assert "link_lost" in f.stderr and "abort" in f.stderr


def test_silent_drone_is_detected_by_the_telemetry_watchdog(flight_factory):
    f = flight_factory(3)
    victim = 1
    threading.Thread(
        target=lambda: (_when(lambda: f.emu.drones[0].events("start_trajectory"), 60, "show start"),
                        f.emu.drones[victim].stop_answering()), daemon=True).start()
    code = f.run("--link-timeout", "0.5")
    assert code == 3, f.stderr[-3000:]
    abort = next(e for e in f.events() if e["kind"] == "abort")
    assert abort["drone"] == victim and abort["rule"] == "link" and "no telemetry" in abort["reason"]
    for i in (0, 2):
        assert f.emu.drones[i].events("land") and f.emu.drones[i].position()[2] == pytest.approx(0.0, abs=1e-6)


def test_low_battery_in_flight_lands_everyone(flight_factory):
    f = flight_factory(3)
    threading.Thread(
        target=lambda: (_when(lambda: f.emu.drones[0].events("start_trajectory"), 60, "show start"),
                        f.emu.drones[0].set_battery(3.0)), daemon=True).start()
    code = f.run()
    assert code == 3, f.stderr[-3000:]
    abort = next(e for e in f.events() if e["kind"] == "abort")
    assert abort["drone"] == 0 and abort["rule"] == "battery"
    for d in f.emu.drones:  # the low one is reachable, so it lands too
        assert d.events("land") and d.position()[2] == pytest.approx(0.0, abs=1e-6)


def test_preflight_refuses_low_battery_and_wrong_spot_without_arming(flight_factory):
    f = flight_factory(3)
    f.emu.drones[1].set_battery(3.5)
    f.emu.drones[2].physics.position[:2] += 1.0  # not where the plan starts it
    code = f.run()
    assert code == 3
    failed = {e["drone"]: e["problems"] for e in f.events() if e["kind"] == "preflight_failed"}
    assert set(failed) == {1, 2}
    assert "battery" in failed[1][0] and "from its plan start" in failed[2][0]
    for d in f.emu.drones:
        assert not d.events("arm") and not d.events("takeoff")


def test_dry_run_uploads_but_never_arms(flight_factory):
    f = flight_factory(3)
    code = f.run("--dry-run")
    assert code == 0, f.stderr[-3000:]
    for i, d in enumerate(f.emu.drones):
        assert d.defined_pieces() is not None and len(d.defined_pieces()) == len(f.plan.pieces[i])
        assert not d.events("arm") and not d.events("takeoff")
    assert "dry_run_complete" in [e["kind"] for e in f.events()]


def test_ctrl_c_lands_and_second_ctrl_c_stops_motors(flight_factory):
    f = flight_factory(3)
    f.start("--land-time", "3")
    _when(lambda: f.emu.drones[0].events("start_trajectory"), 60, "show start")
    f.proc.send_signal(signal.SIGINT)
    _when(lambda: all(d.events("land") for d in f.emu.drones), 10, "every drone told to land")
    f.proc.send_signal(signal.SIGINT)
    code = f.wait()
    assert code == 130, f.stderr[-3000:]
    for d in f.emu.drones:
        assert d.events("emergency_stop") and d.physics.locked
    kinds = [e["kind"] for e in f.events()]
    assert kinds.index("abort") < kinds.index("land") < kinds.index("emergency_stop")


def test_embedded_hold_starts_everyone_at_show_time_zero(flight_factory):
    f = flight_factory(3)
    code = f.run("--start-mode", "embedded")
    assert code == 0, f.stderr[-3000:]
    t0 = f.t0()
    for i, d in enumerate(f.emu.drones):
        pieces = d.defined_pieces()
        hold = 1 if f.plan.start_times[i] > 0 else 0
        assert len(pieces) == len(f.plan.pieces[i]) + hold
        if hold:
            assert pieces[0].duration == pytest.approx(f.plan.start_times[i], rel=1e-6)
            np.testing.assert_allclose(pieces[0].coeffs[:3, 0], f.plan.starts[i], atol=1e-6)
        (start,) = d.events("start_trajectory")
        assert -0.002 <= start.t - t0 <= START_TOLERANCE_S
        np.testing.assert_allclose(d.events("land")[0].details["position"], f.plan.goals[i], atol=0.01)


def test_drone_pushed_off_its_plan_lands_the_swarm(flight_factory):
    f = flight_factory(3)
    threading.Thread(
        target=lambda: (_when(lambda: f.emu.drones[2].events("start_trajectory"), 60, "show start"),
                        f.emu.drones[0].push((0.0, 0.8, 0.0))), daemon=True).start()
    code = f.run("--max-deviation", "0.4")
    assert code == 3, f.stderr[-3000:]
    violation = next(e for e in f.events() if e["kind"] == "violation")
    assert violation["drone"] == 0 and violation["rule"] == "deviation" and violation["deviation"] > 0.4
    for d in f.emu.drones:
        assert d.events("land") and d.position()[2] == pytest.approx(0.0, abs=1e-6)


def test_a_drone_that_never_answers_times_out_the_connection(flight_factory):
    f = flight_factory(2)
    f.emu.drones[1].stop_answering()
    t = time.monotonic()
    code = f.run("--connect-timeout", "2")
    assert code == 3 and time.monotonic() - t < 30
    abort = next(e for e in f.events() if e["kind"] == "abort")
    assert abort["rule"] == "timeout" and abort["drone"] == 1 and "connect" in abort["reason"]
    assert not f.emu.drones[0].events("arm")
