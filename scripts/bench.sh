#!/usr/bin/env bash
# Builds and runs every benchmark; each prints a table (Google Benchmark). Run it alone: two
# LibTorch processes on these cores slow each other down many times over (docs/performance.md "Threads").
#   scripts/bench.sh [--json DIR] [--twin] [BENCHMARK ARGS...]
#   --json DIR  each benchmark's figures as DIR/<bench>.json (Google Benchmark's JSON format;
#               DIR/twin.json with --twin), the tables still printed
#   --twin      also the denoiser against the same model in Python PyTorch
#               (bench/compare_twin.py: forward and training step, small and paper size)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
json="" twin=0 args=()
while (($#)); do
  case "$1" in
    --json) json="${2:?--json needs a folder}"; shift 2 ;;
    --twin) twin=1; shift ;;
    *) args+=("$1"); shift ;;
  esac
done
cmake --build "$BUILD_DIR" -j "$(nproc)" \
  --target data_bench model_bench infer_bench eval_bench objective_bench
[[ -n "$json" ]] && mkdir -p "$json"
run() {  # run NAME [ARGS...]
  local name="$1"; shift
  if [[ -n "$json" ]]; then
    "$BUILD_DIR/bench/$name" "$@" --benchmark_out="$json/$name.json" --benchmark_out_format=json
  else
    "$BUILD_DIR/bench/$name" "$@"
  fi
}
run data_bench "${args[@]}"
run model_bench "${args[@]}"
# infer_bench, objective_bench and eval_bench print their own tables (not Google Benchmark).
"$BUILD_DIR/bench/infer_bench"
"$BUILD_DIR/bench/objective_bench"
"$BUILD_DIR/bench/eval_bench"
if ((twin)); then
  BUILD_DIR="$BUILD_DIR" /usr/bin/python3 bench/compare_twin.py \
    ${json:+--json-out "$json/twin.json"}
fi
