#!/usr/bin/env bash
# Sets up, builds, checks formatting and runs every test.
#   scripts/test.sh              the Release build in build/, every suite
#   scripts/test.sh --sanitize   a clang build under AddressSanitizer and UndefinedBehaviorSanitizer
#                                in build-sanitize/ (the fuzzers' build too), and the suites that
#                                parse, configure, direct, store and drive the CLI
set -euo pipefail
cd "$(dirname "$0")/.."
# A clone of the repository alone has no ../shared: the tests that read its real capture and
# speech skip, each naming the file it lacks.
if [ ! -d ../shared/fixtures ]; then
  echo "tests: $(cd .. && pwd)/shared/fixtures is not here: the $(grep -rl 'shared_fixture(' tests \
    --include='*_test.cpp' | xargs grep -c 'shared_fixture(' | awk -F: '{s += $2} END {print s}') \
tests that read its real capture and speech skip, each naming the file it lacks"
fi
if [ "${1:-}" = "--sanitize" ]; then
  export BUILD_DIR="${SANITIZE_BUILD_DIR:-build-sanitize}" CC=clang CXX=clang++
  export BUILD_TYPE=Sanitize  # -O1, line tables, assertions on (CMakeLists.txt)
  export SA_CMAKE_ARGS="-DSA_SANITIZE=address,undefined -DSA_FUZZ=ON -DSA_BUILD_BENCH=OFF"
  suites=(test_core test_app test_data test_character test_agent test_eval)
  scripts/setup.sh "${suites[@]}" socialagent fuzzers
  # Leaks inside LibTorch and OpenMP's thread pool are theirs (tests/sanitize/lsan.supp).
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_odr_violation=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/sanitize/ubsan.supp"
  label=$(IFS='|'; echo "^(${suites[*]})\$")
  # The training runs inside those suites are left to the Release run (slow here, no parsing).
  ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" -L "$label" \
    -E "${SANITIZE_EXCLUDE:-Trains|Training|Quickstart|RanksPerturbedSystems|PhotorealTree}"
  exit 0
fi
scripts/setup.sh
scripts/check_format.sh
BUILD_DIR="${BUILD_DIR:-build}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)"
