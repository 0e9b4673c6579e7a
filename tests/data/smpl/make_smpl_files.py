#!/usr/bin/python3
"""Writes the SMPL tests' files with numpy, in the datasets' own layouts (tests/data/smpl/):
  make_smpl_files.py DIR
DIR/dtypes.npz      arrays of many dtypes and orders (float32, big-endian float64, int64, bool,
                    a Unicode scalar, a Fortran-order matrix) and DIR/dtypes.json their values
DIR/pickled.npz     an object array (numpy pickles it)
DIR/beat2.npz       a BEAT2 take: poses [F, 165], trans, betas [300], expressions, model, gender,
                    mocap_frame_rate
DIR/seamless.npz    a Seamless Interaction participant: smplh:* with is_valid gaps, and others
DIR/SMPLX_TEST.npz  a body-model file of SMPL-X's layout (60 vertices) and DIR/joints.json the
                    joints it gives with beat2.npz's betas
DIR/bad_*.npz       bad input: a missing key, a pose width of no model, frames that disagree,
                    a frame rate that is text
"""
import json, sys
import numpy as np

d = sys.argv[1]
rng = np.random.default_rng(7)

m = np.arange(6, dtype=np.float64).reshape(2, 3)
np.savez(f'{d}/dtypes.npz', f4=np.array([1.5, -2.25], np.float32), be=np.array([3.5, 7.0], '>f8'),
         i8=np.array([[1, -2], [3, 4]], np.int64), b=np.array([True, False, True]),
         u=np.array('smplx'), fort=np.asfortranarray(m), scalar=np.float64(30.0))
json.dump({'fort': m.ravel().tolist()}, open(f'{d}/dtypes.json', 'w'))
np.savez(f'{d}/pickled.npz', obj=np.array([{'a': 1}], dtype=object))

F, J = 40, 55
poses = rng.uniform(-0.6, 0.6, (F, J * 3))
trans = np.stack([0.1 * np.sin(np.arange(F) / 7), 1.2 + 0.01 * np.arange(F) / F, 0.02 * np.arange(F) / F], 1)
betas = np.zeros(300); betas[:10] = rng.normal(0, 1, 10)
beat = dict(poses=poses, trans=trans, betas=betas, expressions=np.zeros((F, 100)),
            model=np.array('smplx2020'), gender=np.array('neutral'), mocap_frame_rate=np.array(30))
np.savez(f'{d}/beat2.npz', **beat)
np.savez(f'{d}/bad_missing.npz', **{k: v for k, v in beat.items() if k != 'trans'})
np.savez(f'{d}/bad_width.npz', **dict(beat, poses=rng.uniform(-1, 1, (F, 150))))
np.savez(f'{d}/bad_frames.npz', **dict(beat, trans=trans[:-3]))
np.savez(f'{d}/bad_rate.npz', **dict(beat, mocap_frame_rate=np.array('thirty')))

Fs = 30
valid = np.ones(Fs, bool); valid[10:14] = False
seam = {'smplh:global_orient': rng.uniform(-0.3, 0.3, (Fs, 3)),
        'smplh:body_pose': rng.uniform(-0.5, 0.5, (Fs, 21, 3)),
        'smplh:left_hand_pose': rng.uniform(-0.5, 0.5, (Fs, 15, 3)),
        'smplh:right_hand_pose': rng.uniform(-0.5, 0.5, (Fs, 15, 3)),
        'smplh:translation': rng.uniform(-0.1, 0.1, (Fs, 3)),
        'smplh:is_valid': valid,
        'movement:expression': rng.normal(0, 1, (Fs, 8)),
        'boxes_and_keypoints:box': rng.normal(0, 1, (Fs, 4))}
np.savez(f'{d}/seamless.npz', **seam)

# A body-model file of SMPL-X's layout: 60 vertices, each joint regressed from a few.
V, K = 60, 10
v_template = rng.normal(0, 0.3, (V, 3))
shapedirs = rng.normal(0, 0.01, (V, 3, K))
J_regressor = np.zeros((J, V))
for j in range(J):
    idx = rng.choice(V, 4, replace=False); w = rng.uniform(0.1, 1, 4); J_regressor[j, idx] = w / w.sum()
parents = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 15, 15, 15]
for wrist in (20, 21):
    for f in range(5):
        for k in range(3):
            parents.append(wrist if k == 0 else len(parents) - 1)
kintree = np.array([[4294967295] + parents[1:], list(range(J))], np.int64)
np.savez(f'{d}/SMPLX_TEST.npz', v_template=v_template, shapedirs=shapedirs, J_regressor=J_regressor,
         kintree_table=kintree, f=np.zeros((4, 3), np.int64))
joints = J_regressor @ (v_template + shapedirs @ betas[:K])
json.dump({'joints': joints.tolist(), 'parents': parents}, open(f'{d}/joints.json', 'w'))
