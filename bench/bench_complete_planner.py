"""The complete planner, measured side by side (issue: every valid transition gets a plan).

1. Random transitions of 5-40 drones in the paper's 5 x 5 x 3 m room (poses >= 0.35 m apart), for
   interchangeable drones (bottleneck assignment) and fixed roles (identity), in each mode: share
   planned, share valid by windres.validate(plan, sample_dt=0.001) (exact geometry every
   millisecond), makespan / bound (the assignment's slowest straight flight), planning time,
   drones detoured, pairs relaxed; and the same scenes planned as before this planner (start times
   only: detours off, full mode, Hungarian assignment) for the refusal count.
2. Random 100-drone transitions of interchangeable drones in a 4.8 x 4.8 x 2.4 m box: bottleneck
   and Hungarian assignments, makespan / the bottleneck bound.
3. Planar fixed-role transitions (30 and 60 drones at one height in a 4.4 m square) and 10 drones
   on a line swapping ends: windres (auto mode) next to ORCA (pyrvo, bench-only dependency; radius =
   the safety radius) as it is and with its preferred velocity changing no faster than the
   profile's acceleration limit, each against its own bound.

    pip install '.[bench]'                                 # ORCA (pyrvo), bench-only
    python bench/bench_complete_planner.py                 # everything (about an hour on 2 cores)
    python bench/bench_complete_planner.py --scenes 20     # fewer random scenes
    python bench/bench_complete_planner.py --method schedule   # parts 1-2 with one method (default: plan's own)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

ROOM = (0.0, 0.0, 0.0, 5.0, 5.0, 3.0)
MODES = ("auto", "full", "partial")
ROLES = {"interchangeable": "bottleneck", "fixed": "identity"}


def random_scene(seed: int):
    from windres.formations import random_formation

    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 41))
    low, high = (0.0, 0.0, 0.3), (5.0, 5.0, 3.0)
    return random_formation(n, rng, low, high, 0.35), random_formation(n, rng, low, high, 0.35)


def plan_and_check(starts, goals, arena, sample_dt=0.001, **options) -> dict:
    import windres

    problem = windres.Problem(starts, goals, arena=arena)
    t0 = time.perf_counter()
    try:
        plan = windres.plan(problem, **options)
    except RuntimeError as exc:
        return {"n": len(starts), "planned": False, "error": str(exc)[:200]}
    seconds = time.perf_counter() - t0
    info = plan.extra["planner"]
    exact = windres.validate(plan, sample_dt=sample_dt) if sample_dt else None
    return {
        "n": len(starts),
        "planned": True,
        "valid": bool(exact.valid) if exact else None,
        "seconds": seconds,
        "makespan": plan.makespan,
        "bound": info["lower_bound"],
        "ratio": plan.makespan / info["lower_bound"],
        "detoured": len(info["detoured_drones"]),
        "parked": len(info["parked_drones"]),
        "relaxed": len(plan.relaxed),
        "smooth": info.get("smooth") is not None,
        # where straight flights ordered but smooth trajectories ended sooner: the straight flights' makespan
        "straight_makespan": (info.get("smooth") or {}).get("straight_makespan"),
        "assignment_used": info.get("assignment_used"),
        # smooth trajectories: each horizon tried, (multiple of the flown goals' slowest flight, outcome)
        "horizons_tried": (info.get("smooth") or {}).get("tried"),
    }


def random_job(args) -> dict:
    seed, roles, mode, *method = args  # a method given to --method rides along
    method = {"method": method[0]} if method else {}
    s, g = random_scene(seed)
    if mode == "before":
        out = plan_and_check(
            s,
            g,
            ROOM,
            sample_dt=None,
            mode="full",
            method="schedule",
            detours=False,
            assign="hungarian" if roles == "interchangeable" else "identity",
        )
    else:
        out = plan_and_check(s, g, ROOM, mode=mode, assign=ROLES[roles], **method)
    if out["planned"] and roles == "interchangeable":
        _against_bottleneck_bound(out, s, g)
    return {"seed": seed, "roles": roles, "mode": mode, **method, **out}


def _against_bottleneck_bound(out: dict, starts, goals) -> None:
    """Interchangeable drones: the ratio is to the bottleneck bound, whichever assignment was flown."""
    import windres
    from windres.assignment import bottleneck_assignment, flight_times

    limits = windres.load_profile("crazyflie21").limits
    best = bottleneck_assignment(starts, goals, limits)
    out["flown_bound"] = out["bound"]  # the flown assignment's slowest straight flight
    out["bound"] = float(flight_times(starts, goals, np.arange(len(starts)), best, limits).max())
    out["ratio"] = out["makespan"] / out["bound"]


def dense_scene(seed: int):
    """A random 100-drone transition in the 4.8 x 4.8 x 2.4 m box (poses >= 0.35 m apart)."""
    from windres.formations import random_formation

    rng = np.random.default_rng(1000 + seed)
    low, high = (0.2, 0.2, 0.3), (4.8, 4.8, 2.4)
    return random_formation(100, rng, low, high, 0.35), random_formation(100, rng, low, high, 0.35)


def large_job(args) -> dict:
    seed, assign, mode, *method = args
    method = {"method": method[0]} if method else {}
    s, g = dense_scene(seed)
    out = plan_and_check(s, g, None, sample_dt=0.005, mode=mode, assign=assign, **method)
    if out["planned"]:
        _against_bottleneck_bound(out, s, g)
    return {"seed": seed, "assign": assign, "mode": mode, **method, **out}


def planar_scenes():
    from windres.formations import random_formation

    scenes = {}
    for n in (30, 60):
        rng = np.random.default_rng(n)
        low, high = (0.3, 0.3, 1.5), (4.7, 4.7, 1.5)
        scenes[f"planar {n}"] = (random_formation(n, rng, low, high, 0.35), random_formation(n, rng, low, high, 0.35))
    line = np.array([[0.5 + 0.4 * i, 2.5, 1.5] for i in range(10)])
    scenes["line swap 10"] = (line, line[::-1].copy())
    return scenes


def planar_job(name) -> dict:
    from orca_baseline import fly_orca

    import windres

    s, g = planar_scenes()[name]
    profile = windres.load_profile("crazyflie21")
    ours = plan_and_check(s, g, ROOM, mode="auto", assign="identity")
    lim = profile.limits
    orca_bound = float(np.linalg.norm(g - s, axis=1).max() / lim.v_horizontal)
    rows = {"windres": ours}
    for label, accel in (("ORCA", None), ("ORCA, accel-limited", lim.a_horizontal)):
        run = fly_orca(s, g, profile.safety_radius, lim.v_horizontal, accel)
        rows[label] = {
            "planned": run.completed,
            "makespan": run.makespan,
            "bound": orca_bound,
            "ratio": run.makespan / orca_bound,
            "min_distance": run.min_distance,
            "collides": run.min_distance < 2 * profile.safety_radius - 1e-3,
        }
    return {"scene": name, **rows}


def summarise_random(rows: list) -> list[str]:
    out = [
        f"{'roles':16s}{'mode':8s}{'scenes':>7s}{'planned':>9s}{'valid':>8s}{'ratio mean':>11s}{'ratio max':>10s}"
        f"{'plan s mean':>12s}{'plan s max':>11s}{'detoured':>9s}{'relaxed':>8s}{'smooth':>7s}"
    ]
    for roles in ROLES:
        for mode in ("before",) + MODES:
            if not any(r["roles"] == roles and r["mode"] == mode for r in rows):
                continue
            sel = [r for r in rows if r["roles"] == roles and r["mode"] == mode]
            ok = [r for r in sel if r["planned"]]
            if not ok:
                out.append(f"{roles:16s}{mode:8s}{len(sel):7d}{0:9d}")
                continue
            valid = "-" if mode == "before" else f"{sum(bool(r['valid']) for r in ok)}"
            ratio = [r["ratio"] for r in ok]
            secs = [r["seconds"] for r in ok]
            out.append(
                f"{roles:16s}{mode:8s}{len(sel):7d}{len(ok):9d}{valid:>8s}{np.mean(ratio):11.2f}{np.max(ratio):10.2f}"
                f"{np.mean(secs):12.3f}{np.max(secs):11.3f}{np.mean([r['detoured'] for r in ok]):9.2f}"
                f"{np.mean([r['relaxed'] for r in ok]):8.2f}{sum(r.get('smooth', False) for r in ok):7d}"
            )
    return out + _smooth_where_shorter(rows)


def _straight_ratio(row: dict) -> float:
    """The ratio of the straight flights with start times the planner found first: the row's own
    unless smooth trajectories replaced them for ending sooner."""
    straight = row.get("straight_makespan")
    return row["ratio"] if straight is None else straight / row["bound"]


def _before_after(rows: list, statistic, spec: str) -> str:
    """'A x -> B x': the statistic of the straight flights' ratios and of the flown ones."""
    before, after = statistic([_straight_ratio(r) for r in rows]), statistic([r["ratio"] for r in rows])
    return f"{before:{spec}}x -> {after:{spec}}x"


def _smooth_where_shorter(rows: list) -> list[str]:
    """Per roles and mode, the rows whose straight flights ordered but smooth trajectories were
    flown for ending sooner: their straight flights' ratio and the flown one, and the whole
    table's mean ratio with the straight flights kept (the planner before that change)."""
    out = []
    for roles in ROLES:
        for mode in MODES:
            ok = [r for r in rows if r["roles"] == roles and r["mode"] == mode and r["planned"]]
            shorter = [r for r in ok if r.get("straight_makespan") is not None]
            if not shorter:
                continue
            out.append(
                f"  {roles} {mode}: {len(shorter)} rows fly smooth trajectories where straight flights ordered, "
                + _before_after(shorter, np.mean, ".3f")
                + " (max "
                + _before_after(shorter, max, ".2f")
                + "); all rows "
                + _before_after(ok, np.mean, ".3f")
                + ", max "
                + _before_after(ok, max, ".2f")
            )
    return out


def summarise_large(rows: list) -> list[str]:
    out = [
        f"{'assign':12s}{'mode':8s}{'planned':>8s}{'valid':>6s}{'ratio mean':>11s}"
        f"{'ratio max':>10s}{'plan s':>8s}{'detoured':>9s}"
    ]
    for assign in ("bottleneck", "hungarian"):
        for mode in ("auto", "partial"):
            sel = [r for r in rows if r["assign"] == assign and r["mode"] == mode]
            ok = [r for r in sel if r["planned"]]
            if not sel:
                continue
            if not ok:
                out.append(f"{assign:12s}{mode:8s}{0:8d}")
                continue
            out.append(
                f"{assign:12s}{mode:8s}{len(ok):5d}/{len(sel):<2d}{sum(bool(r['valid']) for r in ok):6d}"
                f"{np.mean([r['ratio'] for r in ok]):11.2f}{np.max([r['ratio'] for r in ok]):10.2f}"
                f"{np.mean([r['seconds'] for r in ok]):8.2f}{np.mean([r['detoured'] for r in ok]):9.1f}"
            )
            shorter = [r for r in ok if r.get("straight_makespan") is not None]
            if shorter:
                out.append(
                    f"  {len(shorter)} fly smooth trajectories where straight flights ordered: "
                    + ", ".join(f"seed {r['seed']} {_before_after([r], max, '.3f')}" for r in shorter)
                    + "; all "
                    + _before_after(ok, np.mean, ".3f")
                )
    return out


def summarise_planar(rows: list) -> list[str]:
    out = [f"{'scene':14s}{'method':22s}{'done':>5s}{'makespan s':>11s}{'bound s':>8s}{'ratio':>7s}  {'check':>26s}"]
    for r in rows:
        for label in ("windres", "ORCA", "ORCA, accel-limited"):
            x = r[label]
            if label == "windres":
                check = "valid (1 ms exact)" if x.get("valid") else "INVALID"
            else:
                check = f"min dist {x['min_distance']:.3f} m" + (" COLLIDES" if x["collides"] else "")
            if not x["planned"]:
                out.append(f"{r['scene']:14s}{label:22s}{'no':>5s}{'-':>11s}")
                continue
            out.append(
                f"{r['scene']:14s}{label:22s}{'yes':>5s}{x['makespan']:11.2f}"
                f"{x['bound']:8.2f}{x['ratio']:7.2f}  {check:>26s}"
            )
    return out


def report(rows, large, planar) -> list[str]:
    """The tables of the parts that ran."""
    lines = []
    if rows:
        lines += [
            "",
            "1. Random transitions, 5-40 drones, 5 x 5 x 3 m room ('before': start times only, full mode, Hungarian)",
        ]
        lines += summarise_random(rows)
    if large:
        lines += [
            "",
            "2. Random 100-drone transitions, interchangeable drones, 4.8 x 4.8 x 2.4 m (ratio: bottleneck bound)",
        ]
        lines += summarise_large(large)
    if planar:
        lines += ["", "3. Planar fixed roles and the line swap: windres (auto) vs ORCA, each against its own bound"]
        lines += summarise_planar(planar)
    return lines


def run_jobs(pool, function, jobs, log) -> list:
    """Every job's row, in the order of the jobs; each row is also appended to `log` (one JSON line)
    as soon as it is done, so that a run stopped early keeps what it finished."""
    futures = {pool.submit(function, job): k for k, job in enumerate(jobs)}
    rows = [None] * len(jobs)
    for future in as_completed(futures):
        rows[futures[future]] = future.result()
        if log is not None:
            with open(log, "a") as f:
                f.write(json.dumps(rows[futures[future]]) + "\n")
    return rows


def print_logged(log) -> int:
    """The tables of a --log file's rows (e.g. of a run stopped early), by the kind of each row."""
    logged = [json.loads(line) for line in Path(log).read_text().splitlines() if line.strip()]
    rows = [r for r in logged if "roles" in r]
    large = [r for r in logged if "assign" in r]
    planar = [r for r in logged if "scene" in r]
    print(f"bench_complete_planner.py --from-log {log}: {len(logged)} rows")
    print("\n".join(report(rows, large, planar)))
    return 0


def used_the_construction(row: dict) -> bool:
    """Was this row's scene refused, or planned by the sequential construction (not straight lines
    with start times, not smooth trajectories)?"""
    return not row["planned"] or (not row["smooth"] and (row["detoured"] > 0 or row["parked"] > 0))


def needed_detours(row: dict) -> bool:
    """Was this row's scene refused, planned other than by straight lines with start times (smooth
    trajectories or the construction), or by another assignment's straight lines (tried because
    the requested one's needed detours)?"""
    other = row["planned"] and row.get("assignment_used") not in (None, ROLES[row["roles"]])
    return used_the_construction(row) or bool(row["smooth"]) or bool(other)


RERUN = {
    "construction": (used_the_construction, "refused or planned by the construction"),
    "detoured": (
        needed_detours,
        "refused, planned with smooth trajectories or the construction, or by another assignment",
    ),
}


def _job_of(row: dict) -> tuple:
    """The random_job that planned this row (with its --method, where one was given)."""
    job = (row["seed"], row["roles"], row["mode"])
    return job + (row["method"],) if "method" in row else job


def rerun_rows(pool, previous: Path, log, which: str) -> tuple[list, str]:
    """Part 1 of a previous run's results with only the rows `which` selects run again (for a
    change confined to what those rows ran); the header line says how many and from where."""
    select, what = RERUN[which]
    rows = json.loads(previous.read_text())["random"]
    again = [k for k, r in enumerate(rows) if select(r)]
    fresh = run_jobs(pool, random_job, [_job_of(rows[k]) for k in again], log)
    for k, row in zip(again, fresh):
        rows[k] = row
    note = f"{len(again)} of {len(rows)} rows run again (those {what} in {previous})"
    return rows, note


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=200, help="random scenes per kind of roles (default 200)")
    ap.add_argument("--large", type=int, default=5, help="random 100-drone scenes (default 5)")
    ap.add_argument("--large-assign", default="bottleneck,hungarian", help="assignments of part 2, comma-separated")
    ap.add_argument("--large-modes", default="auto,partial", help="modes of part 2, comma-separated")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument(
        "--modes",
        default=",".join(("before",) + MODES),
        help="modes of part 1, comma-separated (default: before,auto,full,partial)",
    )
    ap.add_argument(
        "--roles", default=",".join(ROLES), help="roles of part 1, comma-separated (default: interchangeable,fixed)"
    )
    ap.add_argument("--parts", default="1,2,3", help="parts to run, comma-separated (default 1,2,3)")
    ap.add_argument("--method", default=None, help="windres.plan's method in parts 1 and 2 (default: its own default)")
    ap.add_argument("--out", default=str(Path(__file__).parent / "results" / "complete_planner"))
    ap.add_argument("--log", default=None, help="append each finished job's row to this file (JSON lines)")
    ap.add_argument("--from-log", default=None, help="only print the tables of the rows in this --log file")
    rerun = ap.add_mutually_exclusive_group()
    rerun.add_argument(
        "--rerun-construction",
        default=None,
        metavar="RESULTS_JSON",
        help="part 1 only: run again the rows of this results file that were refused or planned by the "
        "sequential construction, keep the others (for a change confined to the construction)",
    )
    rerun.add_argument(
        "--rerun-detoured",
        default=None,
        metavar="RESULTS_JSON",
        help="part 1 only: as --rerun-construction, also the rows planned with smooth trajectories (for a change "
        "confined to what runs when straight lines have no ordering)",
    )
    args = ap.parse_args()
    unknown = set(args.roles.split(",")) - set(ROLES)
    if unknown:
        ap.error(f"--roles: unknown {', '.join(sorted(unknown))} (choose from {', '.join(ROLES)})")
    if args.from_log:
        return print_logged(args.from_log)
    sys.path.insert(0, str(Path(__file__).parent))
    t0 = time.perf_counter()
    parts, modes = args.parts.split(","), args.modes.split(",")
    if args.rerun_construction or args.rerun_detoured:
        which = "construction" if args.rerun_construction else "detoured"
        previous = args.rerun_construction or args.rerun_detoured
        with ProcessPoolExecutor(args.workers) as pool:
            rows, note = rerun_rows(pool, Path(previous), args.log, which)
        text = "\n".join([f"bench_complete_planner.py --rerun-{which}: {note}"] + report(rows, [], []))
        print(text)
        Path(args.out + ".txt").write_text(text + "\n")
        Path(args.out + ".json").write_text(json.dumps({"random": rows, "large": [], "planar": []}, indent=1))
        return 0
    with ProcessPoolExecutor(args.workers) as pool:
        planar = run_jobs(pool, planar_job, list(planar_scenes()), args.log) if "3" in parts else []
        given = (args.method,) if args.method else ()
        large_jobs = [
            (s, a, m, *given)
            for s in range(args.large)
            for a in args.large_assign.split(",")
            for m in args.large_modes.split(",")
        ]
        large = run_jobs(pool, large_job, large_jobs, args.log) if "2" in parts else []
        jobs = [
            (seed, roles, mode, *given)
            for roles in args.roles.split(",")
            for mode in modes
            for seed in range(args.scenes)
        ]
        rows = run_jobs(pool, random_job, jobs, args.log) if "1" in parts else []
    lines = [
        f"bench_complete_planner.py --parts {args.parts} --modes {args.modes}"
        + f" --large-assign {args.large_assign} --large-modes {args.large_modes}"
        + (f" --method {args.method}" if args.method else "")
        + f": {args.scenes} random scenes per kind "
        f"of roles, {args.large} 100-drone scenes, {time.perf_counter() - t0:.0f} s with {args.workers} workers"
    ]
    lines += report(rows, large, planar)
    text = "\n".join(lines)
    print(text)
    Path(args.out + ".txt").write_text(text + "\n")
    Path(args.out + ".json").write_text(json.dumps({"random": rows, "large": large, "planar": planar}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
