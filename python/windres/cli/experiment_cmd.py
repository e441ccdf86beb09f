"""windres experiment [--experiment 1|2] [--drones 5,10,15,20] [--trials N] [--seed S] [--workers W] -o DIR"""

from __future__ import annotations

import time
from pathlib import Path

from windres.errors import InputError


def register(sub) -> None:
    p = sub.add_parser(
        "experiment",
        help="reproduce the paper's experiments in the simulator (windres variants vs IM, BVC, APF)",
        description="Run the paper's Experiment 1 (random formations in a 5 m x 5 m x 3 m arena) or Experiment 2 "
        "(six drones in a 3 m x 3 m x 2 m room) in the downwash simulator: the four windres variants (EWF: entering "
        "wind fields, GW: goal swapping) and the IM, BVC and APF baselines on the same seeded scenarios. Writes "
        "DIR/results.csv (one row per run), DIR/summary.csv, DIR/makespan.png and prints a summary table.",
    )
    p.add_argument(
        "--experiment", default="1", metavar="1|2", help="1: 5x5x3 m arena (default); 2: small room, 6 drones"
    )
    p.add_argument(
        "--drones",
        default=None,
        metavar="N,N,...",
        help="drone counts (default: 5,10,15,20,25 for experiment 1, 6 for experiment 2)",
    )
    p.add_argument(
        "--trials", default=None, metavar="N", help="scenarios per drone count (default 5; 10 for experiment 2)"
    )
    p.add_argument("--seed", default="0", metavar="S", help="seed of the scenarios and planners (default 0)")
    p.add_argument("--workers", default="2", metavar="W", help="worker processes (default 2)")
    p.add_argument(
        "--methods",
        default=None,
        metavar="M,M,...",
        help="subset of wr,wr-gw,wr-ewf,wr-ewf-gw,im,bvc,apf (default: these seven), plus wr-ewf-pred, "
        "wr-ewf-gw-pred (partial mode with the deviation predictor; needs torch, slow)",
    )
    p.add_argument(
        "--poses",
        default="spaced",
        metavar="spaced|clear",
        help="spaced: random poses 0.35 m apart (default); clear: also no hovering drone in another's wind buffer",
    )
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder (created; must be empty)")
    p.add_argument(
        "--force", action="store_true", help="write into an existing non-empty folder (overwrites our files)"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--ray",
        action="store_true",
        help="run the scenarios as Ray tasks (ray.init(); RAY_ADDRESS selects a cluster; needs windres[ray])",
    )
    p.set_defaults(run=run)


def _int(name: str, value: str | None, minimum: int):
    if value is None:
        return None
    try:
        v = int(str(value).strip())
    except ValueError:
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r}") from None
    if v < minimum:
        raise InputError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return v


def _output_dir(path: str, force: bool) -> Path:
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise InputError(f"{out} is not empty; pass --force to write into it")
    if not out.exists():
        if not out.parent.exists():
            raise InputError(f"output folder's parent {out.parent} does not exist")
        out.mkdir()
    return out


def run(args) -> int:
    from windres.experiments import format_table, run_experiment, summarize, write_results, write_summary
    from windres.experiments.methods import parse_methods
    from windres.experiments.runner import parse_drones
    from windres.experiments.scenarios import setup

    experiment = _int("--experiment", args.experiment, 1)
    exp = setup(experiment)
    drones = parse_drones(args.drones) if args.drones is not None else exp.default_drones
    trials = _int("--trials", args.trials, 1)
    seed = _int("--seed", args.seed, 0)
    workers = _int("--workers", args.workers, 1)
    methods = parse_methods(args.methods)
    from windres.experiments.scenarios import POSES

    if args.poses not in POSES:
        raise InputError(f"--poses must be one of {', '.join(POSES)}, got {args.poses!r}")
    out = _output_dir(args.output, args.force)

    t0 = time.perf_counter()
    rows = run_experiment(
        experiment,
        drones,
        trials,
        seed,
        workers,
        methods,
        progress=not args.no_progress,
        poses=args.poses,
        use_ray=args.ray,
    )
    wall = time.perf_counter() - t0
    summary = summarize(rows)
    write_results(out / "results.csv", rows)
    write_summary(out / "summary.csv", summary)
    figure = None
    try:
        from windres.experiments.plotting import plot_makespan

        figure = plot_makespan(summary, out / "makespan.png", experiment)
    except ImportError as exc:  # matplotlib missing: results stay usable
        print(f"windres experiment: no figure ({exc})")
    trials_used = trials if trials is not None else exp.default_trials
    print(
        f"Experiment {experiment}: {exp.name}; n = {', '.join(map(str, drones))}; {trials_used} trials; "
        f"seed {seed}; poses {args.poses}; "
        f"wind on; {len(rows)} runs in {wall:.0f} s ({'Ray' if args.ray else f'{workers} workers'})"
    )
    print(format_table(summary))
    print(
        "makespan (common): mean ± std (s) over the scenarios every method completed (count); own mean: over the "
        "runs the method completed; success: reached every goal without a collision; max dev: largest "
        "distance from the nominal plan (windres); vs ref: mean makespan ratio to wr-ewf-gw on the scenarios both "
        "completed (count)"
    )
    print(f"wrote {out / 'results.csv'}, {out / 'summary.csv'}" + (f", {figure}" if figure else ""))
    return 0
