"""Training (determinism, learning, loss curve) and the `windres train` / `evaluate-predictor` verbs."""

from __future__ import annotations

import json

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from windres.cli import main as cli  # noqa: E402
from windres.predict.dataset import DeviationDataset  # noqa: E402
from windres.predict.training import TrainConfig, save_loss_curve, train  # noqa: E402


def synthetic(sequences=12, n=3, seconds=1.5, dt=0.01, seed=0, sink=0.04) -> DeviationDataset:
    """Straight flights; every drone sinks `sink` m/s after t = 0.5 s (a learnable deviation)."""
    rng = np.random.default_rng(seed)
    T = int(round(seconds / dt)) + 1
    t = np.arange(T) * dt
    p0 = rng.uniform([0, 0, 1], [4, 4, 2], (sequences, 1, n, 3))
    v = rng.uniform(-0.5, 0.5, (sequences, 1, n, 3)) * [1, 1, 0]
    ref = p0 + v * t[None, :, None, None]
    flown = ref.copy()
    flown[..., 2] -= sink * np.clip(t - 0.5, 0, None)[None, :, None]
    return DeviationDataset(
        flown, ref, np.ones((sequences, n), bool), dt, np.ones((sequences, n), bool), "sim", {"synthetic": True}
    )


def cfg(**kw):
    base = dict(epochs=3, batch_size=4, hidden=8, embed=8, pair=8, attn=8, horizon_steps=10, threads=1, lr=1e-2)
    base.update(kw)
    return TrainConfig(**base)


def test_training_is_deterministic_for_a_seed():
    ds = synthetic()
    m1, h1 = train(ds, cfg(seed=5), progress=False)
    m2, h2 = train(ds, cfg(seed=5), progress=False)
    _, h3 = train(ds, cfg(seed=6), progress=False)
    s1, s2 = m1.state_dict(), m2.state_dict()
    assert all(torch.equal(s1[k], s2[k]) for k in s1)
    assert h1["train_loss"] == h2["train_loss"] and h1["val_ade"] == h2["val_ade"]
    assert h1["train_loss"] != h3["train_loss"]


def test_training_learns_a_systematic_deviation(tmp_path):
    ds = synthetic(sequences=24)
    model, hist = train(ds, cfg(epochs=12, val_fraction=0.25), progress=False)
    assert hist["baseline_val_ade"] > 0.01
    assert min(hist["val_ade"]) < 0.5 * hist["baseline_val_ade"]
    assert hist["val_ade"][hist["best_epoch"] - 1] == min(hist["val_ade"])
    save_loss_curve(hist, tmp_path / "loss.png")
    assert (tmp_path / "loss.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_train_and_evaluate_verbs(tmp_path, capsys):
    data = synthetic(sequences=8, seconds=5.0).save(tmp_path / "d.npz")
    out = tmp_path / "m.pt"
    argv = ["train", "--data", str(data), "--epochs", "1", "--test-sequences", "0", "--no-real", "-o", str(out)]
    assert cli(argv) == 0
    assert out.exists() and (tmp_path / "m.json").exists() and (tmp_path / "m-loss.png").exists()
    meta = json.loads((tmp_path / "m.json").read_text())
    assert meta["dataset"]["hash"] == DeviationDataset.load(data).hash
    assert meta["train_config"]["epochs"] == 1 and meta["train_drones"] == 3
    capsys.readouterr()
    assert cli(argv) == 2
    assert "already exists; pass --force" in capsys.readouterr().err
    assert cli(argv + ["--force"]) == 0
    # evaluate the new model on the same file as its "held-out" set
    capsys.readouterr()
    assert (
        cli(
            [
                "evaluate-predictor",
                "--model",
                str(out),
                "--test-data",
                str(data),
                "--no-real",
                "--json",
                str(tmp_path / "r.json"),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "nominal line" in text and "constant velocity" in text and "model (intended path)" in text
    r = json.loads((tmp_path / "r.json").read_text())["sim_held_out"]["results"]
    # the nominal line is exactly the flown path until t = 0.5 s, then 4 cm/s sink: ADE known
    t = np.arange(1, 46) * 0.1 + 0.5
    assert r["nominal line"]["all"]["ade"] == pytest.approx(np.mean(0.04 * (t - 0.5)), rel=1e-3)


def test_bad_inputs_are_one_line_errors(tmp_path, capsys):
    bad = tmp_path / "bad.npz"
    np.savez(bad, x=np.zeros(2))
    assert cli(["train", "--data", str(bad), "-o", str(tmp_path / "m.pt")]) == 2
    err = capsys.readouterr().err
    assert "not a windres.deviation-dataset" in err and len(err.strip().splitlines()) == 1
    assert cli(["train", "--data", str(bad), "-o", str(tmp_path / "m.txt")]) == 2
    assert "must end in .pt" in capsys.readouterr().err
    short = synthetic(sequences=2, seconds=1.0).save(tmp_path / "short.npz")
    assert cli(["train", "--data", str(short), "--epochs", "1", "-o", str(tmp_path / "m.pt")]) == 2
    assert "the model needs" in capsys.readouterr().err
    assert cli(["evaluate-predictor", "--model", str(tmp_path / "none.pt"), "--no-real"]) == 2
    assert "model file not found" in capsys.readouterr().err


def test_evaluate_predictor_reads_any_folder_of_neural_swarm_logs(tmp_path, capsys):
    import gzip

    from windres.data import neural_swarm_dir

    logs = tmp_path / "logs"  # one flight, as the data set lays it out: plain .csv files in one folder
    logs.mkdir()
    for f in sorted((neural_swarm_dir() / "uncompensated_swap_sss").glob("cf*_00.csv.gz")):
        (logs / f.name[:-3]).write_bytes(gzip.decompress(f.read_bytes()))
    data = synthetic(sequences=4, seconds=5.0).save(tmp_path / "d.npz")
    out = tmp_path / "r.json"
    assert cli(["evaluate-predictor", "--test-data", str(data), "--real-data", str(logs), "--json", str(out)]) == 0
    real = json.loads(out.read_text())["real_flights"]["results"]
    assert real["nominal line"]["all"]["drones"] % 3 == 0 and real["nominal line"]["in_wind"]["drones"] > 0
    assert "real flights (Neural-Swarm" in capsys.readouterr().out
    assert cli(["evaluate-predictor", "--test-data", str(data), "--real-data", str(tmp_path / "none")]) == 2


def test_evaluate_predictor_says_when_the_real_flights_are_the_ones_the_model_was_fitted_on(tmp_path, capsys):
    data = synthetic(sequences=4, seconds=5.0).save(tmp_path / "d.npz")
    out = tmp_path / "r.json"
    assert cli(["evaluate-predictor", "--test-data", str(data), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "fitted on 12 of these flights, so these figures are in-sample" in text
    assert "nested cross-validation by flight" in text
    assert len(json.loads(out.read_text())["real_flights"]["fitted_on"]) == 12
    sim_only = tmp_path / "s.json"
    assert cli(["evaluate-predictor", "--sim-only", "--test-data", str(data), "--json", str(sim_only)]) == 0
    assert "in-sample" not in capsys.readouterr().out  # trained on simulated flights only
    assert json.loads(sim_only.read_text())["real_flights"]["fitted_on"] == []
