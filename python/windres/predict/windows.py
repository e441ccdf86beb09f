"""Cut dataset sequences into model windows: the observation (first `observe_steps` samples), the
intended future path and the flown future, resampled to the model's sample period `dt`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres.errors import InputError
from windres.predict.dataset import DeviationDataset


@dataclass
class Windows:
    observed: np.ndarray  # (S, To, N, 3) flown positions at t = 0, dt, .., (To-1) dt
    intended: np.ndarray  # (S, H, N, 3) reference positions at t = To dt, .., (To+H-1) dt
    future: np.ndarray  # (S, H, N, 3) flown positions at the same times
    mask: np.ndarray  # (S, N) bool
    in_wind: np.ndarray  # (S, N) bool
    dt: float

    def __len__(self) -> int:
        return self.observed.shape[0]

    def subset(self, idx) -> Windows:
        return Windows(
            self.observed[idx], self.intended[idx], self.future[idx], self.mask[idx], self.in_wind[idx], self.dt
        )


def resample(x: np.ndarray, src_dt: float, times: np.ndarray, axis: int = 1) -> np.ndarray:
    """Linear interpolation of samples spaced src_dt (along `axis`) at `times` (s, from the first
    sample). Exact sub-sampling when the times fall on samples."""
    x = np.moveaxis(np.asarray(x), axis, 0)
    f = np.asarray(times, float) / src_dt
    lo = np.clip(np.floor(f + 1e-9).astype(int), 0, x.shape[0] - 1)
    hi = np.clip(lo + 1, 0, x.shape[0] - 1)
    w = np.clip(f - lo, 0.0, 1.0).reshape((-1,) + (1,) * (x.ndim - 1))
    out = x[lo] * (1 - w) + x[hi] * w
    return np.moveaxis(out.astype(np.float32), 0, axis)


def make_windows(ds: DeviationDataset, dt: float, observe_steps: int, horizon_steps: int) -> Windows:
    total = observe_steps + horizon_steps
    need = (total - 1) * dt
    have = (ds.num_samples - 1) * ds.dt
    if need > have + 1e-6:
        raise InputError(
            f"the dataset's sequences last {have:.2f} s but the model needs {need:.2f} s "
            f"({observe_steps} + {horizon_steps} samples every {dt} s)"
        )
    times = np.arange(total) * dt
    pos = resample(ds.positions, ds.dt, times)
    ref = resample(ds.references, ds.dt, times)
    To = observe_steps
    return Windows(pos[:, :To], ref[:, To:], pos[:, To:], ds.valid.copy(), ds.in_wind.copy(), float(dt))
