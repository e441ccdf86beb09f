"""windres validate plan.json"""
from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("validate", help="check a plan file for collisions and wind entries",
                       description="Reserve every drone's footprint at its start time; report incompatible pairs.")
    p.add_argument("plan", metavar="plan.json")
    p.add_argument("--mode", choices=("auto", "full", "partial"), default=None,
                   help="compatibility to check (default: the plan's mode; auto allows wind entries only between the "
                        "plan's relaxed pairs)")
    p.set_defaults(run=run)


def run(args) -> int:
    import windres
    from windres.cli.plan_cmd import print_relaxed

    plan = windres.TimedPlan.load(args.plan)
    report = windres.validate(plan, args.mode)
    status = "VALID" if report.valid else "INVALID"
    print(f"{status} ({report.mode} compatibility): {plan.n} drones, makespan {plan.makespan:.2f} s, "
          f"{len(report.violations)} incompatible pairs, {len(report.wind_entries)} wind entries")
    for v in report.violations[:10]:
        print(f"  {v}")
    if len(report.violations) > 10:
        print(f"  ... and {len(report.violations) - 10} more")
    if report.mode == "auto":
        print_relaxed(report.relaxed)
    return 0 if report.valid else 1
