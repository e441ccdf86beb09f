"""The real Crazyflie 2.1 swap flights of Neural-Swarm (Shi et al. 2020; shipped trimmed in
windres/data/neural-swarm, see the README there) as a deviation dataset.

Each flight's drones are interpolated onto a common 0.01 s grid. The intended path is not logged,
so it is reconstructed: every swap (a horizontal move between hovers on opposite sides of the
circle) is a Crazyflie `goTo`, whose planner flies the 7th-order rest-to-rest polynomial
s(u) = 35u^4 - 84u^5 + 70u^6 - 20u^7 from the hover position before to the hover position after;
its start time and duration are fitted to the horizontal progress (downwash pushes mostly
vertically), and the drone hovers in between. One window of `duration` seconds starts at each
swap (the earliest drone's start), when it fits inside the flight.
"""

from __future__ import annotations

import os
import re
from collections import defaultdict
from pathlib import Path

import numpy as np

from windres.data import neural_swarm_dir
from windres.errors import InputError
from windres.predict.dataset import DeviationDataset, WindShapeTable, wind_entries

LOG_NAME = re.compile(r"(cf\d+)_(\d+)\.csv(\.gz)?$")  # cf50_03.csv, or trimmed: cf50_03.csv.gz


def default_root() -> Path:
    """$WINDRES_REAL_FLIGHTS (a folder of Neural-Swarm logs, e.g. a full copy of the data set), else
    the trimmed flights shipped with the package."""
    env = os.environ.get("WINDRES_REAL_FLIGHTS")
    return Path(env) if env else neural_swarm_dir()


def _smooth_step(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    u2 = u * u
    return u2 * u2 * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u)))


def read_log(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(times in s, positions (T, 3)) of one Neural-Swarm CSV log (time column in microseconds)."""
    try:
        d = np.loadtxt(path, delimiter=",", comments="#", usecols=(0, 1, 2, 3))
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: cannot read the flight log ({exc})") from None
    if d.ndim != 2 or len(d) < 10:
        raise InputError(f"{path}: too few rows")
    t = d[:, 0] * 1e-6
    order = np.argsort(t, kind="stable")
    t, p = t[order], d[order, 1:4]
    keep = np.concatenate([[True], np.diff(t) > 0])
    return t[keep], p[keep]


def find_flights(root: Path) -> dict[str, list[Path]]:
    """{flight name: [drone log files]}: every cfXX_NN.csv (or .csv.gz) under root, at any depth,
    grouped by folder and the `_NN` suffix; a flight is named "<folder>/<NN>"."""
    root = Path(root)
    if not root.is_dir():
        raise InputError(f"real-flight folder not found: {root}")
    logs: dict[tuple[str, str, str], Path] = {}
    for f in sorted(root.rglob("cf*_*.csv*")):
        m = LOG_NAME.match(f.name)
        if not m or not f.is_file():
            continue
        folder = f.parent.relative_to(root).as_posix()
        key = (root.name if folder == "." else folder, m.group(2), m.group(1))
        if key not in logs or not m.group(3):  # a plain .csv wins over its .gz twin
            logs[key] = f
    if not logs:
        raise InputError(f"no cfXX_NN.csv flight logs under {root}")
    flights: dict[str, list[Path]] = defaultdict(list)
    for (folder, number, _drone), f in sorted(logs.items()):
        flights[f"{folder}/{number}"].append(f)
    return dict(flights)


def _moves(t: np.ndarray, p: np.ndarray, speed_min: float = 0.05, min_len: float = 0.5) -> list[tuple[int, int]]:
    sp = np.hypot(np.gradient(p[:, 0], t), np.gradient(p[:, 1], t))
    moving = sp > speed_min
    segs, start = [], None
    for k, m in enumerate(moving):
        if m and start is None:
            start = k
        elif not m and start is not None:
            if t[k] - t[start] >= min_len:
                segs.append((start, k))
            start = None
    return segs


def _fit_goto(t, p, a, b, prev_end, next_start):
    """Fit (t0, D, start, goal) of one goTo around the moving samples a..b."""
    dtm = np.median(np.diff(t))
    pre = slice(max(prev_end, a - int(0.3 / dtm)), a + 1)
    post = slice(b, min(next_start, b + int(0.3 / dtm)) + 1)
    s0 = np.median(p[pre], axis=0)
    g0 = np.median(p[post], axis=0)
    d = g0[:2] - s0[:2]
    L2 = float(d @ d)
    if L2 < 1e-4:
        return None
    lo = max(prev_end, a - int(1.0 / dtm))
    hi = min(next_start, b + int(1.0 / dtm)) if next_start > b else b
    tt = t[lo : hi + 1 : 4]
    lam = (p[lo : hi + 1 : 4, :2] - s0[:2]) @ d / L2
    Ds = np.arange(1.5, 4.51, 0.05)
    t0s = np.arange(t[a] - 1.0, t[a] + 0.3, 0.02)
    u = (tt[None, None, :] - t0s[None, :, None]) / Ds[:, None, None]  # (D, t0, samples)
    err = np.square(_smooth_step(u) - lam[None, None, :]).sum(axis=2)
    i, j = np.unravel_index(int(np.argmin(err)), err.shape)
    # refine around the coarse optimum on all samples
    tt = t[lo : hi + 1]
    lam = (p[lo : hi + 1, :2] - s0[:2]) @ d / L2
    Ds = Ds[i] + np.arange(-0.05, 0.0501, 0.01)
    t0s = t0s[j] + np.arange(-0.03, 0.0301, 0.0025)
    u = (tt[None, None, :] - t0s[None, :, None]) / Ds[:, None, None]
    err = np.square(_smooth_step(u) - lam[None, None, :]).sum(axis=2)
    i, j = np.unravel_index(int(np.argmin(err)), err.shape)
    best = (float(err[i, j]), float(t0s[j]), float(Ds[i]))
    return best[1], best[2], s0, g0


def intended_path(t: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, list[float]]:
    """Reconstructed intended positions (T, 3) of one drone and the start times of its goTos."""
    segs = _moves(t, p)
    fits = []
    for k, (a, b) in enumerate(segs):
        prev_end = segs[k - 1][1] if k else 0
        next_start = segs[k + 1][0] if k + 1 < len(segs) else len(t) - 1
        f = _fit_goto(t, p, a, b, prev_end, next_start)
        if f is not None:
            fits.append(f)
    if not fits:
        return np.repeat(np.median(p, axis=0)[None], len(t), axis=0), []
    out = np.empty_like(p)
    out[:] = fits[0][2]
    for t0, D, s0, g0 in fits:
        m = t >= t0
        out[m] = s0 + (g0 - s0) * _smooth_step((t[m] - t0) / D)[:, None]
    return out, [f[0] for f in fits]


def load_real_flights(
    root=None, duration: float = 5.0, dt: float = 0.01, profile: str = "crazyflie21"
) -> DeviationDataset:
    """All windows of all flights under root (default: default_root())."""
    root = Path(root) if root is not None else default_root()
    flights = find_flights(root)
    T = int(round(duration / dt)) + 1
    windows_p, windows_r, windows_v, names = [], [], [], []
    N = max(len(v) for v in flights.values())
    for name, files in flights.items():
        logs = [read_log(f) for f in files]
        t_lo = max(lg[0][0] for lg in logs)
        t_hi = min(lg[0][-1] for lg in logs)
        grid = np.arange(t_lo, t_hi + 1e-9, dt)
        pos, ref, starts = [], [], []
        for tl, pl in logs:
            pg = np.stack([np.interp(grid, tl, pl[:, c]) for c in range(3)], axis=1)
            rg, st = intended_path(grid, pg)
            pos.append(pg)
            ref.append(rg)
            starts.append(st)
        pos, ref = np.stack(pos, axis=1), np.stack(ref, axis=1)  # (T_f, n, 3)
        # one window per swap: the earliest start among the drones' goTos of that swap
        all_starts = sorted(s for st in starts for s in st)
        swaps = []
        for s in all_starts:
            if not swaps or s - swaps[-1] > 1.0:
                swaps.append(s)
        for s in swaps:
            k0 = int(np.floor((s - grid[0]) / dt + 1e-9))
            k0 = max(k0, 0)
            if k0 + T > len(grid):
                continue
            n = pos.shape[1]
            wp = np.zeros((T, N, 3), np.float32)
            wr = np.zeros((T, N, 3), np.float32)
            wp[:, :n], wr[:, :n] = pos[k0 : k0 + T], ref[k0 : k0 + T]
            v = np.zeros(N, bool)
            v[:n] = True
            windows_p.append(wp)
            windows_r.append(wr)
            windows_v.append(v)
            names.append(f"{name}@{grid[k0] - grid[0]:.2f}s")
    if not windows_p:
        raise InputError(f"no {duration} s swap windows found in the flights under {root}")
    P, R, V = np.stack(windows_p), np.stack(windows_r), np.stack(windows_v)
    W = wind_entries(P, V, dt, table=WindShapeTable(profile))
    cfg = {
        "loader": "neural-swarm",
        "root": str(root),
        "duration": duration,
        "dt": dt,
        "windows": names,
        "intended": "fitted 7th-order goTo polynomials between hovers",
    }
    return DeviationDataset(P, R, V, dt, W, "neural-swarm", cfg)
