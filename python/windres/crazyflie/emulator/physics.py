"""Simulated motion of an emulated Crazyflie: the high-level commander's planner (takeoff, land,
go_to, uploaded Poly4D trajectories) with perfect tracking of its setpoint, motors that only turn
when armed, and a floor at z = 0. Time is the host's monotonic clock."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from windres.crazyflie import poly4d
from windres.timed_plan import Piece

LANDED_HEIGHT = 0.05  # m: a land ending below this turns the motors off, as the firmware does


def _smoothstep7(u: float) -> tuple[float, float]:
    """Rest-to-rest 7th-order blend (zero velocity, acceleration and jerk at both ends): s, ds/du."""
    u = min(max(u, 0.0), 1.0)
    s = u**4 * (35 - 84 * u + 70 * u**2 - 20 * u**3)
    ds = 140 * u**3 * (1 - u) ** 3
    return s, ds


@dataclass
class _Move:
    """Smooth move from p0 to p1 (takeoff, land, go_to)."""

    p0: np.ndarray
    p1: np.ndarray
    yaw0: float
    yaw1: float
    t0: float
    duration: float
    kind: str

    def at(self, t: float):
        if self.duration <= 0:
            return self.p1.copy(), np.zeros(3), self.yaw1
        s, ds = _smoothstep7((t - self.t0) / self.duration)
        p = self.p0 + s * (self.p1 - self.p0)
        v = ds / self.duration * (self.p1 - self.p0)
        return p, v, self.yaw0 + s * (self.yaw1 - self.yaw0)

    def finished(self, t: float) -> bool:
        return t >= self.t0 + self.duration


@dataclass
class _TrajectoryRun:
    pieces: list[Piece]
    t0: float
    time_scale: float
    shift: np.ndarray
    reverse: bool

    @property
    def duration(self) -> float:
        return sum(p.duration for p in self.pieces) * self.time_scale

    def at(self, t: float):
        local = (t - self.t0) / self.time_scale
        if self.reverse:
            local = self.duration / self.time_scale - local
        q = poly4d.evaluate(self.pieces, max(local, 0.0))
        dq = poly4d.evaluate(self.pieces, max(local, 0.0), 1) / self.time_scale
        if self.reverse:
            dq = -dq
        if t >= self.t0 + self.duration:
            dq = np.zeros(4)
        return q[:3] + self.shift, dq[:3], float(q[3])

    def finished(self, t: float) -> bool:
        return t >= self.t0 + self.duration


class DronePhysics:
    """State of one emulated drone. All methods take the current monotonic time."""

    def __init__(self, position, yaw: float = 0.0):
        self.position = np.array(position, dtype=float)
        self.position[2] = max(self.position[2], 0.0)
        self.velocity = np.zeros(3)
        self.yaw = float(yaw)
        self.armed = False
        self.locked = False  # after an emergency stop: must be rebooted
        self.flying = False
        self.plan: _Move | _TrajectoryRun | None = None
        self.trajectory_finished = False
        self.offset = np.zeros(3)  # fault hook: a displacement the controller does not correct (a gust)

    # ---- commands ----------------------------------------------------------------------
    def arm(self, on: bool) -> bool:
        if self.locked:
            return False
        self.armed = bool(on)
        if not on:
            self._motors_off()
        return True

    def takeoff(self, now: float, height: float, yaw: float | None, duration: float) -> bool:
        sp = self.position - self.offset
        return self._move(now, np.array([sp[0], sp[1], height]), yaw, duration, "takeoff")

    def land(self, now: float, height: float, yaw: float | None, duration: float) -> bool:
        if not self.flying:
            return False
        sp = self.position - self.offset
        return self._move(now, np.array([sp[0], sp[1], height]), yaw, duration, "land")

    def go_to(self, now: float, target, yaw: float, duration: float, relative: bool) -> bool:
        if not self.flying:
            return False
        target = np.array(target, dtype=float)
        if relative:
            target = self.position - self.offset + target
        return self._move(now, target, yaw, duration, "go_to")

    def start_trajectory(
        self, now: float, pieces: list[Piece], time_scale: float, relative: bool, reverse: bool
    ) -> bool:
        if not self.flying or not pieces or time_scale <= 0:
            return False
        run = _TrajectoryRun(pieces, now, time_scale, np.zeros(3), reverse)
        if relative:
            run.shift = self.position - self.offset - run.at(now)[0]
        self.plan = run
        self.trajectory_finished = False
        return True

    def stop(self) -> None:
        """High-level stop: motors off (the drone drops to the floor)."""
        self._motors_off()

    def emergency_stop(self) -> None:
        self._motors_off()
        self.armed = False
        self.locked = True

    # ---- time --------------------------------------------------------------------------
    def step(self, now: float) -> None:
        if self.plan is None:
            self.velocity = np.zeros(3)
            return
        p, v, yaw = self.plan.at(now)
        self.position = np.array(p, dtype=float) + self.offset
        self.velocity = np.array(v, dtype=float)
        self.yaw = yaw
        if self.plan.finished(now):
            if isinstance(self.plan, _TrajectoryRun):
                self.trajectory_finished = True
            if isinstance(self.plan, _Move) and self.plan.kind == "land" and self.position[2] <= LANDED_HEIGHT:
                self._motors_off()
                return
            # hold the end point (the planner keeps its last setpoint)
            sp = self.position - self.offset
            self.plan = _Move(sp, sp.copy(), self.yaw, self.yaw, now, 0.0, "hold")

    @property
    def hl_active(self) -> bool:
        return self.plan is not None and self.flying

    # ---- internals ---------------------------------------------------------------------
    def _move(self, now: float, target: np.ndarray, yaw: float | None, duration: float, kind: str) -> bool:
        if not self.armed or not math.isfinite(duration) or duration < 0 or not np.all(np.isfinite(target)):
            return False
        self.step(now)
        target[2] = max(target[2], 0.0)
        self.plan = _Move(
            self.position - self.offset,
            target,
            self.yaw,
            self.yaw if yaw is None else float(yaw),
            now,
            float(duration),
            kind,
        )
        self.flying = True
        return True

    def _motors_off(self) -> None:
        self.plan = None
        self.flying = False
        self.velocity = np.zeros(3)
        self.offset = np.zeros(3)
        self.position[2] = 0.0  # no lift: it is on the floor (a fall is not simulated)
