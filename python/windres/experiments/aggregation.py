"""Aggregate experiment runs per (method, n): makespan mean and std over the scenarios every
method completed (the paper's comparison, Fig. 6 and 7), each method's own mean over the runs it
completed, success / deadlock / time-out rates, collisions, minimum separation, wind time; and the
CSV files (results.csv, summary.csv) with their readers."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from windres.experiments.methods import METHODS, RUN_FIELDS

SUMMARY_FIELDS = (
    "experiment",
    "poses",
    "n",
    "method",
    "label",
    "runs",
    "plans_made",
    "success_rate",
    "reached_rate",
    "deadlock_rate",
    "timeout_rate",
    "mean_collisions",
    "runs_with_collisions",
    "min_separation",
    "mean_wind_time",
    "common_scenarios",
    "makespan_mean",
    "makespan_std",
    "plan_makespan_mean",
    "own_makespan_mean",
    "own_makespan_std",
    "reference",
    "paired_scenarios",
    "paired_ratio",
    "mean_sim_minus_plan",
    "plan_min_separation",
    "max_deviation",
    "mean_plan_seconds",
)
REFERENCE = "wr-ewf-gw"  # paired comparisons are against the paper's best variant

_BOOL = {"planned", "reached", "deadlock", "timed_out", "success"}
_INT = {"experiment", "n", "trial", "scenario_seed"}
_TEXT = {"method", "label", "plan_error", "poses", "reference"}


def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def _mean(values) -> float:
    v = [x for x in values if math.isfinite(x)]
    return float(np.mean(v)) if v else math.nan


def _std(values) -> float:
    v = [x for x in values if math.isfinite(x)]
    return float(np.std(v, ddof=1)) if len(v) > 1 else (0.0 if v else math.nan)


def _min(values) -> float:
    v = [x for x in values if not math.isnan(x)]
    return min(v) if v else math.nan


def _max(values) -> float:
    v = [x for x in values if not math.isnan(x)]
    return max(v) if v else math.nan


def completed(row) -> bool:
    """A run completed: every drone reached its goal (finite simulated makespan)."""
    return bool(row["reached"]) and math.isfinite(_num(row["makespan"]))


def summarize(rows: list[dict], reference: str | None = None) -> list[dict]:
    """One summary row per (n, method), in the order of first appearance. paired_ratio: the mean,
    over the scenarios both completed, of the method's makespan / the reference method's (default
    wr-ewf-gw if present, else the first method)."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    if reference is None:
        reference = REFERENCE if REFERENCE in methods else (methods[0] if methods else "")
    by_key: dict[tuple, dict] = {}
    for r in rows:
        by_key[(int(r["n"]), int(r["trial"]), r["method"])] = r
    sizes = sorted({int(r["n"]) for r in rows})
    out = []
    for n in sizes:
        trials = sorted({int(r["trial"]) for r in rows if int(r["n"]) == n})
        common = [t for t in trials if all((n, t, m) in by_key and completed(by_key[(n, t, m)]) for m in methods)]
        for m in methods:
            runs = [by_key[(n, t, m)] for t in trials if (n, t, m) in by_key]
            if not runs:
                continue
            sims = [r for r in runs if math.isfinite(_num(r["sim_seconds"]))]  # flown (plan made or baseline)
            done = [r for r in runs if completed(r)]
            common_ms = [_num(by_key[(n, t, m)]["makespan"]) for t in common]
            common_plan = [_num(by_key[(n, t, m)]["plan_makespan"]) for t in common]
            paired = [
                t
                for t in trials
                if (n, t, m) in by_key
                and (n, t, reference) in by_key
                and completed(by_key[(n, t, m)])
                and completed(by_key[(n, t, reference)])
            ]
            ratios = [_num(by_key[(n, t, m)]["makespan"]) / _num(by_key[(n, t, reference)]["makespan"]) for t in paired]
            seps = [_num(r["min_separation"]) for r in sims]
            seps = [s for s in seps if not math.isnan(s)]
            out.append(
                {
                    "experiment": int(runs[0]["experiment"]),
                    "poses": runs[0].get("poses", "spaced"),
                    "n": n,
                    "method": m,
                    "label": METHODS[m].label if m in METHODS else m,
                    "runs": len(runs),
                    "plans_made": len(sims),
                    "success_rate": sum(bool(r["success"]) for r in runs) / len(runs),
                    "reached_rate": len(done) / len(runs),
                    "deadlock_rate": sum(bool(r["deadlock"]) for r in runs) / len(runs),
                    "timeout_rate": sum(bool(r["timed_out"]) for r in runs) / len(runs),
                    "mean_collisions": _mean([_num(r["collisions"]) for r in sims]),
                    "runs_with_collisions": sum(_num(r["collisions"]) > 0 for r in sims),
                    "min_separation": min(seps) if seps else math.nan,
                    "mean_wind_time": _mean([_num(r["wind_time"]) for r in sims]),
                    "common_scenarios": len(common),
                    "makespan_mean": _mean(common_ms),
                    "makespan_std": _std(common_ms),
                    "plan_makespan_mean": _mean(common_plan),
                    "own_makespan_mean": _mean([_num(r["makespan"]) for r in done]),
                    "own_makespan_std": _std([_num(r["makespan"]) for r in done]),
                    "reference": reference,
                    "paired_scenarios": len(paired),
                    "paired_ratio": _mean(ratios),
                    "mean_sim_minus_plan": _mean([_num(r["makespan"]) - _num(r["plan_makespan"]) for r in done]),
                    "plan_min_separation": _min([_num(r.get("plan_min_separation")) for r in sims]),
                    "max_deviation": _max([_num(r.get("max_deviation")) for r in sims]),
                    "mean_plan_seconds": _mean([_num(r["plan_seconds"]) for r in runs]),
                }
            )
    return out


def _fmt(v) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.6g}"
    return str(v)


def write_csv(path, rows: list[dict], fields) -> None:
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(fields)
        for r in rows:
            w.writerow([_fmt(r.get(k, "")) for k in fields])
    os.replace(tmp, path)


def write_results(path, rows) -> None:
    write_csv(path, rows, RUN_FIELDS)


def write_summary(path, summary) -> None:
    write_csv(path, summary, SUMMARY_FIELDS)


def read_results(path) -> list[dict]:
    """results.csv back into typed rows (for re-aggregating or re-plotting a finished run)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        t = {}
        for k, v in r.items():
            if k in _TEXT:
                t[k] = v
            elif k in _BOOL:
                t[k] = v.strip().lower() in ("1", "true")
            elif k in _INT:
                t[k] = int(v)
            else:
                t[k] = _num(v)
        out.append(t)
    return out


def read_summary(path) -> list[dict]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: (v if k in ("method", "label", "poses", "reference") else _num(v)) for k, v in r.items()} for r in rows]


def format_table(summary: list[dict]) -> str:
    """A fixed-width table: one line per (n, method)."""
    head = (
        f"{'n':>3}  {'method':<10} {'makespan (common)':>18} {'plan':>6} {'own mean':>9} {'success':>8} "
        f"{'reached':>8} {'deadlk':>7} {'coll/run':>8} {'min sep':>8} {'max dev':>7} "
        f"{'wind s':>7} {'vs ref':>10} {'plan s':>7}"
    )
    lines = [head, "-" * len(head)]
    last_n = None
    for s in summary:
        if last_n is not None and s["n"] != last_n:
            lines.append("")
        last_n = s["n"]

        def f(x, spec):
            return "-" if not math.isfinite(_num(x)) else format(_num(x), spec)

        ms = (
            "-"
            if not math.isfinite(_num(s["makespan_mean"]))
            else f"{s['makespan_mean']:.2f} ± {s['makespan_std']:.2f}"
        )
        lines.append(
            f"{int(s['n']):>3}  {s['method']:<10} {ms + ' (' + str(int(s['common_scenarios'])) + ')':>18} "
            f"{f(s['plan_makespan_mean'], '.2f'):>6} {f(s['own_makespan_mean'], '.2f'):>9} "
            f"{s['success_rate']:>8.0%} {s['reached_rate']:>8.0%} {s['deadlock_rate']:>7.0%} "
            f"{f(s['mean_collisions'], '.2f'):>8} "
            f"{('>0.5' if _num(s['min_separation']) == math.inf else f(s['min_separation'], '.3f')):>8} "
            f"{f(s['max_deviation'], '.3f'):>7} "
            f"{f(s['mean_wind_time'], '.2f'):>7} "
            f"{(f(s['paired_ratio'], '.2f') + ' (' + str(int(s['paired_scenarios'])) + ')'):>10} "
            f"{f(s['mean_plan_seconds'], '.2f'):>7}"
        )
    return "\n".join(lines)


def markdown_table(summary: list[dict]) -> str:
    """The summary as a Markdown table (docs/experiments.md)."""

    def f(x, spec):
        return "–" if not math.isfinite(_num(x)) else format(_num(x), spec)

    lines = [
        "| n | method | makespan, common (s) | own mean (s) | vs wr-ewf-gw | success | reached | deadlock | "
        "collisions/run | min sep (m) | planned min sep (m) | max dev (m) | wind (drone-s) | plan (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summary:
        common = (
            "–"
            if not math.isfinite(_num(s["makespan_mean"]))
            else (f"{s['makespan_mean']:.2f} ± {s['makespan_std']:.2f} ({int(s['common_scenarios'])})")
        )
        own = (
            "–"
            if not math.isfinite(_num(s["own_makespan_mean"]))
            else (f"{s['own_makespan_mean']:.2f} ± {s['own_makespan_std']:.2f}")
        )
        ratio = (
            "–"
            if not math.isfinite(_num(s["paired_ratio"]))
            else f"{s['paired_ratio']:.2f} ({int(s['paired_scenarios'])})"
        )
        sep = "> 0.5" if _num(s["min_separation"]) == math.inf else f(s["min_separation"], ".3f")
        psep = "–" if not math.isfinite(_num(s["plan_min_separation"])) else f(s["plan_min_separation"], ".3f")
        lines.append(
            f"| {int(s['n'])} | {s['method']} | {common} | {own} | {ratio} | {s['success_rate']:.0%} | "
            f"{s['reached_rate']:.0%} | {s['deadlock_rate']:.0%} | {f(s['mean_collisions'], '.2f')} | {sep} | {psep} | "
            f"{f(s['max_deviation'], '.3f')} | {f(s['mean_wind_time'], '.2f')} | {f(s['mean_plan_seconds'], '.2f')} |"
        )
    return "\n".join(lines)
