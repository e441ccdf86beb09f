#!/usr/bin/env bash
# Install everything windres needs on a fresh Debian machine (run as root): the C++ libraries from
# Debian, a virtual environment in .venv, and windres itself with all extras. Safe to run twice.
set -euo pipefail
cd "$(dirname "$0")/.."

# chromium: the viewer test renders the page headless (tests/py/test_viewer.py)
debian_packages="g++ make libeigen3-dev libfcl-dev liboctomap-dev libgtest-dev chromium"
missing=""
for p in $debian_packages; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
# Debian's python3 creates virtual environments only with python3-venv (it provides ensurepip).
python3 -c "import ensurepip, venv" >/dev/null 2>&1 || missing="$missing python3-venv"
if [ -n "$missing" ]; then
  echo "installing Debian packages:$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
# torch is pinned: the 2.13.0 CPU build is taken from local disk (an unpinned torch pulls CUDA).
.venv/bin/python -m pip install -q "torch==2.13.0"
.venv/bin/python -m pip install -q cmake ninja
echo "building and installing windres (C++ core + Python package)..."
.venv/bin/python -m pip install -q ".[all]"
echo "windres installed in .venv: run  .venv/bin/windres --help"
