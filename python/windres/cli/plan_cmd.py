"""windres plan START.csv GOAL.csv -o plan.json"""

from __future__ import annotations

from windres.cli.common import add_planning_options, output_path, planning_kwargs
from windres.cli.progress import StageProgress


def register(sub) -> None:
    p = sub.add_parser(
        "plan",
        help="plan a formation transition (start times of straight flights, detours where needed)",
        description="Plan a valid, short transition from the formation in START.csv to the one in GOAL.csv.",
    )
    p.add_argument("start_csv", metavar="START.csv", help="start positions: header x,y,z, one row per drone (m)")
    p.add_argument("goal_csv", metavar="GOAL.csv", help="goal positions: header x,y,z, one row per drone (m)")
    p.add_argument(
        "-o", "--output", required=True, metavar="plan.json", help="plan file to write (docs/plan-format.md)"
    )
    p.add_argument("--force", action="store_true", help="overwrite the output file if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar (there is none when stderr is not a terminal)")
    add_planning_options(p)
    p.set_defaults(run=run)


def run(args) -> int:
    import windres
    from windres.planner import PLAN_STAGES

    out = output_path(args.output, args.force)
    problem = windres.Problem.from_csv(args.start_csv, args.goal_csv, profile=args.profile, arena=args.arena)
    progress = StageProgress([*PLAN_STAGES, "validating", "writing the plan"], enabled=False if args.quiet else None)
    try:
        plan = windres.plan(problem, seed=args.seed, progress=progress, **planning_kwargs(args))
        progress("validating")
        report = windres.validate(plan)
        if not report.valid:  # Theorem 1 guarantees this never happens; refuse to write a bad plan
            raise RuntimeError(f"internal error: planned schedule fails validation ({report.first_violation})")
        progress("writing the plan")
        plan.save(out)
    except BaseException:
        progress.close(completed=False)
        raise
    progress.close()
    info = plan.extra["planner"]
    used = info.get("assignment_used") or args.assign
    flown = (
        "" if used == args.assign else f", the {used} one flown: it planned shorter or where the other found no room"
    )
    head = (
        f"planned {problem.n} drones ({args.mode} compatibility, {args.assign} assignment{flown}): "
        f"makespan {plan.makespan:.2f} s, lower bound {info['lower_bound']:.2f} s, "
    )
    if info.get("smooth"):
        print(
            head
            + f"smooth trajectories over one {info['smooth']['horizon']:.2f} s horizon ("
            + _refined_from(info)
            + _why_smooth(info["smooth"])
            + f"), {len(info['detoured_drones'])} detoured from their lines; wrote {out}"
        )
    else:
        print(
            head + f"{int((plan.start_times > 0).sum())} drones delayed, {len(info['detoured_drones'])} detoured, "
            f"{len(info['parked_drones'])} parked on the way; wrote {out}"
        )
    print(f"grid: {info['grid']}")
    if "swaps_tried" in info:
        print(
            f"goal swapping (Algorithm 2): {info['swaps_kept']} of {info['swaps_tried']} trades kept, "
            f"makespan {info['makespan_before_swaps']:.2f} s before them"
        )
    print_relaxed(plan.relaxed)
    return 0


def _refined_from(info: dict) -> str:
    """'refined from X s; ' where a shorter horizon than the first valid one was kept, else ''
    (horizons are tried as multiples of the slowest straight flight, the plan's lower bound)."""
    first = next((factor for factor, outcome in info["smooth"]["tried"] if outcome == "valid"), None)
    if first is None or first * info["lower_bound"] <= info["smooth"]["horizon"] + 1e-9:
        return ""
    return f"refined from {first * info['lower_bound']:.2f} s; "


def _why_smooth(smooth: dict) -> str:
    straight = smooth.get("straight_makespan")
    if straight is None:
        return "start times could not order straight flights"
    return f"straight flights with start times took {straight:.2f} s"


def print_relaxed(relaxed: list, shown: int = 10) -> None:
    """The pairs held to partial compatibility, and why (auto mode)."""
    if not relaxed:
        return
    print(f"{len(relaxed)} pairs held to partial compatibility (their own poses allow no other):")
    for r in relaxed[:shown]:
        print(f"  drones {r['drones'][0]} and {r['drones'][1]}: {r['reason']}")
    if len(relaxed) > shown:
        print(f"  ... and {len(relaxed) - shown} more (the plan file lists them all)")
