"""Can a plan be flown as written? Checks of every drone's polynomial pieces against its start and
goal, against each other (continuity), against the arena and the profile's limits, and against the
Crazyflie trajectory memory (docs/plan-format.md, "What a valid plan satisfies").

Every piece of every drone is evaluated at once (numpy, pieces stacked): analytically at its two ends
for the joint checks, and on a grid of samples at most MAX_SAMPLE_STEP apart for the rest."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

POSITION_TOLERANCE = 1e-3  # m: a piece may begin or end this far from where the drone is
# m/s: a velocity step makes the position loop lag by about step x its time constant (< 0.5 s), so
# 0.01 m/s costs a few mm, well inside the safety margin; a step from hover to 1 m/s costs tens of cm.
VELOCITY_TOLERANCE = 0.01
# Accelerations may step: windres flies rest-to-rest constant-acceleration profiles, which step from
# hover to the limit and, with no cruise phase, from +limit to -limit. No separate check: within the
# limits (checked at both ends of every piece) a step is at most the limit from or to hover and twice it
# between pieces, and with the limits off (geometry only) accelerations are not checked at all.
LIMIT_TOLERANCE = 0.01  # relative: speeds and accelerations may exceed the profile's limits by 1 %
ARENA_TOLERANCE = 1e-3  # m
MAX_SAMPLE_STEP = 0.02  # s between samples of a piece (at least MIN_SAMPLES per piece)
MIN_SAMPLES = 9
MAX_SAMPLES = 4097
CHUNK_SAMPLES = 1 << 21  # samples evaluated at once (bounds the memory used for 16,000-drone plans)

CATEGORY = {
    "ids": "consistency",
    "pieces": "consistency",
    "endpoints": "consistency",
    "finite": "consistency",
    "arena": "consistency",
    "continuity": "continuity",
    "limits": "limits",
    "memory": "memory",
}


@dataclass(frozen=True)
class Finding:
    """One reason a plan cannot be flown as written."""

    check: str  # a key of CATEGORY
    drone: int
    piece: int | None
    time: float | None  # show time (s)
    value: float  # what was found (m, m/s, m/s^2, pieces)
    allowed: float  # what is allowed
    message: str

    @property
    def category(self) -> str:
        return CATEGORY[self.check]

    def __str__(self) -> str:
        return self.message


@dataclass
class _Pieces:
    """Every drone's pieces of positive duration, stacked."""

    coeffs: np.ndarray  # (P, 3, 8) x, y, z in ascending powers of local time
    duration: np.ndarray  # (P,)
    drone: np.ndarray  # (P,) owning drone
    index: np.ndarray  # (P,) index of the piece in the drone's list
    begin: np.ndarray  # (P,) show time at which the piece begins

    def __len__(self) -> int:
        return len(self.duration)


def _stack(plan) -> _Pieces:
    coeffs, duration, drone, index, begin = [], [], [], [], []
    for i, pieces in enumerate(plan.pieces):
        t = float(plan.start_times[i])
        for k, p in enumerate(pieces):
            if p.duration > 0:  # a piece lasting 0 s is never flown
                coeffs.append(np.asarray(p.coeffs, float)[:3])
                duration.append(p.duration)
                drone.append(i)
                index.append(k)
                begin.append(t)
            t += p.duration
    if not coeffs:
        return _Pieces(np.zeros((0, 3, 8)), np.zeros(0), np.zeros(0, int), np.zeros(0, int), np.zeros(0))
    return _Pieces(
        np.stack(coeffs), np.array(duration, float), np.array(drone), np.array(index), np.array(begin, float)
    )


def _derivative(c: np.ndarray) -> np.ndarray:
    """Coefficients of the derivative (same shape, highest power zero)."""
    powers = np.arange(1, c.shape[-1])
    out = np.zeros_like(c)
    out[..., :-1] = c[..., 1:] * powers
    return out


def _horner(c: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Polynomials c (P, 3, 8) at local times tau (P, K): (P, K, 3)."""
    out = np.broadcast_to(c[:, :, -1:], (c.shape[0], 3, tau.shape[1])).copy()
    for k in range(c.shape[-1] - 2, -1, -1):
        out *= tau[:, None, :]
        out += c[:, :, k : k + 1]
    return out.transpose(0, 2, 1)


def _kinematics(c: np.ndarray, tau: np.ndarray):
    """Position, velocity and acceleration (each (P, K, 3)) of pieces c at local times tau."""
    with np.errstate(over="ignore", invalid="ignore"):
        v = _derivative(c)
        return _horner(c, tau), _horner(v, tau), _horner(_derivative(v), tau)


def _split(vec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal and vertical magnitudes of (..., 3) vectors."""
    with np.errstate(over="ignore", invalid="ignore"):
        return np.hypot(vec[..., 0], vec[..., 1]), np.abs(vec[..., 2])


def _fmt(v) -> str:
    return ", ".join(f"{x:.3f}" if abs(x) < 1e6 else f"{x:.3g}" for x in v)


# ---- consistency: what the file says must agree with itself ----------------------------------
def missing_pieces(plan) -> list[Finding]:
    """A drone whose goal is not its start must have pieces that take it there."""
    out = []
    for i in range(plan.n):
        if any(p.duration > 0 for p in plan.pieces[i]):
            continue
        gap = float(np.linalg.norm(np.asarray(plan.goals[i]) - np.asarray(plan.starts[i])))
        if gap > POSITION_TOLERANCE:
            out.append(
                Finding(
                    "pieces",
                    i,
                    None,
                    None,
                    gap,
                    POSITION_TOLERANCE,
                    f"drone {i}: its goal is {gap:.3f} m from its start but it has no pieces to fly there",
                )
            )
    return out


def _ends(pieces: _Pieces):
    """Position, velocity, acceleration at the start (tau = 0) and end (tau = duration) of each piece."""
    tau = np.stack([np.zeros(len(pieces)), pieces.duration], axis=1)
    return _kinematics(pieces.coeffs, tau)


def endpoint_findings(plan, pieces: _Pieces | None = None) -> list[Finding]:
    """Each drone's first piece begins at its start, its last ends at its goal (within 1 mm)."""
    pieces = _stack(plan) if pieces is None else pieces
    if not len(pieces):
        return []
    pos = _ends(pieces)[0]
    first, last = _first_last(pieces)
    out = []
    for name, sel, col, target in (("start", first, 0, plan.starts), ("goal", last, 1, plan.goals)):
        where = np.flatnonzero(sel)
        with np.errstate(over="ignore", invalid="ignore"):
            gap = np.linalg.norm(pos[where, col] - np.asarray(target, float)[pieces.drone[where]], axis=1)
        for j in where[~(gap <= POSITION_TOLERANCE)]:
            i, k = int(pieces.drone[j]), int(pieces.index[j])
            with np.errstate(over="ignore", invalid="ignore"):
                g = float(np.linalg.norm(pos[j, col] - target[i]))
            t = pieces.begin[j] + (pieces.duration[j] if col else 0.0)
            verb = "begins" if col == 0 else "ends"
            if not np.all(np.isfinite(pos[j, col])):
                out.append(
                    Finding(
                        "finite",
                        i,
                        k,
                        float(t),
                        float("nan"),
                        0.0,
                        f"drone {i} piece {k}: {verb} at ({_fmt(pos[j, col])}), a position that is not "
                        f"finite at t = {t:.2f} s (coefficients too large?)",
                    )
                )
                continue
            out.append(
                Finding(
                    "endpoints",
                    i,
                    k,
                    float(t),
                    g,
                    POSITION_TOLERANCE,
                    f"drone {i} piece {k}: {verb} at ({_fmt(pos[j, col])}), {g:.4g} m from the drone's "
                    f"{name} ({_fmt(target[i])}) at t = {t:.2f} s (allowed {POSITION_TOLERANCE * 1000:g} mm)",
                )
            )
    return out


def _first_last(pieces: _Pieces) -> tuple[np.ndarray, np.ndarray]:
    d = pieces.drone
    first = np.ones(len(d), bool)
    first[1:] = d[1:] != d[:-1]
    last = np.ones(len(d), bool)
    last[:-1] = d[1:] != d[:-1]
    return first, last


# ---- continuity: position, velocity, acceleration across joints and from/to hover ------------
def continuity_findings(plan, pieces: _Pieces) -> list[Finding]:
    """Position and velocity jumps between consecutive pieces, and velocity jumps from hover at the
    first piece and to hover after the last."""
    if not len(pieces):
        return []
    pos, vel, _ = _ends(pieces)
    first, last = _first_last(pieces)
    # at piece j: the end of piece j - 1 meets its start; hover (velocity 0) meets a first piece
    pos_before = np.where(first[:, None], np.nan, np.roll(pos[:, 1], 1, axis=0))
    vel_before = np.where(first[:, None], 0.0, np.roll(vel[:, 1], 1, axis=0))
    with np.errstate(over="ignore", invalid="ignore"):
        jump_p = np.linalg.norm(pos[:, 0] - pos_before, axis=1)
        jump_v = np.linalg.norm(vel[:, 0] - vel_before, axis=1)
        end_v = np.where(last, np.linalg.norm(vel[:, 1], axis=1), 0.0)  # a last piece hands over to hover
    return (
        _jumps(
            pieces, np.flatnonzero(jump_p > POSITION_TOLERANCE), jump_p, "position", "m", POSITION_TOLERANCE, "start"
        )
        + _jumps(
            pieces,
            np.flatnonzero(~(jump_v <= VELOCITY_TOLERANCE)),
            jump_v,
            "velocity",
            "m/s",
            VELOCITY_TOLERANCE,
            "start",
        )
        + _jumps(
            pieces, np.flatnonzero(~(end_v <= VELOCITY_TOLERANCE)), end_v, "velocity", "m/s", VELOCITY_TOLERANCE, "end"
        )
    )


def _jumps(pieces: _Pieces, where, size, what: str, unit: str, allowed: float, at: str) -> list[Finding]:
    first = _first_last(pieces)[0]
    out = []
    for j in where:
        i, k = int(pieces.drone[j]), int(pieces.index[j])
        if at == "end":
            t, joint = pieces.begin[j] + pieces.duration[j], f"to hover at the end of piece {k}"
        elif first[j]:
            t, joint = pieces.begin[j], f"from hover at the start of piece {k}"
        else:
            t, joint = pieces.begin[j], f"between pieces {int(pieces.index[j - 1])} and {k}"
        out.append(
            Finding(
                "continuity",
                i,
                k,
                float(t),
                float(size[j]),
                allowed,
                f"drone {i}: {what} jumps by {size[j]:.4g} {unit} {joint} at t = {t:.2f} s "
                f"(allowed {allowed:g} {unit})",
            )
        )
    return out


# ---- sampled: finite, inside the arena, within the profile's limits ---------------------------
def _sample_counts(duration: np.ndarray) -> np.ndarray:
    """Samples per piece: 2^m + 1 (so pieces group into a few batches), at most MAX_SAMPLE_STEP apart."""
    need = np.ceil(duration / MAX_SAMPLE_STEP)
    m = np.ceil(np.log2(np.maximum(need, MIN_SAMPLES - 1)))
    return np.minimum(2 ** m.astype(int) + 1, MAX_SAMPLES)


@dataclass
class _Worst:
    """Per piece: the worst sampled value of each quantity and the local time it was found at."""

    value: dict
    tau: dict
    point: np.ndarray  # (P, 3) the sampled position farthest outside the arena (or a non-finite one)


QUANTITIES = ("nonfinite", "outside", "v_horizontal", "v_vertical", "a_horizontal", "a_vertical")


def _sample(pieces: _Pieces, arena) -> _Worst:
    n = len(pieces)
    worst = _Worst({q: np.zeros(n) for q in QUANTITIES}, {q: np.zeros(n) for q in QUANTITIES}, np.zeros((n, 3)))
    counts = _sample_counts(pieces.duration)
    for count in np.unique(counts):
        rows = np.flatnonzero(counts == count)
        rows_per_batch = max(1, CHUNK_SAMPLES // int(count))
        for lo in range(0, len(rows), rows_per_batch):
            _sample_batch(pieces, rows[lo : lo + rows_per_batch], int(count), arena, worst)
    return worst


def _trimmed(c: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """c without its highest powers where every piece's coefficient is zero (windres's own flights
    are quadratic): Horner's rule gives bit for bit the same values from the first nonzero power on,
    as long as every time is finite (0 x inf would be nan)."""
    if not np.all(np.isfinite(tau)):
        return c
    used = np.flatnonzero(np.any(c != 0, axis=(0, 1)))
    return c[..., : max(int(used[-1]) + 1 if len(used) else 1, 3)]


def _sample_batch(pieces: _Pieces, rows, count: int, arena, worst: _Worst) -> None:
    tau = np.linspace(0.0, 1.0, count)[None, :] * pieces.duration[rows, None]
    pos, vel, acc = _kinematics(_trimmed(pieces.coeffs[rows], tau), tau)
    bad = ~np.all(np.isfinite(pos) & np.isfinite(vel) & np.isfinite(acc), axis=2)  # (R, K)
    values = {"nonfinite": bad.astype(float)}
    if arena is not None:
        low, high = arena
        with np.errstate(invalid="ignore"):
            outside = np.max(np.maximum(low - pos, pos - high), axis=2)
        values["outside"] = np.where(bad, 0.0, outside)
    for name, vec in (("v", vel), ("a", acc)):
        h, v = _split(vec)
        values[f"{name}_horizontal"] = np.where(bad, 0.0, h)
        values[f"{name}_vertical"] = np.where(bad, 0.0, v)
    r = np.arange(len(rows))
    for q, val in values.items():
        k = np.argmax(val, axis=1)
        worst.value[q][rows] = val[r, k]
        worst.tau[q][rows] = tau[r, k]
        if q in ("nonfinite", "outside"):
            hit = val[r, k] > (0 if q == "nonfinite" else ARENA_TOLERANCE)
            worst.point[rows[hit]] = pos[r[hit], k[hit]]


def _per_drone_worst(pieces: _Pieces, score: np.ndarray, flagged: np.ndarray) -> np.ndarray:
    """Indices of the flagged piece with the highest score of each drone."""
    where = np.flatnonzero(flagged)
    if not len(where):
        return where
    order = where[np.lexsort((-score[where], pieces.drone[where]))]
    keep = np.ones(len(order), bool)
    keep[1:] = pieces.drone[order[1:]] != pieces.drone[order[:-1]]
    return order[keep]


def sampled_findings(plan, pieces: _Pieces, limits=None, arena=None) -> list[Finding]:
    """Finite, inside `arena` ((low, high) or None) and, when `limits` is given, within them; one
    finding per drone and quantity (its worst sample)."""
    if not len(pieces):
        return []
    worst = _sample(pieces, arena)
    out = []
    for j in _per_drone_worst(pieces, worst.tau["nonfinite"], worst.value["nonfinite"] > 0):
        i, k, t = int(pieces.drone[j]), int(pieces.index[j]), pieces.begin[j] + worst.tau["nonfinite"][j]
        out.append(
            Finding(
                "finite",
                i,
                k,
                float(t),
                float("nan"),
                0.0,
                f"drone {i} piece {k}: position, velocity or acceleration is not finite at t = {t:.2f} s "
                f"(coefficients too large?)",
            )
        )
    nonfinite_drones = {f.drone for f in out}
    if arena is not None:
        out += _arena_findings(pieces, worst, arena, nonfinite_drones)
    if limits is not None:
        out += _limit_findings(pieces, worst, limits, nonfinite_drones)
    return out


def _arena_findings(pieces: _Pieces, worst: _Worst, arena, skip) -> list[Finding]:
    low, high = arena
    out = []
    for j in _per_drone_worst(pieces, worst.value["outside"], worst.value["outside"] > ARENA_TOLERANCE):
        i, k = int(pieces.drone[j]), int(pieces.index[j])
        if i in skip:
            continue
        t, d = pieces.begin[j] + worst.tau["outside"][j], worst.value["outside"][j]
        out.append(
            Finding(
                "arena",
                i,
                k,
                float(t),
                float(d),
                ARENA_TOLERANCE,
                f"drone {i} piece {k}: at ({_fmt(worst.point[j])}) at t = {t:.2f} s, {d:.3f} m outside the "
                f"arena [{_fmt(low)}] - [{_fmt(high)}]",
            )
        )
    return out


LIMIT_NAMES = {
    "v_horizontal": ("horizontal speed", "m/s"),
    "v_vertical": ("vertical speed", "m/s"),
    "a_horizontal": ("horizontal acceleration", "m/s^2"),
    "a_vertical": ("vertical acceleration", "m/s^2"),
}


def _limit_findings(pieces: _Pieces, worst: _Worst, limits, skip) -> list[Finding]:
    out = []
    for q, (what, unit) in LIMIT_NAMES.items():
        limit = float(getattr(limits, q))
        value = worst.value[q]
        for j in _per_drone_worst(pieces, value, value > limit * (1 + LIMIT_TOLERANCE)):
            i, k = int(pieces.drone[j]), int(pieces.index[j])
            if i in skip:
                continue
            t = pieces.begin[j] + worst.tau[q][j]
            with np.errstate(over="ignore"):
                over = (value[j] / limit - 1) * 100
            out.append(
                Finding(
                    "limits",
                    i,
                    k,
                    float(t),
                    float(value[j]),
                    limit,
                    f"drone {i} piece {k}: {what} {value[j]:.3f} {unit} at t = {t:.2f} s exceeds the "
                    f"profile's {limit:g} {unit} by {over:.0f} % (tolerance {LIMIT_TOLERANCE * 100:g} %)",
                )
            )
    return out


# ---- Crazyflie trajectory memory ------------------------------------------------------------------
def memory_findings(plan, memory_bytes: int, piece_bytes: int, embed_hold: bool = False) -> list[Finding]:
    """Each drone's pieces (plus its hover piece when the start hold is embedded) fit the memory."""
    max_pieces = memory_bytes // piece_bytes
    out = []
    for i in range(plan.n):
        count = len(plan.pieces[i]) + (1 if embed_hold and plan.start_times[i] > 0 else 0)
        if count > max_pieces:
            out.append(
                Finding(
                    "memory",
                    i,
                    None,
                    None,
                    float(count),
                    float(max_pieces),
                    f"drone {i}: {count} pieces ({count * piece_bytes} bytes) do not fit the Crazyflie "
                    f"trajectory memory ({memory_bytes} bytes = {max_pieces} pieces); export and fly "
                    f"need --refit",
                )
            )
    return out


# ---- all of them ------------------------------------------------------------------------------------
def arena_bounds(arena) -> tuple[np.ndarray, np.ndarray] | None:
    """(low, high) of a plan's arena entry (a mapping with min and max, or an Arena), or None."""
    if arena is None:
        return None
    from windres.problem import Arena

    a = Arena.parse(arena)
    return np.array(a.low, float), np.array(a.high, float)


def check_plan(plan, limits=None, *, memory_bytes: int | None = None, embed_hold: bool = False) -> list[Finding]:
    """Every reason the plan cannot be flown as written (empty when it can). `limits` (the profile's
    MotionLimits) None checks geometry only; `memory_bytes` None skips the trajectory memory check."""
    pieces = _stack(plan)
    sampled = sampled_findings(plan, pieces, limits, arena_bounds(plan.arena))
    broken = {f.drone for f in sampled if f.check == "finite"}  # nothing else about them is meaningful
    joints = endpoint_findings(plan, pieces) + continuity_findings(plan, pieces)
    out = missing_pieces(plan) + sampled + [f for f in joints if f.drone not in broken]
    if memory_bytes is not None:
        from windres.crazyflie import poly4d

        out += memory_findings(plan, memory_bytes, poly4d.PIECE_BYTES, embed_hold)
    return sorted(out, key=lambda f: (list(CATEGORY).index(f.check), f.drone, -1 if f.piece is None else f.piece))
