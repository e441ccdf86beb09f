"""Export a plan as per-drone Crazyflie trajectories (Crazyswarm CSV or raw Poly4D bytes), after
fitting each drone's trajectory into the firmware's trajectory memory."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import yaml

from windres.crazyflie import crazyswarm_csv, poly4d
from windres.crazyflie.refit import refit
from windres.errors import InputError
from windres.timed_plan import TimedPlan

FORMATS = ("crazyswarm", "poly4d")
START_TIMES_FILE = "start_times.yaml"  # sidecar: the CSV format has no start time
DEFAULT_TOLERANCE = 0.01  # m: largest refit error accepted


@dataclass(frozen=True)
class FitReport:
    drone: int
    n_pieces_in: int
    n_pieces_out: int
    max_error: float  # 0 when the pieces were uploaded as planned (only float32 rounding)


def plan_trajectories(
    plan: TimedPlan,
    embed_hold: bool = False,
    allow_refit: bool = False,
    tolerance: float = DEFAULT_TOLERANCE,
    memory_bytes: int = poly4d.MEMORY_BYTES,
):
    """Every drone's uploadable trajectory, checked against the memory budget; returns
    (trajectories, reports). Without `allow_refit` a drone that does not fit is refused."""
    max_pieces = memory_bytes // poly4d.PIECE_BYTES
    trajs, reports = [], []
    for i in range(plan.n):
        traj = poly4d.drone_trajectory(plan, i, embed_hold)
        n_in = len(traj.pieces)
        err = 0.0
        if traj.n_bytes > memory_bytes and allow_refit:
            hold = traj.pieces[:1] if embed_hold and plan.start_times[i] > 0 else []
            flight = traj.pieces[len(hold) :]
            result = refit(flight, max_pieces - len(hold))
            if result.max_error > tolerance:
                raise InputError(
                    f"drone {i}: {n_in} pieces do not fit the trajectory memory ({memory_bytes} bytes) and refitting "
                    f"them into {max_pieces - len(hold)} pieces is off by up to {result.max_error:.4f} m "
                    f"(tolerance {tolerance} m)"
                )
            traj = replace(traj, pieces=hold + result.pieces)
            err = result.max_error
        poly4d.check_budget(traj, memory_bytes)
        trajs.append(traj)
        reports.append(FitReport(i, n_in, len(traj.pieces), err))
    return trajs, reports


def prepare_output_dir(out_dir, force: bool) -> Path:
    """Create `out_dir`; refuse one that already holds files unless forced (never clobber user files)."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out} exists and is not a directory")
    if out.exists() and any(out.iterdir()) and not force:
        raise InputError(f"{out} already has files; refusing to overwrite them (use --force)")
    out.mkdir(parents=True, exist_ok=True)
    return out


def file_name(drone: int, fmt: str) -> str:
    return f"drone_{drone:03d}." + ("csv" if fmt == "crazyswarm" else "poly4d")


def export_plan(
    plan: TimedPlan,
    out_dir,
    fmt: str,
    force: bool = False,
    embed_hold: bool = False,
    allow_refit: bool = False,
    tolerance: float = DEFAULT_TOLERANCE,
):
    """Write one file per drone plus the start-time sidecar; returns (paths, reports)."""
    if fmt not in FORMATS:
        raise InputError(f"unknown export format {fmt!r} (choose from {', '.join(FORMATS)})")
    trajs, reports = plan_trajectories(plan, embed_hold, allow_refit, tolerance)
    out = prepare_output_dir(out_dir, force)
    paths, start_times = [], {}
    for traj in trajs:
        pieces = traj.pieces or [poly4d.hold_piece(plan.goals[traj.drone], 0.0)]  # a parked drone: its position
        path = out / file_name(traj.drone, fmt)
        if fmt == "crazyswarm":
            crazyswarm_csv.write_csv(path, pieces)
        else:
            path.write_bytes(poly4d.pack_pieces(pieces))
        start_times[path.name] = float(traj.start_time)
        paths.append(path)
    sidecar = out / START_TIMES_FILE
    sidecar.write_text(
        "# windres export: show time (s) at which each trajectory starts; read by `windres import`\n"
        + yaml.safe_dump({"start_times": start_times}, sort_keys=True)
    )
    paths.append(sidecar)
    return paths, reports
