"""windres view plan.json -o plan.html | windres view run.csv [--plan plan.json] -o run.html"""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    p = sub.add_parser(
        "view",
        help="write an interactive 3D page of a plan or a simulator run (one self-contained HTML file)",
        description="Drones coloured by state (waiting, flying, arrived), with play / pause and a time slider; "
        "wind-buffer entries, collisions and the closest approaches are marked. The page embeds "
        "plotly.js and opens without a network.",
    )
    p.add_argument("input", metavar="plan.json|run.csv", help="a plan, or the trajectory CSV of windres simulate")
    p.add_argument("-o", "--output", required=True, metavar="page.html")
    p.add_argument(
        "--plan",
        default=None,
        metavar="plan.json",
        help="for a run: the plan it flew, to show each drone's deviation from it and its states",
    )
    p.add_argument(
        "--frames", type=int, default=None, help="animation frames (2..500; default one per 0.1 s, at most 120)"
    )
    p.add_argument("--approaches", type=int, default=5, help="closest approaches to mark (default 5)")
    p.add_argument("--no-check", action="store_true", help="plans: skip the validation that finds wind entries")
    p.add_argument("--force", action="store_true", help="overwrite the output file if it exists")
    p.set_defaults(run=run)


def run(args) -> int:
    from windres.cli.common import output_path
    from windres.errors import InputError
    from windres.timed_plan import TimedPlan
    from windres.viewer.page import write_html
    from windres.viewer.scene import scene_from_plan, scene_from_run

    out = output_path(args.output, args.force)
    if args.approaches < 0:
        raise InputError(f"--approaches must be >= 0, got {args.approaches}")
    source = Path(args.input)
    if source.suffix.lower() == ".csv":
        plan = TimedPlan.load(args.plan) if args.plan else None
        scene = scene_from_run(source, plan, args.frames, args.approaches, title=f"{source.name}: simulated run")
    else:
        if args.plan:
            raise InputError("--plan goes with a run CSV; the input is already a plan")
        plan = TimedPlan.load(source)
        scene = scene_from_plan(plan, args.frames, not args.no_check, args.approaches, title=f"{source.name}")
    size = write_html(scene, out)
    print(f"wrote {out} ({size / 1e6:.1f} MB, {scene.n} drones, {len(scene.times)} frames)")
    return 0
