#!/usr/bin/env bash
# Configures, builds and runs vilog's default test suite (what CI runs and the README shows).
#   scripts/test.sh [BUILD_DIR] [extra cmake args...]
# Long accuracy runs and benchmarks carry the ctest labels `long` / `benchmark` and are left
# out here; run them with `ctest --test-dir build -L long`.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
shift || true
jobs=${VILOG_JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" -LE "long|benchmark"
