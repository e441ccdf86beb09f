"""Evenly spaced points inside a 2D boolean mask (a text, an image silhouette): a square grid of a
given pitch, so every two points are at least one pitch apart, widened until it holds n points."""

from __future__ import annotations

import numpy as np

from windres.errors import InputError

_BISECTION_STEPS = 60
_MAX_DOUBLINGS = 40


def grid_inside(mask: np.ndarray, pitch: float) -> np.ndarray:
    """(m, 2) positions (column, row) in mask pixels of the square grid of `pitch` pixels that fall
    on lit pixels, anchored on the pixel centre nearest the mask's middle, row by row from the top."""
    rows, cols = mask.shape
    anchor = np.array([cols // 2 + 0.5, rows // 2 + 0.5])
    reach_c = int(np.ceil(cols / pitch)) + 1
    reach_r = int(np.ceil(rows / pitch)) + 1
    xs = anchor[0] + pitch * np.arange(-reach_c, reach_c + 1)
    ys = anchor[1] + pitch * np.arange(-reach_r, reach_r + 1)
    xs = xs[(xs >= 0) & (xs < cols)]
    ys = ys[(ys >= 0) & (ys < rows)]
    lit = mask[ys.astype(int)[:, None], xs.astype(int)[None, :]]
    r, c = np.nonzero(lit)
    return np.c_[xs[c], ys[r]]


def count_inside(mask: np.ndarray, pitch: float) -> int:
    return len(grid_inside(mask, pitch))


def widest_pitch(mask: np.ndarray, n: int, least: float) -> float:
    """A pitch >= `least` (pixels) whose grid still holds n points; the caller checked `least` does."""
    lo, hi = least, least * 2.0
    for _ in range(_MAX_DOUBLINGS):
        if count_inside(mask, hi) < n:
            break
        lo, hi = hi, hi * 2.0
    else:
        return lo
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        if count_inside(mask, mid) >= n:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-9 * lo:
            break
    return lo


def finest_pitch_needed(mask: np.ndarray, n: int) -> float:
    """A pitch (pixels) at which the mask holds at least n grid points, near the widest such pitch."""
    guess = float(np.sqrt(mask.sum() / n))
    for _ in range(_MAX_DOUBLINGS):
        if count_inside(mask, guess) >= n:
            return widest_pitch(mask, n, guess)
        guess *= 0.5
    raise InputError(f"the shape cannot hold {n} drones")  # pragma: no cover - needs a vanishing mask


def choose_evenly(points: np.ndarray, n: int) -> np.ndarray:
    """n of the points, spread evenly over their order (the points left out are spread too)."""
    if len(points) == n:
        return points
    picks = np.floor(np.linspace(0, len(points) - 1, n) + 0.5).astype(int)
    return points[picks]
