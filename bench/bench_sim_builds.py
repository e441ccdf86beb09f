"""Two builds of windres side by side: the simulation speed of bench_sim.py's scenes (n = 100, wind
on, grid neighbours) with each build, the builds taking turns in fresh processes so that the
machine's slow and fast spells hit both alike. Prints each build's best and median rate and the
ratio of the medians. With --clock cpu the rate is per second of the process's CPU time instead
of wall-clock time: on a machine whose cores are busy with other work a one-thread run then loses
only what it loses to shared caches, not the time it waits for a core (with several threads the
CPU time counts the spinning too, so only one-thread rates compare that way).

    .venv/bin/python bench/bench_sim_builds.py OLD_DIR NEW_DIR [--threads 1 2] [--rounds 6] [--n 100 1000]
                                                               [--clock wall|cpu] [--quiet-below 0.05]
                                                               [--realtime] [--interleave [--also DIR ...]]

With --quiet-below only runs during which some task waited for a CPU less than that share of the
time count (machine_quiet.py: on a shared machine two-thread rates mean something only from quiet
runs); a build's turn is taken again, up to 40 times, until 4 of its runs were quiet. "kept" gives
the quiet runs per build, "thrown" the others. With --realtime (root) each timed simulation runs at
real-time priority, ahead of the other processes (machine_quiet.realtime; the imports and the
result's conversion do not), for a machine that is never quiet.

With --interleave each build keeps one process for the whole comparison and the builds take turns
run by run (the order alternating), instead of turn by turn in fresh processes: on a virtual
machine whose speed jumps between levels for seconds at a time (where the host places its cores),
turns of 4 runs apart can land on different levels; runs a few milliseconds apart rarely do. With
--also, more builds take the same turns: each adds its median and the ratio of it to OLD's.

OLD_DIR and NEW_DIR are directories that hold a `windres` package each (e.g. a copy of python/windres
with the extension module of that build: scripts/dev-build copies it there).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import machine_quiet  # noqa: E402


def seconds_for(n: int) -> float:
    """Length of the move (simulated s): 10 s as in bench_sim.py, shorter for large swarms."""
    return 10.0 if n <= 100 else 1000.0 / n


def worker(scene: str, threads: int, repeats: int, n: int, clock: str, realtime: bool) -> None:
    """Runs in the child process: prints one rate per repeat, with the share of its time during
    which some task waited for a CPU."""
    import bench_sim

    seconds = seconds_for(n)
    refs = bench_sim.references(n, seconds, scene=scene)
    for _ in range(repeats):
        cpu = time.process_time()
        with machine_quiet.realtime(realtime):
            res, waited = machine_quiet.cpu_wait_share(lambda: bench_sim.run_once(refs, seconds, "grid", threads))
        cpu = time.process_time() - cpu  # the run includes converting the result: a little more than the loop
        print(f"{seconds / (res.wall_seconds if clock == 'wall' else cpu):.3f} {waited:.4f}")


def rates(package_dir: str, scene: str, threads: int, n: int, clock: str, realtime: bool) -> list[tuple[float, float]]:
    """(rate, share of the time some task waited for a CPU) of each of one turn's 4 runs."""
    env = dict(os.environ, PYTHONPATH=os.path.abspath(package_dir))
    args = ["--worker", scene, str(threads), "4", str(n), clock, "rt" if realtime else "-"]
    out = subprocess.run(
        [sys.executable, os.path.abspath(__file__), *args], env=env, capture_output=True, text=True, check=True
    ).stdout
    return [(float(r), float(w)) for r, w in (line.split() for line in out.splitlines() if line.strip())]


def serve() -> None:
    """Runs in a build's process under --interleave: one run per request line ("scene threads n clock
    rt|-"), answered with its rate and the share of its time during which some task waited for a CPU."""
    import bench_sim

    refs = {}
    for line in sys.stdin:
        scene, threads, n, clock, rt = line.split()
        n, threads = int(n), int(threads)
        seconds = seconds_for(n)
        if (scene, n) not in refs:
            refs[scene, n] = bench_sim.references(n, seconds, scene=scene)
        ref = refs[scene, n]
        cpu = time.process_time()
        with machine_quiet.realtime(rt == "rt"):
            res, waited = machine_quiet.cpu_wait_share(
                lambda ref=ref, seconds=seconds, threads=threads: bench_sim.run_once(ref, seconds, "grid", threads)
            )
        cpu = time.process_time() - cpu
        print(f"{seconds / (res.wall_seconds if clock == 'wall' else cpu):.3f} {waited:.4f}", flush=True)


class Server:
    """A build's process under --interleave."""

    def __init__(self, package_dir: str):
        env = dict(os.environ, PYTHONPATH=os.path.abspath(package_dir))
        self.proc = subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), "--serve"],
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )

    def run(self, scene: str, threads: int, n: int, clock: str, realtime: bool) -> tuple[float, float]:
        self.proc.stdin.write(f"{scene} {threads} {n} {clock} {'rt' if realtime else '-'}\n")
        line = self.proc.stdout.readline()
        if not line:
            sys.exit("error: a build's benchmark process ended early")
        rate, waited = line.split()
        return float(rate), float(waited)

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def interleaved_rates(servers: dict, scene: str, threads: int, n: int, args) -> tuple[dict, int]:
    """Each build's quiet rates of args.rounds x 4 runs, the builds taking turns run by run."""
    got, thrown = {name: [] for name in servers}, 0
    names = list(servers)
    for k in range(4 * args.rounds):
        for name in names if k % 2 == 0 else names[::-1]:
            rate, waited = servers[name].run(scene, threads, n, args.clock, args.realtime)
            if args.quiet_below >= 1.0 or waited <= args.quiet_below:
                got[name].append(rate)
            else:
                thrown += 1
    return got, thrown


def quiet_rates(package_dir: str, scene: str, threads: int, n: int, clock: str, limit: float, realtime: bool):
    """The rates of one turn's quiet runs (at least 4 unless 40 turns gave fewer), and how many
    runs were thrown away."""
    kept, thrown = [], 0
    for _ in range(40):
        for rate, waited in rates(package_dir, scene, threads, n, clock, realtime):
            if limit >= 1.0 or waited <= limit:
                kept.append(rate)
            else:
                thrown += 1
        if len(kept) >= 4:
            break
        time.sleep(1.0)  # let the other work pass
    return kept, thrown


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=6, help="turns per build (4 runs each)")
    ap.add_argument("--n", type=int, nargs="+", default=[100], help="drone counts")
    ap.add_argument(
        "--clock",
        choices=("wall", "cpu"),
        default="wall",
        help="rates per wall-clock second of the loop, or per CPU second of the process",
    )
    ap.add_argument("--interleave", action="store_true", help="one process per build, taking turns run by run")
    ap.add_argument("--also", nargs="+", default=[], metavar="DIR", help="more builds taking the turns (--interleave)")
    machine_quiet.add_options(ap)
    args = ap.parse_args()
    if args.also and not args.interleave:
        sys.exit("error: --also needs --interleave")
    for d in (args.old, args.new, *args.also):
        if not os.path.isdir(os.path.join(d, "windres")):
            sys.exit(f"error: {d} holds no windres package")
    also = [f"also{k + 1}" for k in range(len(args.also))]
    turns = "runs taking turns in one process per build" if args.interleave else "turns of 4 runs per build"
    print(f"load average before: {machine_quiet.load_average()}")
    print(
        f"10 s move (1000 / n s from n = 100 on), wind on, grid; {args.rounds} x 4 {turns}; "
        f"simulated s per {args.clock} s"
    )
    for name, d in zip(also, args.also):
        print(f"{name} = {d}")
    servers = None
    if args.interleave:
        servers = {name: Server(getattr(args, name)) for name in ("old", "new")}
        servers.update({name: Server(d) for name, d in zip(also, args.also)})
    print(
        f"{'scene':>8} {'n':>5} {'threads':>7} {'old best':>9} {'old median':>11} {'new best':>9} {'new median':>11} "
        f"{'new/old':>8} {'kept':>5} {'thrown':>6}" + "".join(f" {name + ' median':>12} {'/old':>6}" for name in also)
    )
    for n in args.n:
        for scene in ("lattice", "show"):
            for threads in args.threads:
                got = {"old": [], "new": []}
                thrown = 0
                if servers:
                    got, thrown = interleaved_rates(servers, scene, threads, n, args)
                for _ in range(0 if servers else args.rounds):
                    for name in ("old", "new"):
                        package = getattr(args, name)
                        kept, t = quiet_rates(package, scene, threads, n, args.clock, args.quiet_below, args.realtime)
                        got[name] += kept
                        thrown += t
                o, m = got["old"], got["new"]
                if not o or not m or any(not got[name] for name in also):
                    print(f"{scene:>8} {n:>5} {threads:>7}  no quiet runs ({thrown} thrown)", flush=True)
                    continue
                print(
                    f"{scene:>8} {n:>5} {threads:>7} {max(o):9.0f} {statistics.median(o):11.0f} {max(m):9.0f} "
                    f"{statistics.median(m):11.0f} {statistics.median(m) / statistics.median(o):7.2f}x "
                    f"{min(len(o), len(m)):>5} {thrown:>6}"
                    + "".join(
                        f" {statistics.median(got[a]):12.0f} {statistics.median(got[a]) / statistics.median(o):5.2f}x"
                        for a in also
                    ),
                    flush=True,
                )
    for server in (servers or {}).values():
        server.close()
    print(f"load average after: {machine_quiet.load_average()}")


if __name__ == "__main__":
    if sys.argv[1:] == ["--serve"]:
        serve()
    elif len(sys.argv) == 8 and sys.argv[1] == "--worker":
        worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6], sys.argv[7] == "rt")
    else:
        main()
