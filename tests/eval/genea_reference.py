#!/usr/bin/python3
"""GENEA's numerical evaluation written again from its definitions, outside the C++ code: an
independent BVH reader and forward kinematics (tests/python/bvh_fk.py), then
NumPy as the genea_numerical_evaluations scripts use it: np.diff of the flattened positions,
per-joint norms averaged over frames and scaled by 30^n, the mean over joints per file, mean and
population standard deviation over files; np.histogram with np.arange(0, 49 + w, w) bins of the
velocity and acceleration norms (the first `skip` joints left out) summed over joints and files;
Hellinger distance sqrt(1 - sum(sqrt(p q))) to the first system's histograms.
  genea_reference.py --unit-m U --skip N --width W NAME:FILE,FILE... [NAME:FILE,...]  -> JSON
The first system is the real motion; U is metres per file unit (0.01 for cm).
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../python"))
from bvh_fk import fk  # noqa: E402


def positions_cm(path, unit_m):
    _, P, _, _, fps = fk(path)
    step = int(round(fps / 30))
    if abs(fps / 30 - step) > 1e-6:
        sys.exit(f"{path}: {fps} fps is not a multiple of 30 (this reference decimates only)")
    return P[::step] * unit_m * 100.0


def average(P, n):
    d = np.diff(P.reshape(P.shape[0], -1), n=n, axis=0)
    norms = np.linalg.norm(d.reshape(d.shape[0], -1, 3), axis=2)
    return float(np.mean(np.mean(norms, axis=0) * 30.0 ** n))


def histogram(seqs, n, skip, width):
    bins = np.arange(0, 49 + width, width)
    total = np.zeros(len(bins) - 1)
    for P in seqs:
        d = np.diff(P[:, skip:], n=n, axis=0)
        norms = np.linalg.norm(d, axis=2) * 30.0 ** n
        for j in range(norms.shape[1]):
            total += np.histogram(norms[:, j], bins=bins)[0]
    return total


def hellinger(a, b):
    if a.sum() == 0 or b.sum() == 0:
        return None  # every value past the last edge: no distribution
    a, b = a / a.sum(), b / b.sum()
    return float(np.sqrt(max(0.0, 1.0 - np.sum(np.sqrt(a * b)))))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--unit-m", type=float, default=1.0)
    ap.add_argument("--skip", type=int, default=1)
    ap.add_argument("--width", type=float, default=0.05)
    ap.add_argument("systems", nargs="+")
    a = ap.parse_args()
    out, real = [], None
    for spec in a.systems:
        name, files = spec.split(":", 1)
        seqs = [positions_cm(f, a.unit_m) for f in files.split(",")]
        acc = [average(P, 2) for P in seqs]
        jerk = [average(P, 3) for P in seqs]
        hv, ha = histogram(seqs, 1, a.skip, a.width), histogram(seqs, 2, a.skip, a.width)
        if real is None:
            real = (hv, ha)
        out.append({"name": name, "acceleration": {"mean": float(np.mean(acc)),
                                                    "std": float(np.std(acc)), "per_sequence": acc},
                    "jerk": {"mean": float(np.mean(jerk)), "std": float(np.std(jerk)),
                             "per_sequence": jerk},
                    "hellinger_velocity": hellinger(real[0], hv),
                    "hellinger_acceleration": hellinger(real[1], ha)})
    print(json.dumps(out))


if __name__ == "__main__":
    main()
