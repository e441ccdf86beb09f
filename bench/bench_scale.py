"""Record-show scale: a ground grid 1 m apart flies to a sphere 1 m apart, n = 1,000, 5,000 and
16,000 drones, default options (auto mode, bottleneck assignment, adapted grid), crazyflie21, and
in partial mode, each run stopped after --limit seconds.

Each run is its own process (its own peak memory) under a time limit, and prints the seconds of
each stage: the assignment; footprints + delays + schedule search (+ detours); validation's
feasibility checks (plan_checks), its flights and footprints (0 where the planner's are reused) and
its buffer check (reservation sweep + exact confirmation); writing and reading the plan file; then
the peak resident memory, makespan / bound and validity.

Baseline, side by side in the same invocation: --baseline DIR runs the same pipeline with the
windres package found in DIR (e.g. a copy of an earlier version's python/ folder), at the sizes of
--baseline-sizes; which of the two runs first alternates from size to size.

    python bench/bench_scale.py [--sizes 1000,5000,16000] [--modes auto,partial] [--limit 900]
                                [--baseline DIR] [--baseline-sizes 1000,5000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

TARGETS = {1000: 5.0, 5000: 30.0, 16000: 120.0}  # seconds, plan + validate (issue 12)
MEMORY_TARGET_MB = 8 * 1024  # at 16,000 drones


def show(n: int):
    from windres.formations import ground_grid, sphere

    starts = ground_grid(n, spacing=1.0, z=0.0)
    centre = starts.mean(axis=0)
    goals = sphere(n, spacing=1.0)
    goals = goals - goals.mean(axis=0) + [centre[0], centre[1], 0.0]
    goals[:, 2] += 5.0 - goals[:, 2].min()  # the sphere's lowest drone 5 m up
    return starts, goals


def peak_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def one(n: int, mode: str) -> dict:
    """Plan, validate, write and read the show in this process."""
    import tempfile

    import windres
    from windres.timed_plan import TimedPlan

    starts, goals = show(n)
    t0 = time.perf_counter()
    plan = windres.plan(windres.Problem(starts, goals), mode=mode)
    t1 = time.perf_counter()
    planned_mb = peak_mb()
    report = windres.validate(plan)
    t2 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        plan.save(Path(tmp) / "plan.json")
        t3 = time.perf_counter()
        loaded = TimedPlan.load(Path(tmp) / "plan.json")
        t4 = time.perf_counter()
    info = plan.extra["planner"]
    stages = getattr(report, "seconds", {}) or {}
    return {
        "n": n,
        "mode": mode,
        "grid": info["grid"],
        "assign_s": info["seconds_assignment"],
        "plan_s": info["seconds_planning"],
        "plan_total_s": t1 - t0,
        "validate_s": t2 - t1,
        "feasibility_s": stages.get("feasibility"),
        "flights_s": stages.get("flights"),
        "buffers_s": stages.get("buffers"),
        "write_s": t3 - t2,
        "read_s": t4 - t3,
        "plan_peak_mb": planned_mb,
        "peak_mb": peak_mb(),
        "makespan": plan.makespan,
        "bound": info["lower_bound"],
        "valid": bool(report.valid),
        "violations": len(report.violations),
        "wind_entries": len(report.wind_entries),
        "unconfirmed": len(report.unconfirmed),
        "read_back": bool(loaded.n == plan.n and (loaded.start_times == plan.start_times).all()),
    }


def run(n: int, mode: str, limit: float, package_dir: str, label: str) -> dict:
    """`one` in a fresh interpreter importing windres from package_dir."""
    env = {**os.environ, "PYTHONPATH": package_dir}
    cmd = [sys.executable, __file__, "--one", str(n), mode]
    t0 = time.perf_counter()
    head = {"n": n, "mode": mode, "code": label, "load": os.getloadavg()[0]}
    try:
        done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=limit)
    except subprocess.TimeoutExpired:
        return {**head, "finished": False, "seconds": time.perf_counter() - t0}
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    if done.returncode != 0 or not lines:
        why = (done.stderr.strip().splitlines() or ["no output"])[-1]
        return {**head, "finished": False, "failed": True, "exitcode": done.returncode, "why": why}
    return {**head, **json.loads(lines[-1]), "finished": True}


HEADER = (
    f"{'n':>6} {'mode':>8} {'code':>5} {'assign':>7} {'plan':>6} {'check':>6} {'flight':>6} {'buffer':>6} "
    f"{'write':>6} {'read':>5} {'total':>7} {'plan MB':>8} {'peak MB':>8} {'ratio':>6} {'valid':>6} {'met':>4} "
    f"{'load':>5}"
)


def _s(v) -> str:
    return "     -" if v is None else f"{v:>6.1f}"


def row(r: dict) -> str:
    label = f"{r['n']:>6} {r['mode']:>8} {r['code']:>5}"
    if not r["finished"]:
        why = f"failed (exit {r.get('exitcode')}: {r.get('why')})" if r.get("failed") else "not finished"
        return f"{label}  {why} after {r.get('seconds', 0):.0f} s (load {r['load']:.1f})"
    total = r["plan_total_s"] + r["validate_s"]
    target = TARGETS.get(r["n"])
    memory_ok = r["n"] != 16000 or r["peak_mb"] < MEMORY_TARGET_MB
    met = "" if target is None else ("yes" if total <= target and memory_ok else "NO")
    return (
        f"{label} {r['assign_s']:>7.1f} {r['plan_s']:>6.1f} {_s(r['feasibility_s'])} {_s(r['flights_s'])} "
        f"{_s(r['buffers_s'])} {r['write_s']:>6.1f} {r['read_s']:>5.1f} {total:>7.1f} {r['plan_peak_mb']:>8.0f} "
        f"{r['peak_mb']:>8.0f} {r['makespan'] / r['bound']:>6.3f} {str(r['valid']):>6} {met:>4} {r['load']:>5.1f}"
    )


def compare(new: dict, base: dict) -> str:
    """The two codes' results on the same show: the same plan and verdict, and the time ratio."""
    if not (new.get("finished") and base.get("finished")):
        return ""
    same = all(new[k] == base[k] for k in ("makespan", "valid", "violations", "wind_entries", "unconfirmed"))
    ratio = (base["plan_total_s"] + base["validate_s"]) / (new["plan_total_s"] + new["validate_s"])
    return (
        f"  n = {new['n']} {new['mode']}: plan + validate {ratio:.2f}x faster than the baseline, peak memory "
        f"{new['peak_mb'] / base['peak_mb']:.2f}x; makespan, verdict, wind entries and unconfirmed clashes "
        + ("identical" if same else f"DIFFER (makespan {new['makespan']} vs {base['makespan']})")
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,5000,16000")
    ap.add_argument("--modes", default="auto,partial")
    ap.add_argument("--limit", type=float, default=900.0, help="seconds per run before it is stopped")
    ap.add_argument("--baseline", default=None, help="a folder holding an earlier windres package")
    ap.add_argument("--baseline-sizes", default="1000,5000")
    ap.add_argument("--json", default=None)
    ap.add_argument("--one", nargs=2, metavar=("N", "MODE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(one(int(args.one[0]), args.one[1])), flush=True)
        return
    import windres

    current = str(Path(windres.__file__).resolve().parent.parent)
    base_sizes = {int(s) for s in args.baseline_sizes.split(",")} if args.baseline else set()
    print(HEADER, flush=True)
    results = []
    for k, n in enumerate(int(s) for s in args.sizes.split(",")):
        for mode in args.modes.split(","):
            codes = [("new", current)] + ([("base", args.baseline)] if n in base_sizes else [])
            done = {}
            for label, where in codes if k % 2 == 0 else codes[::-1]:
                done[label] = run(n, mode, args.limit, where, label)
                results.append(done[label])
                print(row(done[label]), flush=True)
            if "base" in done:
                print(compare(done["new"], done["base"]), flush=True)
    print(
        "seconds: assign = assignment; plan = footprints, delays, schedule search (and detours); validate = check "
        "(feasibility) + flight (flights and footprints, 0 where the planner's are reused) + buffer (reservation "
        "sweep + exact confirmation); total = plan incl. assignment + validate; plan MB = peak after planning; "
        "ratio = makespan / bound (slowest straight flight of the bottleneck assignment); load = load average at "
        "the start; targets: 1,000 <= 5 s, 5,000 < 30 s, 16,000 < 120 s and < 8 GB"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
