"""The real Neural-Swarm flights as a deviation dataset (the trimmed copy shipped in windres/data)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO

from windres.errors import InputError
from windres.predict.real_flights import (
    _smooth_step,
    default_root,
    find_flights,
    intended_path,
    load_real_flights,
    read_log,
)

pytest.importorskip("windres._core")


@pytest.fixture(scope="module")
def real():
    return load_real_flights()


def test_windows_of_all_flights(real):
    assert real.source == "neural-swarm" and real.dt == 0.01
    assert real.positions.shape[1:] == (501, 3, 3)
    counts = real.valid.sum(axis=1)
    assert set(counts.tolist()) == {2, 3}
    assert real.num_sequences >= 30
    names = real.config["windows"]
    assert len(names) == real.num_sequences and any(n.startswith("uncompensated") for n in names)


def test_reconstructed_intended_path_follows_the_flight_horizontally(real):
    m = np.repeat(real.valid[:, None, :], real.num_samples, axis=1)
    dxy = np.linalg.norm((real.positions - real.references)[..., :2], axis=-1)
    assert dxy[m].mean() < 0.015
    assert np.quantile(dxy[m], 0.99) < 0.08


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


def test_default_is_the_copy_shipped_in_the_package(monkeypatch):
    import windres

    monkeypatch.delenv("WINDRES_REAL_FLIGHTS", raising=False)
    root = default_root()
    assert root.is_relative_to(Path(windres.__file__).resolve().parent)
    assert len(find_flights(root)) == 12  # 11 compensated flights + 1 uncompensated
    monkeypatch.setenv("WINDRES_REAL_FLIGHTS", "/some/full/copy")
    assert default_root() == Path("/some/full/copy")


def _full_format_log(path: Path, t0_us: int, rows: int = 40) -> np.ndarray:
    """A log in the data set's own layout: 30 columns, time in microseconds, positions in mm steps."""
    rng = np.random.default_rng(t0_us)
    d = np.zeros((rows, 30))
    d[:, 0] = t0_us + 10_000 * np.arange(rows)
    d[:, 1:4] = np.round(rng.uniform(-1, 1, (rows, 3)), 3)
    d[:, 4:] = rng.normal(size=(rows, 26))
    header = "time[ms],x[m],y[m],z[m]," + ",".join(f"c{k}" for k in range(26))
    np.savetxt(path, d, delimiter=",", header=header)
    return d


def test_trimmed_copy_reads_like_the_full_logs(tmp_path):
    full = tmp_path / "full"
    (full / "uncompensated_swap_sss").mkdir(parents=True)
    for k, cf in enumerate(("cf50", "cf51")):
        _full_format_log(full / "uncompensated_swap_sss" / f"{cf}_00.csv", 9_000 + k)
    script = REPO / "scripts" / "trim_neural_swarm.py"
    out = tmp_path / "trimmed"
    proc = subprocess.run([sys.executable, str(script), str(full), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    for cf in ("cf50", "cf51"):
        t_full, p_full = read_log(full / "uncompensated_swap_sss" / f"{cf}_00.csv")
        t_trim, p_trim = read_log(out / "uncompensated_swap_sss" / f"{cf}_00.csv.gz")
        assert np.array_equal(t_full, t_trim) and np.array_equal(p_full, p_trim)
    again = subprocess.run([sys.executable, str(script), str(full), "-o", str(out)], capture_output=True, text=True)
    assert again.returncode != 0 and "already exists" in again.stderr  # nothing overwritten without --force


def test_flights_are_found_at_any_depth_and_in_either_format(tmp_path):
    nested = tmp_path / "data" / "training" / "swap_sss"
    nested.mkdir(parents=True)
    for cf in ("cf50", "cf51"):
        _full_format_log(nested / f"{cf}_03.csv", 1_000)
    _full_format_log(tmp_path / "data" / "cf52_07.csv", 1_000)
    (nested / "cf50_03").write_bytes(b"\x00raw")  # the data set's binary logs carry no extension: ignored
    flights = find_flights(tmp_path)
    assert sorted(flights) == ["data/07", "data/training/swap_sss/03"]
    assert [f.name for f in flights["data/training/swap_sss/03"]] == ["cf50_03.csv", "cf51_03.csv"]
    flat = find_flights(nested)  # a folder holding the logs themselves
    assert list(flat) == ["swap_sss/03"]
