"""The spacing check of start and goal formations: the k-d tree finds the same first overlapping
pair as a dense check of every pair, and a bad formation is refused naming it."""

from __future__ import annotations

import numpy as np
import pytest

import windres
from windres.problem import closest_overlap


def first_overlap_dense(points, across, up):
    """Every pair at once: the lexicographically first (i < j) closer than both limits."""
    d = points[None, :, :] - points[:, None, :]
    close = np.triu((np.hypot(d[..., 0], d[..., 1]) < across) & (np.abs(d[..., 2]) < up), k=1)
    pairs = np.argwhere(close)  # row-major: sorted by i, then j
    return (int(pairs[0, 0]), int(pairs[0, 1])) if len(pairs) else (-1, -1)


@pytest.mark.parametrize("seed", range(40))
def test_the_tree_finds_the_scans_first_pair(seed):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0.0, [3.0, 3.0, 1.0], size=(int(rng.integers(2, 120)), 3))
    assert closest_overlap(points, 0.2, 0.12) == first_overlap_dense(points, 0.2, 0.12)


def test_no_overlap_and_one_drone():
    grid = np.array([[x, y, 1.0] for x in range(5) for y in range(5)], dtype=float)
    assert closest_overlap(grid, 0.2, 0.12) == (-1, -1)
    assert closest_overlap(grid[:1], 0.2, 0.12) == (-1, -1)


def test_overlapping_goals_are_refused_naming_the_pair():
    starts = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [2.0, 0.0, 1.0]])
    goals = np.array([[0.0, 2.0, 1.0], [1.0, 2.0, 1.0], [1.05, 2.0, 1.02]])
    with pytest.raises(windres.InputError, match="goal formation: drones 1 and 2 are 0.054 m apart"):
        windres.Problem(starts, goals)
