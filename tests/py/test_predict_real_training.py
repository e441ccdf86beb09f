"""Fine-tuning on real flights: folds are whole flights, no test flight is trained on, and the
fine-tuned model learns what the flights show."""

from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from windres.errors import InputError  # noqa: E402
from windres.predict.dataset import DeviationDataset  # noqa: E402
from windres.predict.flight_cv import flight_folds, flight_of_windows, pooled  # noqa: E402
from windres.predict.model import SocialAttentionLSTM  # noqa: E402
from windres.predict.real_training import BASE_LABEL, cross_validate, fine_tune_all  # noqa: E402

torch.set_num_threads(1)
FLIGHTS = ["swaps/00", "swaps/01", "swaps/02", "other/00"]


def real_like(windows_per_flight=3, n=2, seconds=1.5, dt=0.01, sink=0.05) -> DeviationDataset:
    """Windows named like load_real_flights' ("<folder>/<NN>@<t>s"); every drone sinks after 0.5 s."""
    rng = np.random.default_rng(0)
    S = windows_per_flight * len(FLIGHTS)
    t = np.arange(int(round(seconds / dt)) + 1) * dt
    p0 = rng.uniform([0, 0, 0.5], [1, 1, 1.2], (S, 1, n, 3))
    v = rng.uniform(-0.4, 0.4, (S, 1, n, 3)) * [1, 1, 0]
    ref = p0 + v * t[None, :, None, None]
    flown = ref.copy()
    flown[..., 2] -= sink * np.clip(t - 0.5, 0, None)[None, :, None]
    names = [f"{f}@{2.0 * k:.2f}s" for f in FLIGHTS for k in range(windows_per_flight)]
    return DeviationDataset(
        flown, ref, np.ones((S, n), bool), dt, np.ones((S, n), bool), "neural-swarm", {"windows": names}
    )


def base():
    torch.manual_seed(0)
    m = SocialAttentionLSTM(hidden=8, embed=8, pair=8, attn=8, observe_steps=4, horizon_steps=10)
    return m.eval(), {"model": m.config()}


def test_folds_are_whole_flights_dealt_once():
    flights = flight_of_windows(real_like())
    assert sorted(set(flights)) == sorted(FLIGHTS)
    folds = flight_folds(flights, 3, seed=1)
    dealt = [f for fold in folds for f in fold]
    assert sorted(dealt) == sorted(FLIGHTS) and sorted(len(f) for f in folds) == [1, 1, 2]
    assert flight_folds(flights, 3, seed=1) == folds  # seeded
    with pytest.raises(InputError, match="--folds must be between 2 and the number of flights"):
        flight_folds(flights, 5)


def test_no_window_of_a_test_flight_is_trained_on_and_fine_tuning_learns_the_sink(monkeypatch):
    from windres.predict import real_training

    monkeypatch.setattr(real_training, "LR", 1e-2)  # a tiny untrained model: learn fast
    monkeypatch.setattr(real_training, "LR_FINAL", 1e-3)
    model, meta = base()
    folds = cross_validate(model, meta, real_like(), k=2, epochs=8, log=None)
    assert len(folds) == 2
    tested = [f for fold in folds for f in fold["test_flights"]]
    assert sorted(tested) == sorted(FLIGHTS)
    for fold in folds:
        assert not set(fold["test_flights"]) & set(fold["train_flights"])
        assert fold["validation_flight"] in fold["train_flights"]
        r = fold["results"]
        # the untrained base predicts no deviation: it is the nominal line; fine-tuning learns the sink
        assert r[BASE_LABEL]["in_wind"]["ade"] == pytest.approx(r["nominal line"]["in_wind"]["ade"], rel=1e-4)
        assert r["fine-tuned"]["in_wind"]["ade"] < 0.8 * r["nominal line"]["in_wind"]["ade"]
    total = pooled(folds)
    assert total["fine-tuned"]["all"]["drones"] == 2 * 3 * len(FLIGHTS)


def test_the_model_for_every_flight_keeps_one_flight_for_the_epoch():
    model, meta = base()
    tuned, history = fine_tune_all(model, meta, real_like(), epochs=2)
    assert history["validation_flight"] in FLIGHTS and len(history["val_ade"]) == 2
    assert any(not torch.equal(a, b) for a, b in zip(tuned.state_dict().values(), model.state_dict().values()))
    with pytest.raises(InputError, match="does not name its windows"):
        flight_of_windows(
            DeviationDataset(
                np.zeros((1, 151, 2, 3)), np.zeros((1, 151, 2, 3)), np.ones((1, 2), bool), 0.01, None, "sim", {}
            )
        )
