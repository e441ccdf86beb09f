"""A Scene: what the 3D viewer draws, taken from a plan or from a simulator run (with its plan).
Frames are sampled evenly and their number is bounded, so the page stays small at 1,000 drones."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from windres.errors import InputError
from windres.timed_plan import TimedPlan
from windres.viewer.analysis import MAX_APPROACH_SAMPLES, Approach, closest_approaches, motion_states, plan_states

DEFAULT_FRAMES = 120
MAX_FRAMES = 500
FRAME_STEP = 0.1  # s: frames are at least this far apart
TRACK_POINTS = 40  # samples per drone of the static flight lines
RUN_COLUMNS = ["t", "drone", "x", "y", "z"]


@dataclass(frozen=True)
class Marker:
    """A highlighted event: a wind-buffer entry, an overlap of safety buffers or a collision."""

    kind: str
    time: float
    place: tuple[float, float, float]
    text: str


@dataclass
class Scene:
    title: str
    times: np.ndarray  # (F,) s
    positions: np.ndarray  # (F, n, 3)
    states: np.ndarray  # (F, n) analysis.WAITING / FLYING / ARRIVED
    tracks: np.ndarray  # (n, K, 3) each drone's whole flight, for the static lines
    goals: np.ndarray  # (n, 3)
    markers: list[Marker] = field(default_factory=list)
    approaches: list[Approach] = field(default_factory=list)
    planned: np.ndarray | None = None  # (F, n, 3) planned positions (runs with their plan)
    deviation: np.ndarray | None = None  # (F, n) m from the plan (runs with their plan)
    notes: list[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return self.positions.shape[1]


def frame_times(duration: float, frames: int | None) -> np.ndarray:
    if frames is None:
        frames = min(DEFAULT_FRAMES, int(math.ceil(duration / FRAME_STEP)) + 1)
    if not 2 <= frames <= MAX_FRAMES:
        raise InputError(f"--frames must be between 2 and {MAX_FRAMES}, got {frames}")
    return np.linspace(0.0, max(duration, 1e-3), frames)


def scene_from_plan(
    plan: TimedPlan, frames: int | None = None, check: bool = True, approaches: int = 5, title: str = "plan"
) -> Scene:
    """The plan's flights; with `check`, the validation's wind entries and overlaps are marked."""
    times = frame_times(plan.makespan, frames)
    dense = np.linspace(0.0, max(plan.makespan, 1e-3), MAX_APPROACH_SAMPLES)
    scene = Scene(
        title=title,
        times=times,
        positions=plan.positions(times),
        states=plan_states(times, plan.start_times, plan.durations),
        tracks=_tracks(plan),
        goals=np.asarray(plan.goals, dtype=float),
        approaches=closest_approaches(dense, plan.positions(dense), approaches),
    )
    scene.notes.append(
        f"{plan.n} drones, makespan {plan.makespan:.2f} s, "
        f"{int(np.sum(plan.start_times > 0))} delayed, {len(plan.paths)} detoured"
    )
    if check:
        scene.markers = _validation_markers(plan)
        scene.notes.append(_marker_note(scene.markers))
    return scene


def _tracks(plan: TimedPlan) -> np.ndarray:
    """(n, K, 3): each drone from its start time to its arrival (one drone at a time: O(n), not O(n^2))."""
    s = np.linspace(0.0, 1.0, TRACK_POINTS)
    out = np.repeat(np.asarray(plan.starts, dtype=float)[:, None, :], TRACK_POINTS, axis=1)
    durations = plan.durations
    for i in range(plan.n):
        tau, t0 = s * durations[i], 0.0
        for piece in plan.pieces[i]:
            inside = (tau >= t0) & (tau <= t0 + piece.duration)
            out[i, inside] = np.polynomial.polynomial.polyval(tau[inside] - t0, piece.coeffs[:3].T).T
            t0 += piece.duration
    return out


def _validation_markers(plan: TimedPlan) -> list[Marker]:
    import windres

    report = windres.validate(plan)
    return [Marker(v.kind, v.time, v.place, str(v)) for v in report.violations + report.wind_entries]


def _marker_note(markers: list[Marker]) -> str:
    wind = sum(m.kind == "wind" for m in markers)
    other = len(markers) - wind
    return f"{wind} wind-buffer entries, {other} safety-buffer overlaps or collisions"


def scene_from_run(
    run_csv, plan: TimedPlan | None = None, frames: int | None = None, approaches: int = 5, title: str = "run"
) -> Scene:
    """A simulator run (`windres simulate` CSV); with its plan, each drone's deviation from it and the
    plan's states; the run's metrics JSON (same name, .json), when there, marks its collisions."""
    run_times, run_pos = read_run(run_csv)
    if plan is not None and plan.n != run_pos.shape[1]:
        raise InputError(f"{run_csv} has {run_pos.shape[1]} drones but the plan has {plan.n}")
    times = frame_times(float(run_times[-1]), frames)
    index = np.clip(np.searchsorted(run_times, times), 0, len(run_times) - 1)
    times, positions = run_times[index], run_pos[index]
    sample = np.unique(np.linspace(0, len(run_times) - 1, MAX_APPROACH_SAMPLES).round().astype(int))
    scene = Scene(
        title=title,
        times=times,
        positions=positions,
        states=plan_states(times, plan.start_times, plan.durations) if plan is not None else motion_states(positions),
        tracks=run_pos[np.linspace(0, len(run_times) - 1, TRACK_POINTS).round().astype(int)].transpose(1, 0, 2),
        goals=np.asarray(plan.goals if plan is not None else run_pos[-1], dtype=float),
        approaches=closest_approaches(run_times[sample], run_pos[sample], approaches),
        markers=_collision_markers(Path(run_csv).with_suffix(".json"), run_times, run_pos),
    )
    scene.notes.append(f"{scene.n} drones, simulated {run_times[-1]:.2f} s")
    if plan is not None:
        scene.planned = plan.positions(times)
        scene.deviation = np.linalg.norm(positions - scene.planned, axis=2)
        full = np.linalg.norm(run_pos[sample] - plan.positions(run_times[sample]), axis=2).max(axis=0)
        worst = np.argsort(full)[::-1][:3]
        scene.notes.append(
            "largest deviations from the plan: " + ", ".join(f"drone {i} {full[i]:.3f} m" for i in worst)
        )
    scene.notes.append(f"{len(scene.markers)} collisions")
    return scene


def read_run(path) -> tuple[np.ndarray, np.ndarray]:
    """(times (F,), positions (F, n, 3)) of a `windres simulate` trajectory CSV."""
    path = Path(path)
    try:
        with open(path, newline="") as f:
            header = next(csv.reader(f), [])
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except ValueError as exc:
        raise InputError(f"{path}: not a windres simulate CSV ({exc})") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text file") from None
    if [h.strip() for h in header[:5]] != RUN_COLUMNS or data.size == 0:
        raise InputError(f"{path}: expected a windres simulate CSV with columns {','.join(RUN_COLUMNS)},... and rows")
    drones = data[:, 1].astype(int)
    n = int(drones.max()) + 1
    if len(data) % n or np.any(drones != np.tile(np.arange(n), len(data) // n)) or not np.all(np.isfinite(data)):
        raise InputError(f"{path}: rows must be one per drone 0..{n - 1} at each time, finite numbers")
    times = data[::n, 0]
    if np.any(np.diff(times) <= 0):
        raise InputError(f"{path}: times must increase from one frame to the next")
    return times, data[:, 2:5].reshape(len(times), n, 3)


def _collision_markers(metrics_path: Path, times: np.ndarray, positions: np.ndarray) -> list[Marker]:
    """The run's collisions (from its metrics file), placed midway between the two drones."""
    if not metrics_path.exists():
        return []
    try:
        collisions = json.loads(metrics_path.read_text()).get("collisions", [])
        events = [(int(c["i"]), int(c["j"]), float(c["t_begin"]), float(c["min_distance"])) for c in collisions]
    except (json.JSONDecodeError, AttributeError, UnicodeDecodeError, KeyError, TypeError, ValueError):
        raise InputError(f"{metrics_path}: not a windres simulate metrics file") from None
    out = []
    for i, j, t, d in events:
        f = min(int(np.searchsorted(times, t)), len(times) - 1)
        place = tuple(float(v) for v in (positions[f, i] + positions[f, j]) / 2)
        out.append(Marker("collision", t, place, f"drones {i} and {j} collide at t = {t:.2f} s (closest {d:.3f} m)"))
    return out
