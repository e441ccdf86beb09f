"""Timing on a shared machine. Whether it was quiet while a benchmark ran: the share of the
wall-clock time during which some task waited for a CPU (Linux pressure stall information,
/proc/pressure/cpu, "some"). With as many busy threads as cores, a run during which another
process wanted a core shows up there; a two-thread timing means something only where that share
was near zero, so benchmarks keep only the runs below a limit (--quiet-below). Where the machine
is never quiet, realtime() runs the timed block ahead of other processes (--realtime)."""

from __future__ import annotations

import contextlib
import os
import time

PRESSURE = "/proc/pressure/cpu"


def _waited_seconds() -> float | None:
    """Seconds since boot during which some task waited for a CPU (None without the file)."""
    try:
        with open(PRESSURE) as f:
            some = f.readline().split()
        return int(some[-1].split("=")[1]) / 1e6
    except (OSError, ValueError, IndexError):
        return None


def add_options(parser) -> None:
    """The two options of the benchmarks that time threads: --quiet-below and --realtime."""
    parser.add_argument(
        "--quiet-below",
        type=float,
        default=1.0,
        help="count only runs during which some task waited for a CPU less than this share of the time (1: all)",
    )
    parser.add_argument("--realtime", action="store_true", help="time each simulation at real-time priority (root)")


def available() -> bool:
    return _waited_seconds() is not None


def cpu_wait_share(run):
    """Calls run(); returns its result and the share (0-1) of its wall-clock time during which some
    task waited for a CPU (0 where the machine does not say)."""
    w0, t0 = _waited_seconds(), time.monotonic()
    result = run()
    w1, wall = _waited_seconds(), time.monotonic() - t0
    if w0 is None or w1 is None or wall <= 0.0:
        return result, 0.0
    return result, (w1 - w0) / wall


@contextlib.contextmanager
def realtime(enabled: bool = True):
    """Runs the block at the lowest real-time priority (SCHED_FIFO 1, threads started in it
    included; needs root or CAP_SYS_NICE): other processes then do not take its cores (Linux leaves
    them 5 % of each second). Meant for the timed simulation alone: keep the block short."""
    if not enabled:
        yield
        return
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
    except (AttributeError, PermissionError, OSError) as e:
        raise SystemExit(f"error: --realtime needs SCHED_FIFO (root or CAP_SYS_NICE on Linux): {e}") from None
    try:
        yield
    finally:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))


def load_average() -> str:
    """The 1, 5 and 15 minute load averages, to print beside a timing."""
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"
