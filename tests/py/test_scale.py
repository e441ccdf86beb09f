"""Scale: the sparse bottleneck assignment against the dense optimum, and the adapted grid."""

import numpy as np
import pytest
from conftest import ground_grid_to_sphere

import windres
from windres import _core, assignment
from windres.assignment import bottleneck_assignment, flight_times
from windres.formations import ground_grid, random_formation
from windres.grid_resolution import resolve


def dense_bottleneck(s, g, limits) -> float:
    from scipy.optimize import linear_sum_assignment

    n = len(s)
    rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    t = flight_times(s, g, rows.ravel(), cols.ravel(), limits).reshape(n, n)
    values = np.unique(t)
    lo, hi = 0, len(values) - 1
    while lo < hi:  # least threshold admitting a full matching
        mid = (lo + hi) // 2
        cost = np.where(t <= values[mid], 0.0, 1.0)
        r, c = linear_sum_assignment(cost)
        lo, hi = (lo, mid) if cost[r, c].sum() == 0 else (mid + 1, hi)
    return float(values[lo])


@pytest.mark.parametrize("n,seed", [(150, 0), (150, 1), (300, 2), (300, 3)])
def test_nearest_candidates_alone_reach_the_dense_bottleneck(n, seed):
    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(seed)
    side = 5.0 * np.sqrt(n / 100)
    s = random_formation(n, rng, (0, 0, 0.3), (side, side, 3.0), 0.35)
    g = random_formation(n, rng, (0, 0, 0.3), (side, side, 3.0), 0.35)
    # No exact tie-break: the bottleneck search and the goal exchanges alone.
    got = bottleneck_assignment(s, g, limits, dense_tie_break_max=0)
    assert sorted(got) == list(range(n))
    slowest = flight_times(s, g, np.arange(n), got, limits).max()
    assert slowest == pytest.approx(dense_bottleneck(s, g, limits))


@pytest.mark.parametrize("nearest,seed", [(1, 0), (1, 1), (2, 2), (3, 3), (1, 4), (2, 5)])
def test_the_hall_witness_proves_the_dense_bottleneck_from_poor_candidates(monkeypatch, nearest, seed):
    # One to three nearest goals hold no perfect matching and a worse bottleneck than the dense
    # one: completion among the unmatched and the witness's faster flights must close the gap.
    monkeypatch.setattr(assignment, "NEAREST_GOALS", nearest)
    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(seed)
    n = 120
    s = rng.uniform((0, 0, 0), (12, 12, 1), (n, 3))
    g = rng.uniform((3, 3, 2), (8, 8, 6), (n, 3))  # a denser block above the middle of the starts
    got = bottleneck_assignment(s, g, limits, dense_tie_break_max=0)
    assert sorted(got) == list(range(n))
    assert flight_times(s, g, np.arange(n), got, limits).max() == pytest.approx(dense_bottleneck(s, g, limits))


def test_ground_grid_to_a_sphere_reaches_the_dense_bottleneck():
    # The show shape of bench_scale.py: most of the grid lies outside the sphere's footprint, so
    # the nearest candidates alone hold no perfect matching.
    limits = windres.load_profile("crazyflie21").limits
    s, g = ground_grid_to_sphere(400)
    got = bottleneck_assignment(s, g, limits, dense_tie_break_max=0)
    assert sorted(got) == list(range(400))
    assert flight_times(s, g, np.arange(400), got, limits).max() == pytest.approx(dense_bottleneck(s, g, limits))


def dense_least_squares_within(s, g, bound, limits) -> float:
    """The least sum of squared distances over matchings whose flights all take <= bound."""
    from scipy.optimize import linear_sum_assignment

    n = len(s)
    rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    t = flight_times(s, g, rows.ravel(), cols.ravel(), limits).reshape(n, n)
    cost = np.where(t <= bound + 1e-12, ((s[:, None] - g[None]) ** 2).sum(axis=2), 1e9)
    r, c = linear_sum_assignment(cost)
    return float(cost[r, c].sum())


def test_goal_exchanges_come_close_to_the_dense_tie_break_on_a_show(monkeypatch):
    # Above the dense tie-break's size the exchanges start from the bottleneck search's own
    # matching: they keep its bottleneck and end near the least squared distances, which the
    # search's matching alone is far from.
    limits = windres.load_profile("crazyflie21").limits
    s, g = ground_grid_to_sphere(400)
    bound = dense_bottleneck(s, g, limits)
    best = dense_least_squares_within(s, g, bound, limits)
    got = bottleneck_assignment(s, g, limits, dense_tie_break_max=0)
    assert sorted(got) == list(range(400))
    assert flight_times(s, g, np.arange(400), got, limits).max() == pytest.approx(bound)
    assert ((s - g[got]) ** 2).sum() <= 1.01 * best
    monkeypatch.setattr(assignment._core, "exchange_goals", lambda starts, goals, col_of_row, *rest: col_of_row)
    searched = bottleneck_assignment(s, g, limits, dense_tie_break_max=0)
    assert ((s - g[searched]) ** 2).sum() > 1.05 * best


def test_core_bottleneck_matching_against_the_dense_threshold():
    limits = windres.load_profile("crazyflie21").limits
    rng = np.random.default_rng(11)
    for n in (5, 30, 80):
        s, g = rng.uniform(0, 4, (n, 3)), rng.uniform(0, 4, (n, 3))
        rows, cols = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), indexing="ij"))
        times = flight_times(s, g, rows, cols, limits)
        m = _core.bottleneck_matching(n, rows, cols, times)
        assert m.perfect and m.threshold == pytest.approx(dense_bottleneck(s, g, limits))
        assert sorted(m.col_of_row) == list(range(n))
        assert times.reshape(n, n)[np.arange(n), m.col_of_row].max() <= m.threshold
        below = times < m.threshold
        assert min(_core.maximum_matching(n, rows[below], cols[below], times[below])) == -1
    # No perfect matching: drones 0 and 1 share their only goal; a maximum matching comes back.
    m = _core.bottleneck_matching(3, np.array([0, 1, 2, 2]), np.array([0, 0, 1, 2]), np.array([1.0, 2.0, 1.0, 1.0]))
    assert not m.perfect and sorted(m.col_of_row)[0] == -1 and sorted(m.col_of_row)[1:] in ([0, 1], [0, 2])
    with pytest.raises(ValueError, match="leaves"):
        _core.bottleneck_matching(2, np.array([0, 2]), np.array([0, 0]), np.array([1.0, 2.0]))


def test_grid_adapts_to_the_spacing_and_keeps_what_the_user_gives():
    limits = windres.load_profile("crazyflie21").limits
    close = ground_grid(16, spacing=0.35)
    assert (resolve(close, close + 1.0, limits, None, None).cell, resolve(close, close, limits, None, None).dt) == (
        0.1,
        0.1,
    )
    show = ground_grid(16, spacing=1.0)
    r = resolve(show, show + [0, 0, 2], limits, None, None)
    assert (r.cell, r.dt, r.adapted) == (0.2, 0.2, True)
    assert "adapted: drones 1.00 m apart" in r.describe()
    wide = ground_grid(16, spacing=20.0)
    assert resolve(wide, wide + [0, 0, 2], limits, None, None).cell == 1.0  # capped
    given = resolve(show, show, limits, 0.1, 0.05)
    assert (given.cell, given.dt, given.adapted) == (0.1, 0.05, False)
    assert resolve(show, show, limits, 0.3, None).dt == 0.3  # a step follows the user's cell


def test_a_spacing_read_back_from_a_csv_keeps_its_grid():
    # Six decimals leave a 1 m show a few micrometres short: still 0.2 m cells; 0.99 m is 0.15 m.
    limits = windres.load_profile("crazyflie21").limits
    show = ground_grid(16, spacing=1.0)
    for scale, cell in ((1 - 2e-6, 0.2), (0.99, 0.15)):
        assert resolve(show * scale, show * scale + [0, 0, 2], limits, None, None).cell == cell


def test_plan_on_the_adapted_grid_is_valid_exactly():
    s = ground_grid(36, spacing=1.0, z=0.5)
    g = s[::-1] + [0.3, 0.2, 1.5]
    plan = windres.plan(windres.Problem(s, g))
    assert plan.grid["cell"] == 0.2 and plan.grid["dt"] == 0.2
    assert "adapted" in plan.extra["planner"]["grid"]
    assert windres.validate(plan, sample_dt=0.005).valid
