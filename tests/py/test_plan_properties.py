"""Property-based: random scenarios give plans whose buffers stay apart in continuous time."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import windres
from windres.formations import random_formation


@st.composite
def scenarios(draw):
    n = draw(st.integers(min_value=2, max_value=7))
    seed = draw(st.integers(min_value=0, max_value=10_000))
    rng = np.random.default_rng(seed)
    low, high = (0.0, 0.0, 0.5), (2.5, 2.5, 2.0)
    starts = random_formation(n, rng, low, high, min_gap=0.35)
    goals = random_formation(n, rng, low, high, min_gap=0.35)
    mode = draw(st.sampled_from(["full", "partial"]))
    assign = draw(st.sampled_from(["hungarian", "identity"]))
    cell = draw(st.sampled_from([0.1, 0.15]))
    dt = draw(st.sampled_from([0.1, 0.2]))
    return starts, goals, mode, assign, cell, dt, seed


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_every_plan_keeps_buffers_apart_sampled_every_millisecond(scenario):
    starts, goals, mode, assign, cell, dt, seed = scenario
    problem = windres.Problem(starts, goals)
    try:
        plan = windres.plan(problem, seed=seed % 97, mode=mode, assign=assign, cell=cell, dt=dt, k_max=50, restarts=3)
    except RuntimeError as exc:  # no ordering exists: the message must name the blocking drones
        assert "drones" in str(exc)
        return
    exact = windres.validate(plan, mode, sample_dt=0.001)
    assert exact.method == "continuous"
    assert exact.valid, f"{exact.violations[0]} ({mode}, cell {cell}, dt {dt})"
    assert windres.validate(plan).valid
    again = windres.plan(problem, seed=seed % 97, mode=mode, assign=assign, cell=cell, dt=dt, k_max=50, restarts=3)
    np.testing.assert_array_equal(plan.start_times, again.start_times)
