#!/usr/bin/env python3
"""Cross-validation by flight of fine-tuning a shipped deviation predictor on real Neural-Swarm
flights (windres.predict.real_training, docs/predictor.md section 6): per fold, ADE / FDE of the
fine-tuned model, the simulation-only base model, the nominal line and constant velocity on the
fold's flights, none of whose windows were trained on.

    PYTHONPATH=python .venv/bin/python scripts/cross_validate_real.py [--base deviation-mixed.pt]
        [--real-data DIR] [--folds 4] [--epochs 20] [--seed 0] [--sim-sequences 0] [-o results.json]
        [--model-out MODEL.pt [--reuse results.json]] [--force]

With --model-out it then fine-tunes the base model on every flight the same way and exports it
(TorchScript, torch.export archive, metadata JSON with data, split and the cross-validation
metrics, loss curve); --reuse takes the folds from an earlier run's JSON of the same settings
instead of running them again (the run is deterministic).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from windres.cli.common import check_outputs
from windres.errors import InputError


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default="deviation-mixed.pt", help="shipped model name or model file (.pt)")
    ap.add_argument("--real-data", default=None, help="folder of Neural-Swarm logs (default: the shipped copy)")
    ap.add_argument("--folds", type=int, default=4)
    ap.add_argument("--epochs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--sim-sequences",
        type=int,
        default=0,
        help="train jointly with this many simulated mixed-motion sequences (seed 5)",
    )
    ap.add_argument("-o", "--output", default=None, help="write the folds and pooled results as JSON")
    ap.add_argument("--model-out", default=None, help="also write the model fine-tuned on every flight (.pt)")
    ap.add_argument("--reuse", default=None, help="folds of an earlier run with the same settings (JSON)")
    ap.add_argument("--force", action="store_true", help="overwrite the output files")
    args = ap.parse_args()
    try:  # refused before any work: an existing file (without --force) or a missing folder
        check_outputs((args.output, args.model_out), args.force)
    except InputError as exc:
        sys.exit(str(exc))
    import torch

    from windres.predict.evaluation import improvement
    from windres.predict.export import eager_model
    from windres.predict.flight_cv import pooled
    from windres.predict.metrics import format_table
    from windres.predict.predictor import models_dir
    from windres.predict.real_flights import load_real_flights
    from windres.predict.real_training import BASE_LABEL, cross_validate

    torch.set_num_threads(1)
    base = Path(args.base) if Path(args.base).exists() else models_dir() / args.base
    try:
        model, meta = eager_model(base)
        real = load_real_flights(args.real_data)
        sim = None
        if args.sim_sequences > 0:
            from windres.predict.generate import GeneratorConfig, generate_dataset

            sim = generate_dataset(GeneratorConfig(sequences=args.sim_sequences, seed=5, motion="mixed"), workers=1)
        cfg = {
            "base": str(base.name),
            "folds": args.folds,
            "epochs": args.epochs,
            "seed": args.seed,
            "sim_sequences": args.sim_sequences,
            "dataset_hash": real.hash,
        }
        folds = (
            reused_folds(args.reuse, cfg)
            if args.reuse
            else cross_validate(model, meta, real, args.folds, args.epochs, args.seed, sim=sim)
        )
    except InputError as exc:
        sys.exit(str(exc))
    total = pooled(folds)
    print(format_table(total, f"pooled over {args.folds} folds (every window tested once), ADE/FDE in metres"))
    print(
        f"  in-wind ADE below the better baseline: fine-tuned {100 * improvement(total, 'fine-tuned'):.1f} %, "
        f"{BASE_LABEL} {100 * improvement(total, BASE_LABEL):.1f} %"
    )
    if args.output:
        Path(args.output).write_text(json.dumps({"config": cfg, "folds": folds, "pooled": total}, indent=2) + "\n")
    if args.model_out:
        write_model(model, meta, real, sim, cfg, folds, total, Path(args.model_out))
    return 0


def reused_folds(path: str, cfg: dict) -> list:
    saved = json.loads(Path(path).read_text())
    if saved.get("config") != cfg:
        raise InputError(f"{path} was run with other settings ({saved.get('config')}); run the folds again")
    return saved["folds"]


def write_model(base_model, base_meta, real, sim, cfg: dict, folds: list, total: dict, out: Path) -> None:
    """The base model fine-tuned on every flight, exported with its data, split and CV metrics."""
    from windres.predict.evaluation import improvement
    from windres.predict.export import export_model
    from windres.predict.flight_cv import flight_of_windows
    from windres.predict.real_training import fine_tune_all, fine_tune_config
    from windres.predict.training import save_loss_curve

    model, history = fine_tune_all(base_model, base_meta, real, cfg["epochs"], cfg["seed"], sim)
    flights = sorted(set(flight_of_windows(real).tolist()))
    metadata = {
        "train_config": {**fine_tune_config(base_meta, cfg["epochs"], cfg["seed"]).to_dict(), **cfg},
        "dataset": {
            "hash": real.hash,
            "source": "neural-swarm",
            "flights": flights,
            "windows": real.num_sequences,
            "simulated": None if sim is None else {"hash": sim.hash, "config": sim.config},
            "base_model": base_meta.get("dataset", {}),
            "config": base_meta.get("dataset", {}).get("config"),
        },
        "split": {
            "by": "flight",
            "validation_flight": history["validation_flight"],
            "cross_validation": [
                {k: f[k] for k in ("fold", "test_flights", "validation_flight", "best_epoch")} for f in folds
            ],
        },
        "train_drones": base_meta.get("train_drones", 10),
        "averaging_rounds": base_meta.get("averaging_rounds", 3),
        "history": history,
        "training_seconds": history["seconds"],
        "base": cfg["base"],
        "metrics": {
            "real_flights_cross_validation": {
                "folds": [
                    {
                        k: f[k]
                        for k in (
                            "fold",
                            "test_flights",
                            "results",
                            "in_wind_ade_reduction",
                            "base_in_wind_ade_reduction",
                        )
                    }
                    for f in folds
                ],
                "pooled": total,
                "in_wind_ade_reduction": improvement(total, "fine-tuned"),
            },
            "sim_held_out": base_meta.get("metrics", {}).get("sim_held_out"),
        },
    }
    export_model(model, out, metadata)
    save_loss_curve(history, out.with_name(out.stem + "-loss.png"), "fine-tuning on real flights (+ simulated)")
    print(
        f"wrote {out}, {out.with_suffix('.pt2').name}, {out.with_suffix('.json').name}; best epoch "
        f"{history['best_epoch']} on {history['validation_flight']}"
    )


if __name__ == "__main__":
    raise SystemExit(main())
