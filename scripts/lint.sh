#!/usr/bin/env bash
# Lint and format checks (no file is changed): ruff over the Python, clang-format over the C++.
# Fix formatting with scripts/format.sh. Tools: the "lint" extra (scripts/install.sh installs it).
set -uo pipefail
cd "$(dirname "$0")/.."
bin=${WINDRES_VENV:-$(pwd)/.venv}/bin

failed=""
"$bin/ruff" check --no-cache . || failed="$failed ruff-check"
"$bin/ruff" format --no-cache --check . || failed="$failed ruff-format"
git ls-files -z -- '*.cpp' '*.hpp' '*.h' | xargs -0 "$bin/clang-format" --dry-run -Werror \
  || failed="$failed clang-format"
if [ -n "$failed" ]; then
  echo "lint: failed:$failed (scripts/format.sh fixes formatting)" >&2
  exit 1
fi
echo "lint: ruff and clang-format clean"
