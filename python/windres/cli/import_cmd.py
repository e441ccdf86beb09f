"""`windres import DIR -o PLAN`: a directory of Crazyswarm CSV trajectories as a windres plan."""

from __future__ import annotations

import argparse

from windres.showformats.commands import IMPORT_FORMATS, import_format, import_show


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "import",
        help="import a directory of Crazyswarm CSV trajectories as a plan",
        description="Drone i is the i-th *.csv of DIR in natural name order. Start times: --start-time options, "
        "else DIR/start_times.yaml (written by windres export), else 0.",
    )
    p.add_argument("dir", help="directory of uav_trajectories CSV files, or a .skyc show file")
    p.add_argument(
        "--format",
        choices=("auto", "crazyswarm") + IMPORT_FORMATS,
        default="auto",
        help="auto (default): crazyswarm for a directory, skyc for a file (a Skybrush compiled show)",
    )
    p.add_argument("-o", "--output", required=True, help="plan JSON to write")
    p.add_argument(
        "--start-time",
        action="append",
        default=[],
        metavar="FILE=SECONDS",
        help="start time of one file (repeatable), e.g. --start-time cf3.csv=2.5",
    )
    p.add_argument(
        "--profile",
        default="crazyflie21",
        help="drone profile to embed (built-in name or YAML/JSON file; default crazyflie21), used by "
        "windres validate / simulate",
    )
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from windres.cli.flight_gate import note_feasibility
    from windres.crazyflie.importer import import_dir, parse_start_time_option

    if import_format(args.dir, args.format) in IMPORT_FORMATS:
        return import_show(args)
    times = dict(parse_start_time_option(s) for s in args.start_time)
    plan = import_dir(args.dir, times, profile=args.profile)
    plan.save(args.output, overwrite=args.force)
    note_feasibility(plan, args.output)
    print(f"imported {plan.n} trajectories, makespan {plan.makespan:.3f} s -> {args.output}")
    return 0
