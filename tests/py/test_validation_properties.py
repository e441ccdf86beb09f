"""Property: a mutated plan (pieces dropped, time-scaled, shifted or perturbed, ids duplicated,
coefficients overflowing or NaN) is never VALID where an independent sampling check, written here,
finds it cannot be flown as written; the plans the planner makes always pass."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import windres
from windres.errors import InputError
from windres.profiles import build_profile
from windres.timed_plan import Piece, TimedPlan

# The rules of docs/plan-format.md ("What a valid plan satisfies").
POSITION_TOL, VELOCITY_TOL, LIMIT_TOL, ARENA_TOL = 1e-3, 0.01, 0.01, 1e-3
# The checker samples pieces at most 0.02 s apart; a maximum between its samples can be missed by a
# little, so the oracle only calls a limit exceeded beyond this (relative) margin.
SAMPLING_MARGIN = 0.005
ORACLE_SAMPLES = 400  # per piece


@pytest.fixture(scope="module")
def planned() -> TimedPlan:
    """Six drones: two crossing pairs (one waits) and a pair climbing past each other; arena given."""
    starts = [[-1, 0, 1], [0, -1, 1], [3, 0, 1], [3, 1, 1], [6, 0, 1], [6.8, 0, 1.5]]
    goals = [[1, 0, 1], [0, 1, 1.2], [4, 1, 1.3], [4, 0, 1], [6.8, 0, 1.5], [6, 0, 1]]
    plan = windres.plan(windres.Problem(starts, goals, arena="-2,-2,0,8,2,3"))
    return plan


def test_planned_plans_are_valid(planned):
    assert windres.validate(planned).valid
    assert _oracle(planned) == []


# ---- the independent check ----------------------------------------------------------------------
def _oracle(plan: TimedPlan, ids=None) -> list[str]:
    """Every rule the plan breaks, found by sampling each piece with numpy's own polynomials."""
    n = plan.n
    ids = list(range(n)) if ids is None else ids
    if ids != list(range(n)):
        return ["ids"]
    limits = build_profile(plan.profile).limits
    broken = []
    for i in range(n):
        pieces = [p for p in plan.pieces[i] if p.duration > 0]
        coeffs = [np.asarray(p.coeffs, float)[:3] for p in pieces]
        if not all(np.all(np.isfinite(c)) for c in coeffs) or not all(np.isfinite(p.duration) for p in pieces):
            broken.append(f"{i}: not finite")
            continue
        if not pieces:
            if np.linalg.norm(plan.goals[i] - plan.starts[i]) > POSITION_TOL:
                broken.append(f"{i}: no pieces")
            continue
        with np.errstate(all="ignore"):
            broken += [f"{i}: {b}" for b in _oracle_drone(plan, i, pieces, coeffs, limits)]
    return broken


def _polys(c):
    """Per axis: position, velocity, acceleration as numpy Polynomials."""
    pos = [np.polynomial.Polynomial(c[a]) for a in range(3)]
    return pos, [p.deriv() for p in pos], [p.deriv(2) for p in pos]


def _at(polys, t):
    with np.errstate(all="ignore"):
        return np.array([p(t) for p in polys]).T


def _oracle_drone(plan, i, pieces, coeffs, limits) -> list[str]:
    out = []
    prev_pos, prev_vel = None, np.zeros(3)
    for k, (p, c) in enumerate(zip(pieces, coeffs)):
        pos, vel, acc = _polys(c)
        t = np.linspace(0.0, p.duration, ORACLE_SAMPLES)
        x, v, a = _at(pos, t), _at(vel, t), _at(acc, t)
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
            return out + ["overflow"]
        if k == 0 and np.linalg.norm(x[0] - plan.starts[i]) > POSITION_TOL * (1 + 1e-6):
            out.append("start")
        if prev_pos is not None and np.linalg.norm(x[0] - prev_pos) > POSITION_TOL * (1 + 1e-6):
            out.append("position jump")
        if np.linalg.norm(v[0] - prev_vel) > VELOCITY_TOL * (1 + 1e-6):
            out.append("velocity jump")
        prev_pos, prev_vel = x[-1], v[-1]
        bound = (1 + LIMIT_TOL) * (1 + SAMPLING_MARGIN)
        for name, values in (
            ("v_horizontal", np.hypot(v[:, 0], v[:, 1])),
            ("v_vertical", np.abs(v[:, 2])),
            ("a_horizontal", np.hypot(a[:, 0], a[:, 1])),
            ("a_vertical", np.abs(a[:, 2])),
        ):
            if values.max() > getattr(limits, name) * bound:
                out.append(name)
        if plan.arena is not None:
            low, high = np.array(plan.arena["min"]), np.array(plan.arena["max"])
            if np.any(x < low - ARENA_TOL * 1.01) or np.any(x > high + ARENA_TOL * 1.01):
                out.append("arena")
    if np.linalg.norm(prev_pos - plan.goals[i]) > POSITION_TOL * (1 + 1e-6):
        out.append("goal")
    if np.linalg.norm(prev_vel) > VELOCITY_TOL * (1 + 1e-6):
        out.append("velocity jump to hover")
    return out


# ---- mutations -----------------------------------------------------------------------------------
def _time_scale(plan, i, factor):
    powers = np.arange(8)
    for p in plan.pieces[i]:
        p.coeffs = p.coeffs / factor**powers
        p.duration *= factor


def _straight_pieces(a, b, speed):
    length = float(np.linalg.norm(b - a))
    if length == 0 or speed < 1e-3:
        return []
    out = []
    for p0 in (a, (a + b) / 2):
        c = np.zeros((4, 8))
        c[:3, 0], c[:3, 1] = p0, (b - a) / length * speed
        out.append(Piece(length / 2 / speed, c))
    return out


@st.composite
def mutations(draw):
    kind = draw(
        st.sampled_from(
            ["drop_all", "drop_one", "scale", "shift", "perturb", "straight", "duplicate_id", "overflow", "nan", "none"]
        )
    )
    return dict(
        kind=kind,
        drone=draw(st.integers(0, 5)),
        piece=draw(st.integers(0, 30)),
        axis=draw(st.integers(0, 2)),
        power=draw(st.integers(0, 7)),
        factor=draw(st.floats(0.1, 2.0)),
        delta=draw(st.floats(-1.0, 1.0)) * 10.0 ** draw(st.integers(-5, 0)),
        other=draw(st.integers(0, 5)),
        sign=draw(st.sampled_from([1.0, -1.0])),
    )


def _mutate(plan: TimedPlan, m: dict):
    """Apply the mutation in place; returns the ids the plan file would carry."""
    i, ids = m["drone"], list(range(plan.n))
    pieces = plan.pieces[i]
    k = m["piece"] % len(pieces) if pieces else None
    kind = m["kind"]
    if kind == "drop_all":
        plan.pieces[i] = []
    elif kind == "drop_one" and pieces:
        del pieces[k]
    elif kind == "scale":
        _time_scale(plan, i, m["factor"])
    elif kind == "shift" and pieces:
        pieces[k].coeffs[m["axis"], 0] += m["delta"] * 10
    elif kind == "perturb" and pieces:
        pieces[k].coeffs[m["axis"], m["power"]] += m["delta"]
    elif kind == "straight":  # two constant-velocity pieces: leaves and stops at full speed
        plan.pieces[i] = _straight_pieces(plan.starts[i], plan.goals[i], speed=abs(m["delta"]))
    elif kind == "duplicate_id" and m["other"] != i:
        ids[m["other"]] = i
    elif kind == "overflow" and pieces:
        pieces[k].coeffs[m["axis"], m["power"]] = m["sign"] * 1e308
    elif kind == "nan" and pieces:
        pieces[k].coeffs[m["axis"], m["power"]] = np.nan
    return ids


def _refused(plan: TimedPlan, ids) -> bool:
    """Refused both ways: by windres.validate on the plan in memory (ids aside: a TimedPlan has
    none) and by loading + validating its file."""
    obj = plan.to_json()
    for d, ident in zip(obj["drones"], ids):
        d["id"] = ident
    try:
        loaded = TimedPlan.from_json(obj, "mutated.json")
    except InputError:
        return True
    return not windres.validate(loaded).valid


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutations())
def test_a_mutated_plan_is_never_valid_where_sampling_finds_a_violation(planned, m):
    plan = copy.deepcopy(planned)
    ids = _mutate(plan, m)
    broken = _oracle(plan, ids)
    if m["kind"] == "none":
        assert not broken and not _refused(plan, ids)
    if not broken:
        return
    assert _refused(plan, ids), f"{m['kind']}: {broken}"
    if ids == list(range(plan.n)):
        assert not windres.validate(plan).valid, f"{m['kind']} in memory: {broken}"
