"""The downwash response model: its jet is the simulator's, it responds to changes of the air
only, its push points away from the jet, ridge regression recovers a response it was given, it
saves and exports like the LSTM, and its nested cross-validation keeps every outer test flight out
of the choice and of the fit."""

from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("windres._core")

from windres.errors import InputError  # noqa: E402
from windres.predict.downwash_response import DownwashResponseModel, fit, jet_constants  # noqa: E402
from windres.predict.windows import Windows  # noqa: E402

torch.set_num_threads(1)
DT = 0.1


def crossings(S=24, seed=0, To=6, H=45) -> Windows:
    """Two drones swapping sides of a circle, one 0.2-0.4 m above the other, at random speeds and
    miss distances: the lower one passes through the upper one's jet."""
    rng = np.random.default_rng(seed)
    t = np.arange(To + H) * DT
    paths = np.zeros((S, To + H, 2, 3))
    for s in range(S):
        start, dur = rng.uniform(0.6, 1.5), rng.uniform(2.0, 3.5)
        u = np.clip((t - start) / dur, 0, 1)
        prog = u * u * (3 - 2 * u)
        a = rng.uniform(0, 2 * np.pi)
        d = np.array([np.cos(a), np.sin(a), 0.0])
        miss = rng.uniform(-0.05, 0.05) * np.array([-d[1], d[0], 0.0])
        low = np.array([0.0, 0.0, 0.5])
        paths[s, :, 0] = low + 0.25 * d * (1 - 2 * prog[:, None]) + miss
        paths[s, :, 1] = low + [0, 0, rng.uniform(0.2, 0.4)] - 0.25 * d * (1 - 2 * prog[:, None])
    paths = paths.astype(np.float32)
    mask = np.ones((S, 2), bool)
    return Windows(paths[:, :To], paths[:, To:], paths[:, To:].copy(), mask, mask.copy(), DT)


def test_the_jet_is_the_simulators():
    from windres.sim import hover_wind_speeds

    model = DownwashResponseModel(**jet_constants())
    depths, radii = np.array([0.15, 0.29, 0.58, 1.0]), np.array([0.0, 0.03, 0.08])
    pts = [(d, r) for d in depths for r in radii]
    path = torch.tensor([[[[0.0, 0.0, 1.5], [r, 0.0, 1.5 + d]] for d, r in pts]], dtype=torch.float32)
    path = path.reshape(1, len(pts), 2, 3)  # one sample per (depth, radius): drone 1 above drone 0
    air = model.air(path, torch.zeros_like(path), torch.ones(1, 2, dtype=torch.bool))[0]
    sim = hover_wind_speeds("crazyflie21", -depths, radii).ravel() - jet_constants()["cutoff_speed"]
    assert np.allclose(air[:, 0, 1].numpy(), np.clip(sim, 0, None), rtol=0.01, atol=0.01)
    assert np.all(air[:, 1, 0].numpy() == 0.0)  # the upper drone is not in the lower one's jet
    masked = model.air(path, torch.zeros_like(path), torch.tensor([[True, False]]))[0]
    assert torch.all(masked == 0)


def test_a_steady_jet_is_no_deviation():
    # two drones stacked 0.25 m apart and moving together (compensated_swap_ss/07): the air does not
    # change, so the response model predicts its intercept alone, however strong the jet
    model = DownwashResponseModel(**jet_constants())
    model.set_weights(np.r_[np.full(model.num_z_features(), -0.01), 0.0], np.zeros(model.num_xy_features() + 1))
    t = np.arange(51) * DT
    low = np.stack([0.05 * t, 0 * t, 0.5 + 0 * t], axis=1)
    stack = np.stack([low, low + [0.0, 0.0, 0.25]], axis=1)[None].astype(np.float32)
    obs, itd = torch.from_numpy(stack[:, :6]), torch.from_numpy(stack[:, 6:])
    with torch.no_grad():
        fz, _ = model.features(obs, itd, torch.ones(1, 2, dtype=torch.bool))
        out = model(obs, itd, None)
    assert fz.abs().max() < 1e-6 and torch.allclose(out, itd, atol=1e-6)
    # a jet that arrives during the horizon makes the drone sink
    apart = stack.copy()
    apart[:, :30, 1, 0] += 0.5
    with torch.no_grad():
        out = model(torch.from_numpy(apart[:, :6]), torch.from_numpy(apart[:, 6:]), None)
    assert (out[0, :, 0, 2] - torch.from_numpy(apart[0, 6:, 0, 2])).min() < -0.01


def test_ridge_regression_recovers_a_given_response():
    truth = DownwashResponseModel(**jet_constants())
    rng = np.random.default_rng(3)
    truth.set_weights(
        np.r_[-0.004 * np.exp(-np.arange(truth.num_z_features()) / 5.0), 0.001],
        np.r_[0.02 * rng.standard_normal(truth.num_xy_features()), 0.0],
    )
    w = crossings()
    with torch.no_grad():
        w.future = truth(torch.from_numpy(w.observed), torch.from_numpy(w.intended), None).numpy()
    sink = np.abs(w.future - w.intended).max()
    assert sink > 0.02  # the response is not trivial
    fitted = fit(DownwashResponseModel(**jet_constants()), w, lam=1e-6)
    test = crossings(seed=1)
    with torch.no_grad():
        a = truth(torch.from_numpy(test.observed), torch.from_numpy(test.intended), None).numpy()
        b = fitted(torch.from_numpy(test.observed), torch.from_numpy(test.intended), None).numpy()
    assert np.abs(a - b).max() < 0.02 * sink
    with pytest.raises(InputError, match="ridge penalty"):
        fit(DownwashResponseModel(), w, lam=-1.0)
    with pytest.raises(InputError, match="z_weights must have"):
        fitted.set_weights(np.zeros(3), np.zeros(fitted.num_xy_features() + 1))


def test_saved_like_the_lstm(tmp_path, monkeypatch):
    from windres.predict import DeviationPredictor, export
    from windres.predict.export import eager_model, export_model

    # the archive takes a minute to export; the shipped one is compared with its .pt in test_predict_shipped
    monkeypatch.setattr(export, "supports_export", lambda: False)
    model = DownwashResponseModel(**jet_constants())
    model.set_weights(
        np.r_[np.linspace(-0.01, 0.0, model.num_z_features()), 0.0],
        np.r_[np.linspace(0.0, 0.01, model.num_xy_features()), 0.0],
    )
    export_model(model, tmp_path / "r.pt", {"train_drones": 10})
    w = crossings(S=1)
    obs, itd = w.observed[0].astype(float), w.intended[0].astype(float)
    with torch.no_grad():
        want = model(torch.from_numpy(w.observed), torch.from_numpy(w.intended), None)[0].numpy()
    scripted = DeviationPredictor.load(tmp_path / "r.pt")
    assert np.abs(want - itd).max() > 1e-3 and np.allclose(scripted.predict(obs, itd), want, atol=1e-6)
    rebuilt, meta = eager_model(tmp_path / "r.pt")
    assert isinstance(rebuilt, DownwashResponseModel) and meta["model"]["kind"] == "downwash-response"
    assert not (tmp_path / "r.pt2").exists()


def test_the_push_points_away_from_the_jet_and_every_regressor_scripts():
    # drone 0 sits 3 cm to +x of the centre of drone 1's jet, 0.3 m below: the push is +x, not y
    model = DownwashResponseModel(**jet_constants(), push_shifts=[0], source_shifts=[0, -2], offset_taus=[1.0])
    path = np.zeros((1, 51, 2, 3), np.float32)
    path[..., 0, :] = [0.03, 0.0, 0.5]
    path[..., 1, :] = [0.0, 0.0, 0.8]
    obs, itd = torch.from_numpy(path[:, :6]), torch.from_numpy(path[:, 6:])
    with torch.no_grad():
        _, fxy = model.features(obs, itd, torch.ones(1, 2, dtype=torch.bool))
    push = fxy[0, 0, :, :, 40]  # (drone, axis): after the 40 tracking columns
    assert push[0, 0] > 0.1 and abs(push[0, 1]) < 1e-6 and torch.all(push[1] == 0)
    assert fxy.shape[-1] == model.num_xy_features() == 40 + 1 + 2 + 4
    rng = np.random.default_rng(0)
    model.set_weights(rng.normal(0, 0.01, model.num_z_features() + 1), rng.normal(0, 0.01, model.num_xy_features() + 1))
    from windres.predict.export import jit_script

    w = crossings(S=3)
    o, i = torch.from_numpy(w.observed), torch.from_numpy(w.intended)
    with torch.no_grad():
        assert torch.allclose(jit_script(model)(o, i, None), model(o, i, None), atol=1e-6)
    with pytest.raises(InputError, match="offset_taus must be > 0"):
        DownwashResponseModel(offset_taus=[0.0])


def test_nested_selection_never_sees_the_outer_test_flights(monkeypatch):
    from windres.predict import response_selection as rs
    from windres.predict.flight_cv import pooled
    from windres.predict.real_flights import load_real_flights

    sets = {name: rs.FEATURE_SETS[name] for name in ("jet", "jet+push")}
    data = rs.CandidateData(load_real_flights(), feature_sets=sets)
    candidates = [rs.Candidate(f, lam) for f in sets for lam in (1.0, 100.0)]
    seen = []
    scored = rs.CandidateData.in_wind_ade

    def spy(self, c, idx, k, seed):
        seen.append(set(self.flights[idx].tolist()))
        return scored(self, c, idx, k, seed)

    monkeypatch.setattr(rs.CandidateData, "in_wind_ade", spy)
    folds = rs.nested_cross_validate(data, k=3, inner_k=2, seed=1, candidates=candidates, log=None)
    assert len(seen) == 3 * len(candidates)
    for n, fold in enumerate(folds):
        assert not set(fold["test_flights"]) & set(fold["train_flights"])
        for flights in seen[n * len(candidates) : (n + 1) * len(candidates)]:
            assert flights == set(fold["train_flights"])  # the choice sees the training flights only
        assert set(fold["inner_in_wind_ade"]) == {c.name for c in candidates}
        best = min(fold["inner_in_wind_ade"], key=fold["inner_in_wind_ade"].get)
        assert best == rs.Candidate(fold["chosen"]["features"], fold["chosen"]["lam"]).name
    tested = [f for fold in folds for f in fold["test_flights"]]
    assert sorted(tested) == sorted(set(tested)) and len(tested) == 12
    total = pooled(folds)
    assert total[rs.RESPONSE_LABEL]["all"]["drones"] == int(data.windows.mask.sum())
    assert total[rs.RESPONSE_LABEL]["in_wind"]["ade"] < total["nominal line"]["in_wind"]["ade"]


def test_a_fit_on_cached_regressors_equals_a_fit_on_the_windows():
    from windres.predict.downwash_response import window_features

    w = crossings(S=6)
    model = DownwashResponseModel(**jet_constants(), push_shifts=[0, -3])
    w.future = w.future + np.float32(0.01) * np.sin(np.arange(45) / 5.0)[None, :, None, None].astype(np.float32)
    a = fit(DownwashResponseModel(**jet_constants(), push_shifts=[0, -3]), w, 10.0)
    b = fit(model, w, 10.0, window_features(model, w))
    assert torch.allclose(a.z_weights, b.z_weights) and torch.allclose(a.xy_weights, b.xy_weights)
    assert a.z_weights.abs().max() > 0
