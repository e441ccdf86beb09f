"""Fine-tuning on real flights, with splits by flight: no window of a test flight is trained on.

A flight is one `<folder>/<NN>` group of drone logs (its files share the time base and its windows
the same air), so folds are made of whole flights. `cross_validate` fine-tunes a copy of the base
model once per fold on the other folds' flights (one of them held out for choosing the epoch) and
evaluates it on the fold's flights, next to the nominal-line and constant-velocity baselines and
the base model itself. `fine_tune_all` trains the model to ship on every flight the same way.
The downwash response model (fitted, not trained) has its own cross-validation, nested, in
`windres.predict.response_selection`; both share the fold loop of `windres.predict.flight_cv`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from windres.predict.dataset import DeviationDataset
from windres.predict.evaluation import improvement
from windres.predict.flight_cv import by_flight, flight_of_windows
from windres.predict.metrics import evaluate_methods
from windres.predict.training import TrainConfig, predict_windows, train
from windres.predict.windows import make_windows

BASE_LABEL = "simulation-only model"
LR, LR_FINAL = 5e-4, 5e-5  # fine-tuning: Adam, decayed exponentially over the epochs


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
    cfg = fine_tune_config(base_meta, epochs, seed)

    def fit_fold(train_idx, test_idx, train_flights):
        model, history = fine_tune(base_model, ds, flights, train_flights, cfg, sim)
        r = evaluate_on({"fine-tuned": model, BASE_LABEL: base_model}, ds.subset(test_idx), base_meta["model"])
        return {
            "validation_flight": history["validation_flight"],
            "best_epoch": history["best_epoch"],
            "results": r,
            "in_wind_ade_reduction": improvement(r, "fine-tuned"),
            "base_in_wind_ade_reduction": improvement(r, BASE_LABEL),
        }

    def report(entry):
        r = entry["results"]
        log(
            f"fold {entry['fold']}/{k}: test {', '.join(entry['test_flights'])}: in-wind ADE fine-tuned "
            f"{1000 * r['fine-tuned']['in_wind']['ade']:.1f} mm, "
            f"base {1000 * r[BASE_LABEL]['in_wind']['ade']:.1f}, "
            f"nominal {1000 * r['nominal line']['in_wind']['ade']:.1f}, "
            f"CV {1000 * r['constant velocity']['in_wind']['ade']:.1f} "
            f"({100 * entry['in_wind_ade_reduction']:.0f} % below the better baseline)"
        )

    return by_flight(flights, k, seed, fit_fold, report if log else None)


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
