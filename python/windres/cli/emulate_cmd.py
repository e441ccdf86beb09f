"""`windres emulate --drones N`: run N emulated Crazyflies on UDP ports of 127.0.0.1 for manual trials
(connect with cflib, cfclient or `windres fly` using udp://127.0.0.1:PORT)."""

from __future__ import annotations

import argparse
import json
import sys
import threading
import time


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "emulate",
        help="run emulated Crazyflies (CRTP over UDP) for trials without hardware",
        description="Each drone listens on its own UDP port (base port + index). Type commands on stdin: "
        "'status', 'drop ID', 'silent ID', 'answer ID', 'battery ID VOLTS', 'quit'.",
    )
    p.add_argument("--drones", type=int, default=None, help="number of drones (default: as many as --plan has)")
    p.add_argument("--plan", help="place drone i on the ground under the plan's start i")
    p.add_argument(
        "--base-port", type=int, default=19850, help="UDP port of drone 0 (default 19850, cflib's scan range)"
    )
    p.add_argument("--spacing", type=float, default=0.5, help="grid spacing of the drones without --plan, m")
    p.add_argument("--swarm-out", metavar="FILE", help="write a swarm YAML for `windres fly` with the URIs")
    p.add_argument("--record", metavar="FILE", help="on exit, write every drone's events and position as JSON")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds (default: until quit)")
    p.set_defaults(run=run)


def _positions(args):
    import numpy as np

    from windres.errors import InputError
    from windres.timed_plan import TimedPlan

    if args.plan:
        plan = TimedPlan.load(args.plan)
        n = args.drones or plan.n
        if n > plan.n:
            raise InputError(f"--drones {n} but {args.plan} has {plan.n} drones")
        pos = plan.starts[:n].copy()
        pos[:, 2] = 0.0
        return pos
    n = args.drones or 1
    side = int(np.ceil(np.sqrt(n)))
    return np.array([[(i % side) * args.spacing, (i // side) * args.spacing, 0.0] for i in range(n)])


def run(args: argparse.Namespace) -> int:
    from windres.crazyflie.emulator import EmulatorSwarm
    from windres.crazyflie.swarm_file import write_swarm
    from windres.errors import InputError

    if args.drones is not None and not 1 <= args.drones <= 256:
        raise InputError(f"--drones must be within 1..256, got {args.drones}")
    if not 0 < args.base_port < 65536 - (args.drones or 1):
        raise InputError(f"--base-port {args.base_port} is not a usable UDP port")
    try:
        swarm = EmulatorSwarm(_positions(args), base_port=args.base_port)
    except OSError as exc:
        raise InputError(f"cannot listen on UDP ports from {args.base_port}: {exc.strerror}") from None
    with swarm:
        for i, uri in enumerate(swarm.uris):
            print(f"drone {i}: {uri}  at {swarm.drones[i].position().round(3).tolist()}", flush=True)
        if args.swarm_out:
            write_swarm(args.swarm_out, swarm.uris)
            print(f"swarm file: {args.swarm_out}", flush=True)
        stop = threading.Event()
        if sys.stdin is not None and sys.stdin.isatty():
            threading.Thread(target=_console, args=(swarm, stop), daemon=True).start()
        try:
            end = None if args.duration is None else time.monotonic() + args.duration
            while not stop.is_set() and (end is None or time.monotonic() < end):
                stop.wait(0.2)
        except KeyboardInterrupt:
            pass
        if args.record:
            _record(swarm, args.record)
    return 0


def _console(swarm, stop) -> None:
    for line in sys.stdin:
        words = line.split()
        try:
            if not words:
                continue
            if words[0] == "quit":
                break
            if words[0] == "status":
                for i, d in enumerate(swarm.drones):
                    p = d.physics
                    print(
                        f"drone {i}: pos {d.position().round(3).tolist()} armed={p.armed} flying={p.flying} "
                        f"faults: {d.faults.describe()}"
                    )
                continue
            d = swarm.drones[int(words[1])]
            if words[0] == "drop":
                d.drop_link()
            elif words[0] == "silent":
                d.stop_answering(True)
            elif words[0] == "answer":
                d.stop_answering(False)
            elif words[0] == "battery":
                d.set_battery(float(words[2]))
            else:
                print(f"unknown command {words[0]!r}")
        except (IndexError, ValueError) as exc:
            print(f"bad command {line.strip()!r}: {exc}")
    stop.set()


def _record(swarm, path) -> None:
    out = []
    for d in swarm.drones:
        out.append(
            {
                "uri": d.uri,
                "position": d.position().tolist(),
                "events": [{"t": e.t, "kind": e.kind, **e.details} for e in d.events()],
            }
        )
    with open(path, "w") as f:
        json.dump({"drones": out}, f, indent=1)
