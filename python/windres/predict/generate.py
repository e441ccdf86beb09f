"""Simulated training data (paper Sec. VIII): sequences of drones in constant-velocity straight
flights on random paths that cross and pass over each other, flown by the simulator
(windres.sim.fly_references) with the downwash of all others acting.

Paths are drawn so that encounters happen: most drones are placed in groups of 2 or 3 that pass
the same horizontal point at about the same time at different heights (the lower ones fly through
the upper ones' downwash), with a random horizontal miss distance so that some just miss it; the
rest fly alone. Each reference starts with a smooth velocity ramp from rest (the warm-up, cut off)
so that every drone is in constant-velocity motion during the recorded window.

Sequence k depends only on (seed, k): the result is the same for any number of workers.
Run it as ``python -m windres.predict.generate -o data.npz [--sequences 500] [--workers 2] [--ray]``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from dataclasses import asdict, dataclass

import numpy as np

from windres.errors import InputError
from windres.predict.dataset import DeviationDataset, WindShapeTable, wind_entries


@dataclass
class GeneratorConfig:
    sequences: int = 500
    drones: int = 10
    duration: float = 5.0  # recorded seconds per sequence
    dt: float = 0.01  # sample period (s)
    arena_min: tuple = (0.0, 0.0, 0.0)
    arena_max: tuple = (5.0, 5.0, 3.0)
    margin: float = 0.25  # keep references this far inside the arena
    z_min: float = 0.4  # lowest reference height above the arena floor
    speed_range: tuple = (0.2, 0.8)  # horizontal speed (m/s), within the profile's 1.0 m/s
    vz_max: float = 0.15  # |vertical speed| (m/s), within the profile's 0.5 m/s
    group_fraction: float = 0.8  # share of drones placed in encounter groups
    group_sizes: tuple = (2, 2, 3)  # drawn uniformly from this list
    dz_range: tuple = (0.15, 0.6)  # vertical gap between consecutive group members (m)
    miss_max: float = 0.15  # horizontal miss distance at the encounter (m), uniform
    encounter_time: tuple = (0.8, 4.2)  # when the group meets, in the recorded window (s)
    warmup: float = 2.0  # velocity ramp from rest before the window (s), cut off
    min_separation: float = 0.2  # no two references closer than this horizontally unless
    min_vertical_gap: float = 0.14  # ... they are this far apart vertically
    aligned_fraction: float = 0.3  # groups whose members fly about the same way (overtaking)
    motion: str = "constant"  # "constant", "rest-to-rest" (goTo-like 7th-order
    #                                  polynomial, peak speed drawn as above, 2.5-4 s long) or "mixed"
    wind: bool = True
    noise_std: float = 0.02  # simulator acceleration noise (m/s^2)
    profile: str = "crazyflie21"
    seed: int = 0

    def validate(self) -> GeneratorConfig:
        if self.sequences < 1 or self.drones < 1:
            raise InputError(f"need at least one sequence and one drone, got {self.sequences} and {self.drones}")
        if not (self.duration > 0 and self.dt > 0 and self.duration >= 2 * self.dt):
            raise InputError(f"duration ({self.duration}) and dt ({self.dt}) must be positive, duration >= 2 dt")
        lo, hi = np.asarray(self.arena_min, float), np.asarray(self.arena_max, float)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(hi - lo <= 2 * self.margin):
            raise InputError(f"arena {tuple(lo)}..{tuple(hi)} is too small for margin {self.margin}")
        if self.motion not in ("constant", "rest-to-rest", "mixed"):
            raise InputError(f"motion must be constant, rest-to-rest or mixed, got {self.motion!r}")
        if not (0 < self.speed_range[0] <= self.speed_range[1]):
            raise InputError(f"speed_range must be 0 < lo <= hi, got {self.speed_range}")
        return self

    def to_dict(self) -> dict:
        d = asdict(self)
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in d.items()}

    @classmethod
    def from_dict(cls, d: dict) -> GeneratorConfig:
        known = {k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items() if k in cls.__dataclass_fields__}
        return cls(**known)


def _ramp_offset(u: np.ndarray) -> np.ndarray:
    """Integral of the velocity ramp r(u) = u - sin(2 pi u) / (2 pi) (zero acceleration at both
    ends), from 0 to u; equals 1/2 at u = 1."""
    return u * u / 2 + (np.cos(2 * np.pi * u) - 1) / (4 * np.pi**2)


def _reference(
    anchor: np.ndarray, vel: np.ndarray, t_anchor: float, cfg: GeneratorConfig, times: np.ndarray
) -> np.ndarray:
    """Reference positions (len(times), 3): constant velocity through `anchor` at `t_anchor`
    for t >= 0, preceded by the ramp from rest over [-warmup, 0]."""
    p0 = anchor - vel * t_anchor
    out = p0[None] + vel[None] * times[:, None]
    W = cfg.warmup
    if W > 0:
        m = times < 0
        u = (times[m] + W) / W
        out[m] = p0[None] - vel[None] * (W / 2) + vel[None] * (W * _ramp_offset(u))[:, None]
    return out


PEAK = 35.0 / 16.0  # peak of s'(u) for s(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7


def _rest_to_rest(
    anchor: np.ndarray, vel: np.ndarray, t_anchor: float, duration: float, times: np.ndarray
) -> np.ndarray:
    """A goTo-like flight: at rest, then the 7th-order rest-to-rest polynomial through `anchor`
    at its midpoint `t_anchor` with peak velocity `vel`, then at rest."""
    u = np.clip((times - (t_anchor - duration / 2)) / duration, 0.0, 1.0)
    s = u**4 * (35 - 84 * u + 70 * u**2 - 20 * u**3)
    return anchor[None] + (vel * duration / PEAK)[None] * (s - 0.5)[:, None]


def _inside(path: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    return bool(np.all(path >= lo) and np.all(path <= hi))


def _compatible(path: np.ndarray, others: list[np.ndarray], cfg: GeneratorConfig) -> bool:
    for q in others:
        d = path - q
        close = (np.hypot(d[:, 0], d[:, 1]) < cfg.min_separation) & (np.abs(d[:, 2]) < cfg.min_vertical_gap)
        if close.any():
            return False
    return True


def sample_references(rng: np.random.Generator, cfg: GeneratorConfig) -> np.ndarray:
    """Reference positions (T_warm + T, n, 3) at times -warmup .. duration (step dt)."""
    n = cfg.drones
    n_warm = int(round(cfg.warmup / cfg.dt))
    T = int(round(cfg.duration / cfg.dt)) + 1
    times = (np.arange(n_warm + T) - n_warm) * cfg.dt
    lo = np.asarray(cfg.arena_min, float) + cfg.margin
    hi = np.asarray(cfg.arena_max, float) - cfg.margin
    lo[2] = max(lo[2], np.asarray(cfg.arena_min, float)[2] + cfg.z_min)
    paths: list[np.ndarray] = []

    def make_path(anchor, vel, t_anchor):
        rest = cfg.motion == "rest-to-rest" or (cfg.motion == "mixed" and rng.uniform() < 0.5)
        if rest:
            return _rest_to_rest(anchor, vel, t_anchor, rng.uniform(2.5, 4.0), times)
        return _reference(anchor, vel, t_anchor, cfg, times)

    def draw_velocity():
        speed = rng.uniform(*cfg.speed_range)
        heading = rng.uniform(0, 2 * np.pi)
        return np.array([speed * math.cos(heading), speed * math.sin(heading), rng.uniform(-cfg.vz_max, cfg.vz_max)])

    n_group = int(round(cfg.group_fraction * n))
    placed = 0
    attempts = 0
    while placed < n_group and attempts < 200:
        attempts += 1
        size = int(rng.choice(cfg.group_sizes))
        size = min(size, n_group - placed)
        if size < 2:
            break
        centre = rng.uniform(lo, hi)
        t_meet = rng.uniform(*cfg.encounter_time)
        gaps = rng.uniform(*cfg.dz_range, size=size - 1)
        z0 = rng.uniform(lo[2], max(lo[2], hi[2] - gaps.sum()))
        levels = z0 + np.concatenate([[0.0], np.cumsum(gaps)])
        group = []
        aligned = rng.uniform() < cfg.aligned_fraction
        heading0 = rng.uniform(0, 2 * np.pi)
        for k in range(size):
            ok = False
            for _ in range(60):
                miss_dir = rng.uniform(0, 2 * np.pi)
                miss = rng.uniform(0, cfg.miss_max) if k > 0 else 0.0
                anchor = np.array(
                    [centre[0] + miss * math.cos(miss_dir), centre[1] + miss * math.sin(miss_dir), levels[k]]
                )
                vel = draw_velocity()
                if aligned:
                    h = heading0 + rng.uniform(-0.35, 0.35)
                    sp = np.hypot(vel[0], vel[1])
                    vel[:2] = sp * np.cos(h), sp * np.sin(h)
                path = make_path(anchor, vel, t_meet + rng.uniform(-0.1, 0.1))
                if _inside(path, lo, hi) and _compatible(path, paths + group, cfg):
                    group.append(path)
                    ok = True
                    break
            if not ok:
                break
        if len(group) == size:
            paths.extend(group)
            placed += size
    while len(paths) < n:
        for _ in range(2000):
            anchor = rng.uniform(lo, hi)
            path = make_path(anchor, draw_velocity(), rng.uniform(0, cfg.duration))
            if _inside(path, lo, hi) and _compatible(path, paths, cfg):
                break
        else:
            raise InputError(
                f"cannot place {n} drones in the arena without conflicts; use fewer drones or a larger arena"
            )
        paths.append(path)
    order = rng.permutation(n)
    return np.stack([paths[k] for k in order], axis=1)


def generate_sequence(cfg: GeneratorConfig, index: int) -> tuple[np.ndarray, np.ndarray]:
    """(flown, reference), each (T, n, 3), of sequence `index`; depends only on (cfg, index)."""
    from windres.sim import fly_references

    ss = np.random.SeedSequence([int(cfg.seed), int(index)])
    rng = np.random.default_rng(ss)
    refs = sample_references(rng, cfg)
    sim_seed = int(ss.generate_state(1)[0])
    flown = fly_references(refs, cfg.dt, profile=cfg.profile, wind=cfg.wind, noise_std=cfg.noise_std, seed=sim_seed)
    n_warm = int(round(cfg.warmup / cfg.dt))
    return flown[n_warm:].astype(np.float32), refs[n_warm:].astype(np.float32)


def _chunk(args):
    cfg_dict, indices, side_by_side = args
    if side_by_side:  # a Ray task holds one CPU: one thread per simulation
        from windres.sim import set_default_threads

        set_default_threads(1)
    cfg = GeneratorConfig.from_dict(cfg_dict)
    out = [generate_sequence(cfg, i) for i in indices]
    return indices[0], np.stack([o[0] for o in out]), np.stack([o[1] for o in out])


def _chunks(cfg: GeneratorConfig, size: int):
    idx = list(range(cfg.sequences))
    return [idx[k : k + size] for k in range(0, len(idx), size)]


def generate_dataset(
    cfg: GeneratorConfig | None = None,
    workers: int | None = None,
    use_ray: bool = False,
    progress: bool = True,
    chunk_size: int = 10,
) -> DeviationDataset:
    """Generate the dataset in parallel worker processes (or on a Ray cluster with use_ray)."""
    cfg = (cfg or GeneratorConfig()).validate()
    if use_ray:
        try:
            import ray
        except ImportError:
            raise InputError("--ray needs Ray, which is not installed: pip install ray") from None
    chunks = _chunks(cfg, max(1, int(chunk_size)))
    T = int(round(cfg.duration / cfg.dt)) + 1
    flown = np.zeros((cfg.sequences, T, cfg.drones, 3), np.float32)
    refs = np.zeros_like(flown)
    from tqdm import tqdm

    bar = tqdm(total=cfg.sequences, desc="simulating", unit="seq", disable=not progress, file=sys.stderr)

    def store(first, f, r):
        flown[first : first + len(f)] = f
        refs[first : first + len(r)] = r
        bar.update(len(f))

    cfg_dict = cfg.to_dict()
    if use_ray:
        if not ray.is_initialized():
            ray.init(address=os.environ.get("RAY_ADDRESS") or None, ignore_reinit_error=True, log_to_driver=False)
        remote = ray.remote(_chunk)
        pending = [remote.remote((cfg_dict, c, True)) for c in chunks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            store(*ray.get(done[0]))
    else:
        workers = int(workers if workers is not None else min(2, os.cpu_count() or 1))
        if workers <= 1:
            for c in chunks:
                store(*_chunk((cfg_dict, c, False)))
        else:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor, as_completed

            from windres.sim import set_default_threads

            # The workers run side by side: one thread per simulation.
            with ProcessPoolExecutor(
                max_workers=workers, mp_context=mp.get_context("spawn"), initializer=set_default_threads, initargs=(1,)
            ) as ex:
                futures = [ex.submit(_chunk, (cfg_dict, c, False)) for c in chunks]
                for fut in as_completed(futures):
                    store(*fut.result())
    bar.close()
    valid = np.ones((cfg.sequences, cfg.drones), bool)
    in_wind = wind_entries(flown, valid, cfg.dt, table=WindShapeTable(cfg.profile))
    return DeviationDataset(flown, refs, valid, cfg.dt, in_wind, "sim", {"generator": cfg_dict})


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m windres.predict.generate",
        description="Generate the simulated deviation dataset (docs/predictor.md).",
    )
    p.add_argument("-o", "--output", required=True, help="output .npz file")
    p.add_argument("--sequences", type=int, default=500)
    p.add_argument("--drones", type=int, default=10)
    p.add_argument("--duration", type=float, default=5.0)
    p.add_argument("--dt", type=float, default=0.01)
    p.add_argument("--arena", default="0,0,0,5,5,3", help="xmin,ymin,zmin,xmax,ymax,zmax (m)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-wind", action="store_true")
    p.add_argument(
        "--motion",
        choices=("constant", "rest-to-rest", "mixed"),
        default="constant",
        help="constant-velocity flights (default, the paper's), goTo-like rest-to-rest ones, or both",
    )
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: min(2, CPUs))")
    p.add_argument("--ray", action="store_true", help="run on Ray (ray.init(); RAY_ADDRESS selects a cluster)")
    p.add_argument("--force", action="store_true", help="overwrite the output file")
    args = p.parse_args(argv)
    from pathlib import Path

    try:
        out = Path(args.output)
        if out.exists() and not args.force:
            raise InputError(f"{out} already exists; pass --force to overwrite it")
        arena = [float(v) for v in args.arena.split(",")]
        if len(arena) != 6:
            raise InputError(f"--arena needs 6 numbers, got {args.arena!r}")
        cfg = GeneratorConfig(
            sequences=args.sequences,
            drones=args.drones,
            duration=args.duration,
            dt=args.dt,
            arena_min=tuple(arena[:3]),
            arena_max=tuple(arena[3:]),
            seed=args.seed,
            wind=not args.no_wind,
            motion=args.motion,
        )
        ds = generate_dataset(cfg, workers=args.workers, use_ray=args.ray)
        ds.save(out)
    except InputError as exc:
        print(f"generate: error: {exc}", file=sys.stderr)
        return 2
    st = ds.deviation_stats()
    print(
        f"wrote {out}: {st['sequences']} sequences, {st['drones']} drones, {st['drones_in_wind']} enter a wind field, "
        f"mean deviation in wind {st['mean_deviation_in_wind']:.3f} m"
    )
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
