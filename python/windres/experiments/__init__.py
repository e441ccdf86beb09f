"""The paper's experiments (Sec. VIII) in the simulator: Experiment 1 (random formations in a
5 m x 5 m x 3 m arena, n drones) and Experiment 2 (six drones in a small room), comparing the four
windres variants (entering wind fields on/off x goal swapping on/off) with the IM, BVC and APF
baselines. `windres experiment` runs them; docs/experiments.md has the results."""

from windres.experiments.aggregation import (
    format_table,
    markdown_table,
    read_results,
    read_summary,
    summarize,
    write_results,
    write_summary,
)
from windres.experiments.methods import METHOD_KEYS, METHODS, RUN_FIELDS, Method, run_method
from windres.experiments.runner import parse_drones, run_experiment
from windres.experiments.scenarios import EXPERIMENTS, Scenario, make_scenario, setup

__all__ = [
    "EXPERIMENTS",
    "METHODS",
    "METHOD_KEYS",
    "RUN_FIELDS",
    "Method",
    "Scenario",
    "format_table",
    "make_scenario",
    "markdown_table",
    "parse_drones",
    "plot_makespan",
    "read_results",
    "read_summary",
    "run_experiment",
    "run_method",
    "setup",
    "summarize",
    "write_results",
    "write_summary",
]


def plot_makespan(*args, **kwargs):
    from windres.experiments.plotting import plot_makespan as f

    return f(*args, **kwargs)
