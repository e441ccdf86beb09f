"""Where the smooth programme's planning time goes, horizon by horizon, on the dense 100-drone
scenes of bench_complete_planner.py (interchangeable drones, the planner's defaults): for every
horizon tried (cold, or warm from a longer valid one), its worst shortfall after each sweep, the
outcome and the seconds it took; for a horizon that gives no plan, the pair short at its last
iterate (drones, when, how far, and the pair's poses). Then the share of the planning time spent
on horizons that gave no plan, and the sweeps that the valid ones needed.

    python bench/bench_smooth_horizons.py                  # the fifteen dense scenes, 2 workers
    python bench/bench_smooth_horizons.py --dense 1 14 --mode partial --bows 2

--bows N tries every cold horizon that gives no plan again with N-1 other seeds for the initial
bows (the planner itself tries each once), to tell a wall of the scene from one of the start
(their time is left out of the planning seconds).
The planner is observed, not changed: SmoothTrajectories.solve and _sweep are wrapped to record.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


RECORDS: list = []  # one per horizon the planner tries, in this worker process
BOWS = [1]


def _record() -> None:
    """Wraps the programme's solve (once per process) to append one record per horizon to RECORDS."""
    import windres.smooth_trajectories as st

    if getattr(st.SmoothTrajectories.solve, "recorded", False):
        return
    solve, sweep = st.SmoothTrajectories.solve, st.SmoothTrajectories._sweep

    def recorded_sweep(self, a, drones):
        out = sweep(self, a, drones)
        self.last_iterate = a.copy()
        return out

    def recorded_solve(self, sweeps=st.SWEEPS, accept=None):
        if getattr(self, "is_retry", False):
            return solve(self, sweeps, accept)
        t0 = time.perf_counter()
        history = []
        self.verbose = True
        st.print = lambda message, flush=False: history.append(float(message.split()[-1]))
        try:
            plan = solve(self, sweeps, accept)
        finally:
            del st.print
            self.verbose = False
        valid = plan is not None and plan.accepted is not False
        record = {
            "warm": self.warm_accelerations is not None,
            "horizon": self.horizon,
            "history": history,
            "valid": valid,
            "seconds": time.perf_counter() - t0,
        }
        if not valid and getattr(self, "last_iterate", None) is not None:
            record["short"] = _worst_pair(self, self.last_iterate)
        RECORDS.append(record)
        if not valid and not record["warm"] and BOWS[0] > 1:
            t1 = time.perf_counter()
            record["other_bows"] = [_retry(self, accept, seed) for seed in range(self.seed + 1, self.seed + BOWS[0])]
            record["retry_seconds"] = time.perf_counter() - t1
        return plan

    recorded_solve.recorded = True
    st.SmoothTrajectories.solve = recorded_solve
    st.SmoothTrajectories._sweep = recorded_sweep


def _retry(programme, accept, seed) -> bool:
    """The same cold horizon from bows of another seed: valid or not (not recorded as tried)."""
    import windres.smooth_trajectories as st

    again = st.SmoothTrajectories.__new__(st.SmoothTrajectories)
    again.__dict__.update(programme.__dict__)
    again.seed, again.is_retry, again.last_iterate = seed, True, None
    plan = st.SmoothTrajectories.solve(again, accept=accept)
    return plan is not None and plan.accepted is not False


def _worst_pair(programme, a) -> dict:
    """The pair furthest short at iterate a: drones, sample time, shortfall, and its poses."""
    pos, vel = programme.states(a)
    kappa = programme._stopping_scale(vel)
    worst = (0.0, None)
    for i in range(programme.n):
        near = programme.pairs.near_drones(i, pos, vel, kappa)
        gaps = programme.pairs.gaps(i, pos, vel, kappa, near)
        if gaps.size and gaps.min() < worst[0]:
            s, j = np.unravel_index(np.argmin(gaps), gaps.shape)
            worst = (float(gaps[s, j]), (i, int(near[j]), float(programme.kin.times[s])))
    if worst[1] is None:
        return {}
    i, j, t = worst[1]
    ends = {}
    for name, poses in (("start", programme.starts), ("goal", programme.goals)):
        d = poses[j] - poses[i]
        ends[name] = (float(np.hypot(d[0], d[1])), float(d[2]))
    return {"drones": (i, j), "t": t, "gap": worst[0], "ends": ends, "holds": (programme.holds[i], programme.holds[j])}


def scene_job(args) -> dict:
    seed, mode, bows = args
    from bench_complete_planner import _against_bottleneck_bound, dense_scene

    import windres

    RECORDS.clear()
    BOWS[0] = bows
    _record()
    starts, goals = dense_scene(seed)
    t0 = time.perf_counter()
    plan = windres.plan(windres.Problem(starts, goals), mode=mode, assign="bottleneck")
    retries = sum(record.get("retry_seconds", 0.0) for record in RECORDS)  # not the planner's time
    out = {
        "seed": seed,
        "seconds": time.perf_counter() - t0 - retries,
        "makespan": plan.makespan,
        "records": list(RECORDS),
    }
    _against_bottleneck_bound(out, starts, goals)
    return out


def _describe(record: dict) -> str:
    kind = "warm" if record["warm"] else "cold"
    verdict = "valid" if record["valid"] else "no plan"
    history = " ".join(f"{100 * h:+.1f}" for h in record["history"])
    line = f"    {record['horizon']:.3f} s {kind} {verdict:7s} {record['seconds']:5.2f} s"
    line += f", worst shortfall per sweep (cm): {history}"
    short = record.get("short")
    if short:
        (dxy0, dz0), (dxy1, dz1) = short["ends"]["start"], short["ends"]["goal"]
        holds = "; ".join(f"{h[0]:.2f}/{h[1]:.2f}" for h in short["holds"])
        line += (
            f"\n        short {-100 * short['gap']:.1f} cm: drones {short['drones'][0]}-{short['drones'][1]} at "
            f"{short['t']:.2f} s; apart at the start {dxy0:.3f} m across, {dz0:+.3f} m up; at the goal {dxy1:.3f} m "
            f"across, {dz1:+.3f} m up; holds (s at start/goal) {holds}"
        )
    if "other_bows" in record:
        line += f"\n        other bows: {sum(record['other_bows'])} of {len(record['other_bows'])} valid"
    return line


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dense", type=int, nargs="*", default=list(range(15)))
    ap.add_argument("--mode", default="auto", choices=("auto", "full", "partial"))
    ap.add_argument("--bows", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(scene_job, [(seed, args.mode, args.bows) for seed in args.dense]))
    print(
        f"bench_smooth_horizons.py: {len(results)} dense 100-drone scenes, mode {args.mode}, "
        f"{time.perf_counter() - t0:.0f} s with {args.workers} workers"
    )
    failed = {"cold": 0.0, "warm": 0.0}
    smooth_seconds = 0.0
    valid_sweeps = []
    for out in results:
        print(f"  seed {out['seed']}: {out['ratio']:.3f}x the bottleneck bound, {out['seconds']:.1f} s planning")
        for record in out["records"]:
            print(_describe(record))
            smooth_seconds += record["seconds"]
            if record["valid"]:
                valid_sweeps.append(len(record["history"]))
            else:
                failed["warm" if record["warm"] else "cold"] += record["seconds"]
    total = sum(out["seconds"] for out in results)
    ratios = [out["ratio"] for out in results]
    print(f"ratio mean {np.mean(ratios):.3f}, max {np.max(ratios):.3f}; planning {total:.1f} s in all")
    share = 100 * sum(failed.values()) / total
    print(
        f"smooth horizons: {smooth_seconds:.1f} s ({100 * smooth_seconds / total:.0f} % of planning); those that "
        f"gave no plan {failed['cold']:.1f} s cold + {failed['warm']:.1f} s warm ({share:.0f} %)"
    )
    if valid_sweeps:
        counts = np.bincount(valid_sweeps)
        print("sweeps of the valid horizons: " + ", ".join(f"{k}: {c}" for k, c in enumerate(counts) if c))


if __name__ == "__main__":
    main()
