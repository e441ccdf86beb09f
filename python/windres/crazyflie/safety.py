"""Safety rules of `windres fly` (docs/crazyflie.md): what lands the swarm. Pure logic over the
telemetry the runtime feeds in, so the rules are tested without radios or cflib."""

from __future__ import annotations

import threading
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class SafetyLimits:
    max_deviation: float = 0.5  # m from the plan's position at the same show time
    link_timeout: float = 1.0  # s without telemetry = link lost (catches a silent drone)
    min_battery_preflight: float = 3.7  # V on the ground before takeoff
    min_battery_flight: float = 3.2  # V in flight ...
    low_battery_samples: int = 5  # ... for this many samples in a row (load sags are brief)
    start_tolerance: float = 0.3  # m: estimate vs plan start (xy on the ground, 3D once at the start pose)
    max_ground_z: float = 0.3  # m: a drone higher than this before takeoff is not on the ground
    max_variance: float = 0.001  # m^2: Kalman position variance that counts as a converged estimate
    max_sample_age: float = 0.3  # s: an older position says nothing about where the drone is now


@dataclass
class Telemetry:
    last_t: float | None = None  # monotonic time of the last log sample
    position: np.ndarray | None = None
    vbat: float | None = None
    variance: float | None = None
    low_battery_count: int = 0
    lost: str | None = None  # why the link is considered lost
    max_deviation: float = 0.0  # largest distance from the plan seen so far (m)


@dataclass(frozen=True)
class Violation:
    drone: int
    rule: str  # "link", "deviation", "battery"
    message: str
    details: dict = field(default_factory=dict)


class SafetyMonitor:
    """Thread-safe: cflib callbacks call `sample` / `link_lost`, the runtime calls `check`."""

    def __init__(self, drones, limits: SafetyLimits):
        self.limits = limits
        self.telemetry = {d: Telemetry() for d in drones}
        self._lock = threading.Lock()

    def sample(self, drone: int, t: float, position=None, vbat=None, variance=None) -> None:
        with self._lock:
            tm = self.telemetry[drone]
            tm.last_t = t
            if position is not None:
                tm.position = np.asarray(position, dtype=float)
            if vbat is not None:
                tm.vbat = float(vbat)
                tm.low_battery_count = tm.low_battery_count + 1 if vbat < self.limits.min_battery_flight else 0
            if variance is not None:
                tm.variance = float(variance)

    def link_lost(self, drone: int, reason: str) -> None:
        with self._lock:
            if self.telemetry[drone].lost is None:
                self.telemetry[drone].lost = reason

    def is_lost(self, drone: int) -> bool:
        with self._lock:
            return self.telemetry[drone].lost is not None

    def snapshot(self, drone: int) -> Telemetry:
        with self._lock:
            tm = self.telemetry[drone]
            return Telemetry(
                tm.last_t,
                None if tm.position is None else tm.position.copy(),
                tm.vbat,
                tm.variance,
                tm.low_battery_count,
                tm.lost,
                tm.max_deviation,
            )

    def check(
        self, now: float, expected: dict[int, np.ndarray] | None = None, since: float | None = None, expected_at=None
    ) -> list[Violation]:
        """Violations now. `expected` maps drones to the plan position at the time of their latest
        sample; or `expected_at(sample_times: dict drone -> t)` returns that mapping, evaluated under
        the same lock as the samples it is compared with (a sample arriving in between would be
        compared with the plan at another time). Omit both outside the show. `since` is when
        monitoring began (a drone that never sent telemetry is lost after the timeout)."""
        out = []
        lim = self.limits
        with self._lock:
            if expected_at is not None:
                expected = expected_at({d: tm.last_t for d, tm in self.telemetry.items() if tm.last_t is not None})
            for d, tm in self.telemetry.items():
                if tm.lost is None:
                    ref = tm.last_t if tm.last_t is not None else since
                    if ref is not None and now - ref > lim.link_timeout:
                        tm.lost = f"no telemetry for {now - ref:.2f} s (link timeout {lim.link_timeout} s)"
                if tm.lost is not None:
                    out.append(Violation(d, "link", f"link lost: {tm.lost}"))
                    continue
                if tm.low_battery_count >= lim.low_battery_samples:
                    out.append(
                        Violation(
                            d, "battery", f"battery {tm.vbat:.2f} V below {lim.min_battery_flight} V", {"vbat": tm.vbat}
                        )
                    )
                fresh = tm.last_t is not None and now - tm.last_t <= min(lim.max_sample_age, lim.link_timeout)
                if expected is not None and d in expected and tm.position is not None and fresh:
                    dev = float(np.linalg.norm(tm.position - expected[d]))
                    tm.max_deviation = max(tm.max_deviation, dev)
                    if dev > lim.max_deviation:
                        out.append(
                            Violation(
                                d,
                                "deviation",
                                f"{dev:.2f} m off its plan (limit {lim.max_deviation} m)",
                                {
                                    "deviation": dev,
                                    "position": tm.position.tolist(),
                                    "expected": np.asarray(expected[d]).tolist(),
                                },
                            )
                        )
        return out

    def preflight(self, drone: int, start) -> list[str]:
        """Problems that forbid takeoff: battery, estimate not converged, not at its start spot."""
        lim = self.limits
        tm = self.snapshot(drone)
        problems = []
        if tm.position is None:
            return ["no position estimate received"]
        if tm.vbat is not None and tm.vbat < lim.min_battery_preflight:
            problems.append(f"battery {tm.vbat:.2f} V below {lim.min_battery_preflight} V")
        if tm.variance is not None and tm.variance > lim.max_variance:
            problems.append(f"position estimate not converged (variance {tm.variance:.4g} > {lim.max_variance})")
        start = np.asarray(start, dtype=float)
        off = float(np.linalg.norm(tm.position[:2] - start[:2]))
        if off > lim.start_tolerance:
            problems.append(
                f"estimated at {np.round(tm.position, 3).tolist()}, {off:.2f} m from its plan start "
                f"{np.round(start[:2], 3).tolist()} (tolerance {lim.start_tolerance} m)"
            )
        if tm.position[2] > lim.max_ground_z:
            problems.append(f"estimated {tm.position[2]:.2f} m high: not on the ground (limit {lim.max_ground_z} m)")
        return problems
