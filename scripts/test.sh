#!/usr/bin/env bash
# Quick start, command 2: set up, build, and run the whole test suite: ctest, then pytest
# for the Python module; then the whole ctest suite again, built with AddressSanitizer and
# UBSan (SKELGRAPH_SANITIZE_TESTS=0 skips that stage).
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

# The sanitizer stage: the library, the CLI and the gtest suite built with ASan + UBSan into
# their own directory (build-asan, or $SKELGRAPH_SANITIZE_BUILD_DIR), and ctest run there.
# Undefined behaviour aborts (-fno-sanitize-recover, see cmake/CompilerOptions.cmake), leaks
# fail the process at exit (detect_leaks), so either fails the test that hit it; the CLI
# tests run the sanitized CLI, and the options reach it through the environment. pytest
# stays on the normal build: loading a sanitized extension module into an unsanitized
# Python needs libasan preloaded into the interpreter, whose own allocations then show as
# leaks; the C++ it calls is the same library these tests cover.
# Cost, measured without ccache on a 2-core machine shared with other builds: 36 min to
# build with one job (8 s to configure), 2 min for ctest with one job; no test needs a
# smaller scene under the sanitizers (the slowest, the demo's 60 m maze, takes 11 s).
if [ "${SKELGRAPH_SANITIZE_TESTS:-1}" != "0" ]; then
  ROOT="$(pwd)"
  SAN_DIR="${SKELGRAPH_SANITIZE_BUILD_DIR:-build-asan}"
  if [ ! -f "$SAN_DIR/build.ninja" ]; then
    cmake -S . -B "$SAN_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKELGRAPH_SANITIZE=ON \
      -DSKELGRAPH_BUILD_PYTHON=OFF ${SKELGRAPH_CMAKE_ARGS:-} >/dev/null
  fi
  cmake --build "$SAN_DIR" -j "${SKELGRAPH_JOBS:-2}" --target skelgraph_cli skelgraph_tests
  SAN_DIR="$(cd "$SAN_DIR" && pwd)"
  (cd "$SAN_DIR" &&
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    LSAN_OPTIONS="suppressions=$ROOT/tests/lsan.supp" \
    ctest --output-on-failure -j 2 --timeout 1800)
fi
