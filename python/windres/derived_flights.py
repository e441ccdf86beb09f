"""The flights and footprints a plan was planned with, held in memory next to the plan object, so that
windres.validate need not derive them again (at 16,000 drones that is a minute of work).

Only a plan of straight flights made by windres.plan in this process is held, and only while it is
unchanged: a fingerprint of everything the footprints follow from (starts, goals, grid, profile,
pieces, paths, reserved flights) is taken when it is held and compared when it is used. A plan
loaded from a file, copied or edited is derived again; nothing of this is ever written to a file.
"""

from __future__ import annotations

import hashlib
import json
import weakref

import numpy as np

_HELD: dict[int, tuple[bytes, object]] = {}  # id(plan) -> (fingerprint, _core.Formation)


def fingerprint(plan) -> bytes:
    """A digest of what the plan's footprints and flown trajectories follow from."""
    h = hashlib.blake2b(digest_size=32)
    for array in (plan.starts, plan.goals):
        h.update(np.ascontiguousarray(array, dtype=float).tobytes())
    h.update(json.dumps([plan.grid, plan.profile], sort_keys=True, default=str).encode())
    h.update(repr((sorted(plan.paths), sorted(plan.reserved))).encode())
    for pieces in plan.pieces:
        h.update(len(pieces).to_bytes(4, "little"))
        for p in pieces:
            h.update(np.float64(p.duration).tobytes())
            h.update(np.ascontiguousarray(p.coeffs, dtype=float).tobytes())
    return h.digest()


def _flies_plan(plan, flights) -> bool:
    """The formation's straight lines are the plan's: same starts and goals, no sampled flights."""
    if flights.size != plan.n or plan.paths or plan.reserved:
        return False
    for i in range(plan.n):
        motion = flights.motion(i)
        if flights.sampled(i):
            return False
        if not (np.array_equal(motion.start, plan.starts[i]) and np.array_equal(motion.goal, plan.goals[i])):
            return False
    return True


def hold(plan, flights) -> bool:
    """Keep `flights` (the planner's _core.Formation) with `plan` while both live; False (nothing held)
    when they do not describe the same straight flights."""
    if not _flies_plan(plan, flights):
        return False
    key = id(plan)
    _HELD[key] = (fingerprint(plan), flights)
    weakref.finalize(plan, _HELD.pop, key, None)
    return True


def held(plan):
    """The formation held with `plan`, or None when none is held or the plan changed since."""
    entry = _HELD.get(id(plan))
    if entry is None:
        return None
    digest, flights = entry
    return flights if digest == fingerprint(plan) else None


def release(plan) -> None:
    """Forget the formation held with `plan` (its memory is freed once nothing else refers to it)."""
    _HELD.pop(id(plan), None)
