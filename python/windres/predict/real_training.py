"""Fine-tuning on real flights, with splits by flight: no window of a test flight is trained on.

A flight is one `<folder>/<NN>` group of drone logs (its files share the time base and its windows
the same air), so folds are made of whole flights. `cross_validate` fine-tunes a copy of the base
model once per fold on the other folds' flights (one of them held out for choosing the epoch) and
evaluates it on the fold's flights, next to the nominal-line and constant-velocity baselines and
the base model itself. `fine_tune_all` trains the model to ship on every flight the same way.
`cross_validate_response` and `fit_response_all` do the same for the downwash response model
(fitted, not trained: ridge regression on the physics features).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from windres.errors import InputError
from windres.predict.dataset import DeviationDataset
from windres.predict.evaluation import improvement
from windres.predict.metrics import evaluate_methods
from windres.predict.training import TrainConfig, predict_windows, train
from windres.predict.windows import make_windows

BASE_LABEL = "simulation-only model"
LR, LR_FINAL = 5e-4, 5e-5  # fine-tuning: Adam, decayed exponentially over the epochs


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


def fine_tune_config(base_meta: dict, epochs: int, seed: int) -> TrainConfig:
    """The base model's architecture; a small learning rate and small batches for a small data set."""
    m = base_meta["model"]
    cfg = TrainConfig(epochs=epochs, batch_size=4, lr=LR, lr_final=LR_FINAL, seed=seed, threads=1)
    keys = ("hidden", "embed", "pair", "attn", "dt", "observe_steps", "horizon_steps", "uses_intended", "cv_window")
    return replace(cfg, **{key: m[key] for key in keys})


def fine_tune(
    base_model,
    ds: DeviationDataset,
    flights: np.ndarray,
    train_flights: list[str],
    cfg: TrainConfig,
    sim: DeviationDataset | None = None,
):
    """(model, history): base_model trained on train_flights (and the simulated sequences `sim`, if
    any: joint training keeps what the simulator taught), the epoch chosen on one real flight."""
    val_flight = train_flights[cfg.seed % len(train_flights)] if len(train_flights) > 1 else None
    fit = [f for f in train_flights if f != val_flight]
    fit_idx = np.flatnonzero(np.isin(flights, fit))
    val_ds = ds.subset(np.flatnonzero(flights == val_flight)) if val_flight else None
    fit_ds = ds.subset(fit_idx)
    if sim is not None:
        fit_ds = DeviationDataset.concatenate([fit_ds, sim])
    model, history = train(fit_ds, cfg, progress=False, init_model=base_model, val_ds=val_ds)
    history["validation_flight"] = val_flight
    return model, history


def evaluate_on(models: dict, ds: DeviationDataset, meta_model: dict) -> dict:
    w = make_windows(ds, float(meta_model["dt"]), int(meta_model["observe_steps"]), int(meta_model["horizon_steps"]))
    return evaluate_methods({label: predict_windows(m, w) for label, m in models.items()}, w)


def cross_validate(
    base_model,
    base_meta: dict,
    ds: DeviationDataset,
    k: int = 4,
    epochs: int = 30,
    seed: int = 0,
    log=print,
    sim: DeviationDataset | None = None,
) -> list[dict]:
    """One entry per fold: its test and training flights, the results of the fine-tuned model, the
    base model and both baselines on the test flights, and the in-wind ADE reduction of each model."""
    flights = flight_of_windows(ds)
    folds = flight_folds(flights, k, seed)
    cfg = fine_tune_config(base_meta, epochs, seed)
    out = []
    for f, test_flights in enumerate(folds):
        train_flights = [x for g, fold in enumerate(folds) if g != f for x in fold]
        model, history = fine_tune(base_model, ds, flights, train_flights, cfg, sim)
        test = ds.subset(np.flatnonzero(np.isin(flights, test_flights)))
        r = evaluate_on({"fine-tuned": model, BASE_LABEL: base_model}, test, base_meta["model"])
        entry = {
            "fold": f + 1,
            "test_flights": test_flights,
            "train_flights": train_flights,
            "validation_flight": history["validation_flight"],
            "best_epoch": history["best_epoch"],
            "test_windows": int(test.num_sequences),
            "results": r,
            "in_wind_ade_reduction": improvement(r, "fine-tuned"),
            "base_in_wind_ade_reduction": improvement(r, BASE_LABEL),
        }
        out.append(entry)
        if log:
            log(
                f"fold {f + 1}/{k}: test {', '.join(test_flights)}: in-wind ADE fine-tuned "
                f"{1000 * r['fine-tuned']['in_wind']['ade']:.1f} mm, "
                f"base {1000 * r[BASE_LABEL]['in_wind']['ade']:.1f}, "
                f"nominal {1000 * r['nominal line']['in_wind']['ade']:.1f}, "
                f"CV {1000 * r['constant velocity']['in_wind']['ade']:.1f} "
                f"({100 * entry['in_wind_ade_reduction']:.0f} % below the better baseline)"
            )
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


def fine_tune_all(
    base_model,
    base_meta: dict,
    ds: DeviationDataset,
    epochs: int = 30,
    seed: int = 0,
    sim: DeviationDataset | None = None,
):
    """(model, history) fine-tuned on every flight (one held out for choosing the epoch)."""
    flights = flight_of_windows(ds)
    cfg = fine_tune_config(base_meta, epochs, seed)
    return fine_tune(base_model, ds, flights, sorted(set(flights.tolist())), cfg, sim)


RESPONSE_LABEL = "downwash response"


def cross_validate_response(
    ds: DeviationDataset, k: int = 4, seed: int = 0, lam: float = 10.0, constants: dict | None = None, log=print
) -> list[dict]:
    """The downwash response model (windres.predict.downwash_response) fitted per fold on the
    other folds' flights and evaluated on the fold's flights, next to both baselines; the same
    folds as `cross_validate`. No epochs to choose, so no validation flight."""
    from windres.predict.downwash_response import DownwashResponseModel, fit, jet_constants

    flights = flight_of_windows(ds)
    folds = flight_folds(flights, k, seed)
    constants = constants or jet_constants()
    out = []
    for f, test_flights in enumerate(folds):
        train_flights = [x for g, fold in enumerate(folds) if g != f for x in fold]
        model = DownwashResponseModel(**constants)
        train_ds = ds.subset(np.flatnonzero(np.isin(flights, train_flights)))
        fit(model, make_windows(train_ds, model.dt, model.observe_steps, model.horizon_steps), lam)
        test = ds.subset(np.flatnonzero(np.isin(flights, test_flights)))
        r = evaluate_on({RESPONSE_LABEL: model}, test, model.config())
        entry = {
            "fold": f + 1,
            "test_flights": test_flights,
            "train_flights": train_flights,
            "test_windows": int(test.num_sequences),
            "results": r,
            "in_wind_ade_reduction": improvement(r, RESPONSE_LABEL),
        }
        out.append(entry)
        if log:
            log(
                f"fold {f + 1}/{k}: test {', '.join(test_flights)}: in-wind ADE "
                f"{1000 * r[RESPONSE_LABEL]['in_wind']['ade']:.1f} mm, nominal "
                f"{1000 * r['nominal line']['in_wind']['ade']:.1f} ({100 * entry['in_wind_ade_reduction']:.0f} % below "
                f"the better baseline)"
            )
    return out


def fit_response_all(ds: DeviationDataset, lam: float = 10.0, constants: dict | None = None):
    """The downwash response model fitted on every flight of ds."""
    from windres.predict.downwash_response import DownwashResponseModel, fit, jet_constants

    model = DownwashResponseModel(**(constants or jet_constants()))
    return fit(model, make_windows(ds, model.dt, model.observe_steps, model.horizon_steps), lam)
