#!/usr/bin/env bash
# scripts/check_layers.sh passes on the tree and fails, naming the file and the rule, on a copy
# with an include that breaks the layering.
set -euo pipefail
src="$1"
"$src/scripts/check_layers.sh" "$src"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for d in core data scene model train infer agent eval experiments bench app; do
  cp -r "$src/$d" "$tmp/$d"
done
echo '#include "scene/signals.h"' >>"$tmp/data/motion/bvh.h"
echo '#include "data/dataset/manifest.h"' >>"$tmp/data/audio/audio_io.h"
echo '#include "app/cli.h"' >>"$tmp/core/log.h"
if out=$("$src/scripts/check_layers.sh" "$tmp"); then
  echo "check_layers passed a tree that breaks the layering"; exit 1
fi
echo "$out"
grep -q 'data/motion/bvh.h:[0-9]*: includes "scene/signals.h": data/ may include only core below it' <<<"$out"
grep -q 'data/audio/audio_io.h:[0-9]*: includes "data/dataset/manifest.h": data/audio/ may include only nothing of data/' <<<"$out"
grep -q 'core/log.h:[0-9]*: includes app/' <<<"$out"
[ "$(wc -l <<<"$out")" -eq 4 ]  # core/log.h breaks two rules (core includes nothing)
echo "layering check: passes on the tree, fails on each of the three broken includes"
