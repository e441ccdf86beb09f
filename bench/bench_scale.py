"""Record-show scale: a ground grid 1 m apart flies to a sphere 1 m apart, n = 1,000, 5,000 and
16,000 drones, default options (bottleneck assignment, adapted grid), crazyflie21, in the default
auto mode and in partial mode.

Each size runs in its own process (its own peak memory) under a time limit, and prints the seconds
of each stage (assignment; footprints + delays + refinement + search + detours; validation;
writing the plan file), the peak resident memory, makespan / bound and validity. Baseline, side by
side at the smallest size in partial mode: the same pipeline on the fixed 0.1 m / 0.1 s grid of
earlier versions.

    python bench/bench_scale.py [--sizes 1000,5000,16000] [--modes auto,partial] [--limit 900] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import resource
import tempfile
import time
from pathlib import Path

TARGETS = {1000: 5.0, 5000: 30.0, 16000: 120.0}  # seconds, plan + validate (issue 12)


def show(n: int):
    from windres.formations import ground_grid, sphere

    starts = ground_grid(n, spacing=1.0, z=0.0)
    centre = starts.mean(axis=0)
    goals = sphere(n, spacing=1.0)
    goals = goals - goals.mean(axis=0) + [centre[0], centre[1], 0.0]
    goals[:, 2] += 5.0 - goals[:, 2].min()  # the sphere's lowest drone 5 m up
    return starts, goals


def one(n: int, mode: str, fixed_grid: bool, out) -> None:
    import windres

    starts, goals = show(n)
    problem = windres.Problem(starts, goals)
    grid = dict(cell=0.1, dt=0.1) if fixed_grid else {}
    t0 = time.perf_counter()
    plan = windres.plan(problem, mode=mode, **grid)
    t1 = time.perf_counter()
    report = windres.validate(plan)
    t2 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        plan.save(Path(tmp) / "plan.json")
    t3 = time.perf_counter()
    info = plan.extra["planner"]
    out.put(
        {
            "n": n,
            "mode": mode,
            "grid": info["grid"],
            "fixed_grid": fixed_grid,
            "assign_s": info["seconds_assignment"],
            "plan_s": info["seconds_planning"],
            "plan_total_s": t1 - t0,
            "validate_s": t2 - t1,
            "write_s": t3 - t2,
            "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "makespan": plan.makespan,
            "bound": info["lower_bound"],
            "valid": bool(report.valid),
            "detoured": len(info["detoured_drones"]),
        }
    )


def run(n: int, mode: str, fixed_grid: bool, limit: float) -> dict:
    queue = mp.get_context("fork").Queue()
    proc = mp.get_context("fork").Process(target=one, args=(n, mode, fixed_grid, queue))
    t0 = time.perf_counter()
    proc.start()
    proc.join(limit)
    if proc.is_alive():
        proc.kill()
        proc.join()
        return {"n": n, "mode": mode, "fixed_grid": fixed_grid, "finished": False, "seconds": time.perf_counter() - t0}
    if proc.exitcode != 0 or queue.empty():
        return {
            "n": n,
            "mode": mode,
            "fixed_grid": fixed_grid,
            "finished": False,
            "failed": True,
            "exitcode": proc.exitcode,
        }
    return {**queue.get(), "finished": True}


def row(r: dict) -> str:
    label = f"{r['n']:>6} {r['mode']:>8} {'0.1/0.1' if r['fixed_grid'] else 'adapted':>8}"
    if not r["finished"]:
        why = f"failed (exit {r.get('exitcode')})" if r.get("failed") else f"not finished in {r['seconds']:.0f} s"
        return f"{label}  {why}"
    total = r["plan_total_s"] + r["validate_s"]
    target = TARGETS.get(r["n"])
    met = "" if r["fixed_grid"] or target is None else ("yes" if total < target else "NO")
    return (
        f"{label} {r['assign_s']:>8.1f} {r['plan_s']:>8.1f} {r['validate_s']:>8.1f} {r['write_s']:>7.1f} "
        f"{total:>8.1f} {r['peak_mb']:>8.0f} {r['makespan'] / r['bound']:>7.2f} {str(r['valid']):>6} {met:>5}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,5000,16000")
    ap.add_argument("--modes", default="auto,partial")
    ap.add_argument("--limit", type=float, default=900.0, help="seconds per size before it is stopped")
    ap.add_argument("--json", default=None)
    ap.add_argument("--no-baseline", action="store_true", help="skip the fixed-grid run")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    print(
        f"{'n':>6} {'mode':>8} {'grid':>8} {'assign s':>8} {'plan s':>8} {'valid s':>8} {'write s':>7} {'total s':>8} "
        f"{'peak MB':>8} {'ratio':>7} {'valid':>6} {'met':>5}"
    )
    results = []
    for n in sizes:
        for mode in args.modes.split(","):
            results.append(run(n, mode, False, args.limit))
            print(row(results[-1]), flush=True)
            if n == min(sizes) and mode == "partial" and not args.no_baseline:
                results.append(run(n, mode, True, args.limit))
                print(row(results[-1]), flush=True)
    base = next((r for r in results if r["fixed_grid"] and r["finished"]), None)
    new = next(
        (
            r
            for r in results
            if base and not r["fixed_grid"] and r["finished"] and r["n"] == base["n"] and r["mode"] == base["mode"]
        ),
        None,
    )
    if base and new:
        ratio = (base["plan_total_s"] + base["validate_s"]) / (new["plan_total_s"] + new["validate_s"])
        print(
            f"plan + validate at n = {new['n']}, {new['mode']} mode: fixed 0.1 m / 0.1 s grid "
            f"/ adapted grid = {ratio:.2f}x"
        )
    print(
        "total = plan (incl. assignment) + validate; ratio = makespan / bound (slowest straight flight of the "
        "bottleneck assignment); targets: 1,000 <= 5 s, 5,000 < 30 s, 16,000 < 120 s and < 8 GB"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
