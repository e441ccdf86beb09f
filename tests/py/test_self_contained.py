"""The repository and the installed package name nothing outside themselves: no founding design
file that users do not have, no data folder next to the checkout (docs/architecture.md replaces
the first, python/windres/data the second)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import REPO

import windres

# Spelled in pieces so that this file does not match itself.
FORBIDDEN = ("DESIGN" + ".md", ".." + "/shared", "shared" + "/data")
SKIPPED_DIRS = {".git", ".venv", "build", "dist", "out", "__pycache__", ".hypothesis", ".pytest_cache"}
BINARY_SUFFIXES = {".so", ".pt", ".pt2", ".png", ".gz", ".npz", ".pyc", ".bin"}


def text_files(root: Path):
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d not in SKIPPED_DIRS and not d.endswith(".egg-info"))
        for name in sorted(files):
            path = Path(folder) / name
            if path.suffix not in BINARY_SUFFIXES and path.stat().st_size < 2_000_000:
                yield path


def references_outside(root: Path) -> list[str]:
    found = []
    for path in text_files(root):
        text = path.read_text(encoding="utf-8", errors="ignore")
        for lineno, line in enumerate(text.splitlines(), 1):
            for needle in FORBIDDEN:
                if needle in line:
                    found.append(f"{path.relative_to(root)}:{lineno}: {needle}")
    return found


def test_the_checkout_cites_nothing_outside_it():
    if not (REPO / "pyproject.toml").is_file():
        pytest.fail(f"tests are expected inside the source checkout, not at {REPO}")
    assert references_outside(REPO) == []


def test_the_installed_package_cites_nothing_outside_it():
    assert references_outside(Path(windres.__file__).resolve().parent) == []


def test_the_scan_finds_a_reference(tmp_path):
    (tmp_path / "notes.md").write_text("see " + FORBIDDEN[0] + " for details\n")
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "log.txt").write_text(FORBIDDEN[1] + "\n")  # build output is not the repository
    assert references_outside(tmp_path) == ["notes.md:1: " + FORBIDDEN[0]]
