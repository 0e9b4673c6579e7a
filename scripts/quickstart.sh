#!/usr/bin/env bash
# The main job: set up, build, and run the most complete pipeline the project has so far:
# a two-person demo session (real capture from ../shared/fixtures, speech from espeak-ng)
# -> manifest -> preprocess (mirroring, 30 fps clips, features, audio) -> HDF5 clip store
# -> train the small model -> generate both people with a replayed direction (BVH, video).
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
echo "quickstart: [1/6] demo session: person A = the real capture, person B = its mirror"
"$BIN" bvh convert "$FIXTURE" "$DATA/a.bvh"
"$BIN" bvh convert "$FIXTURE" "$DATA/b.bvh" --mirror
echo "quickstart: [2/6] speech for both people with espeak-ng"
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
echo "quickstart: [3/6] preprocess -> runs/quickstart/clips.h5"
"$BIN" preprocess --config configs/quickstart.yaml
echo "quickstart: [4/6] the store"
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
echo "quickstart: [5/6] train the small model (runs/quickstart/metrics.jsonl, training_curve.png)"
"$BIN" train --config configs/quickstart.yaml
echo "quickstart: [6/6] generate both people with a direction file (gaze, nod, a step)"
cat > runs/quickstart/signals.json <<'JSON'
{"layout": {"theta_deg": 0, "phi_deg": 0, "distance_m": 1.2},
 "signals": [{"type": "gaze", "person": "b", "start_s": 0.5, "duration_s": 2.0},
             {"type": "nod", "person": "b", "start_s": 3.0, "duration_s": 1.0},
             {"type": "move", "person": "a", "start_s": 3.0, "forward_m": 0.3, "turn_deg": 10}]}
JSON
"$BIN" generate --config configs/quickstart.yaml --audio-a "$DATA/a.wav" --audio-b "$DATA/b.wav" \
  --signals runs/quickstart/signals.json --out runs/quickstart/generated
echo "quickstart: done; outputs in runs/quickstart/: clips.h5, checkpoints/, training_curve.png,"
echo "            generated/person_a.bvh, generated/person_b.bvh, generated/signals.json, generated/video.mp4"
