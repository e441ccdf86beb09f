"""windres validate plan.json"""

from __future__ import annotations

from windres.options import MODES

SHOWN = 10  # lines of each section before "... and N more"


def register(sub) -> None:
    p = sub.add_parser(
        "validate",
        help="check that a plan can be flown as written and keeps its drones apart",
        description="Check every drone's trajectory (consistent with its start and goal, continuous, "
        "finite, inside the arena, within the profile's limits), then reserve every drone's "
        "footprint at its start time and report incompatible pairs. Exit code 0: valid; "
        "1: not valid.",
    )
    p.add_argument("plan", metavar="plan.json")
    p.add_argument(
        "--mode",
        choices=MODES,
        default=None,
        help="compatibility to check (default: the plan's mode; auto allows wind entries only between the "
        "plan's relaxed pairs)",
    )
    p.add_argument(
        "--limits",
        choices=("on", "off"),
        default="on",
        help="on: speeds and accelerations within the profile's limits (default); off: geometry only "
        "(for imported trajectories flown beyond the profile's conservative settings)",
    )
    p.add_argument(
        "--for-fly",
        action="store_true",
        help="also check that every drone's pieces fit the Crazyflie trajectory memory (4096 bytes = 31 "
        "pieces), as `windres fly` and `windres export` without --refit need",
    )
    p.set_defaults(run=run)


def run(args) -> int:
    import windres
    from windres.crazyflie.poly4d import MEMORY_BYTES

    plan = windres.TimedPlan.load(args.plan)
    report = windres.validate(
        plan, args.mode, limits=args.limits == "on", memory_bytes=MEMORY_BYTES if args.for_fly else None
    )
    status = "VALID" if report.valid else "INVALID"
    print(
        f"{status} ({report.mode} compatibility): {plan.n} drones, makespan {plan.makespan:.2f} s, "
        f"{len(report.violations)} incompatible pairs, {len(report.wind_entries)} wind entries, "
        f"{len(report.feasibility)} feasibility problems"
    )
    print_safety(report)
    print_feasibility(report, plan, args)
    return 0 if report.valid else 1


def print_safety(report) -> None:
    """Collisions and wind entries (and, in auto mode, the relaxed pairs that allow them)."""
    from windres.cli.plan_cmd import print_relaxed

    if not report.safety_checked:
        print("safety: not checked (a trajectory is not finite or too far from flyable for its buffers to be placed)")
        return
    print(
        f"safety: {'ok' if report.safe else 'FAILED'} ({report.method} check): {len(report.violations)} incompatible "
        f"pairs, {len(report.wind_entries)} wind entries allowed, {len(report.relaxed)} relaxed pairs"
    )
    _print_lines(report.violations)
    if report.mode == "auto":
        print_relaxed(report.relaxed)


def print_feasibility(report, plan, args) -> None:
    """Consistency, continuity, limits (and memory with --for-fly), each with its problems."""
    checked = (
        ["consistency", "continuity"]
        + (["limits"] if report.limits_checked else [])
        + (["memory"] if args.for_fly else [])
    )
    skipped = "" if report.limits_checked else "; limits not checked (--limits off: geometry only)"
    print(f"feasibility: {'ok' if report.feasible else 'FAILED'} ({', '.join(checked)} checked{skipped})")
    for category in checked:
        found = [f for f in report.feasibility if f.category == category]
        if found:
            drones = len({f.drone for f in found})
            print(f"  {category}: {len(found)} problems on {drones} drones")
            _print_lines(found, indent="    ")
    if any(f.category == "limits" for f in report.feasibility) and plan.method == "imported":
        print(
            "  these imported trajectories exceed the plan profile's limits (conservative show settings); "
            "`--limits off` checks geometry only"
        )


def _print_lines(items, indent: str = "  ") -> None:
    for item in items[:SHOWN]:
        print(f"{indent}{item}")
    if len(items) > SHOWN:
        print(f"{indent}... and {len(items) - SHOWN} more")
