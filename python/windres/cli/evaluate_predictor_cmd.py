"""`windres evaluate-predictor`: ADE / FDE of the deviation predictor on a held-out simulated set
and on the real Neural-Swarm flights, next to the nominal-line and constant-velocity baselines."""

from __future__ import annotations

import json
from pathlib import Path

from windres.errors import InputError


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "evaluate-predictor",
        help="ADE/FDE of the deviation predictor vs. nominal-line and constant-velocity baselines",
        description="Evaluate a deviation predictor (default: the shipped one) on a held-out simulated set "
        "and on real Neural-Swarm flights (default: the trimmed copy shipped with windres).",
    )
    p.add_argument("--model", default=None, help="model file (.pt or .pt2); default: the shipped model")
    p.add_argument(
        "--observed-only",
        action="store_true",
        help="with the shipped models: the paper's variant that reads only the observation",
    )
    p.add_argument(
        "--sim-only",
        action="store_true",
        help="with the shipped models: the simulation-only model instead of the one fitted on real flights",
    )
    p.add_argument("--test-data", default=None, help="held-out simulated dataset (.npz); default: generate one")
    p.add_argument("--sequences", type=int, default=100, help="held-out sequences to generate (default 100)")
    p.add_argument("--seed", type=int, default=1_000_003, help="seed of the generated held-out set (default 1000003)")
    p.add_argument(
        "--real-data",
        default=None,
        help="folder of Neural-Swarm flight logs, cfXX_NN.csv at any depth "
        "(default: $WINDRES_REAL_FLIGHTS, else the shipped copy)",
    )
    p.add_argument("--no-real", action="store_true", help="skip the real flights")
    p.add_argument("--json", default=None, help="also write the results to this JSON file")
    p.add_argument("--force", action="store_true", help="overwrite the --json file")
    p.set_defaults(run=run)


def run(args) -> int:
    if args.json and Path(args.json).exists() and not args.force:
        raise InputError(f"{args.json} already exists; pass --force to overwrite it")
    if args.sequences < 1:
        raise InputError(f"--sequences must be >= 1, got {args.sequences}")
    from windres.errors import require

    torch = require("torch", "predict")
    torch.set_num_threads(2)
    from windres.predict.dataset import DeviationDataset
    from windres.predict.evaluation import evaluate, held_out_sim, improvement, report
    from windres.predict.predictor import DeviationPredictor

    trained_on = "sim" if args.sim_only or args.observed_only else "real"
    pred = (
        DeviationPredictor.load(args.model)
        if args.model
        else DeviationPredictor.load_default(not args.observed_only, trained_on=trained_on)
    )
    meta = pred.metadata["model"]
    label = "model (intended path)" if pred.uses_intended else "model (observed only)"
    out = {"model": str(args.model or "shipped"), "uses_intended": pred.uses_intended}
    if args.test_data:
        test = DeviationDataset.load(args.test_data)
        desc = f"{args.test_data}"
    else:
        test = held_out_sim(args.sequences, args.seed)
        desc = f"generated, {args.sequences} sequences, seed {args.seed}"
    r = evaluate(pred.module, meta, test, label)
    print(report(r, f"held-out simulated set ({desc}), ADE/FDE in metres", label))
    out["sim_held_out"] = {"results": r, "in_wind_ade_reduction": improvement(r, label), "dataset_hash": test.hash}
    if not args.no_real:
        from windres.predict.real_flights import default_root, load_real_flights

        root = Path(args.real_data) if args.real_data else default_root()
        if not root.is_dir():
            raise InputError(f"real-flight folder not found: {root} (use --real-data or --no-real)")
        real = load_real_flights(root)
        r = evaluate(pred.module, meta, real, label)
        print()
        print(report(r, f"real flights (Neural-Swarm, {real.num_sequences} swap windows), ADE/FDE in metres", label))
        out["real_flights"] = {"results": r, "in_wind_ade_reduction": improvement(r, label), "dataset_hash": real.hash}
        seen = fitted_flights(pred.metadata, real)
        out["real_flights"]["fitted_on"] = seen
        if seen:
            print(in_sample_note(pred.metadata, seen))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2) + "\n")
    return 0


def fitted_flights(metadata: dict, real) -> list[str]:
    """The flights of `real` the model was fitted or trained on (by name, or all of them where the
    data set is the one the model's metadata records)."""
    from windres.predict.flight_cv import flight_of_windows

    data = metadata.get("dataset", {})
    if data.get("source") != "neural-swarm":
        return []
    flights = sorted(set(flight_of_windows(real).tolist()))
    if data.get("hash") == real.hash:
        return flights
    return sorted(set(flights) & set(data.get("flights", [])))


def in_sample_note(metadata: dict, seen: list[str]) -> str:
    cv = metadata.get("metrics", {}).get("real_flights_cross_validation", {})
    note = f"  note: the model was fitted on {len(seen)} of these flights, so these figures are in-sample"
    if "in_wind_ade_reduction" in cv:
        kind = "nested cross-validation" if cv.get("nested") else "cross-validation"
        note += (
            f"; on flights it was not fitted on ({kind} by flight, in its metadata) it is "
            f"{100 * cv['in_wind_ade_reduction']:.1f} % below the better baseline in the wind"
        )
    return note
