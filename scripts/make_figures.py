"""Regenerate the README/docs figures of the planner: the demo's plan, and its straight flights with start times."""

from __future__ import annotations

from pathlib import Path

import windres
from windres.formations import demo_scenario
from windres.viz import plot_plan

FIG = Path(__file__).resolve().parents[1] / "docs" / "figures"


def main() -> None:
    FIG.mkdir(parents=True, exist_ok=True)
    s, g, arena = demo_scenario()
    problem = windres.Problem(s, g, arena=arena)
    flown = windres.plan(problem, assign="identity")
    plot_plan(
        flown, FIG / "demo_plan.png", f"windres demo (auto mode, smooth trajectories): makespan {flown.makespan:.2f} s"
    )
    straight = windres.plan(problem, assign="identity", smooth=False)
    title = f"windres demo (auto mode, straight flights with start times): makespan {straight.makespan:.2f} s"
    plot_plan(straight, FIG / "demo_plan_straight.png", title)
    print(f"smooth {flown.makespan:.2f} s, straight {straight.makespan:.2f} s; figures in {FIG}")


if __name__ == "__main__":
    main()
