"""Evaluation of a predictor on a deviation dataset: ADE / FDE next to the baselines."""

from __future__ import annotations

from windres.predict.dataset import DeviationDataset
from windres.predict.metrics import evaluate_methods, format_table
from windres.predict.windows import make_windows


def evaluate(module, meta_model: dict, ds: DeviationDataset, label: str = "model") -> dict:
    """{method: {"all": {...}, "in_wind": {...}}} of a scripted/eager model on a dataset."""
    from windres.predict.training import predict_windows

    w = make_windows(ds, float(meta_model["dt"]), int(meta_model["observe_steps"]), int(meta_model["horizon_steps"]))
    pred = predict_windows(module, w)
    return evaluate_methods({label: pred}, w)


def improvement(results: dict, label: str = "model", subset: str = "in_wind") -> float:
    """Relative ADE reduction of `label` against the better of the two baselines (0.3 = 30 %)."""
    base = min(results["nominal line"][subset]["ade"], results["constant velocity"][subset]["ade"])
    return float(1.0 - results[label][subset]["ade"] / base) if base > 0 else float("nan")


def report(results: dict, title: str, label: str = "model") -> str:
    text = format_table(results, title)
    if results[label]["in_wind"]["drones"]:
        r = improvement(results, label)
        word = "below" if r >= 0 else "above"
        text += f"\n  {label}: ADE on the drones in a wind field {100 * abs(r):.1f} % {word} the better baseline"
    return text


def held_out_sim(
    sequences: int = 100, seed: int = 1_000_003, workers: int | None = None, progress: bool = True
) -> DeviationDataset:
    """The held-out simulated set (default generator configuration, a seed training never uses)."""
    from windres.predict.generate import GeneratorConfig, generate_dataset

    return generate_dataset(GeneratorConfig(sequences=sequences, seed=seed), workers=workers, progress=progress)
