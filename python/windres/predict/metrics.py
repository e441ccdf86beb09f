"""ADE / FDE (metres) and the two baselines computed the same way: the nominal line (the intended
path, no deviation) and constant-velocity extrapolation (Schöller et al. 2020)."""

from __future__ import annotations

import numpy as np


def displacement_errors(pred: np.ndarray, truth: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per drone ADE and FDE: pred, truth (S, H, N, 3), mask (S, N) -> two arrays over the masked
    drones (average Euclidean error over the horizon; error at its last sample)."""
    err = np.linalg.norm(np.asarray(pred, float) - np.asarray(truth, float), axis=-1)  # (S, H, N)
    ade = err.mean(axis=1)
    fde = err[:, -1]
    m = np.asarray(mask, bool)
    return ade[m], fde[m]


def constant_velocity_np(observed: np.ndarray, horizon: int, dt: float, window: int = 1) -> np.ndarray:
    """observed (S, To, N, 3) -> (S, horizon, N, 3): the velocity of the last `window` intervals,
    extrapolated from the last observed position (same as windres.predict.model.constant_velocity)."""
    obs = np.asarray(observed, float)
    To = obs.shape[1]
    w = min(window, To - 1)
    last = obs[:, -1]
    vel = (last - obs[:, -1 - w]) / (w * dt) if w >= 1 else np.zeros_like(last)
    lead_times = np.arange(1, horizon + 1) * dt  # s
    return last[:, None] + lead_times[None, :, None, None] * vel[:, None]


def summarize(pred: np.ndarray, truth: np.ndarray, mask: np.ndarray) -> dict:
    ade, fde = displacement_errors(pred, truth, mask)
    return {
        "ade": float(ade.mean()) if ade.size else float("nan"),
        "fde": float(fde.mean()) if fde.size else float("nan"),
        "drones": int(ade.size),
    }


def evaluate_methods(predictions: dict[str, np.ndarray], windows) -> dict:
    """{method: {"all": {...}, "in_wind": {...}}} for predictions (S, H, N, 3) on Windows, next to
    the nominal-line and constant-velocity baselines."""
    preds = {
        "nominal line": windows.intended,
        "constant velocity": constant_velocity_np(windows.observed, windows.future.shape[1], windows.dt),
    }
    preds.update(predictions)
    mask = windows.mask
    wind = windows.mask & windows.in_wind
    return {
        name: {"all": summarize(p, windows.future, mask), "in_wind": summarize(p, windows.future, wind)}
        for name, p in preds.items()
    }


def format_table(results: dict, title: str) -> str:
    lines = [
        title,
        f"  {'method':<28} {'ADE all':>9} {'FDE all':>9} {'ADE wind':>9} {'FDE wind':>9}  drones (all / in wind)",
    ]
    for name, r in results.items():
        a, w = r["all"], r["in_wind"]
        lines.append(
            f"  {name:<28} {a['ade']:9.4f} {a['fde']:9.4f} {w['ade']:9.4f} {w['fde']:9.4f} "
            f" {a['drones']} / {w['drones']}"
        )
    return "\n".join(lines)
