"""windres.validate: can the plan be flown as written (windres.plan_checks), and do its drones keep
their buffers apart (every drone's footprint reserved at its start time; incompatible pairs reported)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from windres import _core, derived_flights
from windres.errors import InputError
from windres.options import check_exact_interval, check_sample_dt, compatibility, grid_spec
from windres.plan_checks import Finding, check_plan
from windres.profiles import build_profile
from windres.timed_plan import TimedPlan


@dataclass
class Violation:
    drones: tuple[int, int]  # (entering drone, wind owner) for wind violations
    time: float
    place: tuple[float, float, float]
    kind: str  # "safety" (safety buffers overlap) or "wind" (a safety buffer inside another's wind buffer)

    def __str__(self) -> str:
        x, y, z = self.place
        if self.kind == "wind":
            what = f"drone {self.drones[0]} enters the wind buffer of drone {self.drones[1]}"
        else:
            what = f"safety buffers of drones {self.drones[0]} and {self.drones[1]} overlap"
        return f"{what} at t = {self.time:.2f} s near ({x:.2f}, {y:.2f}, {z:.2f})"


@dataclass
class ValidationReport:
    valid: bool
    mode: str
    violations: list[Violation] = field(default_factory=list)
    wind_entries: list[Violation] = field(default_factory=list)
    unconfirmed: list[Violation] = field(default_factory=list)  # grid clashes exact geometry rules out
    reservations: int = 0
    cells: int = 0
    method: str = "grid"  # "grid": reservation grid; "continuous": exact geometry sampled every sample_dt
    relaxed: list = field(default_factory=list)  # auto mode: pairs held to partial ({"drones", "reason"})
    feasibility: list[Finding] = field(default_factory=list)  # why the plan cannot be flown as written
    limits_checked: bool = True  # False: geometry only (limits="off")
    safety_checked: bool = True  # False: trajectories not finite, buffers could not be tested
    # Seconds per stage: "feasibility" (plan_checks), "flights" (deriving the flights and footprints;
    # 0 where the planner's were reused), "buffers" (the grid and the exact confirmation, or sampling)
    seconds: dict = field(default_factory=dict)

    @property
    def first_violation(self) -> Violation | Finding | None:
        if self.violations:
            return self.violations[0]
        return self.feasibility[0] if self.feasibility else None

    @property
    def safe(self) -> bool:
        """No collision and no wind entry beyond what the mode allows (safety only)."""
        return self.safety_checked and not self.violations

    @property
    def feasible(self) -> bool:
        """Flyable as written: consistent, continuous, finite, in the arena, within the checked limits."""
        return not self.feasibility


def _convert(v, kind_of) -> Violation:
    return Violation((v.drone_a, v.drone_b), float(v.time), tuple(float(c) for c in v.place), kind_of(v))


def planned_flights(plan: TimedPlan, profile=None, exact_interval: float | None = None):
    """The plan's flights and footprints on its grid (a _core.Formation, the core's plan under
    construction): straight lines, detours along their paths, and drones reserved along predicted
    deviations."""
    profile = profile if profile is not None else build_profile(plan.profile, "plan profile")
    grid = grid_spec(float(plan.grid["cell"]), float(plan.grid["dt"]))
    flights = _core.Formation(profile, np.asarray(plan.starts, float), np.asarray(plan.goals, float), grid, 0)
    interval = float(plan.grid.get("exact_interval", 0.02) if exact_interval is None else exact_interval)
    path_sample_dt = flights.check_interval(interval) if interval > 0 else grid.dt / 5
    for i in plan.paths:
        flights.set_path(int(i), path_of(plan, i, profile), path_sample_dt)
    for i, (sample_dt, positions) in plan.reserved.items():
        flights.set_sampled_trajectory(int(i), np.asarray(positions, float), float(sample_dt))
    return flights


formation_of = planned_flights  # its former name


def trajectories_of(plan: TimedPlan) -> list:
    return [
        _core.PolynomialTrajectory([(p.duration, p.coeffs) for p in plan.pieces[i]], np.asarray(plan.starts[i], float))
        for i in range(plan.n)
    ]


def path_of(plan: TimedPlan, i: int, profile):
    """Drone i's planned flight: its detour path, or its straight line."""
    if i in plan.paths:
        waypoints, holds = plan.paths[i]
        return _core.WaypointPath(list(np.asarray(waypoints, float)), profile.limits, list(np.asarray(holds, float)))
    return _core.StraightLineMotion(np.asarray(plan.starts[i], float), np.asarray(plan.goals[i], float), profile.limits)


def is_planned_flight_plan(plan: TimedPlan, profile) -> bool:
    """True when every drone's pieces fly its straight line or its detour path (as windres plans do)."""
    durations = plan.durations
    for i in range(plan.n):
        motion = path_of(plan, i, profile)
        if abs(motion.duration - durations[i]) > 1e-6:
            return False
        times = np.linspace(0.0, motion.duration, 9)
        flown = plan.drone_positions(i, plan.start_times[i] + times)
        nominal = np.array([motion.position(t) for t in times])
        if np.max(np.abs(flown - nominal)) > 1e-4:
            return False
    return True


def validate(
    plan: TimedPlan,
    mode: str | None = None,
    *,
    sample_dt: float | None = None,
    exact_interval: float | None = None,
    limits: bool = True,
    memory_bytes: int | None = None,
) -> ValidationReport:
    """Feasibility of every drone's trajectory and partial or full compatibility of every pair of
    drones of the plan (default: the plan's mode). Valid means both.

    Feasibility (windres.plan_checks): pieces consistent with starts and goals, continuous, finite,
    inside the plan's arena, within the profile's speed and acceleration limits (limits=False:
    geometry only), and with memory_bytes, within that much Crazyflie trajectory memory per drone.

    By default the plan is checked on its reservation grid (paper Sec. V), and every clash the grid
    reports is confirmed with exact geometry over intervals of exact_interval seconds (default: the
    plan's, 0.02 s; 0 reports every tile clash as the paper does). With sample_dt (s), or when the
    plan's trajectories are not the profile's straight lines (an imported show), the buffers' exact
    geometry is tested every sample_dt seconds instead (default 0.01 s then).
    """
    mode = mode or plan.mode
    compat = _core.Compatibility.PARTIAL if mode == "auto" else compatibility(mode)
    profile = build_profile(plan.profile, "plan profile")
    began = time.perf_counter()
    findings = check_plan(plan, profile.limits if limits else None, memory_bytes=memory_bytes)
    seconds = {"feasibility": time.perf_counter() - began}
    unchecked = ValidationReport(
        False,
        mode,
        feasibility=findings,
        limits_checked=limits,
        safety_checked=False,
        relaxed=list(plan.relaxed) if mode == "auto" else [],
        method="none",
        seconds=seconds,
    )
    if any(f.check == "finite" for f in findings):  # buffers of a trajectory that is nowhere cannot be placed
        return unchecked
    try:
        report, method = _safety(plan, profile, compat, sample_dt, exact_interval, seconds)
    except ValueError as exc:
        if isinstance(exc, InputError) or not findings:
            raise
        return unchecked  # the core refuses buffers this far from flyable (say, a speed of 1e308 m/s)
    kind = lambda v: "wind" if v.wind else "safety"  # noqa: E731
    out = ValidationReport(
        valid=bool(report.valid),
        mode=mode,
        violations=[_convert(v, kind) for v in report.violations],
        wind_entries=[_convert(v, kind) for v in report.wind_entries],
        unconfirmed=[_convert(v, kind) for v in getattr(report, "unconfirmed", [])],
        reservations=int(report.reservations),
        cells=int(report.cells),
        method=method,
        feasibility=findings,
        limits_checked=limits,
        seconds=seconds,
    )
    if mode == "auto":
        _hold_unrelaxed_entries(out, plan.relaxed)
    out.valid = out.safe and out.feasible
    return out


def _safety(plan: TimedPlan, profile, compat, sample_dt, exact_interval, seconds: dict):
    """The core's buffer check: on the reservation grid for windres's own flights, else sampled."""
    began = time.perf_counter()
    held = derived_flights.held(plan) if sample_dt is None else None
    if held is not None or (sample_dt is None and is_planned_flight_plan(plan, profile)):
        interval = plan.grid.get("exact_interval", 0.02) if exact_interval is None else exact_interval
        check_exact_interval(interval)
        # The planner's own footprints where it left them with this unchanged plan (windres.derived_flights)
        flights = held if held is not None else planned_flights(plan, profile, interval)
        seconds["flights"] = time.perf_counter() - began
        report = flights.validate(list(map(float, plan.start_times)), compat, float(interval))
        seconds["buffers"] = time.perf_counter() - began - seconds["flights"]
        return report, "grid"
    sample_dt = 0.01 if sample_dt is None else sample_dt
    check_sample_dt(sample_dt)
    trajectories = trajectories_of(plan)
    start_times = list(map(float, plan.start_times))
    seconds["flights"] = time.perf_counter() - began
    report = _core.validate_continuous(profile, trajectories, start_times, float(sample_dt), compat, True)
    seconds["buffers"] = time.perf_counter() - began - seconds["flights"]
    return report, "continuous"


def _hold_unrelaxed_entries(report: ValidationReport, relaxed: list) -> None:
    """Auto mode: a wind entry is allowed only between the plan's relaxed pairs; any other is a
    violation, as in full mode."""
    allowed = {tuple(sorted(r["drones"])) for r in relaxed}
    kept = [v for v in report.wind_entries if tuple(sorted(v.drones)) in allowed]
    report.violations += [v for v in report.wind_entries if tuple(sorted(v.drones)) not in allowed]
    report.violations.sort(key=lambda v: v.time)
    report.wind_entries = kept
    report.relaxed = list(relaxed)
