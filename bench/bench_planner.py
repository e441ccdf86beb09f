"""Planning time (footprints + delays + schedule) at n = 10 ... 1000 drones, side by side with the
paper's brute-force delay computation measured in the same run, peak memory, and makespan next to
the lower bound (the slowest drone's straight-line time).

Random start and goal formations (0.35 m apart) in a 5 x 5 x 3 m arena up to 100 drones and in
show-sized arenas above (area and height grow with n); Hungarian assignment, partial compatibility.
Each n runs in its own process so its peak memory is its own.

    python bench/bench_planner.py                 # all sizes
    python bench/bench_planner.py 10 100          # chosen sizes
    python bench/bench_planner.py --fixed-roles   # makespans when drone i must reach goal i
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
import time

import numpy as np

SIZES = [10, 50, 100, 200, 1000]
BRUTE_SAMPLE = 120  # ordered pairs timed with the brute force when there are more


def arena(n: int):
    if n <= 100:
        return (0.0, 0.0, 0.3), (5.0, 5.0, 3.0)
    side = 5.0 * np.sqrt(n / 100.0)
    return (0.0, 0.0, 0.3), (side, side, 3.0 + 7.0 * n / 1000.0)


def one(n: int) -> dict:
    import windres
    from windres import _core
    from windres.formations import random_formation
    from windres.planner import assign_goals

    rng = np.random.default_rng(n)
    low, high = arena(n)
    starts = random_formation(n, rng, low, high, 0.35)
    goals = random_formation(n, rng, low, high, 0.35)
    problem = windres.Problem(starts, goals)
    goals = goals[assign_goals(starts, goals, "hungarian")]
    mode = _core.Compatibility.PARTIAL
    grid = _core.GridSpec(0.1, 0.1)

    t0 = time.perf_counter()
    formation = _core.Formation(problem.profile, starts, goals, grid, 0)
    t1 = time.perf_counter()
    coarse = formation.delays(mode)
    t2 = time.perf_counter()
    fine = formation.delays(mode, 0.02)
    t3 = time.perf_counter()
    schedule = formation.schedule(mode, _core.ScheduleOptions(200, 8, 0, True, 0.02))
    t4 = time.perf_counter()
    paper_schedule = formation.schedule(mode, _core.ScheduleOptions(200, 8, 0, False, 0.0))

    # The paper's brute force: for every ordered pair, raise the delay step by step and re-reserve
    # every tile. Timed on a sample of pairs when there are many, and checked against the fast delays.
    pairs = [(i, j) for i in range(n) for j in range(n) if i != j]
    sample = (
        pairs if len(pairs) <= BRUTE_SAMPLE else [pairs[k] for k in rng.choice(len(pairs), BRUTE_SAMPLE, replace=False)]
    )
    fast = coarse.to_numpy()
    tb = time.perf_counter()
    mismatches = 0
    for i, j in sample:
        ref = formation.brute_force_delay(i, j, mode)
        mismatches += (-1 if ref is None else ref) != fast[i, j]
    brute = (time.perf_counter() - tb) * len(pairs) / len(sample)

    planning = (t1 - t0) + (t4 - t3)  # footprints + schedule() (delays, refinement, search)
    search = max(0.0, (t4 - t3) - (t3 - t1))  # schedule() minus its delays and refinement
    return {
        "n": n,
        "footprints_s": t1 - t0,
        "grid_delays_s": t2 - t1,
        "refine_s": t3 - t2,
        "schedule_total_s": t4 - t3,
        "planning_s": planning,
        "brute_force_delays_s": brute,
        "search_s": search,
        "brute_force_extrapolated": len(sample) < len(pairs),
        "brute_force_pairs_checked": len(sample),
        "brute_force_mismatches": int(mismatches),
        "constrained_pairs": int(coarse.constrained_pairs),
        "constrained_pairs_refined": int(fine.constrained_pairs),
        "makespan": schedule.makespan,
        "makespan_paper": paper_schedule.makespan,
        "lower_bound": schedule.lower_bound,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }


def fixed_roles(sizes=(10, 25, 50), seeds=5) -> list[dict]:
    """Harder transitions: drone i must reach goal row i (a show with fixed roles), partial mode.
    Mean makespan of windres (refined delays, independent pairs), the paper's algorithm (tile-only
    delays, its start-time formula), goal swapping from the fixed roles, and the lower bound, over
    the seeds where every method found a plan; mean planning time of windres."""
    import windres
    from windres.formations import random_formation

    rows = []
    for n in sizes:
        got = {"windres": [], "paper": [], "swap": [], "bound": [], "seconds": []}
        planned = 0
        for seed in range(seeds):
            rng = np.random.default_rng(1000 * n + seed)
            s = random_formation(n, rng, (0, 0, 0.3), (5, 5, 3), 0.35)
            g = random_formation(n, rng, (0, 0, 0.3), (5, 5, 3), 0.35)
            problem = windres.Problem(s, g)
            try:
                t0 = time.perf_counter()
                # Start times only (the paper's setting): bench_complete_planner.py measures detours.
                a = windres.plan(problem, assign="identity", mode="partial", seed=seed, detours=False)
                t1 = time.perf_counter()
                b = windres.plan(
                    problem,
                    assign="identity",
                    mode="partial",
                    seed=seed,
                    exact_interval=0.0,
                    independent_pairs=False,
                    detours=False,
                )
                c = windres.plan(problem, method="swap", assign="identity", mode="partial", seed=seed, detours=False)
            except RuntimeError:
                continue  # drones that block each other in every order
            planned += 1
            got["windres"].append(a.makespan)
            got["paper"].append(b.makespan)
            got["swap"].append(c.makespan)
            got["bound"].append(a.extra["planner"]["lower_bound"])
            got["seconds"].append(t1 - t0)
        rows.append(
            {
                "n": n,
                "planned": planned,
                "seeds": seeds,
                **{k: float(np.mean(v)) if v else float("nan") for k, v in got.items()},
            }
        )
    return rows


def main(argv: list[str]) -> None:
    if argv and argv[0] == "--one":
        print(json.dumps(one(int(argv[1]))))
        return
    if argv and argv[0] == "--fixed-roles":
        rows = fixed_roles()
        print(
            " ".join(
                f"{h:>12}" for h in ("n", "planned", "windres s", "windres", "paper alg.", "goal swap", "lower bd")
            )
        )
        for r in rows:
            print(
                " ".join(
                    f"{v:>12}"
                    for v in (
                        r["n"],
                        f"{r['planned']}/{r['seeds']}",
                        f"{r['seconds']:.3f}",
                        f"{r['windres']:.2f}",
                        f"{r['paper']:.2f}",
                        f"{r['swap']:.2f}",
                        f"{r['bound']:.2f}",
                    )
                )
            )
        print("mean makespan [s] over the seeds every method planned; fixed roles (drone i to goal i), partial mode")
        print(
            "paper alg. = tile-only delays + the paper's start-time formula; "
            "goal swap = Algorithm 2 from the fixed roles"
        )
        json.dump(rows, open("bench/results/planner_fixed_roles.json", "w"), indent=1)
        return
    sizes = [int(a) for a in argv] or SIZES
    rows = []
    for n in sizes:
        out = subprocess.run([sys.executable, __file__, "--one", str(n)], capture_output=True, text=True, check=True)
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
    head = (
        "n",
        "plan s",
        "footpr s",
        "delays s",
        "refine s",
        "brute s",
        "delays x",
        "plan x",
        "peak MB",
        "makespan",
        "paper alg.",
        "lower bd",
    )
    print(" ".join(f"{h:>10}" for h in head))
    for r in rows:
        brute = f"{r['brute_force_delays_s']:.1f}{'*' if r['brute_force_extrapolated'] else ''}"
        print(
            " ".join(
                f"{v:>10}"
                for v in (
                    r["n"],
                    f"{r['planning_s']:.3f}",
                    f"{r['footprints_s']:.3f}",
                    f"{r['grid_delays_s']:.3f}",
                    f"{r['refine_s']:.3f}",
                    brute,
                    f"{r['brute_force_delays_s'] / max(r['grid_delays_s'] + r['refine_s'], 1e-9):.0f}x",
                    f"{(r['footprints_s'] + r['brute_force_delays_s'] + r['search_s']) / r['planning_s']:.0f}x",
                    f"{r['peak_rss_mb']:.0f}",
                    f"{r['makespan']:.2f}",
                    f"{r['makespan_paper']:.2f}",
                    f"{r['lower_bound']:.2f}",
                )
            )
        )
    print("plan s = footprints + delays + exact refinement + schedule search (Algorithm 1), seconds")
    print(
        "delays x = brute-force delays (paper: raise each delay, re-reserve every tile) "
        "/ windres delays incl. refinement"
    )
    print("plan x = planning with brute-force delays / windres planning (footprints and search shared), same run")
    print("* brute force timed on a random sample of ordered pairs and scaled to all n(n-1) pairs")
    print("paper alg. = makespan with tile-only delays and the paper's start-time formula (no refinement)")
    bad = sum(r["brute_force_mismatches"] for r in rows)
    print(f"delays equal to the brute force on every checked pair: {'yes' if bad == 0 else f'NO ({bad} mismatches)'}")
    json.dump(rows, open("bench/results/planner.json", "w"), indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
