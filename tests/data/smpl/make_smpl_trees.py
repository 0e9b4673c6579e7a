#!/usr/bin/python3
"""Writes small dataset trees in the exact layouts of BEAT2 and Seamless Interaction, with numpy:
  make_smpl_trees.py DIR
DIR/beat2/smplxflame_30/{take}.npz, wave16k/{take}.wav, textgrid/{take}.TextGrid: 4 one-person
  takes of 12 s (SMPL-X poses swaying with the speech, its words in the TextGrid tier "words")
DIR/seamless/improvised/{split}/V00_S{n}_I{id}_P{p}.{npz,wav,json}: 4 interactions of two
  participants, 12 s; the first interaction's participants have is_valid false on 1.0-2.0 s
The speech is tone bursts (one a word), the motion moves while its person talks."""
import os, sys, wave
import numpy as np

root = sys.argv[1]
rng = np.random.default_rng(3)
FPS, SR, SEC = 30, 16000, 12


def write_wav(path, x):
    with wave.open(path, 'wb') as w:
        w.setnchannels(1); w.setsampwidth(2); w.setframerate(SR)
        w.writeframes((np.clip(x, -1, 1) * 32000).astype('<i2').tobytes())


def speech(words):
    t = np.arange(SEC * SR) / SR; x = np.zeros_like(t)
    for s, e, _ in words:
        m = (t >= s) & (t < e); x[m] = 0.3 * np.sin(2 * np.pi * 180 * t[m]) * np.sin(np.pi * (t[m] - s) / (e - s))
    return x + 0.001 * rng.normal(size=t.size)


def words_for(offset):
    out, s = [], 0.5 + offset
    while s < SEC - 1:
        e = s + rng.uniform(0.25, 0.5); out.append((s, e, 'w%d' % len(out))); s = e + rng.uniform(0.1, 0.6)
        if rng.uniform() < 0.2: s += 1.5
    return out


def poses(joints, words):
    F = SEC * FPS; t = np.arange(F) / FPS
    talk = np.zeros(F)
    for s, e, _ in words: talk[(t >= s) & (t < e)] = 1
    talk = np.convolve(talk, np.ones(9) / 9, 'same')
    p = 0.05 * np.sin(2 * np.pi * 0.3 * t[:, None] + rng.uniform(0, 6, (1, joints * 3)))
    arms = [16, 17, 18, 19]  # shoulders and elbows swing with the speech
    for j in arms:
        p[:, 3 * j + 2] += 0.4 * talk * np.sin(2 * np.pi * 1.5 * t)
    return p


def textgrid(path, words):
    lines = ['File type = "ooTextFile"', 'Object class = "TextGrid"', '', 'xmin = 0', f'xmax = {SEC}',
             'tiers? <exists>', 'size = 2', 'item []:', '    item [1]:', '        class = "IntervalTier"',
             '        name = "phones"', '        xmin = 0', f'        xmax = {SEC}', '        intervals: size = 1',
             '        intervals [1]:', '            xmin = 0', f'            xmax = {SEC}', '            text = ""',
             '    item [2]:', '        class = "IntervalTier"', '        name = "words"', '        xmin = 0',
             f'        xmax = {SEC}', f'        intervals: size = {2 * len(words) + 1}']
    k, prev = 1, 0.0
    for s, e, w in words:
        for a, b, txt in ((prev, s, ''), (s, e, w)):
            lines += [f'        intervals [{k}]:', f'            xmin = {a}', f'            xmax = {b}', f'            text = "{txt}"']; k += 1
        prev = e
    lines += [f'        intervals [{k}]:', f'            xmin = {prev}', f'            xmax = {SEC}', '            text = ""']
    open(path, 'w').write('\n'.join(lines) + '\n')


b = f'{root}/beat2'
for d in ('smplxflame_30', 'wave16k', 'textgrid'): os.makedirs(f'{b}/{d}', exist_ok=True)
for i in range(4):
    take = f'{i + 1}_wayne_0_{i + 1}_{i + 1}'; words = words_for(0)
    F = SEC * FPS
    np.savez(f'{b}/smplxflame_30/{take}.npz', poses=poses(55, words), trans=np.tile([0, 1.2, 0], (F, 1)) + 0.01 * rng.normal(size=(F, 3)).cumsum(0) / 30,
             betas=np.zeros(300), expressions=np.zeros((F, 100)), model=np.array('smplx2020'),
             gender=np.array('neutral'), mocap_frame_rate=np.array(30))
    write_wav(f'{b}/wave16k/{take}.wav', speech(words))
    textgrid(f'{b}/textgrid/{take}.TextGrid', words)

for i in range(4):
    split = 'train' if i < 3 else 'test'
    d = f'{root}/seamless/improvised/{split}'; os.makedirs(d, exist_ok=True)
    interaction = f'I{582 + i:08d}'
    for p, offset in ((947, 0.0), (948, 0.7)):
        words = words_for(offset); F = SEC * FPS
        pp = poses(52, words); valid = np.ones(F, bool)
        if i == 0: valid[30:60] = False
        stem = f'{d}/V00_S{809 + i:04d}_{interaction}_P{p:04d}'
        side = -0.5 if p == 947 else 0.5
        np.savez(f'{stem}.npz', **{'smplh:global_orient': np.tile([0, np.pi / 2 * np.sign(-side), 0], (F, 1)),
                                    'smplh:body_pose': pp[:, 3:66].reshape(F, 21, 3),
                                    'smplh:left_hand_pose': pp[:, 66:111].reshape(F, 15, 3),
                                    'smplh:right_hand_pose': pp[:, 111:156].reshape(F, 15, 3),
                                    'smplh:translation': np.tile([side, 1.2, 0], (F, 1)),
                                    'smplh:is_valid': valid,
                                    'movement:emotion_valence': rng.normal(size=(F, 1)),
                                    'boxes_and_keypoints:box': rng.normal(size=(F, 4))})
        write_wav(f'{stem}.wav', speech(words))
        import json
        json.dump({'words': [{'start': s, 'end': e, 'word': w} for s, e, w in words]}, open(f'{stem}.json', 'w'))
