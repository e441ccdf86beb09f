"""Skybrush compiled shows (.skyc): a ZIP archive whose `show.json` holds, per drone, a trajectory
of timed points `[t, [x, y, z], [control points]]`; each point ends a straight (no control point),
quadratic (one) or cubic (two) Bezier segment that starts at the previous point. Times are show
seconds, shifted by the trajectory's `takeoffTime` when it has one. See docs/show-tools.md."""

from __future__ import annotations

import json
import math
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from windres.errors import InputError
from windres.showformats.bezier import SPLIT_TOLERANCE, BezierSegment, bezier_to_piece, piece_to_bezier, split_error
from windres.timed_plan import TimedPlan

SHOW_FILE = "show.json"
ENVIRONMENTS = ("indoor", "outdoor")
CONTINUITY = 1e-6  # m: a piece must start where the previous one ended
SAME_POINT = 1e-9  # m: control points closer than this are one point (a hover)
MAX_CONTROL_POINTS = 2  # cubic segments at most


@dataclass(frozen=True)
class SkycExport:
    drones: int
    segments: int
    split_pieces: int  # pieces of degree > 3 written as several cubic segments
    max_split_error: float  # m, sampled; 0 when every piece converted exactly


# ---- export ----------------------------------------------------------------------------------
def export_skyc(plan: TimedPlan, path, title: str | None = None, environment: str = "indoor") -> SkycExport:
    """Write the plan as a .skyc show at `path` (atomically; the caller checks overwriting)."""
    if environment not in ENVIRONMENTS:
        raise InputError(f"environment must be one of {', '.join(ENVIRONMENTS)}, got {environment!r}")
    drones, segments, split, worst = [], 0, 0, 0.0
    top = -math.inf
    makespan = plan.makespan  # once: it sums every drone's pieces
    for i in range(plan.n):
        trajectory, stats = _drone_trajectory(plan, i, makespan)
        segments += stats[0]
        split += stats[1]
        worst = max(worst, stats[2])
        top = max(top, max(p[1][2] for p in trajectory["points"]), *(c[2] for p in trajectory["points"] for c in p[2]))
        settings = {"name": f"drone_{i:03d}", "home": [float(v) for v in plan.starts[i]], "trajectory": trajectory}
        yaw = _constant_yaw(plan, i)
        if yaw:
            settings["yawControl"] = {"version": 1, "setpoints": [[0.0, math.degrees(yaw)]]}
        drones.append({"type": "generic", "settings": settings})
    show = {
        "version": 1,
        "environment": {"type": environment},
        "meta": {"title": title or f"windres plan: {plan.n} drones", "sources": ["windres"]},
        "settings": {"validation": _validation_settings(plan, top)},
        "swarm": {"drones": drones},
    }
    _write_zip(Path(path), json.dumps(show, separators=(",", ":")))
    return SkycExport(plan.n, segments, split, worst)


def _drone_trajectory(plan: TimedPlan, i: int, makespan: float):
    """Trajectory object of drone i, lasting until `makespan`, and (segments, split pieces, worst
    split error)."""
    start = plan.starts[i]
    points = [[0.0, _xyz(start), []]]
    t = float(plan.start_times[i])
    if t > 0:
        points.append([t, _xyz(start), []])  # hover at the start until the drone's start time
    at = np.asarray(start, dtype=float)
    split, worst = 0, 0.0
    for k, piece in enumerate(plan.pieces[i]):
        begin = piece.coeffs[:3, 0]
        if np.max(np.abs(begin - at)) > CONTINUITY:
            raise InputError(
                f"drone {i}: piece {k} starts {np.linalg.norm(begin - at):.6f} m away from where the "
                "drone is; .skyc segments are continuous"
            )
        segs = piece_to_bezier(piece)
        if len(segs) > 1:
            split += 1
            worst = max(worst, split_error(piece, segs))
        for seg in segs:
            t += seg.duration
            points.append([t, _xyz(seg.points[-1]), [_xyz(p) for p in seg.points[1:-1]]])
        if segs:
            at = segs[-1].points[-1]
    if makespan > t:
        points.append([makespan, _xyz(at), []])  # every trajectory lasts the whole show
    return {"version": 1, "points": points}, (len(points) - 1, split, worst)


def _xyz(p) -> list[float]:
    return [float(v) for v in p]


def _constant_yaw(plan: TimedPlan, i: int) -> float:
    if not plan.pieces[i]:
        return 0.0
    rates = [piece.coeffs[3, 1:] for piece in plan.pieces[i]]
    levels = [piece.coeffs[3, 0] for piece in plan.pieces[i]]
    if any(np.max(np.abs(r)) > 1e-9 for r in rates) or np.ptp(levels) > 1e-9:
        raise InputError(f"drone {i}: its yaw changes during the flight; .skyc export supports a constant yaw only")
    return float(levels[0])


def _validation_settings(plan: TimedPlan, top: float) -> dict:
    """Skybrush's safety limits: speeds and the minimum distance from the profile, the ceiling from
    the arena (else the highest control point, which bounds every curve)."""
    out = {}
    limits = plan.profile.get("limits", {}) if isinstance(plan.profile, dict) else {}
    safety = plan.profile.get("safety", {}) if isinstance(plan.profile, dict) else {}
    if "v_horizontal" in limits:
        out["maxVelocityXY"] = float(limits["v_horizontal"])
    if "v_vertical" in limits:
        out["maxVelocityZ"] = float(limits["v_vertical"])
    if plan.arena and "max" in plan.arena:
        out["maxAltitude"] = float(plan.arena["max"][2])
    elif math.isfinite(top):
        out["maxAltitude"] = float(top)
    if "radius" in safety:
        out["minDistance"] = 2 * float(safety["radius"])  # safety cylinders touch at twice their radius
    return out


def _write_zip(path: Path, show_json: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            zf.writestr(SHOW_FILE, show_json)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


# ---- import ----------------------------------------------------------------------------------
def read_skyc(path, profile="crazyflie21") -> TimedPlan:
    """A .skyc show as a windres plan: drone i is the show's i-th drone; it waits at its first point
    until its first moving segment and hovers at its last point after its last one."""
    from windres.profiles import profile_dict

    path = Path(path)
    archive = _Archive(path)
    show = archive.json(SHOW_FILE)
    if not isinstance(show, dict):
        raise InputError(f"{path}: {SHOW_FILE} is not a JSON object")
    if show.get("version") != 1:
        raise InputError(f"{path}: unsupported show version {show.get('version')!r} (this windres reads version 1)")
    swarm = archive.resolve(show.get("swarm"), SHOW_FILE)
    drones = archive.resolve(swarm.get("drones"), SHOW_FILE) if isinstance(swarm, dict) else None
    if not isinstance(drones, list) or not drones:
        raise InputError(f"{path}: the show has no drones (swarm.drones must be a non-empty list)")
    tracks = [_drone_track(archive, d, i, f"{path}: drone {i}") for i, d in enumerate(drones)]
    names = [name for name, _ in tracks]
    plans = [_track_to_flight(segments, f"{path}: drone {i}") for i, (_, segments) in enumerate(tracks)]
    return TimedPlan(
        starts=np.array([p[0] for p in plans]),
        goals=np.array([p[1] for p in plans]),
        start_times=np.array([p[2] for p in plans]),
        pieces=[p[3] for p in plans],
        profile=profile_dict(profile) if profile is not None else {},
        method="imported",
        assign="identity",
        extra={"source": {"format": "skyc", "file": path.name, "drones": names}},
    )


class _Archive:
    """The ZIP archive, its JSON members, and `$ref` objects that point at them."""

    def __init__(self, path: Path):
        self.path = path
        if not path.is_file():
            raise InputError(f"{path}: no such file")
        if not zipfile.is_zipfile(path):
            raise InputError(f"{path}: not a .skyc show (not a ZIP archive)")
        try:
            self.zip = zipfile.ZipFile(path)
            self.names = set(self.zip.namelist())
        except zipfile.BadZipFile as exc:
            raise InputError(f"{path}: damaged ZIP archive ({exc})") from None
        if SHOW_FILE not in self.names:
            raise InputError(f"{path}: not a .skyc show (no {SHOW_FILE} in the archive)")

    def json(self, member: str):
        try:
            return json.loads(self.zip.read(member).decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"{self.path}: {member} is not valid JSON ({exc})") from None
        except (zipfile.BadZipFile, OSError) as exc:
            raise InputError(f"{self.path}: cannot read {member} ({exc})") from None

    def resolve(self, obj, base: str, depth: int = 0):
        """Follow `{"$ref": "file.json"}` (relative to the referring member, or `zip:` rooted)."""
        if not (isinstance(obj, dict) and "$ref" in obj):
            return obj
        ref = obj["$ref"]
        if depth > 8:
            raise InputError(f"{self.path}: $ref chain from {base} is too deep (a cycle?)")
        if not isinstance(ref, str) or "#" in ref or "://" in ref:
            raise InputError(f"{self.path}: unsupported $ref {ref!r} in {base} (only files inside the archive)")
        member = (
            ref[len("zip:") :]
            if ref.startswith("zip:")
            else os.path.normpath(os.path.join(os.path.dirname(base), ref)).replace(os.sep, "/")
        )
        if member not in self.names:
            raise InputError(f"{self.path}: {base} refers to {ref!r}, which is not in the archive")
        return self.resolve(self.json(member), member, depth + 1)


def _drone_track(archive: _Archive, drone, index: int, where: str):
    """(name, [(t0, t1, control points (k, 3))]) of one drone, in show time."""
    drone = archive.resolve(drone, SHOW_FILE)
    settings = archive.resolve(drone.get("settings"), SHOW_FILE) if isinstance(drone, dict) else None
    traj = archive.resolve(settings.get("trajectory"), SHOW_FILE) if isinstance(settings, dict) else None
    if not isinstance(traj, dict):
        raise InputError(f"{where}: no trajectory (settings.trajectory)")
    if traj.get("version") != 1:
        raise InputError(f"{where}: unsupported trajectory version {traj.get('version')!r} (this windres reads 1)")
    offset = traj.get("takeoffTime", 0.0) or 0.0
    if isinstance(offset, bool) or not isinstance(offset, (int, float)) or not math.isfinite(offset):
        raise InputError(f"{where}: takeoffTime must be a number of seconds, got {offset!r}")
    points = traj.get("points")
    if not isinstance(points, list) or not points:
        raise InputError(f"{where}: the trajectory has no points")
    parsed = [_point(p, f"{where} point {k}") for k, p in enumerate(points)]
    times = [t + offset for t, _, _ in parsed]
    if times[0] < 0:
        raise InputError(f"{where}: the trajectory starts at show time {times[0]:g} s; windres needs times >= 0")
    segments = []
    for k in range(1, len(parsed)):
        if times[k] < times[k - 1]:
            raise InputError(
                f"{where} point {k}: time {times[k]:g} s is before the previous point's {times[k - 1]:g} s"
            )
        ctrl = np.array([parsed[k - 1][1], *parsed[k][2], parsed[k][1]])
        segments.append((times[k - 1], times[k], ctrl))
    if not segments:
        segments.append((times[0], times[0], np.array([parsed[0][1]])))
    return str(settings.get("name", f"drone_{index:03d}")), segments


def _point(p, where: str):
    if not isinstance(p, (list, tuple)) or len(p) not in (2, 3):
        raise InputError(f"{where}: expected [t, [x, y, z], [control points]]")
    t = _number(p[0], where, "time")
    xyz = _vector(p[1], where)
    ctrl = p[2] if len(p) == 3 and p[2] is not None else []
    if not isinstance(ctrl, (list, tuple)):
        raise InputError(f"{where}: control points must be a list of [x, y, z]")
    if len(ctrl) > MAX_CONTROL_POINTS:
        raise InputError(
            f"{where}: a segment with {len(ctrl)} control points is not supported "
            "(straight, quadratic and cubic segments have 0, 1 or 2)"
        )
    return t, xyz, [_vector(c, where) for c in ctrl]


def _number(v, where: str, what: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"{where}: {what} {v!r} is not a finite number")
    return float(v)


def _vector(v, where: str) -> list[float]:
    if not isinstance(v, (list, tuple)) or len(v) != 3:
        raise InputError(f"{where}: a point must be [x, y, z], got {v!r}")
    return [_number(c, where, "coordinate") for c in v]


def _track_to_flight(segments, where: str):
    """(start, goal, start_time, pieces): hovers before the first and after the last moving segment
    become the plan's wait and final hover; hovers in between stay constant pieces."""
    moving = [k for k, (_, _, ctrl) in enumerate(segments) if np.max(np.abs(ctrl - ctrl[0])) > SAME_POINT]
    start = segments[0][2][0]
    if not moving:
        return start, start, 0.0, []
    pieces = []
    for t0, t1, ctrl in segments[moving[0] : moving[-1] + 1]:
        if t1 == t0:
            if np.max(np.abs(ctrl - ctrl[0])) > SAME_POINT:
                raise InputError(
                    f"{where}: jumps {np.linalg.norm(ctrl[-1] - ctrl[0]):.3f} m at show time {t0:g} s "
                    "(a segment of 0 s); a drone cannot fly that"
                )
            continue
        pieces.append(bezier_to_piece(BezierSegment(t1 - t0, ctrl if len(ctrl) > 1 else np.array([ctrl[0]] * 2))))
    return start, segments[moving[-1]][2][-1], float(segments[moving[0]][0]), pieces


__all__ = ["SPLIT_TOLERANCE", "SkycExport", "export_skyc", "read_skyc"]
