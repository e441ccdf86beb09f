#!/usr/bin/env python3
"""Nested cross-validation by flight of the downwash response model on real Neural-Swarm flights
(windres.predict.response_selection, docs/predictor.md section 6), and the model to ship.

    PYTHONPATH=python .venv/bin/python scripts/fit_downwash_response.py [--real-data DIR] [--folds 4]
        [--inner-folds 3] [--seed 0] [-o results.json] [--model-out deviation-response.pt]
        [--sim-sequences 100] [--force]

Per outer fold: the candidate (feature set, ridge penalty) chosen by an inner cross-validation on
the fold's training flights only, its ADE / FDE on the fold's flights (none of their windows seen
by the choice or the fit) next to the nominal line and constant velocity, and, where the shipped
fine-tuned LSTM was cross-validated on the same folds, its figures from its metadata. With
--model-out the candidate is chosen by cross-validation over every flight, fitted on every flight
and exported (TorchScript, torch.export archive, metadata JSON with the data, the split, the
nested cross-validation and the simulated held-out set's figures).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from windres.cli.common import check_outputs
from windres.errors import InputError

LSTM_LABEL = "fine-tuned LSTM"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--real-data", default=None, help="folder of Neural-Swarm logs (default: the shipped copy)")
    ap.add_argument("--folds", type=int, default=4, help="outer folds of flights (default 4)")
    ap.add_argument("--inner-folds", type=int, default=3, help="folds of the training flights for the choice")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sim-sequences", type=int, default=100, help="simulated held-out set for the metadata")
    ap.add_argument("-o", "--output", default=None, help="write the folds and pooled results as JSON")
    ap.add_argument("--model-out", default=None, help="also write the model chosen and fitted on every flight (.pt)")
    ap.add_argument("--force", action="store_true", help="overwrite the output files")
    args = ap.parse_args()
    try:  # refused before any work: an existing file (without --force) or a missing folder
        check_outputs((args.output, args.model_out), args.force)
    except InputError as exc:
        sys.exit(str(exc))
    import torch

    from windres.predict.evaluation import improvement
    from windres.predict.flight_cv import pooled
    from windres.predict.metrics import format_table
    from windres.predict.real_flights import load_real_flights
    from windres.predict.response_selection import RESPONSE_LABEL, CandidateData, nested_cross_validate

    torch.set_num_threads(1)
    try:
        real = load_real_flights(args.real_data)
        data = CandidateData(real)
        folds = nested_cross_validate(data, args.folds, args.inner_folds, args.seed)
    except InputError as exc:
        sys.exit(str(exc))
    add_lstm_folds(folds)
    total = pooled(folds)
    print(format_table(total, f"pooled over {args.folds} outer folds (every window tested once), ADE/FDE in metres"))
    for label in (RESPONSE_LABEL, LSTM_LABEL):
        if label in total:
            print(f"  in-wind ADE below the better baseline, {label}: {100 * improvement(total, label):.1f} %")
    cfg = {"folds": args.folds, "inner_folds": args.inner_folds, "seed": args.seed, "dataset_hash": real.hash}
    if args.output:
        Path(args.output).write_text(json.dumps({"config": cfg, "folds": folds, "pooled": total}, indent=2) + "\n")
    if args.model_out:
        try:
            write_model(data, real, cfg, folds, total, Path(args.model_out), args.sim_sequences)
        except InputError as exc:
            sys.exit(str(exc))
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


def write_model(data, real, cfg: dict, folds: list, total: dict, out: Path, sim_sequences: int) -> None:
    from windres.predict.evaluation import evaluate, held_out_sim, improvement
    from windres.predict.export import export_model
    from windres.predict.response_selection import CANDIDATES, RESPONSE_LABEL, select_and_fit_all

    model, chosen, scores = select_and_fit_all(data, cfg["folds"], cfg["seed"])
    sim = held_out_sim(sim_sequences, progress=False, workers=1)
    r_sim = evaluate(model, model.config(), sim, RESPONSE_LABEL)
    fold_keys = ("fold", "test_flights", "chosen", "results", "in_wind_ade_reduction")
    metadata = {
        "train_config": {"fit": "ridge regression", "features": chosen.features, "lam": chosen.lam, **cfg},
        "dataset": {
            "hash": real.hash,
            "source": "neural-swarm",
            "flights": sorted(set(data.flights.tolist())),
            "windows": real.num_sequences,
            "config": {k: v for k, v in real.config.items() if k != "root"},
        },
        "split": {
            "by": "flight",
            "fitted_on": "every flight",
            "selection": f"candidate of least in-wind ADE over {cfg['folds']} folds of every flight",
            "candidates": [c.name for c in CANDIDATES],
            "selection_in_wind_ade": scores,
            "cross_validation": [{k: f[k] for k in ("fold", "test_flights", "chosen")} for f in folds],
        },
        "train_drones": 10,
        "averaging_rounds": 3,
        "metrics": {
            "real_flights_cross_validation": {
                "nested": True,
                "inner_folds": cfg["inner_folds"],
                "folds": [{k: f[k] for k in fold_keys} for f in folds],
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
        f"chose {chosen.name}; wrote {out}, {out.with_suffix('.pt2').name}, {out.with_suffix('.json').name}; "
        f"simulated held-out set: in-wind ADE {1000 * r_sim[RESPONSE_LABEL]['in_wind']['ade']:.1f} mm, nominal "
        f"{1000 * r_sim['nominal line']['in_wind']['ade']:.1f} mm"
    )


if __name__ == "__main__":
    raise SystemExit(main())
