"""Tracking calibration: the second-order response and its fit, the simulated drone along its
reconstructed reference with the others replayed, and folds by flight."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("windres._core")

from windres.errors import InputError  # noqa: E402
from windres.predict.dataset import DeviationDataset  # noqa: E402
from windres.sim import tracking_calibration as tc  # noqa: E402

DT = 0.01


def goto_references(S=6, n=2, seconds=5.0, seed=0) -> np.ndarray:
    """(S, T, n, 3): rest-to-rest moves of 0.3-0.5 m in 2-3 s, starting at 0.5-1 s."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(seconds / DT)) + 1) * DT
    refs = np.zeros((S, len(t), n, 3))
    for s in range(S):
        for i in range(n):
            start, dur = rng.uniform(0.5, 1.0), rng.uniform(2.0, 3.0)
            u = np.clip((t - start) / dur, 0, 1)
            prog = u**4 * (35 - 84 * u + 70 * u**2 - 20 * u**3)
            a = rng.uniform(0, 2 * np.pi)
            p0 = np.array([2.0 * i, 0.0, 0.5 + 0.5 * i])
            refs[s, :, i] = p0 + rng.uniform(0.3, 0.5) * prog[:, None] * [np.cos(a), np.sin(a), 0.0]
    return refs


def flown_by_second_order(refs: np.ndarray, params) -> DeviationDataset:
    S, T, n, _ = refs.shape
    ref = np.moveaxis(refs, 0, 1).reshape(T, S * n, 3)
    flown = tc.second_order(ref, ref[0], DT, *params).reshape(T, S, n, 3)
    names = [f"f/{k % 3:02d}@{k:.2f}s" for k in range(S)]
    return DeviationDataset(
        np.moveaxis(flown, 0, 1),
        refs,
        np.ones((S, n), bool),
        DT,
        np.zeros((S, n), bool),
        "neural-swarm",
        {"windows": names},
    )


def test_full_feed_forward_tracks_and_partial_feed_forward_lags():
    refs = goto_references(S=1)[0]
    exact = tc.second_order(refs, refs[0], DT, *tc.SECOND_ORDER_START)
    lagging = tc.second_order(refs, refs[0], DT, 4.0, 1.0, 0.5, 0.0)
    assert np.abs(exact - refs).max() < 2e-3
    assert np.abs(lagging - refs).max() > 0.03


def test_the_fit_recovers_a_second_order_response():
    truth = (6.0, 0.8, 0.9, 0.6)
    ds = flown_by_second_order(goto_references(), truth)
    drones = tc.drones_of(ds, in_wind=False)
    assert len(drones) == 12
    fitted, error = tc.fit_second_order(ds, drones)
    assert error < 2e-4
    assert np.allclose(fitted, truth, rtol=0.1)
    with pytest.raises(InputError, match="no drones"):
        tc.fit_second_order(ds, drones.take(np.zeros(len(drones), bool)))


def test_the_simulated_drone_follows_its_reference_and_the_others_replay_their_logs():
    from windres.predict.real_flights import load_real_flights

    real = load_real_flights()
    calm = tc.drones_of(real, in_wind=False)
    some = calm.take(np.arange(len(calm)) < 4)
    flown = tc.simulate(real, some)
    ref = tc.reference(real, some)
    # (within 2 cm: where one reconstructed goTo ends and the next begins, the reference may jump a little)
    assert flown.shape == ref.shape and np.abs(flown - ref).max() < 0.02 and np.abs(flown - ref).mean() < 0.003
    # stiffer gains follow the reference more closely still
    stiff = tc.simulate(real, some, tc.simulator_gains(24.0, 0.5))
    assert np.abs(stiff - ref).mean() < np.abs(flown - ref).mean()
    # a drone in another's wind sinks in the simulation as on the logs
    windy = tc.drones_of(real, in_wind=True)
    low = windy.take(np.arange(len(windy)) < 2)
    sink = tc.simulate(real, low)[:, :, 2] - tc.reference(real, low)[:, :, 2]
    logged = tc.logged(real, low)[:, :, 2] - tc.reference(real, low)[:, :, 2]
    assert sink.min() < -0.02 and logged.min() < -0.02


def test_cross_validation_fits_on_other_flights_only(monkeypatch):
    truth = (6.0, 0.8, 0.9, 0.6)
    ds = flown_by_second_order(goto_references(S=3), truth)
    fitted_on = []
    real_fit = tc.fit_second_order

    def spy(ds_, drones):
        fitted_on.append(sorted({ds_.config["windows"][s].split("@")[0] for s in drones.windows}))
        return real_fit(ds_, drones)

    monkeypatch.setattr(tc, "fit_second_order", spy)
    monkeypatch.setattr(tc, "fit_simulator_gains", lambda ds_, drones: (4.0, 1.0, 0.0))
    monkeypatch.setattr(tc, "simulate", lambda ds_, drones, gains=None: tc.reference(ds_, drones))
    folds = tc.cross_validate(ds, k=3, log=None)
    for fold, train in zip(folds, fitted_on):
        assert not set(fold["test_flights"]) & set(train)
        t = fold["tracking"]
        assert t["second order, fitted"]["error"] < 0.2 * t["reference (no tracking model)"]["error"]
    pooled = tc.pooled_errors(folds, "tracking")
    assert pooled["second order, fitted"]["drones"] == 6
