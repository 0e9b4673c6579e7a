#!/usr/bin/env bash
# The main job: set up, build, and run the most complete pipeline the project has so far:
# a two-person demo session (real capture from ../shared/fixtures, speech from espeak-ng)
# -> manifest -> preprocess (mirroring, 30 fps clips, features, audio) -> HDF5 clip store.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BIN="${BUILD_DIR:-build}/app/socialagent"
DATA=runs/quickstart/data
FIXTURE=../shared/fixtures/walk_23joints_120fps.bvh
if [ ! -f "$FIXTURE" ]; then
  echo "quickstart: $FIXTURE is missing (the shared real-capture fixture)" >&2
  exit 2
fi
mkdir -p "$DATA"
echo "quickstart: [1/4] demo session: person A = the real capture, person B = its mirror"
"$BIN" bvh convert "$FIXTURE" "$DATA/a.bvh"
"$BIN" bvh convert "$FIXTURE" "$DATA/b.bvh" --mirror
echo "quickstart: [2/4] speech for both people with espeak-ng"
espeak-ng -v en-us -s 150 -w "$DATA/a.wav" \
  "So I finally went hiking last weekend. The view from the top was really something, you should come next time."
espeak-ng -v en-gb -s 140 -p 70 -w "$DATA/b.wav" \
  "Oh really? That sounds wonderful. I would love to join you, as long as it is not too steep for me."
cat > "$DATA/manifest.yaml" <<'YAML'
name: quickstart
length_unit: cm
sessions:
  - id: demo
    people:
      - {bvh: a.bvh, audio: a.wav}
      - {bvh: b.bvh, audio: b.wav}
YAML
echo "quickstart: [3/4] preprocess -> runs/quickstart/clips.h5"
"$BIN" preprocess --config configs/quickstart.yaml
echo "quickstart: [4/4] the store"
"$BIN" bvh info "$DATA/a.bvh" | head -3
if /usr/bin/python3 -c "import h5py" 2>/dev/null; then
  /usr/bin/python3 - <<'PY'
import h5py
with h5py.File("runs/quickstart/clips.h5", "r") as f:
    for name in ("motion", "audio_self", "audio_partner", "state"):
        print(f"  {name:14s} {f[name].shape} {f[name].dtype}")
    print(f"  fps {f.attrs['fps']}, {len(f.attrs['joint_names'])} joints, audio features: {f.attrs['audio_features']}")
PY
fi
echo "quickstart: done; the clip store is runs/quickstart/clips.h5, the run log runs/quickstart/log.txt"
