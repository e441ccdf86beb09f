"""The methods compared in the paper's experiments (Sec. VIII) and one run of a method on a
scenario: the four windres variants (EWF: entering wind fields, mode partial; EWF off: mode auto,
full compatibility for every pair whose poses allow it; GW: goal swapping, Algorithm 2), planned
with the identity as the initial formation plan (with detours where start times cannot help) and
flown by the simulator's plan follower, and the reactive baselines IM, BVC and APF flown by the
simulator. Wind is on."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from windres.errors import InputError


@dataclass(frozen=True)
class Method:
    key: str
    label: str
    controller: str  # "plan" for windres, else the baseline controller
    mode: str | None = None  # windres: "auto" (EWF off: full where the poses allow) or "partial" (EWF on)
    method: str | None = None  # windres: "schedule" (GW off) or "swap" (GW on)
    predict: bool = False  # windres partial mode: reserve predicted deviated trajectories (Sec. VI)

    @property
    def planned(self) -> bool:
        return self.controller == "plan"


METHODS = {
    m.key: m
    for m in (
        Method("wr", "windres (EWF off, GW off)", "plan", "auto", "schedule"),
        Method("wr-gw", "windres (EWF off, GW on)", "plan", "auto", "swap"),
        Method("wr-ewf", "windres (EWF on, GW off)", "plan", "partial", "schedule"),
        Method("wr-ewf-gw", "windres (EWF on, GW on)", "plan", "partial", "swap"),
        Method("im", "IM (intersection management)", "im"),
        Method("bvc", "BVC (buffered Voronoi cells)", "bvc"),
        Method("apf", "APF (artificial potential fields)", "apf"),
        # not run by default (the deviation predictor makes planning 10-100x slower): --methods
        Method("wr-ewf-pred", "windres (EWF on + prediction, GW off)", "plan", "partial", "schedule", True),
        Method("wr-ewf-gw-pred", "windres (EWF on + prediction, GW on)", "plan", "partial", "swap", True),
    )
}
METHOD_KEYS = ("wr", "wr-gw", "wr-ewf", "wr-ewf-gw", "im", "bvc", "apf")  # the paper's seven, the default
EXTRA_METHOD_KEYS = tuple(k for k in METHODS if k not in METHOD_KEYS)

# Columns of one run (results.csv), in order.
RUN_FIELDS = (
    "experiment",
    "poses",
    "n",
    "trial",
    "scenario_seed",
    "method",
    "label",
    "planned",
    "plan_error",
    "plan_makespan",
    "makespan",
    "reached",
    "deadlock",
    "timed_out",
    "collisions",
    "min_separation",
    "wind_time",
    "plan_min_separation",
    "max_deviation",
    "plan_seconds",
    "sim_seconds",
    "swaps_kept",
    "predicted_drones",
    "relaxed_pairs",
    "detoured_drones",
    "success",
)


# What a planner's refusal says (anything else is a bug and propagates).
PLANNING_FAILURES = ("no valid ordering", "no room for the detours", "full compatibility is impossible")


def min_pair_distance(positions: np.ndarray) -> float:
    """Smallest centre distance of any two drones over the frames (F, n, 3); inf for one drone."""
    n = positions.shape[1]
    if n < 2:
        return math.inf
    iu, ju = np.triu_indices(n, 1)
    best = math.inf
    for chunk in range(0, len(positions), 256):  # bounded memory for long runs
        p = positions[chunk : chunk + 256]
        best = min(best, float(np.linalg.norm(p[:, iu] - p[:, ju], axis=2).min()))
    return best


def parse_methods(spec) -> tuple[str, ...]:
    """Method keys from a comma-separated string or a list; all methods when None."""
    if spec is None:
        return METHOD_KEYS
    items = [s.strip() for s in spec.split(",")] if isinstance(spec, str) else [str(s) for s in spec]
    bad = [s for s in items if s not in METHODS]
    if not items or bad:
        raise InputError(f"methods must be a comma-separated list of {', '.join(METHODS)}, got {spec!r}")
    return tuple(dict.fromkeys(items))


def run_method(scenario, key: str, threads: int = 1) -> dict:
    """Plan (windres variants) and simulate one method on one scenario; one results row.
    A plan that cannot be made (no valid ordering) is recorded as a failure, not raised."""
    import windres
    from windres.sim import simulate

    m = METHODS[key]
    row = {
        "experiment": scenario.experiment,
        "poses": scenario.poses,
        "n": scenario.n,
        "trial": scenario.trial,
        "scenario_seed": scenario.seed,
        "method": m.key,
        "label": m.label,
        "planned": m.planned,
        "plan_error": "",
        "plan_makespan": math.nan,
        "makespan": math.nan,
        "reached": False,
        "deadlock": False,
        "timed_out": False,
        "collisions": math.nan,
        "min_separation": math.nan,
        "wind_time": math.nan,
        "plan_min_separation": math.nan,
        "max_deviation": math.nan,
        "plan_seconds": math.nan,
        "sim_seconds": math.nan,
        "swaps_kept": math.nan,
        "predicted_drones": math.nan,
        "relaxed_pairs": math.nan,
        "detoured_drones": math.nan,
        "success": False,
    }
    if m.planned:
        problem = windres.Problem(scenario.starts, scenario.goals, arena=scenario.arena)
        t0 = time.perf_counter()
        extra = {}
        if m.predict:
            import torch

            torch.set_num_threads(threads)  # one core per worker process
            extra["predict"] = True
        try:
            plan = windres.plan(
                problem, method=m.method, mode=m.mode, assign="identity", seed=scenario.seed, threads=threads, **extra
            )
        except RuntimeError as exc:
            if not any(why in str(exc) for why in PLANNING_FAILURES):
                raise
            row["plan_seconds"] = time.perf_counter() - t0
            row["plan_error"] = str(exc).splitlines()[0][:200]
            return row
        row["plan_seconds"] = time.perf_counter() - t0
        row["plan_makespan"] = float(plan.makespan)
        row["swaps_kept"] = plan.extra.get("planner", {}).get("swaps_kept", math.nan)
        row["relaxed_pairs"] = len(plan.relaxed)
        row["detoured_drones"] = len(plan.extra["planner"]["detoured_drones"])
        if m.predict:  # drones reserved along predicted deviated trajectories
            row["predicted_drones"] = len(plan.extra.get("prediction", {}).get("deviated_drones", []))
        t0 = time.perf_counter()
        res = simulate(plan, wind=True, seed=scenario.seed)
    else:
        t0 = time.perf_counter()
        res = simulate(scenario.starts, scenario.goals, controller=m.controller, wind=True, seed=scenario.seed)
    row["sim_seconds"] = time.perf_counter() - t0
    row.update(
        makespan=float(res.makespan),
        reached=bool(res.reached),
        deadlock=bool(res.deadlock),
        timed_out=bool(res.timed_out),
        collisions=int(res.collision_count),
        min_separation=float(res.min_separation),
        wind_time=float(np.sum(res.wind_time)),
    )
    if m.planned:
        # deviation from the nominal plan (downwash pushes drones in partial mode) and the plan's
        # own closest approach, to tell planned closeness from wind-induced closeness
        nominal = np.asarray(plan.positions(res.times))
        row["max_deviation"] = float(np.linalg.norm(res.positions - nominal, axis=2).max())
        row["plan_min_separation"] = min_pair_distance(nominal)
    row["success"] = bool(res.reached and res.collision_count == 0)
    return row


def run_scenario(job) -> list[dict]:
    """All requested methods on one scenario (the unit of work of a worker process)."""
    from windres.experiments.scenarios import make_scenario

    experiment, n, trial, seed, methods, poses = job
    scenario = make_scenario(experiment, n, trial, seed, poses)
    return [run_method(scenario, key) for key in methods]
