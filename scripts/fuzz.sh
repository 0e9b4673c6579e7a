#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, in the sanitizer build of scripts/test.sh
# --sanitize) and runs each for SECONDS (default 60) from its seed corpus (tests/fuzz/corpus/).
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 300 bvh config
# New inputs that find coverage go to build-sanitize/fuzz/corpus/<target>/; a crash is written to
# build-sanitize/fuzz/crashes/ and fails the run: add it to tests/fuzz/corpus/<target>/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"
shift || true
export BUILD_DIR="${SANITIZE_BUILD_DIR:-build-sanitize}" CC=clang CXX=clang++ BUILD_TYPE=Sanitize
export SA_CMAKE_ARGS="-DSA_SANITIZE=address,undefined -DSA_FUZZ=ON -DSA_BUILD_BENCH=OFF"
scripts/setup.sh fuzzers >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(bvh config manifest states transcript signals safetensors llm_reply retry_after)
fi
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_NUM_THREADS=1
work="$BUILD_DIR/fuzz"
mkdir -p "$work/crashes"
printf '%-12s %10s %12s %8s %s\n' target seconds executions exec/s result
failed=0
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus/$t"
  log="$work/$t.log"
  status=ok
  # -timeout: one input may take 10 s at most (a hang is a finding too).
  if ! "$BUILD_DIR/tests/fuzz/${t}_fuzz" -max_total_time="$SECONDS_EACH" -timeout=10 \
      -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$work/crashes/$t-" "$work/corpus/$t" "tests/fuzz/corpus/$t" \
      >"$log" 2>&1; then
    status="FINDING (see $log)"
    failed=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  printf '%-12s %10s %12s %8s %s\n' "$t" "$SECONDS_EACH" "${runs:-?}" "${rate:-?}" "$status"
done
exit $failed
