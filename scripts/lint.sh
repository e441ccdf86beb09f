#!/usr/bin/env bash
# Lint and format checks (no file is changed): ruff over the Python, clang-format over the C++.
# Fix formatting with scripts/format.sh. Tools: the "lint" extra (scripts/install.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${WINDRES_VENV:-$(pwd)/.venv}/bin

"$bin/ruff" check --no-cache .
"$bin/ruff" format --no-cache --check .
git ls-files -z -- '*.cpp' '*.hpp' '*.h' | xargs -0 "$bin/clang-format" --dry-run -Werror
echo "lint: ruff and clang-format clean"
