"""plan_checks samples pieces without their all-zero highest powers: the same worst values, times and
points, bit for bit, as the full polynomials (quadratic flights, full-degree pieces, non-finite ones)."""

import numpy as np
import pytest

from windres import plan_checks
from windres.plan_checks import _Pieces, _sample


def random_pieces(rng, count: int, degree: int) -> _Pieces:
    coeffs = np.zeros((count, 3, 8))
    coeffs[:, :, : degree + 1] = rng.normal(0.0, 2.0, (count, 3, degree + 1))
    coeffs[rng.random(count) < 0.2, :, degree] = 0.0  # some pieces of lower degree still
    duration = rng.uniform(0.05, 6.0, count)
    return _Pieces(coeffs, duration, np.arange(count), np.zeros(count, int), np.zeros(count))


def worst_of(pieces, arena):
    worst = _sample(pieces, arena)
    return worst.value, worst.tau, worst.point


@pytest.mark.parametrize("degree", [0, 1, 2, 5, 7])
def test_trimmed_sampling_equals_the_full_polynomials(monkeypatch, degree):
    rng = np.random.default_rng(degree)
    pieces = random_pieces(rng, 300, degree)
    pieces.coeffs[7, 1, 0] = np.nan  # a piece that is nowhere
    pieces.coeffs[9, 2, min(degree, 3)] = np.inf
    arena = (np.array([-3.0, -3.0, 0.0]), np.array([3.0, 3.0, 4.0]))
    trimmed = worst_of(pieces, arena)
    monkeypatch.setattr(plan_checks, "_trimmed", lambda c, tau: c)
    full = worst_of(pieces, arena)
    for got, want in zip(trimmed[:2], full[:2], strict=True):
        for q in plan_checks.QUANTITIES:
            np.testing.assert_array_equal(got[q], want[q], err_msg=q)
    np.testing.assert_array_equal(trimmed[2], full[2])
    assert np.any(full[0]["nonfinite"] > 0) and np.any(full[0]["outside"] > 0)  # the checks do find things


def test_a_quadratic_batch_is_evaluated_on_three_powers():
    rng = np.random.default_rng(3)
    pieces = random_pieces(rng, 10, 2)
    tau = np.linspace(0.0, 1.0, 9)[None, :] * pieces.duration[:, None]
    assert plan_checks._trimmed(pieces.coeffs, tau).shape[-1] == 3
    tau[0, -1] = np.inf
    assert plan_checks._trimmed(pieces.coeffs, tau).shape[-1] == 8  # 0 x inf would be nan: nothing trimmed
