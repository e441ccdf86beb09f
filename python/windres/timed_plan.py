"""TimedPlan: a formation plan (straight-line flights as polynomial pieces) plus start times, and
its JSON file format (docs/plan-format.md)."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from windres.errors import InputError

FORMAT = "windres.plan"
VERSION = 1
DEGREE = 7  # Crazyflie Poly4D / Crazyswarm CSV: 8 coefficients per axis


@dataclass
class Piece:
    """One polynomial piece: coefficients (4, 8) for x, y, z, yaw in ascending powers of local time."""

    duration: float
    coeffs: np.ndarray

    def to_json(self) -> dict:
        x, y, z, yaw = (self.coeffs[a].tolist() for a in range(4))
        return {"duration": self.duration, "x": x, "y": y, "z": z, "yaw": yaw}

    @staticmethod
    def from_json(obj: dict, where: str) -> Piece:
        try:
            duration = float(obj["duration"])
            rows = []
            for axis in ("x", "y", "z", "yaw"):
                c = [float(v) for v in obj.get(axis, [0.0])]
                if len(c) > DEGREE + 1:
                    raise InputError(f"{where}: axis {axis} has {len(c)} coefficients, at most {DEGREE + 1} allowed")
                rows.append(c + [0.0] * (DEGREE + 1 - len(c)))
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, InputError):
                raise
            raise InputError(f"{where}: malformed piece ({exc})") from None
        coeffs = np.array(rows, dtype=float)
        if not (math.isfinite(duration) and duration >= 0) or not np.all(np.isfinite(coeffs)):
            raise InputError(f"{where}: piece duration and coefficients must be finite, duration >= 0")
        return Piece(duration, coeffs)


def pieces_of(motion) -> list[Piece]:
    """A core motion's polynomial pieces as Pieces."""
    return [Piece(float(d), np.array(c, dtype=float)) for d, c in motion.to_polynomial().pieces]


@dataclass
class TimedPlan:
    """Assignment + start times + polynomial trajectories (docs/architecture.md section 4)."""

    starts: np.ndarray  # (n, 3)
    goals: np.ndarray  # (n, 3) assigned goals
    start_times: np.ndarray  # (n,)
    pieces: list[list[Piece]]  # per drone
    profile: dict = field(default_factory=dict)
    grid: dict = field(default_factory=lambda: {"cell": 0.1, "dt": 0.1})
    arena: dict | None = None
    mode: str = "full"
    method: str = "schedule"
    assign: str = "hungarian"
    seed: int = 0
    goal_index: np.ndarray | None = None  # goal row assigned to each drone, when known
    # Drones reserved along a predicted deviated flight instead of their line: drone -> (sample
    # period s, positions (K, 3) from the drone's start time). The commanded flight stays `pieces`.
    reserved: dict = field(default_factory=dict)
    # Drones flown along a detour instead of their straight line: drone -> (waypoints (K, 3),
    # holds (K,) s of hover at each waypoint), rest-to-rest straight segments (`pieces` fly it).
    paths: dict = field(default_factory=dict)
    # Auto mode: the pairs held to partial compatibility, [{"drones": [i, j], "reason": str}].
    relaxed: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)

    # ---- derived quantities -------------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.starts)

    @property
    def durations(self) -> np.ndarray:
        return np.array([sum(p.duration for p in ps) for ps in self.pieces], dtype=float)

    @property
    def makespan(self) -> float:
        if self.n == 0:
            return 0.0
        return float(np.max(self.start_times + self.durations))

    def _evaluate(self, times, derivative: int) -> np.ndarray:
        times = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.zeros((len(times), self.n, 3))
        durations = self.durations  # once: each drone's sum over its pieces
        for i in range(self.n):
            out[:, i, :] = self._evaluate_drone(i, times, derivative, durations[i])
        return out

    def _evaluate_drone(self, i: int, times: np.ndarray, derivative: int, duration: float) -> np.ndarray:
        out = np.zeros((len(times), 3))
        powers = np.arange(DEGREE + 1)
        local = times - self.start_times[i]
        if derivative == 0:
            out[:] = self.starts[i]
            out[local >= duration] = self.goals[i]
        t0 = 0.0
        for piece in self.pieces[i]:
            mask = (local >= t0) & (local < t0 + piece.duration)
            if np.any(mask):
                tau = local[mask] - t0
                c = piece.coeffs[:3]  # (3, 8)
                if derivative == 0:
                    out[mask] = (tau[:, None] ** powers[None, :]) @ c.T
                else:
                    dc = c[:, 1:] * powers[1:][None, :]
                    out[mask] = (tau[:, None] ** powers[:-1][None, :]) @ dc.T
            t0 += piece.duration
        return out

    def drone_positions(self, i: int, times) -> np.ndarray:
        """Positions of drone i at the given times: array (len(times), 3)."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        return self._evaluate_drone(i, times, 0, sum(p.duration for p in self.pieces[i]))

    def positions(self, times) -> np.ndarray:
        """Positions of every drone at the given times: array (len(times), n, 3)."""
        return self._evaluate(times, 0)

    def velocities(self, times) -> np.ndarray:
        """Velocities of every drone at the given times: array (len(times), n, 3)."""
        return self._evaluate(times, 1)

    # ---- file format ----------------------------------------------------------------------
    def to_json(self) -> dict:
        drones = []
        durations = self.durations
        for i in range(self.n):
            d = {
                "id": i,
                "start": self.starts[i].tolist(),
                "goal": self.goals[i].tolist(),
                "start_time": float(self.start_times[i]),
                "duration": float(durations[i]),
                "pieces": [p.to_json() for p in self.pieces[i]],
            }
            if self.goal_index is not None:
                d["goal_index"] = int(self.goal_index[i])
            if i in self.paths:
                waypoints, holds = self.paths[i]
                d["path"] = {"waypoints": np.asarray(waypoints).tolist(), "holds": np.asarray(holds).tolist()}
            if i in self.reserved:
                sample_dt, positions = self.reserved[i]
                d["reserved_trajectory"] = {"dt": float(sample_dt), "positions": np.asarray(positions).tolist()}
            drones.append(d)
        obj = {
            "format": FORMAT,
            "version": VERSION,
            "profile": self.profile,
            "grid": self.grid,
            "arena": self.arena,
            "mode": self.mode,
            "method": self.method,
            "assign": self.assign,
            "seed": self.seed,
            "makespan": self.makespan,
            "relaxed_pairs": self.relaxed,
            "drones": drones,
        }
        obj.update(self.extra)
        return obj

    def save(self, path, overwrite: bool = True) -> None:
        """Write the plan JSON atomically (a failed write never leaves a half-written file)."""
        path = Path(path)
        if path.exists() and not overwrite:
            raise InputError(f"{path} exists; refusing to overwrite it")
        tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
        with open(tmp, "w") as f:
            json.dump(self.to_json(), f, indent=1)
        os.replace(tmp, path)

    @staticmethod
    def from_json(obj: dict, source: str = "plan") -> TimedPlan:
        if not isinstance(obj, dict) or obj.get("format") != FORMAT:
            raise InputError(f'{source}: not a windres plan (expected "format": "{FORMAT}")')
        if obj.get("version") != VERSION:
            raise InputError(
                f"{source}: unsupported plan version {obj.get('version')!r} (this windres reads {VERSION})"
            )
        drones = obj.get("drones")
        if not isinstance(drones, list) or not drones:
            raise InputError(f'{source}: "drones" must be a non-empty list')
        _check_ids(drones, source)
        starts, goals, times, pieces, goal_index, reserved, paths = [], [], [], [], [], {}, {}
        for i, d in enumerate(drones):
            where = f"{source}: drone {i}"
            try:
                s = [float(v) for v in d["start"]]
                g = [float(v) for v in d["goal"]]
                t = float(d["start_time"])
            except (KeyError, TypeError, ValueError) as exc:
                raise InputError(f"{where}: missing or malformed start/goal/start_time ({exc})") from None
            if len(s) != 3 or len(g) != 3 or not all(map(math.isfinite, s + g + [t])) or t < 0:
                raise InputError(
                    f"{where}: start and goal need 3 finite coordinates and start_time must be finite and >= 0"
                )
            ps = [Piece.from_json(p, f"{where} piece {k}") for k, p in enumerate(d.get("pieces", []))]
            starts.append(s)
            goals.append(g)
            times.append(t)
            pieces.append(ps)
            goal_index.append(d.get("goal_index", i))
            if "reserved_trajectory" in d:
                try:
                    r = d["reserved_trajectory"]
                    sample_dt, positions = float(r["dt"]), np.asarray(r["positions"], dtype=float)
                except (KeyError, TypeError, ValueError):
                    raise InputError(f"{where}: malformed reserved_trajectory (needs dt and positions)") from None
                if (
                    not (sample_dt > 0)
                    or positions.ndim != 2
                    or positions.shape[1] != 3
                    or len(positions) < 2
                    or not np.all(np.isfinite(positions))
                ):
                    raise InputError(
                        f"{where}: reserved_trajectory needs dt > 0 and at least 2 finite (x, y, z) positions"
                    )
                reserved[i] = (sample_dt, positions)
            if "path" in d:
                paths[i] = _path_from_json(d["path"], s, g, where)
        plan = TimedPlan(
            starts=np.array(starts),
            goals=np.array(goals),
            start_times=np.array(times),
            pieces=pieces,
            profile=obj.get("profile") or {},
            grid=obj.get("grid") or {"cell": 0.1, "dt": 0.1},
            arena=obj.get("arena"),
            mode=obj.get("mode", "full"),
            method=obj.get("method", "schedule"),
            assign=obj.get("assign", "hungarian"),
            seed=int(obj.get("seed", 0)),
            goal_index=np.array(goal_index, dtype=int),
            reserved=reserved,
            paths=paths,
            relaxed=_relaxed_from_json(obj.get("relaxed_pairs", []), len(drones), source),
        )
        _check_consistency(plan, source)
        return plan

    @staticmethod
    def load(path) -> TimedPlan:
        path = Path(path)
        try:
            with open(path) as f:
                obj = json.load(f)
        except json.JSONDecodeError as exc:
            raise InputError(f"{path}: not valid JSON (line {exc.lineno}: {exc.msg})") from None
        return TimedPlan.from_json(obj, str(path))


def _check_ids(drones: list, source: str) -> None:
    """Drone ids (optional; default: the position) are 0..n-1, each once, in order."""
    seen = {}
    for pos, d in enumerate(drones):
        if not isinstance(d, dict):
            raise InputError(f"{source}: drone at position {pos} is not an object")
        ident = d.get("id", pos)
        if isinstance(ident, bool) or not isinstance(ident, int):
            raise InputError(f"{source}: drone at position {pos} has id {ident!r}; ids must be integers")
        if ident in seen:
            raise InputError(
                f"{source}: drones at positions {seen[ident]} and {pos} both have id {ident}; ids must be unique"
            )
        seen[ident] = pos
    n = len(drones)
    for ident, pos in seen.items():
        if not 0 <= ident < n:
            raise InputError(f"{source}: drone at position {pos} has id {ident}; ids must be 0..{n - 1}")
        if ident != pos:
            raise InputError(
                f"{source}: drone at position {pos} has id {ident}; list the drones in id order 0..{n - 1}"
            )


def _check_consistency(plan: TimedPlan, source: str) -> None:
    """Every moving drone has pieces, and they begin at its start and end at its goal."""
    from windres.plan_checks import endpoint_findings, missing_pieces

    problems = missing_pieces(plan) + endpoint_findings(plan)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise InputError(f"{source}: {problems[0]}{more}")


def _path_from_json(obj, start, goal, where: str):
    try:
        waypoints = np.asarray(obj["waypoints"], dtype=float)
        holds = np.asarray(obj.get("holds", [0.0] * len(waypoints)), dtype=float)
    except (KeyError, TypeError, ValueError):
        raise InputError(f"{where}: malformed path (needs waypoints and holds)") from None
    if (
        waypoints.ndim != 2
        or waypoints.shape[1] != 3
        or len(waypoints) < 2
        or holds.shape != (len(waypoints),)
        or not np.all(np.isfinite(waypoints))
        or not np.all(np.isfinite(holds))
        or np.any(holds < 0)
    ):
        raise InputError(f"{where}: path needs at least 2 finite (x, y, z) waypoints and one hold >= 0 s per waypoint")
    for name, pose, w in (("start", start, waypoints[0]), ("goal", goal, waypoints[-1])):
        if np.max(np.abs(np.asarray(pose) - w)) > 1e-6:
            raise InputError(f"{where}: path must begin at the drone's start and end at its goal ({name} differs)")
    return waypoints, holds


def _relaxed_from_json(items, n: int, source: str) -> list:
    if not isinstance(items, list):
        raise InputError(f'{source}: "relaxed_pairs" must be a list')
    out = []
    for k, item in enumerate(items):
        try:
            i, j = (int(v) for v in item["drones"])
            reason = str(item.get("reason", ""))
        except (KeyError, TypeError, ValueError):
            raise InputError(f'{source}: relaxed pair {k} needs "drones": [i, j]') from None
        if not (0 <= i < n and 0 <= j < n and i != j):
            raise InputError(f"{source}: relaxed pair {k} names drones {i} and {j}; the plan has drones 0..{n - 1}")
        out.append({"drones": [min(i, j), max(i, j)], "reason": reason})
    return out
