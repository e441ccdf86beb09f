"""Two builds of windres side by side on the transitions that fly smooth trajectories: each scene is
planned (auto mode, the CLI's defaults) by one build and then by the other, in two processes kept
for the whole run and taking turns scene by scene, the order alternating, so that the machine's slow
and fast spells hit both alike. Prints each scene's planning seconds per build, their ratio, each
build's makespan, and whether the two plans are the same (every drone's pieces, start time and
goal, bit for bit); then the exact check of each build's plan (windres.validate at --check-dt, the
check the planner runs on every smooth plan) per build, its ratio, and whether the reports agree.

    .venv/bin/python bench/bench_plan_builds.py OLD_DIR NEW_DIR [--dense 0 1 2 3 4] [--room 3 7 12]
                                                                [--rounds 1] [--mode auto]
                                                                [--check-dt 0.01]

Scenes: bench_complete_planner.py's planar fixed-role cases (30 and 60 drones, the 10-drone line
swap), its random room transitions of the given seeds with fixed roles, and its random 100-drone
transitions in the dense box of the given seeds (interchangeable drones). OLD_DIR and NEW_DIR hold
a `windres` package each (e.g. a copy of python/windres with its extension module).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def scenes(room_seeds, dense_seeds) -> dict:
    """name -> (starts, goals, arena, assign)."""
    from bench_complete_planner import ROOM, dense_scene, planar_scenes, random_scene

    out = {name: (s, g, ROOM, "identity") for name, (s, g) in planar_scenes().items()}
    for seed in room_seeds:
        s, g = random_scene(seed)
        out[f"room {seed}"] = (s, g, ROOM, "identity")
    for seed in dense_seeds:
        s, g = dense_scene(seed)
        out[f"dense 100 #{seed}"] = (s, g, None, "bottleneck")
    return out


def worker(room_seeds, dense_seeds, mode: str, check_dt: float) -> None:
    """Runs in the child: plans the scene named on each line of stdin and checks the plan, answers
    one JSON line."""
    import windres

    table = scenes(room_seeds, dense_seeds)
    for line in sys.stdin:
        s, g, arena, assign = table[line.strip()]
        t0 = time.perf_counter()
        plan = windres.plan(windres.Problem(s, g, arena=arena), assign=assign, mode=mode)
        seconds = time.perf_counter() - t0
        report = windres.validate(plan, sample_dt=check_dt)
        check_seconds = time.perf_counter() - t0 - seconds
        clashes = [str(v) for v in report.violations + report.wind_entries]
        print(
            json.dumps(
                {
                    "seconds": seconds,
                    "makespan": plan.makespan,
                    "digest": _digest(plan.to_json()["drones"]),
                    "check_seconds": check_seconds,
                    "report": _digest([report.valid, clashes]),
                }
            ),
            flush=True,
        )


def _digest(data) -> str:
    return hashlib.sha1(json.dumps(data, sort_keys=True).encode()).hexdigest()


def start(build: str, args) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([build, HERE]))
    command = [sys.executable, __file__, "--worker", "--room", *map(str, args.room), "--dense", *map(str, args.dense)]
    command += ["--mode", args.mode, "--check-dt", str(args.check_dt)]
    return subprocess.Popen(command, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)


def ask(process: subprocess.Popen, name: str) -> dict:
    process.stdin.write(name + "\n")
    process.stdin.flush()
    return json.loads(process.stdout.readline())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", nargs="?")
    ap.add_argument("new", nargs="?")
    ap.add_argument("--room", type=int, nargs="*", default=[3, 7, 12])
    ap.add_argument("--dense", type=int, nargs="*", default=[0, 1, 2, 3, 4])
    ap.add_argument("--rounds", type=int, default=1, help="turns per scene and build (the median is printed)")
    ap.add_argument("--mode", default="auto", help="the planner's compatibility mode (auto, full, partial)")
    ap.add_argument("--check-dt", type=float, default=0.01, help="the exact check's sample_dt (s)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.room, args.dense, args.mode, args.check_dt)
        return 0
    builds = {"old": start(args.old, args), "new": start(args.new, args)}
    sys.path.insert(0, HERE)
    names = list(scenes(args.room, args.dense))
    print(
        f"{'scene':18s} {'old s':>8s} {'new s':>8s} {'new/old':>8s} {'old makespan':>13s} {'new makespan':>13s}"
        f"  same plan {'old check':>9s} {'new check':>9s} {'new/old':>8s}  same report"
    )
    totals = {"old": 0.0, "new": 0.0}
    check_totals = {"old": 0.0, "new": 0.0}
    for k, name in enumerate(names):
        seconds, checks, answers = {"old": [], "new": []}, {"old": [], "new": []}, {}
        for turn in range(args.rounds):
            order = ("old", "new") if (k + turn) % 2 == 0 else ("new", "old")
            for build in order:
                answers[build] = ask(builds[build], name)
                seconds[build].append(answers[build]["seconds"])
                checks[build].append(answers[build]["check_seconds"])
        median = {b: statistics.median(v) for b, v in seconds.items()}
        check = {b: statistics.median(v) for b, v in checks.items()}
        for b in totals:
            totals[b] += median[b]
            check_totals[b] += check[b]
        same = answers["old"]["digest"] == answers["new"]["digest"]
        same_report = answers["old"]["report"] == answers["new"]["report"]
        timing = f"{median['old']:8.2f} {median['new']:8.2f} {median['new'] / median['old']:8.2f}x"
        makespans = f"{answers['old']['makespan']:13.3f} {answers['new']['makespan']:13.3f}"
        checking = f"{check['old']:9.3f} {check['new']:9.3f} {check['new'] / check['old']:8.2f}x"
        print(f"{name:18s} {timing} {makespans}  {str(same):9s} {checking}  {same_report}")
    timing = f"{totals['old']:8.2f} {totals['new']:8.2f} {totals['new'] / totals['old']:8.2f}x"
    checking = (
        f"{check_totals['old']:9.3f} {check_totals['new']:9.3f} {check_totals['new'] / check_totals['old']:8.2f}x"
    )
    print(f"{'all scenes':18s} {timing} {'':27s}  {'':9s} {checking}")
    for process in builds.values():
        process.stdin.close()
        process.wait()
    return 0


if __name__ == "__main__":
    sys.exit(main())
