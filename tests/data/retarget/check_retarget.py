#!/usr/bin/python3
# An independent check of a retargeted BVH against its source (its own BVH reader and forward
# kinematics, numpy): per bone pair, the largest angle over all frames between the source bone's
# world direction and the target's; and foot skating (the mean horizontal speed of each foot on
# the frames it is within `contact` of the floor, in the source's units: the target's positions
# divided by the hip heights' ratio), within 2 cm (in the source's metres) of its rest height.
# and ground contact: the lowest foot point per frame (feet, the joints below them, their End Sites)
# of each, the target's in the source's units, and the target root's height range.
#   check_retarget.py SOURCE.bvh TARGET.bvh PAIRS.json  ->  JSON on stdout
# PAIRS.json: {"bones": [[src, src_child, tgt, tgt_child], ...], "feet": [[src_foot, tgt_foot], ...],
#              "hips": [src_hips, tgt_hips]}
import json, os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '../../python'))
from bvh_fk import fk, fk_with_ends, load  # noqa: E402


def skate(P, rest, floor, index, foot, fps, unit):
    y = P[:, index[foot], 1] - floor
    low = y[:-1] < (rest[index[foot]][1] - floor) + 0.02 * unit
    v = np.linalg.norm(np.diff(P[:, index[foot], [0, 2]], axis=0), axis=1) * fps / unit
    return float(v[low].mean()) if low.any() else 0.0


def lowest_foot_point(path, feet):
    """Per frame the lowest height of the feet, every joint below them and their End Sites."""
    names, parents = load(path)[:2]
    index, P, rest, floor, fps, ends = fk_with_ends(path)
    below = [False] * len(names)
    for j, p in enumerate(parents):
        below[j] = names[j] in feet or (p >= 0 and below[p])
    ys = [P[:, j, 1] for j in range(len(names)) if below[j]]
    ys += [e[:, 1] for n, e in ends.items() if below[index[n]]]
    return np.min(np.stack(ys, 1), 1)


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
# Ground contact: the lowest foot point per frame over the world floor (y = 0), the target's in
# the source's units (divided by the hip heights' ratio); the root's height (a root that only
# carries the body over the floor, as Talking With Hands' body_world, stays at 0).
low_s = lowest_foot_point(src, [f for f, _ in pairs['feet']])
low_t = lowest_foot_point(tgt, [f for _, f in pairs['feet']]) / k
out['ground'] = {'source_p1': float(np.percentile(low_s, 1)), 'target_p1': float(np.percentile(low_t, 1)),
                 'source_min': float(low_s.min()), 'target_min': float(low_t.min()),
                 'target_below_1cm': float(np.mean(low_t < -0.01)),
                 'clearance_gap_max': float(np.max(np.abs(low_t - low_s)))}
out['root_height'] = [float(TP[:, 0, 1].min()), float(TP[:, 0, 1].max())]
print(json.dumps(out))
