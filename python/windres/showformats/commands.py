"""The show formats' side of `windres export` and `windres import`: their options and what they do
once the plan (or the show) is read. Kept apart from the verbs' own checks so each stays short."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from windres.errors import InputError

EXPORT_FORMATS = ("skyc", "crazyswarm2")
IMPORT_FORMATS = ("skyc",)


def add_export_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("show formats (skyc, crazyswarm2)")
    g.add_argument("--title", default=None, help="skyc: the show's title (default: windres plan: N drones)")
    g.add_argument(
        "--environment",
        choices=("indoor", "outdoor"),
        default="indoor",
        help="skyc: the show's environment type (default indoor)",
    )
    g.add_argument(
        "--swarm",
        default=None,
        metavar="FILE",
        help="crazyswarm2: radio URI per drone, a swarm file as windres fly reads (default "
        "radio://R/80/2M/E7E7E7E7XX, XX the robot number in hex, 15 drones per radio R)",
    )


def export_show(plan, args: argparse.Namespace) -> int:
    """`windres export PLAN --format skyc show.skyc` or `--format crazyswarm2 DIR`."""
    if args.embed_hold:
        raise InputError(f"--embed-hold applies to the crazyswarm and poly4d formats, not {args.format}")
    if args.format == "skyc":
        return _export_skyc(plan, args)
    return _export_crazyswarm2(plan, args)


def _export_skyc(plan, args: argparse.Namespace) -> int:
    from windres.cli.common import output_path
    from windres.showformats.skyc import export_skyc

    if args.refit or args.swarm:
        raise InputError(f"{'--refit' if args.refit else '--swarm'} does not apply to the skyc format")
    out = output_path(args.dir, args.force)
    if out.is_dir():
        raise InputError(f"{out} is a directory; give the .skyc file to write")
    report = export_skyc(plan, out, title=args.title, environment=args.environment)
    if report.split_pieces:
        print(
            f"{report.split_pieces} pieces of degree > 3 split into cubic segments, max error "
            f"{report.max_split_error * 1000:.3f} mm",
            file=sys.stderr,
        )
    print(f"wrote {report.drones} drones ({report.segments} segments) to {out}")
    return 0


def _export_crazyswarm2(plan, args: argparse.Namespace) -> int:
    from windres.showformats import crazyswarm2

    uris = crazyswarm2.load_uris(args.swarm, plan.n) if args.swarm else None
    paths, reports = crazyswarm2.export_crazyswarm2(
        plan, args.dir, force=args.force, uris=uris, allow_refit=args.refit, tolerance=args.tolerance
    )
    for r in reports:
        if r.n_pieces_out != r.n_pieces_in:
            print(
                f"drone {r.drone}: refit {r.n_pieces_in} -> {r.n_pieces_out} pieces, max error {r.max_error:.4f} m",
                file=sys.stderr,
            )
    body = plan.profile.get("body", {}) if isinstance(plan.profile, dict) else {}
    stacked = crazyswarm2.shared_ground_points(plan, 2 * float(body.get("radius", 0.05)))
    if stacked:
        i, j = stacked[0]
        print(
            f"warning: {len(stacked)} pairs of drones start above one another (first: drones {i} and {j}); they "
            "cannot take off vertically from the ground below their starts",
            file=sys.stderr,
        )
    n_csv = sum(1 for p in paths if p.suffix == ".csv")
    print(f"wrote crazyflies.yaml, show.yaml, fly_show.py and {n_csv} trajectories to {args.dir}")
    return 0


def import_format(source: str, fmt: str) -> str:
    """The import format: as given, or `skyc` for a file and `crazyswarm` for a directory."""
    if fmt != "auto":
        return fmt
    return "crazyswarm" if Path(source).is_dir() else "skyc"


def import_show(args: argparse.Namespace) -> int:
    """`windres import show.skyc -o plan.json`: nothing is written unless the whole show reads."""
    from windres.showformats.skyc import read_skyc

    if args.start_time:
        raise InputError("--start-time applies to a directory of Crazyswarm CSV files; a .skyc show has its times")
    if Path(args.output).exists() and not args.force:
        raise InputError(f"{args.output} already exists; pass --force to overwrite it")
    plan = read_skyc(args.dir, profile=args.profile)
    plan.save(args.output, overwrite=args.force)
    print(f"imported {plan.n} drones from {args.dir}, makespan {plan.makespan:.3f} s -> {args.output}")
    return 0
