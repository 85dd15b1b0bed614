#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang into build-fuzz and runs each for SECONDS
# (default 60), one after the other. Each target starts from its seeds in fuzz/corpus/<name>
# and keeps what it learns in build-fuzz/corpus/<name> (not in the source tree); an input
# that crashes, leaks or hits undefined behaviour is kept in fuzz/crashes/<name>/, to be
# fixed and then moved to tests/data/fuzz_regressions/<name>/. Exits 1 if any target failed.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
shift || true
BUILD_DIR="${SKELGRAPH_FUZZ_BUILD_DIR:-build-fuzz}"
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=($(sed -n 's/^skelgraph_add_fuzzer(\([a-z_0-9]*\))$/\1/p' fuzz/CMakeLists.txt))
fi

if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  LAUNCHER=()
  command -v ccache >/dev/null 2>&1 &&
    LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${LAUNCHER[@]}" \
    -DSKELGRAPH_BUILD_FUZZERS=ON -DSKELGRAPH_BUILD_TESTS=OFF -DSKELGRAPH_BUILD_PYTHON=OFF >/dev/null
fi
cmake --build "$BUILD_DIR" -j "${SKELGRAPH_JOBS:-1}" --target "${TARGETS[@]/#/fuzz_}"

# Leaks fail a run too; UBSan reports abort (-fno-sanitize-recover) so libFuzzer keeps them.
export ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
failed=()
for t in "${TARGETS[@]}"; do
  mkdir -p "$BUILD_DIR/corpus/$t" "fuzz/crashes/$t"
  echo "skelgraph fuzz: $t for ${SECONDS_PER_TARGET} s" >&2
  if ! "$BUILD_DIR/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -max_len=4096 \
      -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="fuzz/crashes/$t/" "$BUILD_DIR/corpus/$t" "fuzz/corpus/$t" \
      >"$BUILD_DIR/fuzz_$t.log" 2>&1; then
    failed+=("$t")
  fi
  # Executions, coverage (edges: cov, features: ft) and corpus size at the end, and errors.
  { grep -E "cov:" "$BUILD_DIR/fuzz_$t.log" | tail -1
    grep -E "^stat::(number_of_executed_units|average_exec_per_sec)|SUMMARY|ERROR" \
      "$BUILD_DIR/fuzz_$t.log"; } | sed "s/^/  $t: /" >&2 || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "skelgraph fuzz: failures in ${failed[*]} (inputs in fuzz/crashes/, logs in $BUILD_DIR)" >&2
  exit 1
fi
