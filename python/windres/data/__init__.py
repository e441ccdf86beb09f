"""Data shipped inside the package, so a source checkout and an installed wheel find it alike:
the trimmed Neural-Swarm flights (README.md in this folder gives source, citation and terms)."""

from __future__ import annotations

from pathlib import Path


def neural_swarm_dir() -> Path:
    """Folder of the shipped Neural-Swarm flights (compensated_swap_ss/, uncompensated_swap_sss/)."""
    return Path(__file__).resolve().parent / "neural-swarm"
