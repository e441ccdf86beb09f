"""`windres train`: train the deviation predictor (Social LSTM with attention) and export it
with TorchScript (and a torch.export archive), its metadata JSON and its loss curve (docs/predictor.md)."""

from __future__ import annotations

import time
from pathlib import Path

from windres.errors import InputError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "train",
        help="train the deviation predictor on simulated flights and export it (TorchScript and torch.export)",
        description="Train the Social-attention LSTM deviation predictor. Without --data the default "
        "simulated dataset (500 sequences of 10 drones, 5 s at 0.01 s) is generated first. "
        "Writes MODEL.pt, MODEL.json (metadata) and MODEL-loss.png.",
    )
    p.add_argument("-o", "--output", required=True, help="model file to write (.pt)")
    p.add_argument(
        "--data", default=None, help="training dataset (.npz, windres.deviation-dataset); default: generate it"
    )
    p.add_argument("--epochs", type=int, default=None, help="training epochs (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed of training (and of the generated dataset) (default 0)")
    p.add_argument(
        "--no-intended",
        action="store_true",
        help="the paper's variant: read only the observed 0.5 s, not the intended future path",
    )
    p.add_argument("--batch-size", type=int, default=None, help="sequences per batch (default 8)")
    p.add_argument("--sequences", type=int, default=500, help="sequences to generate without --data (default 500)")
    p.add_argument("--workers", type=int, default=None, help="worker processes for generation (default min(2, CPUs))")
    p.add_argument("--ray", action="store_true", help="generate on Ray (needs `pip install ray`)")
    p.add_argument("--threads", type=int, default=2, help="torch threads, at most 2 (default 2)")
    p.add_argument(
        "--test-sequences",
        type=int,
        default=100,
        help="held-out simulated sequences evaluated into the metadata (0: skip) (default 100)",
    )
    p.add_argument("--no-real", action="store_true", help="do not evaluate on the real flights")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(run=run)


def _outputs(path: str, force: bool) -> tuple[Path, Path, Path]:
    out = Path(path)
    if out.suffix != ".pt":
        raise InputError(f"the model file must end in .pt, got {out}")
    meta = out.with_suffix(".json")
    png = out.with_name(out.stem + "-loss.png")
    if not out.parent.exists():
        raise InputError(f"output folder {out.parent} does not exist")
    for p in (out, meta, png, out.with_suffix(".pt2")):  # the .pt2 archive is written next to the .pt
        if p.exists() and not force:
            raise InputError(f"{p} already exists; pass --force to overwrite it")
    return out, meta, png


def run(args) -> int:
    out, meta_path, png = _outputs(args.output, args.force)
    if args.epochs is not None and args.epochs < 1:
        raise InputError(f"--epochs must be >= 1, got {args.epochs}")
    if args.threads < 1:
        raise InputError(f"--threads must be >= 1, got {args.threads}")
    from windres.errors import require

    require("torch", "predict")
    from windres.predict.dataset import DeviationDataset
    from windres.predict.evaluation import evaluate, held_out_sim, improvement, report
    from windres.predict.export import export_model
    from windres.predict.generate import GeneratorConfig, generate_dataset
    from windres.predict.training import TrainConfig, save_loss_curve, train

    t0 = time.perf_counter()
    if args.data:
        ds = DeviationDataset.load(args.data)
        data_desc = str(args.data)
    else:
        ds = generate_dataset(
            GeneratorConfig(sequences=args.sequences, seed=args.seed), workers=args.workers, use_ray=args.ray
        )
        data_desc = f"generated: {args.sequences} sequences, seed {args.seed}"
    gen_s = time.perf_counter() - t0
    cfg = TrainConfig(seed=args.seed, uses_intended=not args.no_intended, threads=min(2, args.threads))
    if args.epochs is not None:
        cfg.epochs = args.epochs
    if args.batch_size is not None:
        if args.batch_size < 1:
            raise InputError(f"--batch-size must be >= 1, got {args.batch_size}")
        cfg.batch_size = args.batch_size
    model, history = train(ds, cfg)
    stats = ds.deviation_stats()
    metadata = {
        "train_config": cfg.to_dict(),
        "dataset": {
            "hash": ds.hash,
            "source": ds.source,
            "description": data_desc,
            "config": ds.config,
            "stats": stats,
        },
        "train_drones": int(ds.max_drones),
        "averaging_rounds": 3,
        "history": history,
        "training_seconds": history["seconds"],
        "generation_seconds": gen_s,
        "metrics": {},
    }
    # write the model before the (long) evaluation, then again with the metrics
    export_model(model, out, metadata)
    save_loss_curve(history, png)
    metrics = metadata["metrics"]
    if args.test_sequences > 0:
        test = held_out_sim(args.test_sequences, progress=True)
        r = evaluate(model, model.config(), test)
        metrics["sim_held_out"] = {
            "dataset_hash": test.hash,
            "sequences": test.num_sequences,
            "results": r,
            "in_wind_ade_reduction": improvement(r),
        }
        print(report(r, f"held-out simulated set ({test.num_sequences} sequences, seed 1000003)"))
    if not args.no_real:
        from windres.predict.real_flights import default_root, load_real_flights

        if default_root().is_dir():
            real = load_real_flights()
            r = evaluate(model, model.config(), real)
            metrics["real_flights"] = {
                "dataset_hash": real.hash,
                "windows": real.num_sequences,
                "results": r,
                "in_wind_ade_reduction": improvement(r),
            }
            print(report(r, f"real flights (Neural-Swarm, {real.num_sequences} windows)"))
    export_model(model, out, metadata)
    archive = f", {out.with_suffix('.pt2').name}" if out.with_suffix(".pt2").exists() else ""
    print(
        f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB){archive}, {meta_path.name}, {png.name}; "
        f"trained {cfg.epochs} epochs in {history['seconds']:.0f} s (best epoch {history['best_epoch']})"
    )
    return 0
