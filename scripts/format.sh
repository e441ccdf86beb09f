#!/usr/bin/env bash
# Format the tree in place: ruff sorts the imports and formats the Python, clang-format the C++
# (style in pyproject.toml and .clang-format; the same tools scripts/lint.sh checks with).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${WINDRES_VENV:-$(pwd)/.venv}/bin

"$bin/ruff" check --no-cache --select I --fix --quiet .
"$bin/ruff" format --no-cache .
git ls-files -z -- '*.cpp' '*.hpp' '*.h' | xargs -0 "$bin/clang-format" -i
