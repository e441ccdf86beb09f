"""Deviation dataset: generator (determinism, parallel path, Ray), format, wind-field membership."""

from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("windres._core")
sim = pytest.importorskip("windres.sim")

from windres.errors import InputError  # noqa: E402
from windres.predict.dataset import DeviationDataset, WindShapeTable, wind_entries  # noqa: E402
from windres.predict.generate import GeneratorConfig, generate_dataset, generate_sequence, main  # noqa: E402


def small(seed=3, sequences=3, **kw):
    return GeneratorConfig(sequences=sequences, drones=6, duration=2.0, seed=seed, **kw)


def test_generator_is_deterministic_per_seed_and_seed_matters():
    a = generate_dataset(small(seed=3), workers=1, progress=False)
    b = generate_dataset(small(seed=3), workers=1, progress=False)
    c = generate_dataset(small(seed=4), workers=1, progress=False)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.references, b.references)
    assert a.hash == b.hash
    assert not np.allclose(a.references, c.references)
    assert a.hash != c.hash


def test_worker_processes_give_the_same_dataset():
    one = generate_dataset(small(sequences=4), workers=1, progress=False, chunk_size=1)
    two = generate_dataset(small(sequences=4), workers=2, progress=False, chunk_size=1)
    assert np.array_equal(one.positions, two.positions)
    assert np.array_equal(one.in_wind, two.in_wind)


def test_ray_without_ray_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if Ray were not installed: `import ray` fails
    with pytest.raises(InputError, match="pip install ray"):
        generate_dataset(small(sequences=1), use_ray=True, progress=False)


def test_references_are_constant_velocity_inside_the_arena():
    cfg = small(sequences=2)
    ds = generate_dataset(cfg, workers=1, progress=False)
    assert ds.positions.shape == (2, 201, 6, 3)
    v = np.diff(ds.references, axis=1) / cfg.dt
    assert np.allclose(v, v[:, :1], atol=1e-3)  # no ramp left in the recorded window
    lo = np.array(cfg.arena_min) + cfg.margin - 1e-4
    hi = np.array(cfg.arena_max) - cfg.margin + 1e-4
    assert np.all(ds.references >= lo) and np.all(ds.references <= hi)
    speed = np.hypot(v[..., 0], v[..., 1])
    assert speed.min() >= cfg.speed_range[0] - 1e-3 and speed.max() <= cfg.speed_range[1] + 1e-3
    # the simulator tracks them: flown and intended agree for drones out of the wind
    dev = np.linalg.norm(ds.positions - ds.references, axis=-1).max(axis=1)
    assert np.all(dev[~ds.in_wind] < 0.03)


def test_wind_makes_drones_deviate():
    # two drones, the upper one crossing 0.2 m above the lower one at the same time
    cfg = GeneratorConfig(sequences=1, drones=2, seed=0, noise_std=0.0)
    T, dt = 401, 0.01
    t = np.arange(T) * dt
    low = np.stack([1.0 + 0.5 * t, np.full(T, 2.0), np.full(T, 1.0)], axis=1)
    up = np.stack([np.full(T, 2.0), 1.0 + 0.5 * t, np.full(T, 1.2)], axis=1)
    refs = np.stack([low, up], axis=1)
    flown = sim.fly_references(refs, dt, wind=True)
    calm = sim.fly_references(refs, dt, wind=False)
    sink = (refs - flown)[:, 0, 2].max()
    assert sink > 0.02 and np.abs(calm - refs)[:, 0, 2].max() < sink / 5
    w = wind_entries(flown[None], np.ones((1, 2), bool), dt)
    assert w.tolist() == [[True, False]]
    assert cfg.validate() is cfg


def test_vectorised_wind_shapes_match_the_profile():
    import windres

    prof = windres.load_profile("crazyflie21")
    table = WindShapeTable(prof)
    rng = np.random.default_rng(0)
    pts = np.column_stack([rng.uniform(-0.2, 0.2, 400), rng.uniform(-0.2, 0.2, 400), rng.uniform(-1.8, 0.1, 400)])
    for speed in (0.0, 0.35, 1.0):
        exact = np.array([prof.wind_shape(speed).contains(p) for p in pts])
        mine = table.contains(pts, np.full(len(pts), speed))
        assert exact.any() and not exact.all()
        assert np.array_equal(mine, exact)


def test_save_load_round_trip_and_bad_files(tmp_path):
    ds = generate_dataset(small(sequences=2), workers=1, progress=False)
    path = ds.save(tmp_path / "d.npz")
    back = DeviationDataset.load(path)
    assert back.hash == ds.hash and back.config == ds.config and back.source == "sim"
    assert np.array_equal(back.in_wind, ds.in_wind)
    assert back.config["generator"]["seed"] == 3
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(InputError, match="not a windres.deviation-dataset"):
        DeviationDataset.load(tmp_path / "other.npz")
    with pytest.raises(InputError, match="not found"):
        DeviationDataset.load(tmp_path / "missing.npz")


def test_generate_module_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "g.npz"
    argv = ["-o", str(out), "--sequences", "1", "--drones", "3", "--duration", "1", "--workers", "1"]
    assert main(argv) == 0 and out.exists()
    assert main(argv) == 2
    assert "already exists" in capsys.readouterr().err
    assert DeviationDataset.load(out).positions.shape == (1, 101, 3, 3)


def test_sequence_depends_only_on_seed_and_index():
    cfg = small(sequences=5)
    f1, r1 = generate_sequence(cfg, 2)
    f2, r2 = generate_sequence(GeneratorConfig(**{**cfg.__dict__, "sequences": 50}), 2)
    assert np.array_equal(f1, f2) and np.array_equal(r1, r2)


def test_rest_to_rest_motion_starts_and_ends_at_rest():
    cfg = GeneratorConfig(sequences=2, drones=4, duration=5.0, seed=1, motion="rest-to-rest")
    ds = generate_dataset(cfg, workers=1, progress=False)
    v = np.linalg.norm(np.diff(ds.references, axis=1), axis=-1) / cfg.dt  # (S, T-1, n)
    moving = v.max(axis=1) > 0.1
    assert moving.all()
    # goTo-like: the speed changes (not constant velocity) and each drone is at rest at one end
    assert np.all(v.max(axis=1) - v.min(axis=1) > 0.1)
    assert np.all((v[:, 0] < 1e-3) | (v[:, -1] < 1e-3))
    with pytest.raises(InputError, match="motion must be"):
        GeneratorConfig(motion="zigzag").validate()
