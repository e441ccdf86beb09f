"""Plots of plans: top view of the flights coloured by start time, and height over time."""

from __future__ import annotations

import numpy as np

from windres.errors import require
from windres.timed_plan import TimedPlan


def plot_plan(plan: TimedPlan, path, title: str | None = None) -> None:
    """Write a PNG: left, the flights seen from above (colour = start time); right, each drone's
    height over time (solid while flying, dotted while hovering)."""
    import matplotlib.pyplot as plt

    fig = plan_figure(plan, title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def start_time_scale(start_times: np.ndarray) -> tuple[float, str]:
    """Top of the colour scale and its label: when every drone starts at once, a 1 s scale with
    that said, rather than a scale of nothing."""
    latest = float(np.max(start_times)) if len(start_times) else 0.0
    if latest > 0.0:
        return latest, "start time [s]"
    return 1.0, f"start time [s] (every drone starts at {latest:g} s)"


def plan_figure(plan: TimedPlan, title: str | None = None):
    matplotlib = require("matplotlib", "viz")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    times = np.linspace(0.0, max(plan.makespan, 1e-3), 400)
    pos = plan.positions(times)
    cmap = plt.get_cmap("viridis")
    t_max, scale_label = start_time_scale(plan.start_times)
    fig, (ax, az) = plt.subplots(1, 2, figsize=(12, 5.2))
    durations = plan.durations  # once: it sums every drone's pieces
    for i in range(plan.n):
        colour = cmap(plan.start_times[i] / t_max)
        ax.plot(pos[:, i, 0], pos[:, i, 1], color=colour, lw=1.4)
        ax.plot(*plan.starts[i, :2], "o", color=colour, ms=4)
        ax.plot(*plan.goals[i, :2], "x", color=colour, ms=6)
        flying = (times >= plan.start_times[i]) & (times <= plan.start_times[i] + durations[i])
        az.plot(times, pos[:, i, 2], ":", color=colour, lw=0.8)
        az.plot(times[flying], pos[flying, i, 2], color=colour, lw=1.6)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("flights from above (o start, x goal)")
    az.set_xlabel("time [s]")
    az.set_ylabel("height z [m]")
    az.set_title(f"heights; makespan {plan.makespan:.2f} s")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0.0, t_max))
    fig.colorbar(sm, ax=az, label=scale_label)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
