#!/usr/bin/env bash
# Installs every package the project needs (apt-get, idempotent) and builds a Release build.
#   Torch_DIR=/path/to/libtorch/share/cmake/Torch scripts/setup.sh   # an official (CUDA) LibTorch
#   BUILD_DIR=build-debug BUILD_TYPE=Debug scripts/setup.sh
#   scripts/setup.sh socialagent        # build only these targets (the quickstart needs one)
#   SA_CMAKE_ARGS="-DSA_SANITIZE=address" CC=clang CXX=clang++ BUILD_DIR=b scripts/setup.sh
#                                       # extra CMake arguments (scripts/test.sh --sanitize)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format
  clang libclang-rt-14-dev llvm
  libtorch-dev libgloo-dev libopenblas0-openmp libeigen3-dev libhdf5-dev libyaml-cpp-dev nlohmann-json3-dev
  libfmt-dev libcurl4-openssl-dev libcpp-httplib-dev libopencv-dev libsndfile1-dev libsoxr-dev libtinygltf-dev libzip-dev
  libprotobuf-dev protobuf-compiler
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  espeak-ng ffmpeg python3 python3-numpy python3-h5py python3-torchaudio python3-protobuf
  chromium
)
# Node and npm for the report's viewer (three.js) and its browser test: Debian's, unless a node
# with npm is already there (e.g. NodeSource's, whose package conflicts with Debian's npm).
if ! command -v npm >/dev/null 2>&1; then PACKAGES+=(nodejs npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} package(s): ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#PACKAGES[@]} packages present"
fi

# three.js for the report's viewer and puppeteer-core for its browser test, pinned by the lock
# file (experiments/viewer/package-lock.json); the report inlines three.js, so no page needs npm.
lock=experiments/viewer/package-lock.json
stamp=experiments/viewer/node_modules/.package-lock.json
if [ ! -f "$stamp" ] || [ "$lock" -nt "$stamp" ]; then
  echo "setup: npm ci in experiments/viewer"
  npm ci --prefix experiments/viewer --no-audit --no-fund --loglevel=error
fi

BUILD_DIR="${BUILD_DIR:-build}"
BUILD_TYPE="${BUILD_TYPE:-Release}"
cmake_args=(-S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE")
if [ -n "${Torch_DIR:-}" ]; then cmake_args+=(-DTorch_DIR="$Torch_DIR"); fi
if [ -n "${SA_CMAKE_ARGS:-}" ]; then read -r -a extra <<< "$SA_CMAKE_ARGS"; cmake_args+=("${extra[@]}"); fi
cmake "${cmake_args[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$BUILD_DIR" -j "$(nproc)" "${targets[@]}"
echo "setup: built $BUILD_DIR/app/socialagent${*:+ (targets: $*)}"
