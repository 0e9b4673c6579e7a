#!/usr/bin/env python3
"""The denoiser's Linear layers on this machine, two ways: OpenBLAS (what `F.linear` takes in
Debian's PyTorch, and the project without MKL-DNN) and oneDNN the way model/cpu_kernels.cpp calls
it (`mkldnn_linear`, with and without the conversion to and from oneDNN's layout). Prints ms and
GFLOP/s per shape: the small model's layers at batch 16 x 150 frames (2400 rows) and the paper
model's at batch 2 (300 rows). Where oneDNN is not faster (an AVX2-only machine), the project's
lead over bench/python_twin.py is small (docs/performance.md). Run alone, with the allocator
settings bench/compare_twin.py gives the twin:

    MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=67108864 \\
      /usr/bin/python3 bench/linear_backends.py [--threads N]
"""
import argparse
import os
import sys
import time

import torch
import torch.nn.functional as F

SMALL = [(450, 128), (384, 128), (164, 128), (128, 128), (128, 384), (128, 768), (128, 256),
         (256, 128), (128, 150)]
PAPER = [(450, 1280), (1280, 1280), (1280, 3840), (1280, 7680), (1280, 5120), (5120, 1280),
         (1280, 2560)]


def timed(f, calls=30):
    for _ in range(3):
        f()
    start = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - start) / calls * 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)))
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    if not torch.backends.mkldnn.is_available():
        print("this PyTorch has no MKL-DNN: the project takes LibTorch's own Linear", file=sys.stderr)
        return 1
    print(f"{args.threads} threads; ms per call (GFLOP/s)")
    print(f"{'rows':>5} {'in x out':>12} {'OpenBLAS':>16} {'oneDNN':>16} {'oneDNN, no conversion':>22}")
    with torch.no_grad():
        for rows, shapes in ((2400, SMALL), (300, PAPER)):
            for i, o in shapes:
                x, w, b = torch.randn(rows, i), torch.randn(o, i), torch.randn(o)
                xm = x.to_mkldnn()
                blas = timed(lambda: F.linear(x, w, b))
                dnn = timed(lambda: torch._C._nn.mkldnn_linear(x.to_mkldnn(), w, b).to_dense())
                bare = timed(lambda: torch._C._nn.mkldnn_linear(xm, w, b))
                gf = 2 * rows * i * o / 1e6
                cell = lambda ms: f"{ms:7.3f} ({gf / ms:4.0f})"
                print(f"{rows:5d} {f'{i}x{o}':>12} {cell(blas):>16} {cell(dnn):>16} {cell(bare):>22}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
