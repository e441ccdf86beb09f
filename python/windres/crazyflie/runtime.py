"""Fly a windres plan on a Crazyflie swarm through cflib (docs/crazyflie.md, "The runtime sequence").

connect (cflib Swarm, TOC cache, every wait bounded) -> telemetry log blocks -> pre-flight checks
(battery, estimate converged, each drone on the ground at its plan start) -> upload and define each
trajectory -> [--dry-run stops here] -> arm -> take off and go to the start poses -> show clock:
start each drone's trajectory at its start time -> hover at the goals -> land -> motors off.

Start times are kept by the host: one monotonic clock, one start_trajectory command per drone at
t0 + start_time (the default, "timed"). The alternative ("embedded") prepends a hold piece to each
trajectory and starts all drones at t0; see the docs for why timed is the default.

Any safety violation (lost link, off plan, low battery) or Ctrl-C lands every drone still reachable;
a second Ctrl-C sends an emergency stop (motors off) to all of them.
"""

from __future__ import annotations

import signal
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from windres.crazyflie.clock_sync import SampleClock
from windres.crazyflie.events import EventLog
from windres.crazyflie.export import DEFAULT_TOLERANCE, plan_trajectories
from windres.crazyflie.poly4d import DroneTrajectory
from windres.crazyflie.safety import SafetyLimits, SafetyMonitor, Violation
from windres.crazyflie.swarm_file import SwarmFile
from windres.errors import InputError, require
from windres.timed_plan import TimedPlan

TRAJECTORY_ID = 1
EXIT_OK, EXIT_ABORTED, EXIT_INTERRUPTED = 0, 3, 130
CHECK_PERIOD = 0.05  # s between safety checks while waiting
START_MODES = ("timed", "embedded")


@dataclass(frozen=True)
class FlightConfig:
    start_mode: str = "timed"
    takeoff_time: float = 2.0  # s to climb to the start height
    goto_time: float = 2.0  # s to move from the takeoff point to the exact start pose
    start_delay: float = 1.0  # s from "all at their start poses" to show time 0
    settle_time: float = 1.0  # s of hover at the goals after the makespan, before landing
    land_time: float = 2.0
    connect_timeout: float = 15.0  # s for all links to open (cflib's open_link alone waits forever)
    step_timeout: float = 10.0  # s for any other step that waits on a drone
    log_period_ms: int = 50
    dry_run: bool = False
    trace_path: str | None = None  # CSV of every telemetry sample, written at the end
    allow_refit: bool = False
    tolerance: float = DEFAULT_TOLERANCE
    limits: SafetyLimits = field(default_factory=SafetyLimits)


class Abort(Exception):
    def __init__(self, rule: str, message: str, drone: int | None = None):
        super().__init__(message)
        self.rule = rule
        self.drone = drone


class FlightRuntime:
    def __init__(self, plan: TimedPlan, swarm: SwarmFile, config: FlightConfig, events: EventLog):
        if config.start_mode not in START_MODES:
            raise InputError(f"start mode must be one of {', '.join(START_MODES)}, got {config.start_mode!r}")
        swarm.check_plan(plan.n)
        self.plan = plan
        self.config = config
        self.events = events
        self.uris = swarm.uris
        self.cache = swarm.cache
        self.drones = sorted(self.uris)
        self.monitor = SafetyMonitor(self.drones, config.limits)
        self.scf: dict = {}
        self.swarm = None
        self._interrupts = 0
        self._estopped = False
        self._airborne = False
        self._armed = False
        self._lost_while_landing: set[int] = set()
        self._monitor_since: float | None = None  # when telemetry began: the link rule counts from here
        self._trace: list[tuple] = []  # (monotonic t, drone, x, y, z, vbat): list.append is atomic
        # checked before any radio traffic: a plan that does not fit is refused here
        self.trajectories, self.fit_reports = plan_trajectories(
            plan, embed_hold=config.start_mode == "embedded", allow_refit=config.allow_refit, tolerance=config.tolerance
        )

    # ---- entry point --------------------------------------------------------------------------
    def run(self) -> int:
        require("cflib", "crazyflie")  # a missing extra is a one-line CLI error, not an aborted flight
        ev = self.events
        ev.record(
            "plan",
            drones=self.plan.n,
            makespan=self.plan.makespan,
            start_mode=self.config.start_mode,
            dry_run=self.config.dry_run,
        )
        for r in self.fit_reports:
            if r.n_pieces_out != r.n_pieces_in:
                ev.record(
                    "refit",
                    r.drone,
                    level="warn",
                    pieces_in=r.n_pieces_in,
                    pieces_out=r.n_pieces_out,
                    max_error_m=r.max_error,
                )
        old_handler = None
        if threading.current_thread() is threading.main_thread():
            old_handler = signal.signal(signal.SIGINT, self._on_sigint)
        code = EXIT_OK
        try:
            self._fly()
        except Abort as a:
            ev.record("abort", a.drone, level="error", rule=a.rule, reason=str(a))
            code = EXIT_INTERRUPTED if a.rule == "interrupt" else EXIT_ABORTED
            if self._airborne:
                self._land_all(reason=a.rule)
            elif self._armed:
                self._disarm_all()
        except Exception as exc:  # a bug or an unexpected cflib error must still bring the drones down
            ev.record("abort", level="error", rule="error", reason=f"{type(exc).__name__}: {exc}")
            code = EXIT_ABORTED
            if self._airborne:
                self._land_all(reason="error")
            elif self._armed:
                self._disarm_all()
        finally:
            self._close()
            self._write_trace()
            if old_handler is not None:
                signal.signal(signal.SIGINT, old_handler)
        if self._interrupts and code == EXIT_OK:
            code = EXIT_INTERRUPTED
        ev.record("done", exit_code=code)
        return code

    def _fly(self) -> None:
        cfg, ev = self.config, self.events
        self._connect()
        self._start_telemetry()
        self._preflight()
        self._upload()
        if cfg.dry_run:
            ev.record("dry_run_complete", note="connected, checked and uploaded; not arming")
            return
        self._arm()
        self._take_off()
        self._show()
        self._land_all(reason="plan complete")

    # ---- steps -------------------------------------------------------------------------------
    def _connect(self) -> None:
        import cflib.crtp
        from cflib.crazyflie.swarm import CachedCfFactory, Swarm

        cflib.crtp.init_drivers()
        self.cache.mkdir(parents=True, exist_ok=True)
        self.swarm = Swarm([self.uris[d] for d in self.drones], factory=CachedCfFactory(rw_cache=str(self.cache)))
        self.events.record("connecting", uris=[self.uris[d] for d in self.drones], cache=str(self.cache))

        def connect(scf, drone):
            self.scf[drone] = scf
            scf.cf.connection_lost.add_callback(
                lambda uri, msg, d=drone: self._lost(d, f"cflib: {msg.splitlines()[0]}")
            )
            scf.open_link()
            self.events.record("connected", drone, uri=self.uris[drone])

        self._parallel("connect", connect, self.config.connect_timeout)

    def _start_telemetry(self) -> None:
        from cflib.crazyflie.log import LogConfig

        def start(scf, drone):
            cf = scf.cf
            has = lambda name: cf.log.toc.get_element_by_complete_name(name) is not None  # noqa: E731
            has_param = lambda name: cf.param.toc.get_element_by_complete_name(name) is not None  # noqa: E731
            if has_param("commander.enHighLevel"):
                cf.param.set_value("commander.enHighLevel", "1")
            if has_param("kalman.resetEstimation"):  # start from a fresh estimate, as cflib's reset_estimators
                cf.param.set_value("kalman.resetEstimation", "1")
                time.sleep(0.1)
                cf.param.set_value("kalman.resetEstimation", "0")
            lc = LogConfig(name="windres", period_in_ms=self.config.log_period_ms)
            for axis in "xyz":
                lc.add_variable(f"stateEstimate.{axis}", "float")
            if has("pm.vbat"):
                lc.add_variable("pm.vbat", "float")
            kalman = [f"kalman.varP{a}" for a in "XYZ"]
            if all(has(k) for k in kalman):
                for k in kalman:
                    lc.add_variable(k, "FP16")  # 2 bytes each: the block stays within 26 bytes

            clock = SampleClock()

            def on_data(ts, data, conf, d=drone):
                var = max((data[k] for k in kalman if k in data), default=None)
                now = clock.to_host(ts, time.monotonic())  # when it was sampled, not when we got it
                pos = (data["stateEstimate.x"], data["stateEstimate.y"], data["stateEstimate.z"])
                self.monitor.sample(d, now, pos, data.get("pm.vbat"), var)
                if self.config.trace_path:
                    self._trace.append((now, d, *pos, data.get("pm.vbat")))

            cf.log.add_config(lc)
            lc.data_received_cb.add_callback(on_data)
            lc.start()

        self._parallel("start telemetry", start, self.config.step_timeout)
        self._wait_until("first telemetry", lambda d: self.monitor.snapshot(d).last_t is not None)

    def _preflight(self) -> None:
        # an estimate converges within a few seconds of a reset: wait for that (bounded), but
        # nothing else (a flat battery or a drone on the wrong spot does not fix itself)
        deadline = time.monotonic() + self.config.step_timeout
        while time.monotonic() < deadline:
            problems = [p for d in self.drones for p in self.monitor.preflight(d, self.plan.starts[d])]
            if not any("not converged" in p for p in problems):
                break
            self._check()
            time.sleep(0.1)
        failed = None
        for d in self.drones:
            problems = self.monitor.preflight(d, self.plan.starts[d])
            tm = self.monitor.snapshot(d)
            if problems:
                self.events.record("preflight_failed", d, level="error", problems=problems)
                failed = failed if failed is not None else (d, problems[0])
            else:
                self.events.record("preflight_ok", d, vbat=tm.vbat, position=tm.position, variance=tm.variance)
        if failed is not None:
            raise Abort("preflight", f"pre-flight check failed: {failed[1]}", failed[0])

    def _upload(self) -> None:
        from cflib.crazyflie.mem import MemoryElement, Poly4D

        def upload(scf, drone):
            traj: DroneTrajectory = self.trajectories[drone]
            if not traj.pieces:
                self.events.record("upload_skipped", drone, note="start equals goal: it hovers")
                return
            mems = scf.cf.mem.get_mems(MemoryElement.TYPE_TRAJ)
            if not mems:
                raise RuntimeError("no trajectory memory (firmware without the high-level commander?)")
            mem = mems[0]
            if traj.n_bytes > mem.size:
                raise RuntimeError(f"{traj.n_bytes} bytes do not fit its {mem.size}-byte trajectory memory")
            mem.trajectory = [
                Poly4D(p.duration, *(Poly4D.Poly([float(v) for v in p.coeffs[a]]) for a in range(4)))
                for p in traj.pieces
            ]
            if not mem.write_data_sync():
                raise RuntimeError("trajectory upload failed")
            scf.cf.high_level_commander.define_trajectory(TRAJECTORY_ID, 0, len(traj.pieces))
            self.events.record(
                "uploaded",
                drone,
                pieces=len(traj.pieces),
                bytes=traj.n_bytes,
                memory_bytes=mem.size,
                start_time=traj.start_time,
            )

        self._parallel("upload", upload, self.config.step_timeout)

    def _arm(self) -> None:
        self._armed = True  # from the first request on: an abort must disarm

        def arm(scf, drone):
            scf.cf.supervisor.send_arming_request(True)
            deadline = time.monotonic() + self.config.step_timeout
            while not scf.cf.supervisor.is_armed:
                if time.monotonic() > deadline:
                    raise RuntimeError("did not report armed")
                time.sleep(0.05)
            self.events.record("armed", drone)

        self._parallel("arm", arm, self.config.step_timeout + 1.0)

    def _take_off(self) -> None:
        cfg = self.config
        self._airborne = True
        for d in self._reachable():
            self.scf[d].cf.high_level_commander.takeoff(float(self.plan.starts[d][2]), cfg.takeoff_time)
        self.events.record(
            "takeoff", heights=[float(self.plan.starts[d][2]) for d in self.drones], duration=cfg.takeoff_time
        )
        self._wait(cfg.takeoff_time)
        for d in self._reachable():
            x, y, z = (float(v) for v in self.plan.starts[d])
            self.scf[d].cf.high_level_commander.go_to(x, y, z, 0.0, cfg.goto_time)
        self.events.record("go_to_start", duration=cfg.goto_time)
        self._wait(cfg.goto_time + 2 * cfg.log_period_ms / 1000.0)
        for d in self.drones:
            pos = self.monitor.snapshot(d).position
            off = float(np.linalg.norm(pos - self.plan.starts[d]))
            if off > cfg.limits.start_tolerance:
                raise Abort(
                    "start_pose",
                    f"{off:.2f} m from its start pose after going there (tolerance {cfg.limits.start_tolerance} m)",
                    d,
                )
        self.events.record("at_start_poses")

    def _show(self) -> None:
        cfg, ev = self.config, self.events
        t0 = time.monotonic() + cfg.start_delay
        ev.set_epoch(t0)
        ev.record("show_clock", t0_monotonic=t0, makespan=self.plan.makespan, start_mode=cfg.start_mode)
        schedule = sorted((t0 + traj.start_time, d) for d, traj in enumerate(self.trajectories) if traj.pieces)
        end = t0 + self.plan.makespan + cfg.settle_time
        k = 0
        next_check = 0.0
        while True:
            now = time.monotonic()
            if k < len(schedule) and schedule[k][0] <= now:
                sent = []
                while k < len(schedule) and schedule[k][0] <= now:  # all that are due, before any logging
                    planned, d = schedule[k]
                    if not self.monitor.is_lost(d):
                        self.scf[d].cf.high_level_commander.start_trajectory(TRAJECTORY_ID, 1.0, False)
                        sent.append((d, planned, time.monotonic()))
                    k += 1
                for d, planned, at in sent:
                    ev.record(
                        "start_trajectory",
                        d,
                        planned_show_t=planned - t0,
                        sent_show_t=at - t0,
                        late_ms=(at - planned) * 1000.0,
                    )
                continue
            if now >= next_check:
                self._check(expected_at=self._plan_at(t0))
                next_check = now + CHECK_PERIOD
            if now >= end:
                break
            wake = min(schedule[k][0] if k < len(schedule) else end, next_check, end)
            time.sleep(max(0.0, wake - time.monotonic()))
        ev.record(
            "show_complete", max_deviation_m={d: round(self.monitor.snapshot(d).max_deviation, 4) for d in self.drones}
        )

    def _plan_at(self, t0: float):
        """sample times -> each drone's plan position at the show time of its own sample (comparing
        an old sample with the plan now would count the telemetry latency as an error)."""

        def expected(sample_times: dict[int, float]) -> dict[int, np.ndarray]:
            drones = list(sample_times)
            if not drones:
                return {}
            positions = self.plan.positions([max(sample_times[d] - t0, 0.0) for d in drones])
            return {d: positions[k, d] for k, d in enumerate(drones)}  # one call, then the diagonal

        return expected

    def _land_all(self, reason: str) -> None:
        cfg, ev = self.config, self.events
        targets = self._reachable()
        for d in targets:
            self.scf[d].cf.high_level_commander.land(0.0, cfg.land_time)
        ev.record("land", drones=targets, reason=reason, duration=cfg.land_time)
        deadline = time.monotonic() + cfg.land_time + 0.5
        while time.monotonic() < deadline and not self._estopped:
            self._handle_second_interrupt()
            for v in self.monitor.check(time.monotonic()):
                if v.rule == "link" and v.drone not in self._lost_while_landing:
                    self._lost_while_landing.add(v.drone)
                    ev.record("link_lost_while_landing", v.drone, level="error", message=v.message)
            time.sleep(CHECK_PERIOD)
        if self._estopped:
            return
        for d in self._reachable():
            self.scf[d].cf.high_level_commander.stop()
            self.scf[d].cf.supervisor.send_arming_request(False)
        self._airborne = False
        self._armed = False
        positions = {d: self.monitor.snapshot(d).position for d in self._reachable()}
        ev.record("landed", drones=self._reachable(), positions={d: p.round(4).tolist() for d, p in positions.items()})
        for d, p in positions.items():
            if p[2] > self.config.limits.max_ground_z:
                ev.record("not_on_ground", d, level="warn", z=float(p[2]), note="motors were stopped anyway")

    def _write_trace(self) -> None:
        if not self.config.trace_path:
            return
        t0 = self.events.epoch
        lines = ["t_monotonic,show_t,drone,x,y,z,vbat"]
        for t, d, x, y, z, vbat in list(self._trace):
            show_t = "" if t0 is None else f"{t - t0:.4f}"
            lines.append(f"{t:.4f},{show_t},{d},{x:.4f},{y:.4f},{z:.4f},{'' if vbat is None else f'{vbat:.3f}'}")
        with open(self.config.trace_path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.events.record("trace_written", path=str(self.config.trace_path), samples=len(lines) - 1)

    def _disarm_all(self) -> None:
        for d in self._reachable():
            self.scf[d].cf.supervisor.send_arming_request(False)
        self._armed = False
        self.events.record("disarmed", drones=self._reachable())

    def _close(self) -> None:
        """Close every open link in parallel (cflib closes one link in up to ~1 s), bounded."""
        if self.swarm is None:
            return
        opened = [d for d in self.drones if d in self.scf and self.scf[d].is_link_open()]
        done = set()

        def close_one(scf, drone):
            if drone in opened:
                scf.close_link()
                done.add(drone)

        args = {self.uris[d]: [d] for d in self.drones}
        worker = threading.Thread(target=self.swarm.parallel, args=(close_one, args), name="windres-close", daemon=True)
        worker.start()
        worker.join(5.0)
        if worker.is_alive():
            self.events.record(
                "close_timeout", level="warn", drones=sorted(set(opened) - done), note="links did not close within 5 s"
            )
        else:
            self.events.record("links_closed", drones=opened)

    # ---- safety ------------------------------------------------------------------------------
    def _lost(self, drone: int, reason: str) -> None:
        if not self.monitor.is_lost(drone):
            self.monitor.link_lost(drone, reason)
            self.events.record("link_lost", drone, level="error", reason=reason)

    def _check(self, expected_at=None) -> None:
        if self._interrupts:
            raise Abort("interrupt", "Ctrl-C: landing every drone (Ctrl-C again: emergency stop)")
        violations: list[Violation] = self.monitor.check(
            time.monotonic(), since=self._monitor_since, expected_at=expected_at
        )
        for v in violations:
            if v.rule == "link":
                self._lost(v.drone, v.message)
        if violations:
            v = violations[0]
            for w in violations:
                self.events.record("violation", w.drone, level="error", rule=w.rule, message=w.message, **w.details)
            raise Abort(v.rule, v.message, v.drone)

    def _reachable(self) -> list[int]:
        return [d for d in self.drones if d in self.scf and not self.monitor.is_lost(d) and self.scf[d].is_link_open()]

    def _on_sigint(self, signum, frame) -> None:
        self._interrupts += 1  # acted on by the main loop: a handler must not send (cflib holds locks)

    def _handle_second_interrupt(self) -> None:
        if self._interrupts >= 2 and not self._estopped:
            self._estopped = True
            for d in self._reachable():
                self.scf[d].cf.supervisor.send_emergency_stop()
            self.events.record("emergency_stop", level="error", drones=self._reachable(), reason="second Ctrl-C")

    # ---- waiting -----------------------------------------------------------------------------
    def _wait(self, duration: float) -> None:
        """Wait while checking links and battery (no plan to compare with outside the show)."""
        if self._monitor_since is None:
            self._monitor_since = time.monotonic()
        end = time.monotonic() + duration
        while True:
            self._check()
            left = end - time.monotonic()
            if left <= 0:
                return
            time.sleep(min(CHECK_PERIOD, left))

    def _wait_until(self, what: str, ready) -> None:
        deadline = time.monotonic() + self.config.step_timeout
        while True:
            pending = [d for d in self.drones if not ready(d)]
            if not pending:
                self._monitor_since = time.monotonic()
                return
            if self._interrupts:
                raise Abort("interrupt", f"Ctrl-C during {what}")
            if time.monotonic() > deadline:
                raise Abort("timeout", f"{what}: no answer within {self.config.step_timeout} s", pending[0])
            time.sleep(0.02)

    def _parallel(self, step: str, fn, timeout: float) -> None:
        """Run fn(scf, drone) on every reachable drone through cflib's Swarm, bounded by `timeout`."""
        targets = set(self.drones if step == "connect" else self._reachable())
        done, errors = set(), {}

        def wrapped(scf, drone):
            if drone not in targets:
                return
            try:
                fn(scf, drone)
            except Exception as exc:  # reported below with the drone's id
                errors[drone] = exc
                return
            done.add(drone)

        args = {self.uris[d]: [d] for d in self.drones}
        worker = threading.Thread(target=self.swarm.parallel, args=(wrapped, args), name=f"windres-{step}", daemon=True)
        worker.start()
        deadline = time.monotonic() + timeout
        while worker.is_alive():
            worker.join(0.05)
            if self._interrupts:
                raise Abort("interrupt", f"Ctrl-C during {step}")
            if time.monotonic() > deadline:
                pending = sorted(targets - done - set(errors))
                raise Abort(
                    "timeout",
                    f"{step}: drone(s) {pending} did not finish within {timeout} s",
                    pending[0] if pending else None,
                )
        if errors:
            d = min(errors)
            msg = str(errors[d]).splitlines()[0] if str(errors[d]) else type(errors[d]).__name__
            raise Abort(step, f"{step} failed on drone {d} ({self.uris[d]}): {msg}", d)
