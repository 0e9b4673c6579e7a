#!/usr/bin/env bash
# Builds and runs every benchmark; each prints a table (Google Benchmark).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
cmake --build "$BUILD_DIR" -j "$(nproc)" --target data_bench model_bench infer_bench eval_bench objective_bench
"$BUILD_DIR/bench/data_bench" "$@"
"$BUILD_DIR/bench/model_bench" "$@"
"$BUILD_DIR/bench/infer_bench"
"$BUILD_DIR/bench/objective_bench"
"$BUILD_DIR/bench/eval_bench"
