#!/usr/bin/env python3
"""Cross-validation by flight of the downwash response model on real Neural-Swarm flights
(windres.predict.downwash_response, docs/predictor.md section 6), and the model to ship.

    PYTHONPATH=python .venv/bin/python scripts/fit_downwash_response.py [--real-data DIR] [--folds 4]
        [--seed 0] [--lam 10] [-o results.json] [--model-out deviation-response.pt] [--sim-sequences 100]
        [--force]

Per fold: ADE / FDE of the model fitted on the other folds' flights, the nominal line and constant
velocity on the fold's flights (none of their windows fitted on), and, where the shipped fine-tuned
LSTM was cross-validated on the same folds, its figures from its metadata. With --model-out the
model is fitted on every flight and exported (TorchScript, torch.export archive, metadata JSON with
the data, the split, the cross-validation and the simulated held-out set's figures).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from windres.errors import InputError

LSTM_LABEL = "fine-tuned LSTM"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--real-data", default=None, help="folder of Neural-Swarm logs (default: the shipped copy)")
    ap.add_argument("--folds", type=int, default=4)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--lam", type=float, default=10.0, help="ridge penalty (default 10)")
    ap.add_argument("--sim-sequences", type=int, default=100, help="simulated held-out set for the metadata")
    ap.add_argument("-o", "--output", default=None, help="write the folds and pooled results as JSON")
    ap.add_argument("--model-out", default=None, help="also write the model fitted on every flight (.pt)")
    ap.add_argument("--force", action="store_true", help="overwrite the output files")
    args = ap.parse_args()
    for out in (args.output, args.model_out):
        if out and Path(out).exists() and not args.force:
            sys.exit(f"{out} already exists; pass --force to overwrite it")
    import torch

    from windres.predict.evaluation import improvement
    from windres.predict.metrics import format_table
    from windres.predict.real_flights import load_real_flights
    from windres.predict.real_training import RESPONSE_LABEL, cross_validate_response, pooled

    torch.set_num_threads(1)
    try:
        real = load_real_flights(args.real_data)
        folds = cross_validate_response(real, args.folds, args.seed, args.lam)
    except InputError as exc:
        sys.exit(str(exc))
    add_lstm_folds(folds)
    total = pooled(folds)
    print(format_table(total, f"pooled over {args.folds} folds (every window tested once), ADE/FDE in metres"))
    for label in (RESPONSE_LABEL, LSTM_LABEL):
        if label in total:
            print(f"  in-wind ADE below the better baseline, {label}: {100 * improvement(total, label):.1f} %")
    cfg = {"folds": args.folds, "seed": args.seed, "lam": args.lam, "dataset_hash": real.hash}
    if args.output:
        Path(args.output).write_text(json.dumps({"config": cfg, "folds": folds, "pooled": total}, indent=2) + "\n")
    if args.model_out:
        write_model(real, cfg, folds, total, Path(args.model_out), args.sim_sequences)
    return 0


def add_lstm_folds(folds: list) -> None:
    """The shipped fine-tuned LSTM's results on the same folds (from its metadata), where they match."""
    from windres.predict.predictor import REAL_LSTM_MODEL, models_dir

    meta = json.loads((models_dir() / REAL_LSTM_MODEL).with_suffix(".json").read_text())
    theirs = meta.get("metrics", {}).get("real_flights_cross_validation", {}).get("folds", [])
    if [f["test_flights"] for f in theirs] != [f["test_flights"] for f in folds]:
        return
    for ours, other in zip(folds, theirs):
        ours["results"][LSTM_LABEL] = other["results"]["fine-tuned"]


def write_model(real, cfg: dict, folds: list, total: dict, out: Path, sim_sequences: int) -> None:
    from windres.predict.evaluation import evaluate, held_out_sim, improvement
    from windres.predict.export import export_model
    from windres.predict.real_training import RESPONSE_LABEL, fit_response_all, flight_of_windows

    model = fit_response_all(real, cfg["lam"])
    sim = held_out_sim(sim_sequences, progress=False, workers=1)
    r_sim = evaluate(model, model.config(), sim, RESPONSE_LABEL)
    metadata = {
        "train_config": {"fit": "ridge regression", **cfg},
        "dataset": {
            "hash": real.hash,
            "source": "neural-swarm",
            "flights": sorted(set(flight_of_windows(real).tolist())),
            "windows": real.num_sequences,
            "config": {k: v for k, v in real.config.items() if k != "root"},
        },
        "split": {
            "by": "flight",
            "fitted_on": "every flight",
            "cross_validation": [{k: f[k] for k in ("fold", "test_flights")} for f in folds],
        },
        "train_drones": 10,
        "averaging_rounds": 3,
        "metrics": {
            "real_flights_cross_validation": {
                "folds": [
                    {k: f[k] for k in ("fold", "test_flights", "results", "in_wind_ade_reduction")} for f in folds
                ],
                "pooled": total,
                "in_wind_ade_reduction": improvement(total, RESPONSE_LABEL),
            },
            "sim_held_out": {
                "results": r_sim,
                "in_wind_ade_reduction": improvement(r_sim, RESPONSE_LABEL),
                "dataset_hash": sim.hash,
                "sequences": sim_sequences,
            },
        },
    }
    export_model(model, out, metadata)
    print(
        f"wrote {out}, {out.with_suffix('.pt2').name}, {out.with_suffix('.json').name}; simulated held-out set: "
        f"in-wind ADE {1000 * r_sim[RESPONSE_LABEL]['in_wind']['ade']:.1f} mm, nominal "
        f"{1000 * r_sim['nominal line']['in_wind']['ade']:.1f} mm"
    )


if __name__ == "__main__":
    raise SystemExit(main())
