"""The deviation dataset: one file format (npz) for simulated and real flights (docs/predictor.md).

A dataset holds S sequences of up to N drones sampled every `dt` seconds for T samples:

- ``positions``  float32 (S, T, N, 3): flown positions (m, world frame, z up)
- ``references`` float32 (S, T, N, 3): intended positions (the reference each drone tracks)
- ``valid``      bool (S, N): which drone slots hold a drone (real flights have 2 or 3 of N)
- ``in_wind``    bool (S, N): the drone's centre lies inside another drone's wind shape
  (profile.wind_shape(speed of the other drone)) at some sample of the sequence
- ``dt`` float, ``format`` = "windres.deviation-dataset", ``version`` = 1, ``source`` ("sim" or
  "neural-swarm"), ``config`` (JSON text: the generation or loading configuration)

`DeviationDataset.hash` is the SHA-256 of positions, references and valid (training metadata
records it).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from windres.errors import InputError

FORMAT = "windres.deviation-dataset"
VERSION = 1


@dataclass
class DeviationDataset:
    positions: np.ndarray
    references: np.ndarray
    valid: np.ndarray
    dt: float
    in_wind: np.ndarray | None = None
    source: str = "sim"
    config: dict = field(default_factory=dict)

    def __post_init__(self):
        self.positions = np.asarray(self.positions, dtype=np.float32)
        self.references = np.asarray(self.references, dtype=np.float32)
        self.valid = np.asarray(self.valid, dtype=bool)
        if self.positions.ndim != 4 or self.positions.shape[-1] != 3:
            raise InputError(f"positions must have shape (S, T, N, 3), got {self.positions.shape}")
        if self.references.shape != self.positions.shape:
            raise InputError(f"references {self.references.shape} and positions {self.positions.shape} differ")
        S, _, N, _ = self.positions.shape
        if self.valid.shape != (S, N):
            raise InputError(f"valid must have shape {(S, N)}, got {self.valid.shape}")
        if not (self.dt > 0):
            raise InputError(f"dt must be > 0, got {self.dt}")
        self.dt = float(self.dt)
        if self.in_wind is None:
            self.in_wind = np.zeros((S, N), dtype=bool)
        self.in_wind = np.asarray(self.in_wind, dtype=bool)

    @property
    def num_sequences(self) -> int:
        return self.positions.shape[0]

    @property
    def num_samples(self) -> int:
        return self.positions.shape[1]

    @property
    def max_drones(self) -> int:
        return self.positions.shape[2]

    @property
    def hash(self) -> str:
        h = hashlib.sha256()
        for a in (self.positions, self.references, self.valid):
            h.update(np.ascontiguousarray(a).tobytes())
        h.update(repr(self.dt).encode())
        return h.hexdigest()

    def subset(self, index) -> DeviationDataset:
        idx = np.asarray(index)
        return DeviationDataset(
            self.positions[idx],
            self.references[idx],
            self.valid[idx],
            self.dt,
            self.in_wind[idx],
            self.source,
            dict(self.config),
        )

    def deviation_stats(self) -> dict:
        """Counts of drones in wind and their deviation from the intended path (metres)."""
        dev = np.linalg.norm(self.positions - self.references, axis=-1)  # (S, T, N)
        valid = self.valid
        mx = dev.max(axis=1)
        mean_dev = dev.mean(axis=1)
        w = self.in_wind & valid
        o = ~self.in_wind & valid
        return {
            "sequences": int(self.num_sequences),
            "drones": int(valid.sum()),
            "drones_in_wind": int(w.sum()),
            "mean_deviation_in_wind": float(mean_dev[w].mean()) if w.any() else 0.0,
            "max_deviation_in_wind_mean": float(mx[w].mean()) if w.any() else 0.0,
            "mean_deviation_others": float(mean_dev[o].mean()) if o.any() else 0.0,
        }

    def save(self, path) -> Path:
        path = Path(path)
        np.savez_compressed(
            path,
            format=np.array(FORMAT),
            version=np.array(VERSION),
            positions=self.positions,
            references=self.references,
            valid=self.valid,
            in_wind=self.in_wind,
            dt=np.array(self.dt),
            source=np.array(self.source),
            config=np.array(json.dumps(self.config, sort_keys=True)),
        )
        return path

    @classmethod
    def load(cls, path) -> DeviationDataset:
        path = Path(path)
        if not path.exists():
            raise InputError(f"dataset file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as z:
                if "format" not in z.files or str(z["format"]) != FORMAT:
                    raise InputError(f"{path}: not a {FORMAT} file (docs/predictor.md)")
                if int(z["version"]) != VERSION:
                    raise InputError(
                        f"{path}: dataset version {int(z['version'])} is not supported (expected {VERSION})"
                    )
                return cls(
                    z["positions"],
                    z["references"],
                    z["valid"],
                    float(z["dt"]),
                    z["in_wind"],
                    str(z["source"]),
                    json.loads(str(z["config"])),
                )
        except (OSError, ValueError, KeyError) as exc:
            if isinstance(exc, InputError):
                raise
            raise InputError(f"{path}: cannot read the dataset ({exc})") from None

    @classmethod
    def concatenate(cls, parts: list[DeviationDataset]) -> DeviationDataset:
        if not parts:
            raise InputError("no datasets to concatenate")
        N = max(p.max_drones for p in parts)
        T = parts[0].num_samples
        out_p, out_r, out_v, out_w = [], [], [], []
        for p in parts:
            if p.num_samples != T or abs(p.dt - parts[0].dt) > 1e-12:
                raise InputError("datasets to concatenate need the same number of samples and dt")
            pad = N - p.max_drones
            out_p.append(np.pad(p.positions, ((0, 0), (0, 0), (0, pad), (0, 0))))
            out_r.append(np.pad(p.references, ((0, 0), (0, 0), (0, pad), (0, 0))))
            out_v.append(np.pad(p.valid, ((0, 0), (0, pad))))
            out_w.append(np.pad(p.in_wind, ((0, 0), (0, pad))))
        return cls(
            np.concatenate(out_p),
            np.concatenate(out_r),
            np.concatenate(out_v),
            parts[0].dt,
            np.concatenate(out_w),
            parts[0].source,
            dict(parts[0].config),
        )


# ---------------------------------------------------------------- wind-field membership


class WindShapeTable:
    """The profile's wind shapes (VerticalSolid: frustums about the drone centre, z up) tabulated
    on a speed grid, for a vectorised `contains` over many relative points at once."""

    def __init__(self, profile="crazyflie21", max_speed: float = 3.0, step: float = 0.05):
        from windres.profiles import load_profile

        prof = load_profile(profile) if not hasattr(profile, "wind_shape") else profile
        self.step = float(step)
        self.speeds = np.arange(0.0, max_speed + 1e-9, step)
        parts = [prof.wind_shape(float(s)).parts for s in self.speeds]
        P = max(len(p) for p in parts)
        # (K, P, 4): z_bottom, z_top, r_bottom, r_top; padding parts are empty (z_bottom > z_top)
        tab = np.zeros((len(self.speeds), P, 4))
        tab[:, :, 0], tab[:, :, 1] = 1.0, -1.0
        for k, ps in enumerate(parts):
            for q, f in enumerate(ps):
                tab[k, q] = (f.z_bottom, f.z_top, f.r_bottom, f.r_top)
        self.table = tab

    def contains(self, rel: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """rel (..., 3) points relative to the wind source's centre; speed (...) of the source
        (rounded up to the table grid, so the shape is never smaller). Returns bool (...)."""
        rel = np.asarray(rel, dtype=float)
        k = np.clip(np.ceil(np.asarray(speed, dtype=float) / self.step - 1e-9).astype(int), 0, len(self.speeds) - 1)
        tab = self.table[k]  # (..., P, 4)
        r = np.hypot(rel[..., 0], rel[..., 1])[..., None]
        z = rel[..., 2][..., None]
        zb, zt, rb, rt = tab[..., 0], tab[..., 1], tab[..., 2], tab[..., 3]
        height = np.where(zt > zb, zt - zb, 1.0)
        frac = np.clip((z - zb) / height, 0.0, 1.0)
        radius = rb + (rt - rb) * frac
        inside = (z >= zb) & (z <= zt) & (r <= radius)
        return inside.any(axis=-1)


def wind_entries(
    positions: np.ndarray, valid: np.ndarray, dt: float, profile="crazyflie21", table: WindShapeTable | None = None
) -> np.ndarray:
    """bool (S, N): drone i's centre lies inside the wind shape of another valid drone j (at j's
    speed) at some sample. positions (S, T, N, 3)."""
    positions = np.asarray(positions, dtype=float)
    valid = np.asarray(valid, dtype=bool)
    table = table or WindShapeTable(profile)
    S, T, N, _ = positions.shape
    out = np.zeros((S, N), dtype=bool)
    vel = np.gradient(positions, dt, axis=1) if T > 1 else np.zeros_like(positions)
    speed = np.linalg.norm(vel, axis=-1)  # (S, T, N)
    for s in range(S):
        p = positions[s]
        rel = p[:, :, None, :] - p[:, None, :, :]  # (T, i, j, 3): i relative to j
        # cheap prefilter: only pairs ever within the widest shape's reach
        near = (
            (np.hypot(rel[..., 0], rel[..., 1]) <= table.table[..., 3].max() + 1e-9)
            & (rel[..., 2] <= 0.5)
            & (rel[..., 2] >= table.table[..., 0].min() - 1e-9)
        )
        pair_ok = valid[s][:, None] & valid[s][None, :] & ~np.eye(N, dtype=bool)
        near &= pair_ok[None]
        if not near.any():
            continue
        t_idx, i_idx, j_idx = np.nonzero(near)
        inside = table.contains(rel[t_idx, i_idx, j_idx], speed[s, t_idx, j_idx])
        out[s, np.unique(i_idx[inside])] = True
    return out
