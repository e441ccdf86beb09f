"""Two builds of windres side by side on the transitions that fly smooth trajectories: each scene is
planned (auto mode, the CLI's defaults) by one build and then by the other, in two processes kept
for the whole run and taking turns scene by scene, the order alternating, so that the machine's slow
and fast spells hit both alike. Prints each scene's planning seconds per build, their ratio, each
build's makespan, and whether the two plans are the same (every drone's pieces, start time and
goal, bit for bit).

    .venv/bin/python bench/bench_plan_builds.py OLD_DIR NEW_DIR [--dense 0 1 2 3 4] [--room 3 7 12]
                                                                [--rounds 1]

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


def worker(room_seeds, dense_seeds) -> None:
    """Runs in the child: plans the scene named on each line of stdin, answers one JSON line."""
    import windres

    table = scenes(room_seeds, dense_seeds)
    for line in sys.stdin:
        s, g, arena, assign = table[line.strip()]
        t0 = time.perf_counter()
        plan = windres.plan(windres.Problem(s, g, arena=arena), assign=assign)
        seconds = time.perf_counter() - t0
        digest = hashlib.sha1(json.dumps(plan.to_json()["drones"], sort_keys=True).encode()).hexdigest()
        print(json.dumps({"seconds": seconds, "makespan": plan.makespan, "digest": digest}), flush=True)


def start(build: str, args) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([build, HERE]))
    command = [sys.executable, __file__, "--worker", "--room", *map(str, args.room), "--dense", *map(str, args.dense)]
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
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.room, args.dense)
        return 0
    builds = {"old": start(args.old, args), "new": start(args.new, args)}
    sys.path.insert(0, HERE)
    names = list(scenes(args.room, args.dense))
    print(
        f"{'scene':18s} {'old s':>8s} {'new s':>8s} {'new/old':>8s} {'old makespan':>13s} {'new makespan':>13s}"
        "  same plan"
    )
    totals = {"old": 0.0, "new": 0.0}
    for k, name in enumerate(names):
        seconds, answers = {"old": [], "new": []}, {}
        for turn in range(args.rounds):
            order = ("old", "new") if (k + turn) % 2 == 0 else ("new", "old")
            for build in order:
                answers[build] = ask(builds[build], name)
                seconds[build].append(answers[build]["seconds"])
        median = {b: statistics.median(v) for b, v in seconds.items()}
        for b in totals:
            totals[b] += median[b]
        same = answers["old"]["digest"] == answers["new"]["digest"]
        timing = f"{median['old']:8.2f} {median['new']:8.2f} {median['new'] / median['old']:8.2f}x"
        makespans = f"{answers['old']['makespan']:13.3f} {answers['new']['makespan']:13.3f}"
        print(f"{name:18s} {timing} {makespans}  {same}")
    print(f"{'all scenes':18s} {totals['old']:8.2f} {totals['new']:8.2f} {totals['new'] / totals['old']:8.2f}x")
    for process in builds.values():
        process.stdin.close()
        process.wait()
    return 0


if __name__ == "__main__":
    sys.exit(main())
