#!/usr/bin/python3
# An independent check of a retargeted BVH against its source (its own BVH reader and forward
# kinematics, numpy): per bone pair, the largest angle over all frames between the source bone's
# world direction and the target's; and foot skating (the mean horizontal speed of each foot on
# the frames it is within `contact` of the floor, in the source's units: the target's positions
# divided by the hip heights' ratio), within 2 cm (in the source's metres) of its rest height.
#   check_retarget.py SOURCE.bvh TARGET.bvh PAIRS.json  ->  JSON on stdout
# PAIRS.json: {"bones": [[src, src_child, tgt, tgt_child], ...], "feet": [[src_foot, tgt_foot], ...],
#              "hips": [src_hips, tgt_hips]}
import json, sys
import numpy as np


def load(path):
    head, motion = open(path).read().split('MOTION')
    names, parents, offsets, channels, ends, stack = [], [], [], [], {}, []
    current = None
    for line in head.splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] in ('ROOT', 'JOINT'):
            names.append(w[1]); parents.append(stack[-1] if stack else -1); current = len(names) - 1
        elif w[0] == 'End':
            current = 'end'
        elif w[0] == '{':
            stack.append(current if current != 'end' else stack[-1])
            if current == 'end':
                current = ('end', stack[-1])
        elif w[0] == '}':
            stack.pop()
        elif w[0] == 'OFFSET':
            v = [float(x) for x in w[1:4]]
            if isinstance(current, tuple):
                ends[current[1]] = v
            else:
                offsets.append(v)
        elif w[0] == 'CHANNELS':
            channels.append(w[2:])
    lines = motion.strip().splitlines()
    fps = 1 / float(lines[1].split()[-1])
    data = np.array([[float(x) for x in l.split()] for l in lines[2:]]).reshape(len(lines) - 2, -1)
    return names, parents, np.array(offsets), channels, ends, data, fps


def axis_rotation(axis, deg):
    a = np.radians(deg); c, s = np.cos(a), np.sin(a)
    R = np.zeros((len(a), 3, 3)); i = 'XYZ'.index(axis); j, k = [(1, 2), (2, 0), (0, 1)][i]
    R[:, i, i] = 1; R[:, j, j] = c; R[:, k, k] = c; R[:, j, k] = -s; R[:, k, j] = s
    return R


def fk(path):
    names, parents, offsets, channels, ends, data, fps = load(path)
    F = len(data); col = 0; Rw = []; Pw = []
    for j, ch in enumerate(channels):
        R = np.tile(np.eye(3), (F, 1, 1)); pos = np.tile(offsets[j], (F, 1))
        for c in ch:
            v = data[:, col]; col += 1
            if c.endswith('position'):
                pos[:, 'XYZ'.index(c[0])] = v
            else:
                R = R @ axis_rotation(c[0], v)
        if parents[j] < 0:
            Rw.append(R); Pw.append(pos)
        else:
            q = parents[j]; Pw.append(Pw[q] + np.einsum('fij,fj->fi', Rw[q], pos)); Rw.append(Rw[q] @ R)
    rest = []
    for j in range(len(names)):
        rest.append(offsets[j] if parents[j] < 0 else rest[parents[j]] + offsets[j])
    rest = np.array(rest)
    floor = min([rest[:, 1].min()] + [rest[j][1] + e[1] for j, e in ends.items()])
    return {n: i for i, n in enumerate(names)}, np.stack(Pw, 1), rest, floor, fps


def skate(P, rest, floor, index, foot, fps, unit):
    y = P[:, index[foot], 1] - floor
    low = y[:-1] < (rest[index[foot]][1] - floor) + 0.02 * unit
    v = np.linalg.norm(np.diff(P[:, index[foot], [0, 2]], axis=0), axis=1) * fps / unit
    return float(v[low].mean()) if low.any() else 0.0


src, tgt, pairs = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3]))
si, SP, srest, sfloor, sfps = fk(src)
ti, TP, trest, tfloor, tfps = fk(tgt)
k = (trest[ti[pairs['hips'][1]]][1] - tfloor) / (srest[si[pairs['hips'][0]]][1] - sfloor)
out = {'frames': [len(SP), len(TP)], 'scale': k, 'max_angle_deg': {}}
for s, sc, t, tc in pairs['bones']:
    a = SP[:, si[sc]] - SP[:, si[s]]; b = TP[:, ti[tc]] - TP[:, ti[t]]
    cos = np.sum(a * b, 1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
    out['max_angle_deg'][t] = float(np.degrees(np.arccos(np.clip(cos, -1, 1))).max())
out['skate_source'] = float(np.mean([skate(SP, srest, sfloor, si, f, sfps, 1.0) for f, _ in pairs['feet']]))
out['skate_target'] = float(np.mean([skate(TP, trest, tfloor, ti, f, tfps, k) for _, f in pairs['feet']]))
print(json.dumps(out))
