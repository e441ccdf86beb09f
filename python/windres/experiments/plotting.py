"""Figures of the experiments: average makespan vs number of drones per method (Experiment 1, the
paper's Fig. 6) or a bar chart per method (Experiment 2, Fig. 7), with the success rate beside."""

from __future__ import annotations

import math
from pathlib import Path

from windres.errors import require
from windres.experiments.methods import METHODS

STYLE = {  # colour, marker: windres variants solid, baselines dashed
    "wr": ("#1f77b4", "o"),
    "wr-gw": ("#2ca02c", "s"),
    "wr-ewf": ("#9467bd", "^"),
    "wr-ewf-gw": ("#d62728", "D"),
    "wr-ewf-pred": ("#17becf", "<"),
    "wr-ewf-gw-pred": ("#ff7f0e", ">"),
    "im": ("#7f7f7f", "v"),
    "bvc": ("#8c564b", "P"),
    "apf": ("#e377c2", "X"),
}


def _f(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def plot_makespan(summary: list[dict], path, experiment: int = 1, title: str | None = None) -> Path:
    """Left: mean simulated makespan per method over the runs it completed (lines, windres solid,
    baselines dashed) and over the scenarios every method completed (large hollow markers, where any).
    Right: success rate (reached every goal without a collision). Returns the path."""
    mpl = require("matplotlib", "viz")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    methods = list(dict.fromkeys(s["method"] for s in summary))
    sizes = sorted({int(_f(s["n"])) for s in summary})
    get = {(int(_f(s["n"])), s["method"]): s for s in summary}
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [3, 2]})
    label = lambda m: METHODS[m].label if m in METHODS else m  # noqa: E731
    if experiment == 2 or len(sizes) == 1:
        n = sizes[0]
        xs = range(len(methods))
        common = [_f(get[(n, m)]["makespan_mean"]) for m in methods]
        std = [_f(get[(n, m)]["makespan_std"]) for m in methods]
        own_std = [_f(get[(n, m)]["own_makespan_std"]) for m in methods]
        own = [_f(get[(n, m)]["own_makespan_mean"]) for m in methods]
        cols = [STYLE.get(m, ("k", "o"))[0] for m in methods]
        use_common = all(math.isfinite(c) for c in common)
        vals = common if use_common else own
        ax.bar(
            xs,
            [v if math.isfinite(v) else 0 for v in vals],
            yerr=[s if math.isfinite(s) else 0 for s in (std if use_common else own_std)],
            color=cols,
            capsize=3,
        )
        for x, v in zip(xs, vals):
            ax.text(
                x + 0.22,
                (v if math.isfinite(v) else 0) + 0.05,
                "n/a" if not math.isfinite(v) else f"{v:.1f}",
                ha="center",
                va="bottom",
                fontsize=8,
            )
        ax.set_xticks(list(xs), methods, rotation=45)
        k = int(_f(get[(n, methods[0])]["common_scenarios"]))
        ax.set_ylabel("average makespan (s)")
        over = f"the {k} scenarios every method completed" if use_common else "each method’s completed runs (± std)"
        ax.set_title(f"{n} drones: mean over {over}", fontsize=9)
        ax2.bar(xs, [_f(get[(n, m)]["success_rate"]) * 100 for m in methods], color=cols)
        ax2.set_xticks(list(xs), methods, rotation=45)
    else:
        step = (sizes[-1] - sizes[0]) / max(len(sizes) - 1, 1) if len(sizes) > 1 else 1.0
        for k, m in enumerate(methods):
            c, mk = STYLE.get(m, ("k", "o"))
            dx = (k - (len(methods) - 1) / 2) * 0.025 * step  # a small offset so that equal values stay visible
            xs = [n + dx for n in sizes]
            own = [_f(get[(n, m)]["own_makespan_mean"]) if (n, m) in get else math.nan for n in sizes]
            sd = [_f(get[(n, m)]["own_makespan_std"]) if (n, m) in get else math.nan for n in sizes]
            common = [_f(get[(n, m)]["makespan_mean"]) if (n, m) in get else math.nan for n in sizes]
            ls = "-" if METHODS.get(m) is None or METHODS[m].planned else "--"
            ax.errorbar(
                xs,
                own,
                yerr=[0 if not math.isfinite(v) else v for v in sd],
                fmt=ls,
                color=c,
                marker=mk,
                label=label(m),
                capsize=2,
                lw=1.5,
                ms=5,
            )
            ax.plot(xs, common, "none", marker=mk, ms=11, markerfacecolor="none", markeredgecolor=c)
            ax2.plot(
                xs,
                [_f(get[(n, m)]["success_rate"]) * 100 if (n, m) in get else math.nan for n in sizes],
                ls,
                color=c,
                marker=mk,
            )
        ax.set_xlabel("number of drones")
        ax.set_ylabel("average makespan (s)")
        ax.set_xticks(sizes)
        ax.set_title(
            "lines: mean ± std over each method's completed runs; large hollow markers: mean over the "
            "scenarios every method completed",
            fontsize=7,
        )
        ax.legend(fontsize=7, loc="best")
        ax2.set_xlabel("number of drones")
        ax2.set_xticks(sizes)
    ax2.set_ylabel("success rate (%): reached, no collision")
    ax2.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    fig.suptitle(title or f"Experiment {experiment} (simulated, wind on)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
