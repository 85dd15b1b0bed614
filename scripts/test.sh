#!/usr/bin/env bash
# Quick start, command 2: set up, build, and run the whole test suite: ctest, then pytest
# for the Python module.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR="$(cd "${SKELGRAPH_BUILD_DIR:-build}" && pwd)"
(cd "$BUILD_DIR" && ctest --output-on-failure -j 2 --timeout 900)

# The Python module's tests (python/tests), unless it was configured off. pytest's exit code 5
# (no tests collected) fails this script like any other non-zero code: the tests must run.
if grep -q '^SKELGRAPH_BUILD_PYTHON:BOOL=ON' "$BUILD_DIR/CMakeCache.txt"; then
  PYTHON="$(sed -n 's/^Python_EXECUTABLE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")"
  PYTHONPATH="$BUILD_DIR/python${PYTHONPATH:+:$PYTHONPATH}" SKELGRAPH_CLI="$BUILD_DIR/skelgraph" \
    "${PYTHON:-/usr/bin/python3}" -m pytest -q -p no:cacheprovider python/tests
else
  echo "skelgraph test: Python module not built (SKELGRAPH_BUILD_PYTHON=OFF), pytest skipped" >&2
fi
