#!/usr/bin/env python3
"""A slow, smooth corpus made from the quickstart's (docs/generation.md "Muted motion"): each
person's first 20 s of motion played 3x slower (60 s) and resampled to 60 fps with
`socialagent bvh convert`, the same speech beside it (no longer in time with it), no states,
events or transcripts. It stands in for a held-out corpus of slow conversational motion whose
pacing and posture shifts the audio does not predict.

  scripts/slow_corpus.py SRC_CORPUS OUT_DIR [--slow K] [--seconds S] [--fps N]

SRC_CORPUS is a `dataset synthetic` folder (runs/quickstart/corpus); needs a build
(build/app/socialagent, or $BUILD_DIR/app/socialagent).
"""
import argparse
import os
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('src')
    ap.add_argument('out')
    ap.add_argument('--slow', type=float, default=3.0, help='how many times slower (3)')
    ap.add_argument('--seconds', type=float, default=20.0, help='source seconds kept (20)')
    ap.add_argument('--fps', type=int, default=60, help='the output frame rate (60)')
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    exe = os.path.join(os.environ.get('BUILD_DIR', os.path.join(root, 'build')), 'app', 'socialagent')
    manifest = os.path.join(a.src, 'manifest.yaml')
    if not os.path.isfile(manifest):
        sys.exit(f'slow_corpus.py: {manifest}: missing (a dataset synthetic folder)')
    os.makedirs(a.out, exist_ok=True)
    lines = []
    for line in open(manifest).read().split('\n'):
        s = line.strip()
        if s.startswith('events:') or s.startswith('transcript:'):
            continue
        if ', states: ' in line:
            line = line.split(', states: ')[0] + '}'
        lines.append(line.replace('name: synthetic', 'name: slow'))
    open(os.path.join(a.out, 'manifest.yaml'), 'w').write('\n'.join(lines))
    tmp = os.path.join(a.out, '.slow.bvh')
    for f in sorted(os.listdir(a.src)):
        src = os.path.join(a.src, f)
        if f.endswith('.wav'):
            shutil.copy(src, os.path.join(a.out, f))
        if not f.endswith('.bvh'):
            continue
        text = open(src).read().split('\n')
        i = text.index('MOTION')
        frame_time = float(text[i + 2].split()[-1])
        frames = [x for x in text[i + 3:] if x.strip()][:int(round(a.seconds / frame_time))]
        head = text[:i + 1] + ['Frames: %d' % len(frames), 'Frame Time: %.6f' % (frame_time * a.slow)]
        open(tmp, 'w').write('\n'.join(head + frames) + '\n')
        subprocess.run([exe, 'bvh', 'convert', tmp, os.path.join(a.out, f), '--fps', str(a.fps)],
                       check=True, capture_output=True)
    os.remove(tmp)
    print(f'slow_corpus.py: {a.out}: the motion {a.slow:g}x slower at {a.fps} fps')


if __name__ == '__main__':
    main()
