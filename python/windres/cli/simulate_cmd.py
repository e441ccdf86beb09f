"""windres simulate plan.json [--wind on|off] -o run.csv
windres simulate --controller im|bvc|apf START.csv GOAL.csv -o run.csv"""

from __future__ import annotations

import math
from pathlib import Path

from windres.cli.common import output_path
from windres.errors import InputError


def register(sub) -> None:
    p = sub.add_parser(
        "simulate",
        help="fly a plan or a reactive baseline (IM, BVC, APF) in the downwash simulator",
        description="Simulate a timed plan (plan.json) or a reactive baseline from START.csv to GOAL.csv with the "
        "calibrated downwash model; writes the trajectories (CSV) and the metrics (JSON) and prints a summary.",
    )
    p.add_argument(
        "inputs", nargs="+", metavar="FILE", help="plan.json (controller plan) or START.csv GOAL.csv (im, bvc, apf)"
    )
    p.add_argument(
        "--controller",
        choices=("plan", "im", "bvc", "apf"),
        default="plan",
        help="plan: execute the plan's start times and trajectories (default); im: intersection management; "
        "bvc: buffered Voronoi cells (Crazyflie firmware rule); apf: artificial potential fields",
    )
    p.add_argument("--wind", choices=("on", "off"), default="on", help="downwash between drones (default on)")
    p.add_argument("-o", "--output", required=True, metavar="run.csv", help="trajectories: t,drone,x,y,z,vx,vy,vz")
    p.add_argument("--metrics", metavar="run.json", default=None, help="metrics file (default: the output with .json)")
    p.add_argument("--profile", default=None, help="profile name or file (default: the plan's, or crazyflie21)")
    p.add_argument("--dt", type=float, default=0.01, help="simulation step in seconds (default 0.01)")
    p.add_argument("--max-time", type=float, default=None, help="time-out in simulated seconds")
    p.add_argument("--noise", type=float, default=0.0, help="white acceleration noise, m/s^2 per axis (default 0)")
    p.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    p.add_argument("--tolerance", type=float, default=0.1, help="goal tolerance for the makespan, m (default 0.1)")
    p.add_argument(
        "--threads",
        type=int,
        default=0,
        help="threads that share each step (default 0: automatic); the run is the same for any count",
    )
    p.add_argument(
        "--option",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="controller option, e.g. sidestep_threshold=0 (bvc), k_repulse=0.5 (apf), lookahead_scale=2 (im)",
    )
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument(
        "--strict",
        action="store_true",
        help="exit with status 1 when the run had a collision, a deadlock or a time-out",
    )
    p.set_defaults(run=run)


def _options(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        try:
            if not sep or not key:
                raise ValueError
            out[key.strip()] = float(value)
        except ValueError:
            raise InputError(f"--option expects KEY=NUMBER, got {item!r}") from None
    return out


def run(args) -> int:
    from windres.sim import simulate

    for name, value in (("--dt", args.dt), ("--tolerance", args.tolerance)):
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"{name} must be > 0, got {value}")
    out = output_path(args.output, args.force)
    metrics = output_path(args.metrics or str(Path(args.output).with_suffix(".json")), args.force)
    if out.resolve() == metrics.resolve():
        raise InputError("the metrics file must differ from the trajectory file")
    common = dict(
        wind=args.wind == "on",
        dt=args.dt,
        max_time=args.max_time,
        noise_std=args.noise,
        seed=args.seed,
        goal_tolerance=args.tolerance,
        threads=args.threads,
    )
    if args.controller == "plan":
        if len(args.inputs) != 1:
            raise InputError("controller plan takes one plan.json (use --controller im|bvc|apf for START.csv GOAL.csv)")
        if args.option:
            raise InputError("--option applies to the im, bvc and apf controllers only")
        res = simulate(args.inputs[0], controller="plan", profile=args.profile, **common)
    else:
        if len(args.inputs) != 2:
            raise InputError(f"controller {args.controller} takes START.csv GOAL.csv")
        res = simulate(
            args.inputs[0],
            args.inputs[1],
            controller=args.controller,
            profile=args.profile,
            options=_options(args.option),
            **common,
        )
    res.to_csv(out)
    res.to_json(metrics)
    print(res.summary())
    print(f"wrote {out} and {metrics}")
    return 1 if args.strict and (res.collision_count or res.deadlock or res.timed_out) else 0
