"""Options shared by several CLI verbs, and safe output-file handling."""

from __future__ import annotations

import argparse
from pathlib import Path

from windres.errors import InputError
from windres.options import ASSIGNMENTS, AUTO_SWAP_MAX, METHODS, MODES


def add_planning_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--profile",
        default="crazyflie21",
        help="built-in profile name or a .yaml/.json profile file (default: crazyflie21)",
    )
    p.add_argument(
        "--cell",
        type=float,
        default=None,
        help="reservation grid cell size in metres (default: a fifth of the formations' least spacing, 0.1-1 m)",
    )
    p.add_argument(
        "--dt",
        type=float,
        default=None,
        help="reservation grid time step in seconds (default: one cell at the profile's top speed, 0.1-1 s)",
    )
    p.add_argument(
        "--mode",
        choices=MODES,
        default="auto",
        help="auto: full compatibility except for the pairs whose own poses put one drone in the other's wind "
        "(default); full: no safety buffer ever enters another's wind buffer; partial: safety buffers only",
    )
    p.add_argument(
        "--assign",
        choices=ASSIGNMENTS,
        default="bottleneck",
        help="bottleneck: least makespan of straight flights (default); hungarian: least sum of squared "
        "distances (CAPT); identity: drone i to goal row i",
    )
    p.add_argument(
        "--no-detours",
        action="store_true",
        help="refuse a transition that start times alone cannot solve instead of detouring drones",
    )
    p.add_argument(
        "--no-smooth",
        action="store_true",
        help="no smooth trajectories: where start times cannot help, only rest-to-rest detours (the sequential "
        "construction); where straight flights with start times end late, those all the same",
    )
    p.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="schedule: Algorithm 1 on the assignment; swap: Algorithm 2, goal swapping from it; auto (default): "
        f"swap for interchangeable drones (--assign other than identity) up to {AUTO_SWAP_MAX} drones, else schedule",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed of the schedule search (default 0)")
    p.add_argument("--k-max", type=int, default=200, help="swaps without improvement before a restart (default 200)")
    p.add_argument("--restarts", type=int, default=8, help="random restarts of the schedule search (default 8)")
    p.add_argument("--arena", default=None, help="xmin,ymin,zmin,xmax,ymax,zmax: every pose must lie inside")
    p.add_argument(
        "--predict",
        action="store_true",
        help="with --mode partial: reserve drones that enter a wind buffer along their predicted "
        "deviated flights (needs torch)",
    )
    p.add_argument(
        "--exact-interval",
        type=float,
        default=0.02,
        help="refine grid delays with exact geometry over intervals of this many seconds (default 0.02; "
        "0: tiles only, as in the paper)",
    )


def planning_kwargs(args) -> dict:
    return dict(
        method=args.method,
        mode=args.mode,
        assign=args.assign,
        cell=args.cell,
        dt=args.dt,
        k_max=args.k_max,
        restarts=args.restarts,
        exact_interval=args.exact_interval,
        predict=args.predict,
        detours=not args.no_detours,
        smooth=not args.no_smooth,
    )


def check_outputs(paths, force: bool) -> None:
    """output_path for each given path (None: not asked for), before any work is done."""
    for path in paths:
        if path:
            output_path(path, force)


def output_path(path: str, force: bool) -> Path:
    """Refuse to overwrite a user's file unless asked (--force)."""
    p = Path(path)
    if p.exists() and not force:
        raise InputError(f"{p} already exists; pass --force to overwrite it")
    if not p.parent.exists():
        raise InputError(f"output folder {p.parent} does not exist")
    return p
