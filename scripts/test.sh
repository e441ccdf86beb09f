#!/usr/bin/env bash
# Run every test: install (scripts/install.sh), lint (scripts/lint.sh), build and run the C++
# GoogleTest suite with ctest, then the Python suite with pytest against the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh
bash scripts/lint.sh

py=$(pwd)/.venv/bin/python
build=build/tests
.venv/bin/cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DWINDRES_TESTS=ON \
  -DCMAKE_MAKE_PROGRAM="$(pwd)/.venv/bin/ninja" >/dev/null
.venv/bin/cmake --build "$build" -j2
.venv/bin/ctest --test-dir "$build" -j2 --output-on-failure --timeout 600

# From the tests folder, so `import windres` finds the installed package, not python/ in the tree.
cd tests/py && "$py" -m pytest -q -p no:cacheprovider
