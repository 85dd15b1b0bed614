#!/usr/bin/env bash
# Quick start, command 2: set up, build, and run the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cd "${SKELGRAPH_BUILD_DIR:-build}"
ctest --output-on-failure -j 2 --timeout 900
