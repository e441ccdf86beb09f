"""windres plot plan.json -o plan.png"""

from __future__ import annotations

from windres.cli.common import output_path


def register(sub) -> None:
    p = sub.add_parser("plot", help="draw a plan (top view and heights over time) as PNG")
    p.add_argument("plan", metavar="plan.json")
    p.add_argument("-o", "--output", required=True, metavar="plan.png")
    p.add_argument("--force", action="store_true", help="overwrite the output file if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    import windres
    from windres.viz import plot_plan

    out = output_path(args.output, args.force)
    plan = windres.TimedPlan.load(args.plan)
    plot_plan(plan, out, title=f"{args.plan}: {plan.n} drones")
    print(f"wrote {out}")
    return 0
