"""Cross-validation by flight on real-flight windows: the one fold loop that the fine-tuned LSTM, the
downwash response model and its nested selection share.

A flight is one `<folder>/<NN>` group of drone logs (its files share the time base and its windows
the same air), so folds are made of whole flights: no window of a test flight is ever fitted on.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from windres.errors import InputError
from windres.predict.dataset import DeviationDataset


def flight_of_windows(ds: DeviationDataset) -> np.ndarray:
    """The flight ("<folder>/<NN>") of every window of a real-flight dataset."""
    names = ds.config.get("windows")
    if not names or len(names) != ds.num_sequences:
        raise InputError("the dataset does not name its windows' flights (load it with load_real_flights)")
    return np.array([n.split("@")[0] for n in names])


def flight_folds(flights: np.ndarray, k: int, seed: int = 0) -> list[list[str]]:
    """The distinct flights shuffled (seeded) and dealt into k folds of near-equal size."""
    names = sorted(set(flights.tolist()))
    if not 2 <= k <= len(names):
        raise InputError(f"--folds must be between 2 and the number of flights ({len(names)}), got {k}")
    order = np.random.default_rng(seed).permutation(len(names))
    return [sorted(names[i] for i in order[f::k]) for f in range(k)]


# fit_fold(train_idx, test_idx, train_flights) -> the fold's entries, "results" among them
FitFold = Callable[[np.ndarray, np.ndarray, list], dict]


def by_flight(flights: np.ndarray, k: int, seed: int, fit_fold: FitFold, log=None) -> list[dict]:
    """One entry per fold of `flight_folds(flights, k, seed)`: its test and training flights, the
    number of test windows, and what `fit_fold` returns for the indices of the training and test
    windows (a model fitted on the first, evaluated on the second). `log(entry)` after each fold."""
    folds = flight_folds(flights, k, seed)
    out = []
    for f, test_flights in enumerate(folds):
        train_flights = [x for g, fold in enumerate(folds) if g != f for x in fold]
        train_idx = np.flatnonzero(np.isin(flights, train_flights))
        test_idx = np.flatnonzero(np.isin(flights, test_flights))
        entry = {
            "fold": f + 1,
            "test_flights": test_flights,
            "train_flights": train_flights,
            "test_windows": int(len(test_idx)),
        }
        entry.update(fit_fold(train_idx, test_idx, train_flights))
        out.append(entry)
        if log:
            log(entry)
    return out


def pooled(folds: list[dict]) -> dict:
    """Drone-weighted means over the folds of every method's ADE / FDE (each drone is tested once)."""
    methods = folds[0]["results"].keys()
    out = {}
    for name in methods:
        out[name] = {}
        for subset in ("all", "in_wind"):
            n = np.array([f["results"][name][subset]["drones"] for f in folds], float)
            agg = {"drones": int(n.sum())}
            for key in ("ade", "fde"):
                v = np.array([f["results"][name][subset][key] for f in folds], float)
                agg[key] = float(np.nansum(v * n) / n.sum()) if n.sum() else float("nan")
            out[name][subset] = agg
    return out
