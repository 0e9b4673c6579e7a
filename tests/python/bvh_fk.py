"""An independent BVH reader and forward kinematics (NumPy), for the checks that compare the
C++ code's motion with another reading of the same files: tests/data/retarget/check_retarget.py,
tests/eval/genea_reference.py.
  fk(path) -> ({joint name: index}, world positions [frames, joints, 3], rest positions
              [joints, 3], the floor (the lowest rest point, End Sites included), fps)
  fk_with_ends(path) -> the same and the End Sites' world positions {joint name: [frames, 3]}
BVH position channels replace the joint's OFFSET (as Blender and this project read them).
"""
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
    index, P, rest, floor, fps, _ = fk_with_ends(path)
    return index, P, rest, floor, fps


def fk_with_ends(path):
    """fk's five, and the End Sites' world positions {joint name: [frames, 3]}."""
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
    end_world = {names[j]: Pw[j] + np.einsum('fij,j->fi', Rw[j], np.array(e)) for j, e in ends.items()}
    return {n: i for i, n in enumerate(names)}, np.stack(Pw, 1), rest, floor, fps, end_world
