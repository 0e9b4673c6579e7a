"""Checks an HDF5 clip store with h5py (an independent reader) and prints a JSON summary.

usage: check_store.py STORE   (exit 1 with a message when a check fails)
"""
import json
import sys

import h5py
import numpy as np


def main(path):
    with h5py.File(path, "r") as f:
        motion = f["motion"][()]
        n, k, d = motion.shape
        joints = [j.decode() if isinstance(j, bytes) else j for j in f.attrs["joint_names"]]
        assert d == 3 * len(joints) + 6, (d, len(joints))
        for name in ("audio_self", "audio_partner"):
            assert f[name].shape[:2] == (n, k), (name, f[name].shape)
        assert f["state"].shape == (n, k)
        split = np.array([s.decode() if isinstance(s, bytes) else s for s in f["split"][()]])
        session = np.array([s.decode() if isinstance(s, bytes) else s for s in f["session"][()]])
        mirrored = f["mirrored"][()]
        assert set(split) <= {"train", "val", "test"}, set(split)
        for s in set(session):
            assert len(set(split[session == s])) == 1, f"session {s} crosses splits"
        assert not mirrored[split != "train"].any(), "mirrored clip outside train"
        train = motion[split == "train"].reshape(-1, d).astype(np.float64)
        mean, std = f["stats/motion_mean"][()], f["stats/motion_std"][()]
        assert np.allclose(mean, train.mean(0), atol=1e-4), "stats/motion_mean"
        assert np.allclose(std, np.maximum(train.std(0), 1e-4), atol=1e-3), "stats/motion_std"
        # Every clip starts at the horizontal origin.
        root = motion[:, 0, 3 * len(joints):3 * len(joints) + 3]
        assert np.abs(root[:, [0, 2]]).max() < 1e-5, "clip start not at x=z=0"
        summary = {
            "clips": int(n), "frames": int(k), "motion_dim": int(d),
            "audio_dim": int(f["audio_self"].shape[2]), "fps": int(f.attrs["fps"]),
            "splits": {s: int((split == s).sum()) for s in ("train", "val", "test")},
            "mirrored": int(mirrored.sum()), "sessions": len(set(session)),
            "states": sorted(int(v) for v in np.unique(f["state"][()])),
            "parents": [int(p) for p in f.attrs["parents"]],
            "offsets_shape": list(f.attrs["offsets"].shape),
            "audio_features": str(f.attrs["audio_features"]),
        }
    print(json.dumps(summary, sort_keys=True))


if __name__ == "__main__":
    try:
        main(sys.argv[1])
    except AssertionError as e:
        print(f"check failed: {e}")
        sys.exit(1)
