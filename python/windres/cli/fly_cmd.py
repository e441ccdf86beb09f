"""`windres fly PLAN --swarm SWARM.yaml [--dry-run]`: fly a plan on Crazyflies (docs/crazyflie.md)."""

from __future__ import annotations

import argparse

from windres.cli.flight_gate import add_limits_option, require_valid


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "fly",
        help="fly a plan on a Crazyflie swarm (cflib)",
        description="Connect, check, upload, take off, start every drone at its start time, monitor, land. "
        "A lost link, a drone off its plan, a low battery or Ctrl-C lands every drone; a second Ctrl-C "
        "stops all motors. Exit code 0: flown; 3: aborted by a safety rule; 130: interrupted.",
    )
    p.add_argument("plan", help="plan JSON (windres plan / windres import)")
    p.add_argument("--swarm", required=True, help="swarm YAML mapping drone ids to radio URIs")
    p.add_argument("--dry-run", action="store_true", help="connect, check and upload, but do not arm or take off")
    p.add_argument("--log", metavar="FILE", help="append every event as a JSON line to FILE")
    p.add_argument(
        "--trace",
        metavar="FILE.csv",
        help="write every telemetry sample (show time, drone, x, y, z, battery) to a new CSV file",
    )
    p.add_argument(
        "--start-mode",
        choices=("timed", "embedded"),
        default="timed",
        help="timed: the host starts each drone at its start time (default); embedded: the hold is "
        "uploaded as a first piece and all drones start at show time 0",
    )
    p.add_argument("--refit", action="store_true", help="refit trajectories that do not fit the trajectory memory")
    p.add_argument("--tolerance", type=float, default=0.01, help="largest refit error accepted, m (default 0.01)")
    add_limits_option(p)
    g = p.add_argument_group("timing (s)")
    g.add_argument("--takeoff-time", type=float, default=2.0)
    g.add_argument("--goto-time", type=float, default=2.0, help="move from takeoff point to the exact start pose")
    g.add_argument("--start-delay", type=float, default=1.0, help="from all at start poses to show time 0")
    g.add_argument("--settle-time", type=float, default=1.0, help="hover at the goals before landing")
    g.add_argument("--land-time", type=float, default=2.0)
    g.add_argument("--connect-timeout", type=float, default=15.0)
    g.add_argument("--step-timeout", type=float, default=10.0)
    g.add_argument("--log-period-ms", type=int, default=50, help="telemetry period (10..2550 ms)")
    s = p.add_argument_group("safety")
    s.add_argument("--max-deviation", type=float, default=0.5, help="m off the plan that lands the swarm")
    s.add_argument("--link-timeout", type=float, default=1.0, help="s without telemetry that counts as a lost link")
    s.add_argument("--min-battery", type=float, default=3.7, help="V needed before takeoff")
    s.add_argument("--min-battery-flight", type=float, default=3.2, help="V in flight below which the swarm lands")
    s.add_argument("--start-tolerance", type=float, default=0.3, help="m between estimate and plan start")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from windres.crazyflie.events import EventLog
    from windres.crazyflie.runtime import FlightConfig, FlightRuntime
    from windres.crazyflie.safety import SafetyLimits
    from windres.crazyflie.swarm_file import load_swarm
    from windres.errors import InputError
    from windres.timed_plan import TimedPlan

    for name in (
        "takeoff_time",
        "goto_time",
        "land_time",
        "connect_timeout",
        "step_timeout",
        "max_deviation",
        "link_timeout",
        "start_tolerance",
        "tolerance",
    ):
        if not getattr(args, name) > 0:
            raise InputError(f"--{name.replace('_', '-')} must be > 0, got {getattr(args, name)}")
    if args.start_delay < 0 or args.settle_time < 0:
        raise InputError("--start-delay and --settle-time must be >= 0")
    if not 10 <= args.log_period_ms <= 2550:
        raise InputError(f"--log-period-ms must be within 10..2550, got {args.log_period_ms}")
    from pathlib import Path

    if args.trace and Path(args.trace).exists():
        raise InputError(f"{args.trace} exists; refusing to overwrite it (choose another --trace file)")
    plan = TimedPlan.load(args.plan)
    require_valid(plan, args.plan, "fly", args.limits)  # before any radio traffic
    swarm = load_swarm(args.swarm)
    limits = SafetyLimits(
        max_deviation=args.max_deviation,
        link_timeout=args.link_timeout,
        min_battery_preflight=args.min_battery,
        min_battery_flight=args.min_battery_flight,
        start_tolerance=args.start_tolerance,
    )
    config = FlightConfig(
        start_mode=args.start_mode,
        takeoff_time=args.takeoff_time,
        goto_time=args.goto_time,
        start_delay=args.start_delay,
        settle_time=args.settle_time,
        land_time=args.land_time,
        connect_timeout=args.connect_timeout,
        step_timeout=args.step_timeout,
        log_period_ms=args.log_period_ms,
        dry_run=args.dry_run,
        allow_refit=args.refit,
        trace_path=args.trace,
        tolerance=args.tolerance,
        limits=limits,
    )
    events = EventLog(args.log)
    try:
        runtime = FlightRuntime(plan, swarm, config, events)
        return runtime.run()
    finally:
        events.close()
