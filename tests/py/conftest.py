"""Shared fixtures: small planning problems and a CLI runner that captures one-line errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def run_cli(tmp_path):
    """Run `python -m windres ...` in tmp_path; returns (exit code, stdout, stderr)."""

    def run(*args, timeout=300):
        proc = subprocess.run(
            [sys.executable, "-m", "windres", *map(str, args)],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        return proc.returncode, proc.stdout, proc.stderr

    return run


def write_csv(path: Path, points) -> Path:
    rows = ["x,y,z"] + [",".join(f"{v:.6f}" for v in p) for p in np.asarray(points, float)]
    path.write_text("\n".join(rows) + "\n")
    return path


def ground_grid_to_sphere(n: int, lowest: float = 5.0):
    """bench/bench_scale.py's show: a ground grid 1 m apart to a sphere 1 m apart above its middle,
    the sphere's lowest drone `lowest` m up. (starts, goals)."""
    from windres.formations import ground_grid, sphere

    starts = ground_grid(n, spacing=1.0, z=0.0)
    goals = sphere(n, spacing=1.0)
    goals = goals - goals.mean(axis=0) + [starts[:, 0].mean(), starts[:, 1].mean(), 0.0]
    goals[:, 2] += lowest - goals[:, 2].min()
    return starts, goals
