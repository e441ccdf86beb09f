"""Scenarios of the paper's experiments (Sec. VIII): random start and goal formations in the
experiment's room, drone i flying to goal row i (the identity: the paper's initial formation plan),
every random choice drawn from a seed derived from (seed, experiment, n, trial)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres.errors import InputError


@dataclass(frozen=True)
class ExperimentSetup:
    """The room of an experiment and its default drone counts."""

    number: int
    name: str
    room: tuple[float, float, float]  # x, y, z extent (m), the room's corner at the origin
    margin: float  # poses keep this distance (m) from the walls, floor and ceiling
    default_drones: tuple[int, ...]
    default_trials: int
    min_gap: float = 0.35  # poses of one formation at least this far apart (m)

    @property
    def arena(self) -> tuple[float, ...]:
        return (0.0, 0.0, 0.0, *self.room)

    @property
    def low(self) -> np.ndarray:
        return np.full(3, self.margin)

    @property
    def high(self) -> np.ndarray:
        return np.asarray(self.room, float) - self.margin


EXPERIMENTS = {
    # Experiment 1: the simulator in the paper's 5 m x 5 m x 3 m motion-capture arena.
    1: ExperimentSetup(1, "simulated 5 m x 5 m x 3 m arena", (5.0, 5.0, 3.0), 0.3, (5, 10, 15, 20, 25), 5),
    # Experiment 2: six Crazyflies in a small room (the paper flew real drones; here simulated).
    2: ExperimentSetup(2, "small 3 m x 3 m x 2 m room, 6 drones", (3.0, 3.0, 2.0), 0.3, (6,), 10),
}


def setup(experiment: int) -> ExperimentSetup:
    if experiment not in EXPERIMENTS:
        raise InputError(f"experiment must be 1 or 2, got {experiment!r}")
    return EXPERIMENTS[experiment]


POSES = ("spaced", "clear")


@dataclass(frozen=True)
class Scenario:
    experiment: int
    n: int
    trial: int
    seed: int  # the scenario's own seed (planner and simulator seeds too)
    starts: np.ndarray  # (n, 3)
    goals: np.ndarray  # (n, 3), drone i to row i
    arena: tuple[float, ...]
    poses: str = "spaced"


def scenario_seed(seed: int, experiment: int, n: int, trial: int) -> int:
    """A 31-bit seed that depends only on (seed, experiment, n, trial), not on run order."""
    return int(np.random.SeedSequence([int(seed), int(experiment), int(n), int(trial)]).generate_state(1)[0] >> 1)


def capacity_of(exp: ExperimentSetup) -> int:
    """An upper bound on the drones random placement can fit: the cube packing of the pose box
    grown by half a gap on every side (random sequential placement jams well below it)."""
    return int(np.prod((exp.high - exp.low + exp.min_gap) / exp.min_gap))


def hover_clearance(profile="crazyflie21") -> tuple[float, float]:
    """(horizontal, vertical) distances within which one hovering drone's safety buffer may touch
    the other's hover wind buffer: wind radius + safety radius, wind depth + half the safety height
    (a conservative cylinder around the profile's hover wind shape)."""
    from windres.profiles import load_profile

    prof = load_profile(profile)
    wind = prof.hover_wind_shape
    return (wind.max_radius + prof.safety_radius, max(-wind.z_min, wind.z_max) + prof.safety_height / 2)


def wind_clear_formation(
    n: int, rng: np.random.Generator, low, high, min_gap: float, clearance, max_tries: int = 200000
) -> np.ndarray:
    """Like formations.random_formation, and no hovering drone inside another's hover wind buffer
    (no pose within the horizontal clearance of another and within the vertical one)."""
    low = np.asarray(low, float)
    high = np.asarray(high, float)
    r_h, r_v = clearance
    pts = np.empty((0, 3))
    tries = 0
    while len(pts) < n:
        tries += 1
        if tries > max_tries:
            raise ValueError(
                f"could not place {n} drones {min_gap} m apart and out of each other's wind in the box {low} - {high}"
            )
        p = low + rng.random(3) * (high - low)
        d = pts - p
        dh = np.hypot(d[:, 0], d[:, 1])
        if np.any(np.linalg.norm(d, axis=1) < min_gap) or np.any((dh < r_h) & (np.abs(d[:, 2]) < r_v)):
            continue
        pts = np.vstack([pts, p])
    return pts


def make_scenario(experiment: int, n: int, trial: int, seed: int = 0, poses: str = "spaced") -> Scenario:
    """Random start and goal formations in the experiment's room, drone i to goal row i.
    poses='spaced': poses >= min_gap apart (formations.random_formation); 'clear': also no hovering
    drone inside another's hover wind buffer (so that full compatibility is not ruled out at the
    start or the goal, where drones hover at once)."""
    from windres.formations import random_formation

    if poses not in POSES:
        raise InputError(f"poses must be one of {', '.join(POSES)}, got {poses!r}")
    exp = setup(experiment)
    capacity = capacity_of(exp)
    if n > capacity:
        raise InputError(
            f"experiment {experiment}: the room cannot hold {n} drones {exp.min_gap} m apart (at most about {capacity})"
        )
    s = scenario_seed(seed, experiment, n, trial)
    rng = np.random.default_rng(s)
    try:
        if poses == "spaced":
            starts = random_formation(n, rng, exp.low, exp.high, min_gap=exp.min_gap)
            goals = random_formation(n, rng, exp.low, exp.high, min_gap=exp.min_gap)
        else:
            clearance = hover_clearance()
            starts = wind_clear_formation(n, rng, exp.low, exp.high, exp.min_gap, clearance)
            goals = wind_clear_formation(n, rng, exp.low, exp.high, exp.min_gap, clearance)
    except ValueError as exc:
        raise InputError(f"experiment {experiment}: {exc}") from None
    return Scenario(experiment, int(n), int(trial), s, starts, goals, exp.arena, poses)
