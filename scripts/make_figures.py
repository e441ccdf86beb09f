"""Regenerate the README/docs figures of the planner: the demo plan, tile-only vs refined."""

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
    exact = windres.plan(problem, assign="identity")
    plot_plan(exact, FIG / "demo_plan.png", f"windres demo (full compatibility): makespan {exact.makespan:.2f} s")
    print(f"refined {exact.makespan:.2f} s; figures in {FIG}")


if __name__ == "__main__":
    main()
