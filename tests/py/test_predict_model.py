"""The Social-attention LSTM: TorchScript and torch.export export, baselines at initialisation,
equivariance, masking, and model averaging (order invariance, batched = per subset)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from windres.errors import InputError  # noqa: E402
from windres.predict.averaging import averaged_forward, choose_subsets, per_subset_forward  # noqa: E402
from windres.predict.export import export_model, jit_script, load_model, load_scripted, supports_export  # noqa: E402
from windres.predict.metrics import constant_velocity_np  # noqa: E402
from windres.predict.model import SocialAttentionLSTM  # noqa: E402
from windres.predict.predictor import DeviationPredictor  # noqa: E402

torch.set_num_threads(1)


def tiny(uses_intended=True, seed=0, randomize_out=True, horizon=8):
    torch.manual_seed(seed)
    m = SocialAttentionLSTM(
        hidden=8, embed=8, pair=8, attn=8, observe_steps=4, horizon_steps=horizon, uses_intended=uses_intended
    )
    if randomize_out:  # the output layer starts at zero; make the network do something
        with torch.no_grad():
            m.out.weight.normal_(0, 0.5)
            m.out.bias.normal_(0, 0.1)
    return m.eval()


def scene(n, seed=0, To=4, H=8, dt=0.1):
    rng = np.random.default_rng(seed)
    p0 = rng.uniform([0, 0, 0.5], [3, 3, 2.5], (n, 3))
    v = rng.uniform(-0.5, 0.5, (n, 3)) * [1, 1, 0.2]
    t = np.arange(To + H) * dt
    path = p0[None] + t[:, None, None] * v[None]
    obs = path[:To] + rng.normal(0, 0.002, (To, n, 3))
    return obs.astype(np.float32), path[To:].astype(np.float32)


def as_t(*xs):
    return [torch.from_numpy(np.ascontiguousarray(x))[None] for x in xs]


def test_untrained_model_is_the_nominal_or_cv_baseline():
    obs, itd = scene(5)
    o, i = as_t(obs, itd)
    m = tiny(True, randomize_out=False)
    y = m(o, i, None)[0].detach().numpy()
    d0 = obs[-1] - (2 * itd[0] - itd[1])
    assert np.allclose(y, itd + d0[None], atol=1e-6)
    m2 = tiny(False, randomize_out=False)
    y2 = m2(o, None, None)[0].detach().numpy()
    assert np.allclose(y2, constant_velocity_np(obs[None], 8, 0.1)[0], atol=1e-5)


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """tiny() exported once: (model, path of the .pt; the .json and .pt2 lie next to it)."""
    m = tiny()
    return m, export_model(m, tmp_path_factory.mktemp("export") / "m.pt", {"train_drones": 6})


def test_scripted_model_equals_eager_and_loads_without_training_code(tmp_path, exported):
    m, path = exported
    obs, itd = scene(6, seed=1)
    o, i = as_t(obs, itd)
    eager = m(o, i, None).detach().numpy()
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["model"]["horizon_steps"] == 8 and meta["train_drones"] == 6
    module, meta2 = load_scripted(path)
    assert meta2 == meta
    assert np.allclose(module(o, i, None).detach().numpy(), eager, atol=1e-6)
    np.save(tmp_path / "obs.npy", obs)
    np.save(tmp_path / "itd.npy", itd)
    code = (
        "import sys, numpy as np, torch\n"
        "m = torch.jit.load(sys.argv[1])\n"
        "o = torch.from_numpy(np.load(sys.argv[2]))[None]; i = torch.from_numpy(np.load(sys.argv[3]))[None]\n"
        "np.save(sys.argv[4], m(o, i, None).detach().numpy())\n"
        "assert not any(k.startswith('windres') for k in sys.modules), 'windres was imported'\n"
    )
    # a fresh interpreter that cannot import windres (no PYTHONPATH): only torch and the file
    subprocess.run(
        [
            sys.executable,
            "-I",
            "-c",
            code,
            str(path),
            str(tmp_path / "obs.npy"),
            str(tmp_path / "itd.npy"),
            str(tmp_path / "out.npy"),
        ],
        check=True,
        cwd=tmp_path,
    )
    assert np.allclose(np.load(tmp_path / "out.npy"), eager, atol=1e-6)


def test_model_is_permutation_equivariant_and_ignores_padding():
    m = tiny()
    obs, itd = scene(5, seed=2)
    o, i = as_t(obs, itd)
    y = m(o, i, None)[0].detach().numpy()
    assert np.abs(y - itd).max() > 1e-3  # the randomised network deviates
    perm = np.array([3, 0, 4, 1, 2])
    op, ip = as_t(obs[:, perm], itd[:, perm])
    yp = m(op, ip, None)[0].detach().numpy()
    assert np.allclose(yp, y[:, perm], atol=1e-5)
    # two padding slots with garbage, masked out
    pad_o = np.concatenate([obs, np.full((4, 2, 3), 7.0, np.float32)], axis=1)
    pad_i = np.concatenate([itd, np.full((8, 2, 3), 7.0, np.float32)], axis=1)
    mask = torch.tensor([[True] * 5 + [False] * 2])
    yq = m(*as_t(pad_o, pad_i), mask)[0, :, :5].detach().numpy()
    assert np.allclose(yq, y, atol=1e-5)


def test_other_drones_change_the_prediction():
    m = tiny()
    obs, itd = scene(4, seed=3)
    alone = m(*as_t(obs[:, :1], itd[:, :1]), None)[0, :, 0].detach().numpy()
    together = m(*as_t(obs, itd), None)[0, :, 0].detach().numpy()
    assert np.abs(alone - together).max() > 1e-5


@pytest.mark.skipif(not supports_export(), reason="this torch has no torch.export archives")
def test_exported_archive_equals_eager_for_every_scene_size(exported):
    m, path = exported
    module, meta = load_model(path.with_suffix(".pt2"))
    assert meta == json.loads(path.with_suffix(".json").read_text())
    rng = np.random.default_rng(3)
    for batch, drones, horizon in [(1, 6, 8), (3, 4, 5), (2, 1, 8), (1, 2, 1)]:
        o = torch.from_numpy(rng.uniform(0.5, 2.5, (batch, 4, drones, 3)).astype(np.float32))
        i = o[:, -1:] + torch.from_numpy(rng.normal(0, 0.05, (batch, horizon, drones, 3)).astype(np.float32))
        mask = torch.from_numpy(rng.uniform(size=(batch, drones)) < 0.7)
        with torch.no_grad():
            for args in [(o, i, None), (o, None, None), (o, i, mask)]:  # None: constant-velocity reference
                want = m(*args).numpy()
                assert np.allclose(module(*args).numpy(), want, atol=1e-6), (batch, drones, horizon, args[1] is None)
    pred = DeviationPredictor.load(path.with_suffix(".pt2"))  # the planner-facing interface reads it too
    obs, itd = scene(5, seed=4)
    assert np.allclose(pred.predict(obs, itd), m(*as_t(obs, itd), None)[0].detach().numpy(), atol=1e-6)


def test_a_file_that_is_no_model_is_an_input_error(tmp_path):
    bad = tmp_path / "bad.pt2"
    bad.write_bytes(b"not an archive")
    with pytest.raises(InputError, match="bad.pt2"):
        load_model(bad)
    with pytest.raises(InputError, match="not found"):
        load_model(tmp_path / "missing.pt2")
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"junk")
    with pytest.raises(InputError, match="not a TorchScript model file"):
        load_model(junk)


def _predictor(m, k):
    meta = {"model": m.config(), "train_drones": k, "averaging_rounds": 3}
    return DeviationPredictor(jit_script(m), meta)


def test_model_averaging_is_invariant_to_drone_order():
    m = tiny()
    pred = _predictor(m, 5)
    obs, itd = scene(17, seed=4)
    y = pred.predict(obs, itd, seed=7)
    assert y.shape == (8, 17, 3) and np.isfinite(y).all()
    perm = np.random.default_rng(0).permutation(17)
    yp = pred.predict(obs[:, perm], itd[:, perm], seed=7)
    assert np.allclose(yp, y[:, perm], atol=1e-5)
    # and the subsets really differ with the seed (so the invariance is not trivial)
    assert not np.array_equal(choose_subsets(obs, itd, 5, 3, seed=7), choose_subsets(obs, itd, 5, 3, seed=8))


def test_batched_averaging_equals_one_subset_at_a_time_and_subsets_hold_their_owner():
    m = jit_script(tiny())
    obs, itd = scene(12, seed=5)
    subsets = choose_subsets(obs, itd, 4, 2, seed=1)
    assert subsets.shape == (24, 4)
    assert np.array_equal(subsets[:, 0], np.tile(np.arange(12), 2))
    assert all(len(set(r)) == 4 for r in subsets)
    a = averaged_forward(m, obs, itd, itd, 4, 2, seed=1, batch=5)
    b = per_subset_forward(m, obs, itd, itd, 4, 2, seed=1)
    assert np.allclose(a, b, atol=1e-5)


def test_subsets_prefer_the_drones_whose_paths_come_near():
    obs, itd = scene(30, seed=6)
    # drone 29 flies 0.3 m above drone 0 all the time
    itd[:, 29] = itd[:, 0] + [0, 0, 0.3]
    obs[:, 29] = obs[:, 0] + [0, 0, 0.3]
    subsets = choose_subsets(obs, itd, 10, 8, seed=0)
    own0 = subsets[np.arange(8) * 30]
    assert all(29 in row for row in own0)


def test_predict_checks_its_inputs():
    from windres.errors import InputError

    pred = _predictor(tiny(), 5)
    obs, itd = scene(3)
    with pytest.raises(InputError, match="needs the last 4"):
        pred.predict(obs[:2], itd)
    with pytest.raises(InputError, match="intended must have shape"):
        pred.predict(obs, itd[:, :2])
    out = pred.predict(obs, None)
    assert out.shape == (8, 3, 3)
