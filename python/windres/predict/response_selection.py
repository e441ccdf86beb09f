"""The downwash response model's variant chosen, and its error measured, without selection bias:
nested cross-validation by flight (docs/predictor.md section 6).

The candidates (`CANDIDATES`: feature sets times ridge penalties) are fixed here, before any fold
is drawn. Outer folds of flights measure; for each outer fold, the candidate is chosen by an inner
cross-validation over that fold's training flights only, refitted on all of them and tested on the
outer fold's flights, which no choice and no fit has seen. The model to ship is chosen the same way
one level up (cross-validation over every flight) and fitted on every flight; its honest figure is
the nested one.

Every candidate's regressors are computed once on every window (a window's regressors depend on
that window alone), so each fit is a ridge solve on the rows of its training windows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from windres.errors import require
from windres.predict.dataset import DeviationDataset
from windres.predict.downwash_response import DownwashResponseModel, fit, jet_constants, window_features
from windres.predict.evaluation import improvement
from windres.predict.flight_cv import by_flight, flight_of_windows
from windres.predict.metrics import evaluate_methods, summarize
from windres.predict.windows import make_windows

torch = require("torch", "predict")

RESPONSE_LABEL = "downwash response"
PUSH_SHORT = [0, -2, -5]  # samples relative to t: now and 0.2, 0.5 s back
PUSH_LONG = [2, 1, 0, -1, -2, -4, -6, -9, -12]  # 0.2 s ahead to 1.2 s back
SOURCE = [0, -2, -4, -8]
OFFSET_TAUS = [0.3, 1.0, 3.0]  # s
FEATURE_SETS = {
    "jet": {},
    "jet+push(short)": {"push_shifts": PUSH_SHORT},
    "jet+push": {"push_shifts": PUSH_LONG},
    "jet+push+source": {"push_shifts": PUSH_LONG, "source_shifts": SOURCE},
    "jet+push+source+offset": {"push_shifts": PUSH_LONG, "source_shifts": SOURCE, "offset_taus": OFFSET_TAUS},
}
PENALTIES = (1.0, 10.0, 100.0)


@dataclass(frozen=True)
class Candidate:
    features: str  # a key of FEATURE_SETS
    lam: float  # ridge penalty

    @property
    def name(self) -> str:
        return f"{self.features}, penalty {self.lam:g}"


CANDIDATES = tuple(Candidate(f, lam) for f in FEATURE_SETS for lam in PENALTIES)


class CandidateData:
    """The windows of a real-flight dataset and every feature set's regressors on all of them."""

    def __init__(self, ds: DeviationDataset, constants: dict | None = None, feature_sets: dict | None = None):
        self.constants = constants or jet_constants()
        self.feature_sets = feature_sets or FEATURE_SETS
        self.flights = flight_of_windows(ds)
        self.models = {name: self.model(name) for name in self.feature_sets}
        first = next(iter(self.models.values()))
        self.windows = make_windows(ds, first.dt, first.observe_steps, first.horizon_steps)
        self.features = {name: window_features(m, self.windows) for name, m in self.models.items()}

    def model(self, feature_set: str) -> DownwashResponseModel:
        return DownwashResponseModel(**self.constants, **self.feature_sets[feature_set])

    def fitted(self, c: Candidate, idx: np.ndarray) -> DownwashResponseModel:
        fz, fxy = self.features[c.features]
        return fit(self.model(c.features), self.windows.subset(idx), c.lam, (fz[idx], fxy[idx]))

    def predict(self, model: DownwashResponseModel, feature_set: str, idx: np.ndarray) -> np.ndarray:
        fz, fxy = self.features[feature_set]
        with torch.no_grad():
            dev = model.respond(torch.from_numpy(fz[idx]), torch.from_numpy(fxy[idx])).numpy()
        return self.windows.intended[idx] + dev

    def in_wind_ade(self, c: Candidate, idx: np.ndarray, k: int, seed: int) -> float:
        """Pooled in-wind ADE of the candidate over a k-fold cross-validation by flight within idx."""
        pred = np.empty_like(self.windows.future[idx])

        def fit_fold(train, test, _flights):
            pred[test] = self.predict(self.fitted(c, idx[train]), c.features, idx[test])
            return {}

        by_flight(self.flights[idx], k, seed, fit_fold)
        w = self.windows.subset(idx)
        return summarize(pred, w.future, w.mask & w.in_wind)["ade"]

    def select(self, idx: np.ndarray, k: int, seed: int, candidates=CANDIDATES) -> tuple[Candidate, dict]:
        """The candidate of least pooled in-wind ADE over a k-fold cross-validation within idx, and
        every candidate's score (m)."""
        scores = {c.name: self.in_wind_ade(c, idx, k, seed) for c in candidates}
        best = min(candidates, key=lambda c: scores[c.name])
        return best, scores


def nested_cross_validate(
    data: CandidateData, k: int = 4, inner_k: int = 3, seed: int = 0, candidates=CANDIDATES, log=print
) -> list[dict]:
    """Per outer fold of flights: the candidate chosen on its training flights alone (inner
    cross-validation), refitted on them, its results on the fold's flights next to both baselines,
    and every candidate's inner score."""

    def fit_fold(train, test, _flights):
        best, scores = data.select(train, inner_k, seed, candidates)
        model = data.fitted(best, train)
        r = evaluate_methods({RESPONSE_LABEL: data.predict(model, best.features, test)}, data.windows.subset(test))
        return {
            "chosen": {"features": best.features, "lam": best.lam},
            "inner_in_wind_ade": scores,
            "results": r,
            "in_wind_ade_reduction": improvement(r, RESPONSE_LABEL),
        }

    def report(entry):
        r = entry["results"]
        log(
            f"fold {entry['fold']}/{k}: test {', '.join(entry['test_flights'])}: chosen "
            f"{entry['chosen']['features']}, penalty {entry['chosen']['lam']:g}: in-wind ADE "
            f"{1000 * r[RESPONSE_LABEL]['in_wind']['ade']:.1f} mm, "
            f"nominal {1000 * r['nominal line']['in_wind']['ade']:.1f} "
            f"({100 * entry['in_wind_ade_reduction']:.0f} % below the better baseline)"
        )

    return by_flight(data.flights, k, seed, fit_fold, report if log else None)


def cross_validate_fixed(data: CandidateData, c: Candidate, k: int = 4, seed: int = 0) -> list[dict]:
    """Plain cross-validation of one fixed candidate (no selection inside): the same outer folds."""

    def fit_fold(train, test, _flights):
        pred = data.predict(data.fitted(c, train), c.features, test)
        r = evaluate_methods({RESPONSE_LABEL: pred}, data.windows.subset(test))
        return {"results": r, "in_wind_ade_reduction": improvement(r, RESPONSE_LABEL)}

    return by_flight(data.flights, k, seed, fit_fold)


def select_and_fit_all(
    data: CandidateData, k: int = 4, seed: int = 0, candidates=CANDIDATES
) -> tuple[DownwashResponseModel, Candidate, dict]:
    """The model to ship: the candidate chosen by cross-validation over every flight, fitted on
    every flight; with every candidate's score."""
    every = np.arange(len(data.windows))
    best, scores = data.select(every, k, seed, candidates)
    return data.fitted(best, every), best, scores
