"""The real Neural-Swarm flights as a deviation dataset (read from ../shared/data, never copied)."""
from __future__ import annotations

import numpy as np
import pytest

from windres.errors import InputError
from windres.predict.real_flights import _smooth_step, default_root, intended_path, load_real_flights

pytest.importorskip("windres._core")
needs_data = pytest.mark.skipif(not default_root().is_dir(), reason="../shared/data/neural-swarm is not present")


@pytest.fixture(scope="module")
def real():
    return load_real_flights()


@needs_data
def test_windows_of_all_flights(real):
    assert real.source == "neural-swarm" and real.dt == 0.01
    assert real.positions.shape[1:] == (501, 3, 3)
    counts = real.valid.sum(axis=1)
    assert set(counts.tolist()) == {2, 3}
    assert real.num_sequences >= 30
    names = real.config["windows"]
    assert len(names) == real.num_sequences and any(n.startswith("uncompensated") for n in names)


@needs_data
def test_reconstructed_intended_path_follows_the_flight_horizontally(real):
    m = np.repeat(real.valid[:, None, :], real.num_samples, axis=1)
    dxy = np.linalg.norm((real.positions - real.references)[..., :2], axis=-1)
    assert dxy[m].mean() < 0.015
    assert np.quantile(dxy[m], 0.99) < 0.08


@needs_data
def test_the_lowest_drone_sinks_in_the_upper_ones_wind(real):
    # uncompensated flight: cf50 lowest (~0.52 m), cf52 top (~1.1 m); README: the lowest sinks ~0.13 m
    idx = [k for k, n in enumerate(real.config["windows"]) if n.startswith("uncompensated")]
    assert idx
    sink = (real.references - real.positions)[idx, :, 0, 2].max(axis=1)
    assert np.all(sink > 0.08) and np.all(sink < 0.25)
    assert real.in_wind[idx, 0].all() and not real.in_wind[idx, 2].any()


def test_intended_path_of_a_synthetic_goto():
    t = np.arange(0, 8, 0.01)
    s, g = np.array([0.3, 0.0, 1.0]), np.array([-0.3, 0.0, 1.0])
    p = s + (g - s) * _smooth_step((t - 1.5) / 3.0)[:, None]
    ref, starts = intended_path(t, p)
    assert len(starts) == 1 and abs(starts[0] - 1.5) < 0.03
    assert np.abs(ref - p).max() < 0.01


def test_missing_folder_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="not found"):
        load_real_flights(tmp_path / "nope")
    with pytest.raises(InputError, match="no cfXX_NN.csv"):
        load_real_flights(tmp_path)
