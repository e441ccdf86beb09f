"""The shipped models: they load with torch only, are small, carry their metadata, and beat the
nominal-line baseline on a small fixed simulated set."""

from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("windres._core")

from windres.errors import InputError  # noqa: E402
from windres.predict import DeviationPredictor  # noqa: E402
from windres.predict.evaluation import evaluate  # noqa: E402
from windres.predict.export import supports_export  # noqa: E402
from windres.predict.generate import GeneratorConfig, generate_dataset  # noqa: E402
from windres.predict.predictor import (  # noqa: E402
    DEFAULT_MODEL,
    MIXED_MODEL,
    OBSERVED_ONLY_MODEL,
    REAL_LSTM_MODEL,
    REAL_MODEL,
    SIM_MODEL,
    models_dir,
)

torch.set_num_threads(2)


@pytest.fixture(scope="module")
def fixed_set():
    # 12 sequences with a seed neither training nor the held-out evaluation uses
    return generate_dataset(GeneratorConfig(sequences=12, seed=777), workers=1, progress=False)


@pytest.mark.parametrize("name", [SIM_MODEL, OBSERVED_ONLY_MODEL, MIXED_MODEL])
def test_shipped_files_are_small_and_documented(name):
    path = models_dir() / name
    assert path.exists() and path.stat().st_size < 3e6
    assert path.with_suffix(".json").exists() and path.with_name(path.stem + "-loss.png").exists()
    pred = DeviationPredictor.load(path)
    meta = pred.metadata
    assert len(meta["dataset"]["hash"]) == 64 and meta["train_config"]["seed"] == 0
    motion = meta["dataset"]["config"]["generator"]["motion"] if name == MIXED_MODEL else "constant"
    assert motion == ("mixed" if name == MIXED_MODEL else "constant")
    assert meta["metrics"]["sim_held_out"]["results"]["nominal line"]["in_wind"]["drones"] > 0
    assert pred.uses_intended == (name != OBSERVED_ONLY_MODEL)
    assert pred.dt == pytest.approx(0.1) and pred.observe_steps == 6 and pred.horizon_steps == 45


def test_simulation_only_model_beats_both_baselines_on_drones_in_the_wind(fixed_set):
    pred = DeviationPredictor.load_default(trained_on="sim")
    r = evaluate(pred.module, pred.metadata["model"], fixed_set)
    assert r["nominal line"]["in_wind"]["drones"] >= 20
    assert r["model"]["in_wind"]["ade"] < 0.7 * r["nominal line"]["in_wind"]["ade"]
    assert r["model"]["in_wind"]["ade"] < 0.7 * r["constant velocity"]["in_wind"]["ade"]
    assert r["model"]["all"]["ade"] < r["nominal line"]["all"]["ade"]


def test_observed_only_model_beats_constant_velocity(fixed_set):
    # the paper's variant does not know the intended path: its baseline is constant velocity
    pred = DeviationPredictor.load_default(uses_intended=False)
    r = evaluate(pred.module, pred.metadata["model"], fixed_set)
    assert r["model"]["in_wind"]["ade"] < 0.9 * r["constant velocity"]["in_wind"]["ade"]
    assert r["model"]["all"]["ade"] < 0.9 * r["constant velocity"]["all"]["ade"]
    # and its own starting point, the mean velocity of the whole observation, extrapolated
    from windres.predict.metrics import constant_velocity_np, summarize
    from windres.predict.windows import make_windows

    w = make_windows(fixed_set, pred.dt, pred.observe_steps, pred.horizon_steps)
    cv5 = constant_velocity_np(w.observed, pred.horizon_steps, pred.dt, window=pred.observe_steps - 1)
    assert r["model"]["in_wind"]["ade"] < 0.9 * summarize(cv5, w.future, w.mask & w.in_wind)["ade"]


def test_predict_matches_the_batched_evaluation_and_averages_large_scenes(fixed_set):
    pred = DeviationPredictor.load_default(trained_on="sim")
    To, H = pred.observe_steps, pred.horizon_steps
    from windres.predict.windows import make_windows

    w = make_windows(fixed_set, pred.dt, To, H)
    one = pred.predict(w.observed[0], w.intended[0])
    with torch.no_grad():
        batch = pred.module(torch.from_numpy(w.observed[:1]), torch.from_numpy(w.intended[:1]), None)[0].numpy()
    assert one.shape == (H, 10, 3) and np.allclose(one, batch, atol=1e-5)
    # three scenes side by side (30 drones): averaging over subsets, invariant to drone order
    obs = np.concatenate([w.observed[k] + [6.0 * k, 0, 0] for k in range(3)], axis=1)
    itd = np.concatenate([w.intended[k] + [6.0 * k, 0, 0] for k in range(3)], axis=1)
    big = pred.predict(obs, itd)
    perm = np.random.default_rng(1).permutation(30)
    assert np.allclose(pred.predict(obs[:, perm], itd[:, perm]), big[:, perm], atol=1e-5)
    # scenes 6 m apart do not interact: averaging over subsets stays close to the per-scene result
    alone = np.concatenate([pred.predict(w.observed[k], w.intended[k]) + [6.0 * k, 0, 0] for k in range(3)], axis=1)
    assert np.abs(big - alone).max() < 0.01


def test_shipped_model_equals_the_eager_model_rebuilt_from_its_weights(fixed_set):
    from windres.predict.model import SocialAttentionLSTM
    from windres.predict.windows import make_windows

    pred = DeviationPredictor.load_default(trained_on="sim")
    eager = SocialAttentionLSTM(**pred.metadata["model"])
    eager.load_state_dict(pred.module.state_dict())
    eager.eval()
    w = make_windows(fixed_set, pred.dt, pred.observe_steps, pred.horizon_steps)
    o, i = torch.from_numpy(w.observed[:4]), torch.from_numpy(w.intended[:4])
    with torch.no_grad():
        a = eager(o, i, None).numpy()
        b = pred.module(o, i, None).numpy()
    assert np.abs(a - w.intended[:4]).max() > 1e-3  # it predicts deviations
    assert np.allclose(a, b, atol=1e-5)


def test_mixed_model_beats_the_nominal_line_on_rest_to_rest_flights():
    flights = generate_dataset(
        GeneratorConfig(sequences=12, seed=778, motion="rest-to-rest"), workers=1, progress=False
    )
    pred = DeviationPredictor.load_default(motion="mixed")
    r = evaluate(pred.module, pred.metadata["model"], flights)
    assert r["model"]["in_wind"]["ade"] < 0.7 * r["nominal line"]["in_wind"]["ade"]
    assert r["model"]["all"]["ade"] < r["nominal line"]["all"]["ade"]


@pytest.mark.parametrize("name", [REAL_MODEL, REAL_LSTM_MODEL, SIM_MODEL, OBSERVED_ONLY_MODEL, MIXED_MODEL])
def test_every_shipped_model_has_its_torch_export_archive(name):
    archive = (models_dir() / name).with_suffix(".pt2")
    assert archive.exists() and archive.stat().st_size < 3e6


@pytest.mark.skipif(not supports_export(), reason="this torch has no torch.export archives")
def test_shipped_archive_predicts_like_the_torchscript_file(fixed_set):
    from windres.predict.windows import make_windows

    scripted = DeviationPredictor.load_default(format="torchscript")
    archived = DeviationPredictor.load_default(format="export")
    assert archived.metadata == scripted.metadata
    w = make_windows(fixed_set, scripted.dt, scripted.observe_steps, scripted.horizon_steps)
    for k in range(2):
        a = archived.predict(w.observed[k], w.intended[k])
        assert np.abs(a - w.intended[k]).max() > 1e-3  # it predicts deviations
        assert np.allclose(a, scripted.predict(w.observed[k], w.intended[k]), atol=1e-5)
    one = archived.predict(w.observed[0][:, :1], w.intended[0][:5, :1])  # one drone, a short horizon
    assert np.allclose(one, scripted.predict(w.observed[0][:, :1], w.intended[0][:5, :1]), atol=1e-5)
    with pytest.raises(InputError, match="format must be one of"):
        DeviationPredictor.load_default(format="onnx")


def test_the_default_model_is_the_downwash_response_fitted_on_real_flights_split_by_flight():
    from windres.predict.response_selection import CANDIDATES

    pred = DeviationPredictor.load_default()
    assert DEFAULT_MODEL == REAL_MODEL and pred.uses_intended and pred.horizon_steps == 45
    meta = pred.metadata
    assert meta["model"]["kind"] == "downwash-response" and meta["split"]["by"] == "flight"
    flights = meta["dataset"]["flights"]
    assert len(flights) == 12 and meta["dataset"]["source"] == "neural-swarm"
    tested = [f for fold in meta["split"]["cross_validation"] for f in fold["test_flights"]]
    assert sorted(tested) == sorted(flights)  # every flight is a test flight of exactly one fold
    names = [c.name for c in CANDIDATES]
    assert meta["split"]["candidates"] == names and set(meta["split"]["selection_in_wind_ade"]) == set(names)
    chosen = min(names, key=meta["split"]["selection_in_wind_ade"].get)  # the shipped model is the choice
    assert chosen.startswith(meta["train_config"]["features"] + ", penalty")
    cv = meta["metrics"]["real_flights_cross_validation"]
    assert cv["nested"] and cv["inner_folds"] >= 2
    for fold in cv["folds"]:  # every outer fold's model beats both baselines on flights it never saw
        assert fold["in_wind_ade_reduction"] > 0.2
    lstm = DeviationPredictor.load_default(trained_on="real-lstm").metadata["metrics"]
    assert cv["in_wind_ade_reduction"] > lstm["real_flights_cross_validation"]["in_wind_ade_reduction"] + 0.1


def test_the_default_model_beats_both_baselines_on_held_out_real_flights():
    # the nested cross-validation rerun on the shipped flights (data/neural-swarm): each outer fold's
    # candidate chosen and fitted on the other folds' flights, tested on the fold's; the figures of
    # docs/predictor.md and of the shipped metadata
    from windres.predict.evaluation import improvement
    from windres.predict.flight_cv import pooled
    from windres.predict.real_flights import load_real_flights
    from windres.predict.response_selection import RESPONSE_LABEL, CandidateData, nested_cross_validate

    meta = DeviationPredictor.load_default().metadata
    real = load_real_flights()
    assert real.hash == meta["dataset"]["hash"]
    cfg = meta["train_config"]
    folds = nested_cross_validate(CandidateData(real), cfg["folds"], cfg["inner_folds"], cfg["seed"], log=None)
    total = pooled(folds)
    assert total[RESPONSE_LABEL]["in_wind"]["drones"] == 51
    assert improvement(total, RESPONSE_LABEL) >= 0.30  # the target, on flights never seen
    for name in ("nominal line", "constant velocity"):
        for subset in ("all", "in_wind"):
            for key in ("ade", "fde"):
                assert total[RESPONSE_LABEL][subset][key] < 0.9 * total[name][subset][key]
    shipped = meta["metrics"]["real_flights_cross_validation"]
    assert improvement(total, RESPONSE_LABEL) == pytest.approx(shipped["in_wind_ade_reduction"], abs=1e-4)
    assert [f["chosen"] for f in folds] == [f["chosen"] for f in shipped["folds"]]


def test_the_lstm_fine_tuned_on_real_flights_split_by_flight():
    pred = DeviationPredictor.load_default(trained_on="real-lstm")
    assert pred.uses_intended and pred.horizon_steps == 45
    meta = pred.metadata
    flights = meta["dataset"]["flights"]
    assert len(flights) == 12 and meta["split"]["by"] == "flight" and meta["split"]["validation_flight"] in flights
    folds = meta["split"]["cross_validation"]
    tested = [f for fold in folds for f in fold["test_flights"]]
    assert sorted(tested) == sorted(flights)  # every flight is a test flight of exactly one fold
    cv = meta["metrics"]["real_flights_cross_validation"]
    # on flights none of whose windows it was trained on, every fold's model beats both baselines and
    # the simulation-only model it started from (the numbers of docs/predictor.md)
    for fold in cv["folds"]:
        r = fold["results"]
        assert fold["in_wind_ade_reduction"] > 0.1
        assert r["fine-tuned"]["in_wind"]["ade"] < r["simulation-only model"]["in_wind"]["ade"]
    assert cv["in_wind_ade_reduction"] > 0.15
    assert DeviationPredictor.load_default(trained_on="sim").metadata["dataset"]["source"] == "sim"
    with pytest.raises(InputError, match="trained_on='sim'"):
        DeviationPredictor.load_default(trained_on="real", motion="mixed")
    with pytest.raises(InputError, match="trained_on must be one of real, real-lstm, sim"):
        DeviationPredictor.load_default(trained_on="lab")


def test_the_fine_tuned_lstm_helps_on_the_real_flights_it_was_tuned_on():
    from windres.predict.real_flights import load_real_flights

    real = load_real_flights()
    pred = DeviationPredictor.load_default(trained_on="real-lstm")
    tuned = evaluate(pred.module, pred.metadata["model"], real)
    sim = DeviationPredictor.load_default(motion="mixed")  # the simulation-only model it started from
    base = evaluate(sim.module, sim.metadata["model"], real)
    assert tuned["model"]["in_wind"]["ade"] < base["model"]["in_wind"]["ade"]
    assert tuned["model"]["in_wind"]["ade"] < 0.9 * tuned["nominal line"]["in_wind"]["ade"]
