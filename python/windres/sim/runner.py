"""Entry points of the simulator: simulate (plans and baselines), fly_references (predictor
training data), hover_wind_speeds (the calibrated model's anemometer grid)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from windres.errors import InputError
from windres.sim.result import SimResult

CONTROLLERS = ("plan", "im", "bvc", "apf")

# The calibrated constants (spreading rate, push coefficient, rejection time constant) are the
# C++ defaults of DownwashParams / SimConfig, fitted on the Neural-Swarm flights (windres/data) by
# scripts/calibrate_downwash.py (docs/simulator.md); tests/py/test_sim_calibration.py checks them.


def _core():
    from windres import _core

    return _core


def sim_drone(profile: Any = "crazyflie21"):
    """The simulator's drone parameters (windres._core.SimDrone) for a profile name/path/object.
    Built-in names are parsed once per process (fly_references is called in tight loops)."""
    core = _core()
    if isinstance(profile, core.SimDrone):
        return profile
    from windres.profiles import BUILT_IN, load_profile

    if isinstance(profile, str) and profile in BUILT_IN:
        if profile not in _BUILT_IN_DRONES:
            _BUILT_IN_DRONES[profile] = core.sim_drone_from_profile(load_profile(profile))
        return _BUILT_IN_DRONES[profile].copy()
    return core.sim_drone_from_profile(load_profile(profile))


_BUILT_IN_DRONES: dict = {}


_default_threads = 0


def set_default_threads(threads: int) -> None:
    """Threads each simulation of this process uses unless told otherwise (0: automatic, one per
    hardware thread from 200 drones on). Process pools that run simulations side by side set 1."""
    global _default_threads
    _default_threads = _threads(threads)


def _threads(value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise InputError(f"threads must be a whole number >= 0 (0: automatic), got {value!r}")
    return int(value)


def _skin(value) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float, np.integer, np.floating))
        or not (math.isfinite(value) and value >= 0)
    ):
        raise InputError(f"neighbor_skin must be a finite number of metres >= 0, got {value!r}")
    return float(value)


def default_config(dt: float = 0.01, wind: bool = True, noise_std: float = 0.0, seed: int = 0, **overrides):
    """A SimConfig with the calibrated downwash and controller parameters; keyword overrides set
    any SimConfig field (e.g. max_time=60, goal_tolerance=0.1, neighbors='all_pairs', threads=1,
    neighbor_skin=0.2). Results depend on neither the number of threads nor the skin."""
    core = _core()
    cfg = core.SimConfig()
    cfg.dt = float(dt)
    cfg.wind = bool(wind)
    cfg.noise_std = float(noise_std)
    cfg.seed = int(seed)
    cfg.threads = _default_threads
    for key, value in overrides.items():
        if key == "threads":
            value = _threads(value)
        if key == "neighbor_skin":
            value = _skin(value)
        if key == "neighbors" and isinstance(value, str):
            try:
                value = getattr(core.NeighborMode, value)
            except AttributeError:
                raise InputError(f"neighbors must be auto, grid or all_pairs, got {value!r}") from None
        if key in ("spreading_rate", "push_coefficient", "push_exponent", "cutoff_speed", "air_density"):
            d = cfg.downwash
            setattr(d, key, float(value))
            cfg.downwash = d
            continue
        if not hasattr(cfg, key):
            raise InputError(f"unknown simulation option '{key}'")
        setattr(cfg, key, value)
    return cfg


def hover_wind_speeds(profile: Any, heights, radii) -> np.ndarray:
    """Maximum air speed (m/s) of the calibrated downwash model around a hovering drone: array
    (len(heights), len(radii)); heights relative to the drone centre (negative below), radii from
    its vertical axis."""
    core = _core()
    drone = sim_drone(profile)
    cfg = default_config()
    model = core.DownwashModel(drone, cfg.downwash)
    h = np.asarray(heights, dtype=float).ravel()
    r = np.asarray(radii, dtype=float).ravel()
    return np.asarray(model.hover_speeds(h, r))


def fly_references(
    references: np.ndarray,
    dt: float,
    profile="crazyflie21",
    wind: bool = True,
    noise_std: float = 0.0,
    seed: int = 0,
) -> np.ndarray:
    """Fly every drone along its sampled reference positions (T, n, 3) spaced dt seconds (velocity
    and acceleration feed-forward by finite differences), with the downwash of all others acting,
    starting at the first sample at rest. Returns the flown positions (T, n, 3) at the sample
    times. noise_std: white acceleration noise (m/s^2 per axis), seeded."""
    core = _core()
    refs = np.ascontiguousarray(references, dtype=float)
    if refs.ndim != 3 or refs.shape[2] != 3:
        raise InputError(f"references must have shape (T, n, 3), got {refs.shape}")
    if not np.all(np.isfinite(refs)):
        raise InputError("references contain non-finite values")
    dt = float(dt)
    if not (dt > 0 and np.isfinite(dt)):
        raise InputError(f"dt must be > 0, got {dt}")
    T = refs.shape[0]
    if T == 1:
        return refs.copy()
    substeps = max(1, int(np.ceil(dt / 0.01 - 1e-9)))
    cfg = default_config(dt=dt / substeps, wind=wind, noise_std=noise_std, seed=seed)
    cfg.max_time = (T - 1) * dt
    cfg.stop_when_done = False
    cfg.record_interval = dt
    res = core.sim_run_references(sim_drone(profile), refs, dt, [], cfg)
    pos = np.asarray(res.positions)
    if pos.shape[0] != T:  # defensive: align on sample times
        times = np.asarray(res.times)
        idx = np.clip(np.searchsorted(times, np.arange(T) * dt - 1e-9), 0, len(times) - 1)
        pos = pos[idx]
    return pos


def _plan_inputs(plan):
    core = _core()
    trajs = []
    for i in range(plan.n):
        pieces = [(float(p.duration), np.asarray(p.coeffs, dtype=float)) for p in plan.pieces[i]]
        trajs.append(core.PolynomialTrajectory(pieces, np.asarray(plan.starts[i], dtype=float)))
    return trajs


def simulate(
    source=None,
    goals=None,
    *,
    controller: str = "plan",
    profile=None,
    wind: bool = True,
    dt: float = 0.01,
    max_time: float | None = None,
    noise_std: float = 0.0,
    seed: int = 0,
    options: dict | None = None,
    scripted: dict | None = None,
    scripted_dt: float = 0.01,
    **config,
) -> SimResult:
    """Simulate a formation transition and return a SimResult (numpy arrays + metrics).

    - controller="plan": `source` is a TimedPlan (or a plan JSON path); drones hover at their
      starts until their start times, track the polynomials, then hold their goals.
    - controller="im" | "bvc" | "apf": `source` are the starts (n, 3) (array or CSV path) and
      `goals` the goals; the reactive baseline flies them (options: controller parameters).
    - scripted: {drone index: positions (T, 3) sampled every scripted_dt from t = 0}: those drones
      replay the positions instead of being controlled (replays of real logs or of another
      planner's output); they blow wind on the others and count for collisions, not for makespan.
    Other keyword arguments set SimConfig fields (goal_tolerance, settle_time, neighbors, ...).
    """
    core = _core()
    if controller not in CONTROLLERS:
        raise InputError(f"unknown controller '{controller}' (expected one of {', '.join(CONTROLLERS)})")
    cfg = default_config(dt=dt, wind=wind, noise_std=noise_std, seed=seed, **config)
    script = _scripted(scripted, scripted_dt)
    if controller == "plan":
        from windres.timed_plan import TimedPlan

        plan = TimedPlan.load(source) if not isinstance(source, TimedPlan) else source
        if goals is not None:
            raise InputError("a plan carries its own goals; do not pass goals with controller='plan'")
        prof = profile if profile is not None else (plan.profile or "crazyflie21")
        drone = sim_drone(prof)
        cfg.max_time = float(max_time) if max_time is not None else plan.makespan + 30.0
        res = core.sim_run_plan(
            drone,
            np.asarray(plan.starts, float),
            np.asarray(plan.goals, float),
            [float(t) for t in plan.start_times],
            _plan_inputs(plan),
            cfg,
            script,
            float(scripted_dt),
        )
        return SimResult.from_core(res, goals=np.asarray(plan.goals, float), plan_makespan=plan.makespan)
    starts = _positions(source, "starts")
    goal_arr = _positions(goals, "goals")
    if starts.shape != goal_arr.shape:
        raise InputError(f"{len(starts)} starts but {len(goal_arr)} goals")
    drone = sim_drone(profile if profile is not None else "crazyflie21")
    if max_time is None:
        dist = np.linalg.norm(goal_arr - starts, axis=1).max(initial=0.0)
        max_time = 60.0 + 10.0 * dist / max(drone.limits.v_vertical, 1e-3)
    cfg.max_time = float(max_time)
    opts = {str(k): float(v) for k, v in (options or {}).items()}
    res = core.sim_run_reactive(drone, controller, starts, goal_arr, cfg, opts, script, float(scripted_dt))
    return SimResult.from_core(res, goals=goal_arr)


def _scripted(scripted, dt) -> dict:
    if not scripted:
        return {}
    if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0):
        raise InputError(f"scripted_dt must be > 0, got {dt!r}")
    out = {}
    for key, value in dict(scripted).items():
        arr = np.ascontiguousarray(value, dtype=float)
        if arr.ndim != 2 or arr.shape[1] != 3 or len(arr) == 0 or not np.all(np.isfinite(arr)):
            raise InputError(f"scripted drone {key}: positions must be a finite (T, 3) array")
        out[int(key)] = arr
    return out


def simulate_references(
    references: np.ndarray,
    dt: float,
    *,
    scripted=None,
    profile="crazyflie21",
    wind: bool = True,
    noise_std: float = 0.0,
    seed: int = 0,
    **config,
) -> SimResult:
    """Like fly_references, but returns the full SimResult (metrics included); drones whose index
    is in `scripted` (an iterable of indices) replay their reference exactly instead of tracking it."""
    core = _core()
    refs = np.ascontiguousarray(references, dtype=float)
    if refs.ndim != 3 or refs.shape[2] != 3 or len(refs) == 0:
        raise InputError(f"references must have shape (T, n, 3), got {refs.shape}")
    cfg = default_config(dt=min(0.01, float(dt)), wind=wind, noise_std=noise_std, seed=seed, **config)
    cfg.max_time = max((len(refs) - 1) * float(dt), cfg.dt)
    cfg.stop_when_done = False
    mask = [0] * refs.shape[1]
    for i in scripted or ():
        if not 0 <= int(i) < refs.shape[1]:
            raise InputError(f"scripted drone {i} does not exist ({refs.shape[1]} drones)")
        mask[int(i)] = 1
    res = core.sim_run_references(sim_drone(profile), refs, float(dt), mask, cfg)
    return SimResult.from_core(res, goals=refs[-1])


def _positions(spec, what: str) -> np.ndarray:
    if spec is None:
        raise InputError(f"{what} are required for a reactive controller")
    if isinstance(spec, (str, bytes)) or hasattr(spec, "__fspath__"):
        from windres.problem import read_positions_csv

        return read_positions_csv(spec)
    arr = np.asarray(spec, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"{what} must have shape (n, 3), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{what} contain non-finite values")
    return np.ascontiguousarray(arr)
