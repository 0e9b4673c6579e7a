#!/usr/bin/env bash
# The main job: set up, build, and run the most complete pipeline the project has so far.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BIN="${BUILD_DIR:-build}/app/socialagent"
"$BIN" config --config configs/small.yaml
