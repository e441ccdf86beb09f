"""The version is written once, in python/windres/__init__.py; the package metadata and the CLI read it."""

from __future__ import annotations

import importlib.metadata
import re

import pytest
from conftest import REPO

import windres


def _pyproject() -> dict:
    tomllib = pytest.importorskip("tomllib")
    return tomllib.loads((REPO / "pyproject.toml").read_text())


def test_pyproject_reads_the_version_from_the_package():
    config = _pyproject()
    assert "version" not in config["project"]
    assert "version" in config["project"]["dynamic"]
    version = config["tool"]["scikit-build"]["metadata"]["version"]
    assert version["provider"] == "scikit_build_core.metadata.regex"
    source = (REPO / version["input"]).read_text()
    assert re.findall(r'^__version__ = "([^"]+)"', source, flags=re.M) == [windres.__version__]


def test_installed_metadata_has_the_package_version():
    try:
        installed = importlib.metadata.version("windres")
    except importlib.metadata.PackageNotFoundError:
        pytest.skip("windres is imported from the source tree, not installed")
    assert installed == windres.__version__


def test_cli_prints_the_version(run_cli):
    code, out, err = run_cli("--version")
    assert (code, out.strip(), err) == (0, f"windres {windres.__version__}", "")
