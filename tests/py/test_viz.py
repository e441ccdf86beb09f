"""The PNG plot of a plan."""

import numpy as np

import windres
from windres.formations import ground_grid
from windres.viz import plan_figure, plot_plan


def colour_bar_range(fig):
    bar = fig.axes[-1]  # the colour bar is added last
    return bar.get_ylim(), bar.get_ylabel()


def test_colour_bar_of_a_plan_whose_drones_all_start_at_once_spans_a_second():
    s = ground_grid(4, spacing=1.0, z=0.5)
    plan = windres.plan(windres.Problem(s, s + [0.0, 0.0, 1.0]))
    assert np.all(plan.start_times == 0)
    (low, high), label = colour_bar_range(plan_figure(plan))
    assert (low, high) == (0.0, 1.0)
    assert "every drone starts at 0 s" in label


def test_colour_bar_spans_the_start_times_and_the_png_is_written(tmp_path):
    s, g = np.array([[0.0, 1.0, 1.5], [1.0, 0.0, 1.5]]), np.array([[2.0, 1.0, 1.5], [1.0, 2.0, 1.5]])
    # crossing at (1, 1): one waits (straight flights: smooth ones would leave at once)
    plan = windres.plan(windres.Problem(s, g), assign="identity", smooth=False)
    assert plan.start_times.max() > 0
    (low, high), label = colour_bar_range(plan_figure(plan))
    assert (low, high) == (0.0, plan.start_times.max()) and label == "start time [s]"
    plot_plan(plan, tmp_path / "plan.png")
    assert (tmp_path / "plan.png").stat().st_size > 10_000
