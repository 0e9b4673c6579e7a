#!/usr/bin/env bash
# The main job: set up and build, then the whole pipeline on a synthetic corpus that needs
# nothing from outside: corpus (procedural motion, espeak-ng speech) -> preprocess -> train the
# small model -> the FGD extractor -> a two-minute conversation generated with the director
# (the offline `rules` director, or an LLM when agent.base_url is set in the config) -> the
# test split generated six ways for the paper's comparison (experiments/paper_table.yaml) and
# evaluated -> the same recipe on a second corpus whose listeners' rules the director does not
# know (scripts/pause_corpus.sh) -> runs/quickstart/report.html.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh socialagent   # the tests and benchmarks are not needed here
BIN="${BUILD_DIR:-build}/app/socialagent"
CFG=configs/quickstart.yaml
OUT=runs/quickstart
step() { echo; echo "quickstart: [$1/10] $2"; }
start=$(date +%s)
step 1 "synthetic corpus: 12 conversations of 60 s -> $OUT/corpus"
"$BIN" dataset synthetic --out "$OUT/corpus" --sessions 12 --seconds 60 --seed 0
step 2 "preprocess -> $OUT/clips.h5"
"$BIN" preprocess --config "$CFG"
step 3 "train the small model -> $OUT/checkpoints, training_curve.png"
"$BIN" train --config "$CFG"
step 4 "the FGD feature extractor -> $OUT/fgd_extractor.pt"
"$BIN" train-fgd --config "$CFG"
step 5 "a new two-minute conversation -> $OUT/demo"
"$BIN" dataset synthetic --out "$OUT/demo" --sessions 1 --seconds 120 --seed 42
step 6 "generate it with the director -> $OUT/generated (BVH, signals.json, video.mp4)"
"$BIN" generate --config "$CFG" --audio-a "$OUT/demo/s00_a.wav" --audio-b "$OUT/demo/s00_b.wav" \
  --transcript "$OUT/demo/s00_words.json" --out "$OUT/generated"
step 7 "the paper's comparison on the test split -> $OUT/paper_table (report.md, paper_table.json)"
# Six systems, each generating the test split as `generate --split test` does and evaluated:
# the generator alone, w/o DCA, the director (rules; and through the OpenAI-compatible path,
# scripted replies from a local server), tau 100/80/50%.
python3 scripts/llm_server.py --replies experiments/llm_director_replies.json --port 18734 \
  --port-file "$OUT/llm_server.port" &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -s "$OUT/llm_server.port" ] && break; sleep 0.1; done
"$BIN" sweep --config experiments/paper_table.yaml --fresh
kill $server 2>/dev/null || true
step 8 "the generator alone and directed, side by side, each sampled 3 times -> $OUT/eval/metrics.md"
# The test split is reported over three samplings (seeds 0, 1, 2) scored together: one
# sampling moves the hands' 90th-percentile speed by up to a third (docs/evaluation.md "Several
# samplings"). Seed 0 is the paper table's; metrics.md's "Samplings" has each alone.
mkdir -p "$OUT/test"
ln -sfn ../paper_table/runs/system=generator__seed=0/generated "$OUT/test/generator"
ln -sfn ../paper_table/runs/system=director__seed=0/generated "$OUT/test/directed"
folders=(--generated "$OUT/test/generator" --generated "$OUT/test/directed")
for seed in 1 2; do
  "$BIN" generate --config "$CFG" --split test --seed "$seed" --no-agent --set infer.video=false \
    --out "$OUT/test/seed$seed/generator"
  "$BIN" generate --config "$CFG" --split test --seed "$seed" --set infer.video=false \
    --out "$OUT/test/seed$seed/directed"
  folders+=(--generated "$OUT/test/seed$seed/generator" --generated "$OUT/test/seed$seed/directed")
done
"$BIN" evaluate --pool --config "$CFG" "${folders[@]}" --out "$OUT/eval"   # prints the table (metrics.md's first)
step 9 "a second corpus the director was not written for: listeners nod into pauses -> $OUT/pause_corpus"
# The same recipe on a corpus whose listeners nod 0.3 s into the speaker's pauses, with no cue
# words (docs/evaluation.md "A corpus the director was not written for"): its interaction table,
# over three samplings as above.
scripts/pause_corpus.sh --out "$OUT/pause_corpus" --samplings 3
awk '/^## Interaction/ { f = 1; next } /^## / { f = 0 } f && /^\|/' \
  "$OUT/pause_corpus/test/eval/metrics.md"
step 10 "the report"
"$BIN" report --generated "$OUT/generated" --metrics "$OUT/eval/metrics.json" \
  --curve "$OUT/training_curve.png" --transcript "$OUT/demo/s00_words.json" \
  --paper-table "$OUT/paper_table/paper_table.json" \
  --title "Social Agent quickstart" --out "$OUT/report.html"
echo
echo "quickstart: done in $(( $(date +%s) - start )) s after the build."
echo "quickstart: open $OUT/report.html"
