"""Model averaging for more drones than the model was trained on (paper Sec. VI).

For each drone i we draw `rounds` random subsets of `k` drones that contain i (i plus k - 1
others), run the model on all subsets in one batch, and average i's predictions over its subsets.

The others are drawn without replacement with probabilities that favour drones whose paths come
near i's (Gumbel top-k with score -d_ij / scale, d_ij the least distance between the two reference
paths over the horizon, vertical distance weighted by 1/4 since downwash reaches far down): a
uniformly drawn subset of 9 out of 99 would almost never hold the one drone whose downwash i
crosses. The random numbers come from a hash of the two drones' observed positions and the
round, not of their indices, so the result does not depend on the order of the drones.
"""

from __future__ import annotations

import numpy as np


def _pair_uniforms(observed: np.ndarray, rounds: int, seed: int) -> np.ndarray:
    """(rounds, n, n) numbers in (0, 1) that depend on the drones' data, not their indices."""
    last = np.asarray(observed[-1], dtype=np.float64)  # (n, 3)
    first = np.asarray(observed[0], dtype=np.float64)
    a = last @ np.array([12.9898, 78.233, 37.719]) + first @ np.array([4.898, 7.23, 9.1137])
    b = last @ np.array([39.3467, 11.135, 83.155]) + first @ np.array([2.1721, 5.473, 1.3131])
    r = np.arange(rounds, dtype=np.float64)[:, None, None]
    x = np.sin(a[None, :, None] * 1.0 + b[None, None, :] * 1.0 + r * 17.171 + seed * 3.7137) * 43758.5453
    u = x - np.floor(x)
    return np.clip(u, 1e-9, 1 - 1e-9)


def path_distances(paths: np.ndarray, vertical_weight: float = 0.25) -> np.ndarray:
    """(n, n) least weighted distance between drones' paths (T, n, 3) over the samples."""
    p = np.asarray(paths, dtype=np.float64)
    d = p[:, :, None, :] - p[:, None, :, :]
    dist = np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + (vertical_weight * d[..., 2]) ** 2)
    return dist.min(axis=0)


def choose_subsets(
    observed: np.ndarray, paths: np.ndarray, k: int, rounds: int, seed: int = 0, scale: float = 0.3
) -> np.ndarray:
    """int (n * rounds, k): row r * n + i is a subset of drone indices whose first entry is i.
    observed (T_obs, n, 3); paths (T, n, 3) the drones' expected future positions."""
    n = observed.shape[1]
    k = min(k, n)
    dist = path_distances(paths)
    u = _pair_uniforms(observed, rounds, seed)
    gumbel = -np.log(-np.log(u))
    score = -dist[None] / scale + gumbel  # (rounds, n, n)
    idx = np.arange(n)
    score[:, idx, idx] = -np.inf
    others = np.argsort(-score, axis=2, kind="stable")[:, :, : k - 1]  # (rounds, n, k-1)
    own = np.broadcast_to(idx[None, :, None], (rounds, n, 1))
    return np.concatenate([own, others], axis=2).reshape(rounds * n, k)


def averaged_forward(
    module,
    observed: np.ndarray,
    intended: np.ndarray | None,
    paths: np.ndarray,
    k: int,
    rounds: int,
    seed: int = 0,
    batch: int = 1024,
) -> np.ndarray:
    """Average of each drone's prediction over its subsets: (H, n, 3). One batched forward call
    per `batch` subsets."""
    import torch

    n = observed.shape[1]
    subsets = choose_subsets(observed, paths, k, rounds, seed)  # (R*n, k)
    obs = np.transpose(observed[:, subsets], (1, 0, 2, 3))  # (R*n, To, k, 3)
    itd = np.transpose(intended[:, subsets], (1, 0, 2, 3)) if intended is not None else None
    H = paths.shape[0]
    out = np.zeros((H, n, 3))
    owners = subsets[:, 0]
    with torch.no_grad():
        for s in range(0, len(subsets), batch):
            sl = slice(s, s + batch)
            o = torch.from_numpy(np.ascontiguousarray(obs[sl], dtype=np.float32))
            i = torch.from_numpy(np.ascontiguousarray(itd[sl], dtype=np.float32)) if itd is not None else None
            y = module(o, i, None)[:, :, 0].numpy()  # owner's prediction (B, H, 3)
            np.add.at(out, (slice(None), owners[sl]), np.transpose(y, (1, 0, 2)))
    return out / rounds


def per_subset_forward(module, observed, intended, paths, k, rounds, seed=0) -> np.ndarray:
    """The same average computed one subset at a time (the unbatched baseline of bench/)."""
    import torch

    n = observed.shape[1]
    subsets = choose_subsets(observed, paths, k, rounds, seed)
    out = np.zeros((paths.shape[0], n, 3))
    with torch.no_grad():
        for row in subsets:
            o = torch.from_numpy(np.ascontiguousarray(observed[:, row][None], dtype=np.float32))
            i = (
                torch.from_numpy(np.ascontiguousarray(intended[:, row][None], dtype=np.float32))
                if intended is not None
                else None
            )
            out[:, row[0]] += module(o, i, None)[0, :, 0].numpy()
    return out / rounds
