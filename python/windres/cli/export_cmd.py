"""`windres export PLAN --format crazyswarm|poly4d DIR`: per-drone Crazyflie trajectories."""

from __future__ import annotations

import argparse
import sys

from windres.cli.flight_gate import add_limits_option, require_valid
from windres.showformats.commands import EXPORT_FORMATS, add_export_options, export_show


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "export",
        help="export a plan as Crazyflie trajectories (Crazyswarm CSV or Poly4D binary)",
        description="Write one trajectory file per drone into DIR, checked against the Crazyflie trajectory memory "
        "(4096 bytes = 31 pieces), plus start_times.yaml (the show time each trajectory starts at).",
    )
    p.add_argument("plan", help="plan JSON")
    p.add_argument("dir", help="output directory (must be empty or new, unless --force); for skyc, the show file")
    p.add_argument(
        "--format",
        choices=("crazyswarm", "poly4d") + EXPORT_FORMATS,
        default="crazyswarm",
        help="crazyswarm: uav_trajectories CSV (33 columns); poly4d: the bytes uploaded to the drone; "
        "skyc: a Skybrush compiled show file; crazyswarm2: a Crazyswarm2 folder (docs/show-tools.md)",
    )
    p.add_argument(
        "--embed-hold",
        action="store_true",
        help="prepend a hover piece lasting each drone's start time (all start at show time 0)",
    )
    p.add_argument("--refit", action="store_true", help="refit drones whose trajectory does not fit the memory")
    p.add_argument("--tolerance", type=float, default=0.01, help="largest refit error accepted, m (default 0.01)")
    p.add_argument("--force", action="store_true", help="write into a directory that already has files")
    add_limits_option(p)
    add_export_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from windres.crazyflie.export import export_plan
    from windres.timed_plan import TimedPlan

    plan = TimedPlan.load(args.plan)
    require_valid(plan, args.plan, "export", args.limits)  # every format: nothing unflyable is written
    if args.format in EXPORT_FORMATS:
        return export_show(plan, args)
    paths, reports = export_plan(
        plan,
        args.dir,
        args.format,
        force=args.force,
        embed_hold=args.embed_hold,
        allow_refit=args.refit,
        tolerance=args.tolerance,
    )
    for r in reports:
        if r.n_pieces_out != r.n_pieces_in:
            print(
                f"drone {r.drone}: refit {r.n_pieces_in} -> {r.n_pieces_out} pieces, max error {r.max_error:.4f} m",
                file=sys.stderr,
            )
    print(f"wrote {len(paths) - 1} {args.format} trajectories and {paths[-1].name} to {args.dir}")
    return 0
