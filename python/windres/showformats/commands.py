"""The show formats' side of `windres export` and `windres import`: their options and what they do
once the plan (or the show) is read. Kept apart from the verbs' own checks so each stays short."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from windres.errors import InputError

EXPORT_FORMATS = ("skyc",)
IMPORT_FORMATS = ("skyc",)


def add_export_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("show formats (skyc)")
    g.add_argument("--title", default=None, help="skyc: the show's title (default: windres plan: N drones)")
    g.add_argument("--environment", choices=("indoor", "outdoor"), default="indoor",
                   help="skyc: the show's environment type (default indoor)")


def export_show(plan, args: argparse.Namespace) -> int:
    """`windres export PLAN --format skyc show.skyc`."""
    from windres.cli.common import output_path
    from windres.showformats.skyc import export_skyc

    for flag, given in (("--embed-hold", args.embed_hold), ("--refit", args.refit)):
        if given:
            raise InputError(f"{flag} applies to the crazyswarm and poly4d formats, not {args.format}")
    out = output_path(args.dir, args.force)
    if out.is_dir():
        raise InputError(f"{out} is a directory; give the .skyc file to write")
    report = export_skyc(plan, out, title=args.title, environment=args.environment)
    if report.split_pieces:
        print(f"{report.split_pieces} pieces of degree > 3 split into cubic segments, max error "
              f"{report.max_split_error * 1000:.3f} mm", file=sys.stderr)
    print(f"wrote {report.drones} drones ({report.segments} segments) to {out}")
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
