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
