"""windres demo: plan, validate and summarise a built-in 20-Crazyflie transition."""

from __future__ import annotations

import time

import numpy as np

from windres.cli.common import output_path


def register(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="plan and validate a built-in transition of 20 Crazyflies",
        description="20 Crazyflies take off from a pad grid and form a ring, each drone three slots "
        "round from its nearest one, in a 5 x 5 x 3 m room.",
    )
    p.add_argument("-o", "--output", default=None, metavar="plan.json", help="also write the auto-mode plan here")
    p.add_argument("--force", action="store_true", help="overwrite the output file if it exists")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(run=run)


def run(args) -> int:
    import windres
    from windres import _core
    from windres.formations import demo_scenario
    from windres.report import table
    from windres.timed_plan import pieces_of

    out = output_path(args.output, args.force) if args.output else None
    starts, goals, arena = demo_scenario()
    problem = windres.Problem(starts, goals, profile="crazyflie21", arena=arena)
    rows = []
    plans = {}
    for mode in ("auto", "partial"):
        t0 = time.perf_counter()
        plan = windres.plan(problem, seed=args.seed, mode=mode, assign="identity")
        elapsed = time.perf_counter() - t0
        report = windres.validate(plan, mode)
        plans[mode] = plan
        rows.append(
            [
                f"windres ({mode})",
                plan.makespan,
                plan.extra["planner"]["lower_bound"],
                int((plan.start_times > 0).sum()),
                len(plan.extra["planner"]["detoured_drones"]),
                len(report.violations),
                len(windres.validate(plan, "partial").wind_entries),
                "valid" if report.valid else "INVALID",
                f"{elapsed * 1000:.0f} ms",
            ]
        )
    # What a synchronised straight-line transition (everyone leaves at t = 0) would do, checked with
    # the buffers' exact geometry every 5 ms.
    sync = plans["auto"]
    limits = problem.profile.limits
    sync_plan = windres.TimedPlan(
        sync.starts,
        sync.goals,
        np.zeros(problem.n),
        [pieces_of(_core.StraightLineMotion(s, g, limits)) for s, g in zip(sync.starts, sync.goals)],
        profile=sync.profile,
        grid=sync.grid,
        arena=sync.arena,
        mode="partial",
    )
    sync_full = windres.validate(sync_plan, "full", sample_dt=0.005)
    collisions = [v for v in sync_full.violations if v.kind == "safety"]
    rows.append(
        [
            "synchronous start",
            sync_plan.makespan,
            sync.extra["planner"]["lower_bound"],
            0,
            0,
            len(collisions),
            len(sync_full.violations) - len(collisions),
            "valid" if not collisions else "COLLIDES",
            "-",
        ]
    )

    plan = plans["auto"]
    print(
        f"windres demo: {problem.n} Crazyflie 2.1, pad grid -> ring (each drone 3 slots round), arena 5 x 5 x 3 m, "
        f"grid {plan.grid['cell']} m / {plan.grid['dt']} s\n"
    )
    per_drone = []
    durations = plan.durations  # once: it sums every drone's pieces
    finish = plan.start_times + durations
    for i in range(problem.n):
        s, g = plan.starts[i], plan.goals[i]
        per_drone.append(
            [
                i,
                f"({s[0]:.2f}, {s[1]:.2f}, {s[2]:.2f})",
                f"({g[0]:.2f}, {g[1]:.2f}, {g[2]:.2f})",
                float(plan.start_times[i]),
                float(durations[i]),
                float(finish[i]),
            ]
        )
    print(table(["drone", "start", "goal", "start [s]", "flight [s]", "arrive [s]"], per_drone, "rllrrr"))
    print()
    print(
        table(
            [
                "plan",
                "makespan [s]",
                "lower bound [s]",
                "delayed",
                "detoured",
                "collisions",
                "wind entries",
                "check",
                "planning",
            ],
            rows,
            "lrrrrrrlr",
        )
    )
    print(
        "\ncollisions: pairs whose safety buffers overlap; wind entries: pairs where one drone's safety buffer enters"
    )
    print(
        "the other's wind buffer; detoured: drones flying a smooth trajectory off their straight line; lower bound: "
        "the slowest drone's straight-line time"
    )
    if out:
        plan.save(out)
        print(f"\nwrote the auto-mode plan to {out}")
    return 0 if all(windres.validate(p).valid for p in plans.values()) else 1
