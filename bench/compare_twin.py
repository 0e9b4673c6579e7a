#!/usr/bin/env python3
"""The project's denoiser (build/bench/model_bench) against the same model in Python PyTorch
(bench/python_twin.py, its attention spelled out and written with nn.MultiheadAttention), run one
after the other, never together, for several rounds: forward and training step at the small
size (batch 16) and the paper's (batch 2). Prints a table of medians with each figure's range
and the ratios Python / project (> 1: the project is faster),
or with --json one object. Run alone on a quiet machine (scripts/bench.sh --twin).

Both sides get the same threads and the same glibc allocator settings (the project sets them
in core/runtime.cpp's tune_allocator; the twin gets them through MALLOC_*_ variables, without
which its forward pass took 3x as long here).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FIGURES = [("forward, small, batch 16", "BM_ForwardSmall", "small", "forward_ms"),
           ("train step, small, batch 16", "BM_TrainStepSmall", "small", "train_step_ms"),
           ("forward, paper size, batch 2", "BM_ForwardPaper", "paper", "forward_ms"),
           ("train step, paper size, batch 2", "BM_TrainStepPaper", "paper", "train_step_ms")]
ALLOCATOR = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20), "MALLOC_TRIM_THRESHOLD_": str(1 << 30),
             "MALLOC_TOP_PAD_": str(64 << 20)}


def project(bench, threads):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    out = subprocess.run([bench, "--benchmark_filter=^BM_(Forward|TrainStep)(Small|Paper)",
                          "--benchmark_format=json"], env=env, check=True,
                         capture_output=True, text=True).stdout
    ms = {}
    for b in json.loads(out)["benchmarks"]:
        name = b["name"].split("/")[0]
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        ms[name] = b["real_time"] * scale
    return ms


def twin(python, threads, attention):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), **ALLOCATOR)
    out = subprocess.run([python, os.path.join(HERE, "python_twin.py"), "--threads", str(threads),
                          "--attention", attention, "--json"], env=env, check=True,
                         capture_output=True, text=True).stdout
    rows = json.loads(out.strip().splitlines()[-1])["rows"]
    return {(r["config"], key): r[key] for r in rows for key in ("forward_ms", "train_step_ms")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bench", default=os.path.join(os.environ.get("BUILD_DIR", "build"),
                                                        "bench", "model_bench"))
    parser.add_argument("--python", default="/usr/bin/python3", help="a Python with torch")
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print one JSON object, no table")
    parser.add_argument("--json-out", help="also write the JSON object to this file")
    args = parser.parse_args()
    ours, theirs, mha = [], [], []
    for r in range(args.rounds):
        print(f"round {r + 1}/{args.rounds}: project, then Python (spelled-out attention, then "
              "nn.MultiheadAttention)", file=sys.stderr)
        ours.append(project(args.bench, args.threads))
        theirs.append(twin(args.python, args.threads, "matmul"))
        mha.append(twin(args.python, args.threads, "mha"))
    rows = []
    for label, bench_name, config, key in FIGURES:
        p = [o[bench_name] for o in ours]
        q = [t[(config, key)] for t in theirs]
        m = [t[(config, key)] for t in mha]
        rows.append({"figure": label, "project_ms": statistics.median(p),
                     "project_range": [min(p), max(p)],
                     "python_ms": statistics.median(q), "python_range": [min(q), max(q)],
                     "python_over_project": statistics.median(q) / statistics.median(p),
                     "python_mha_ms": statistics.median(m), "python_mha_range": [min(m), max(m)],
                     "python_mha_over_project": statistics.median(m) / statistics.median(p)})
    result = {"threads": args.threads, "rounds": args.rounds, "rows": rows}
    if args.json_out:
        with open(args.json_out, "w") as f:
            json.dump(result, f)
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"{args.threads} threads, {args.rounds} rounds (medians, range in brackets)")
    print("| figure | project | Python | Python / project | Python, nn.MultiheadAttention | "
          "MHA / project |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        fmt = lambda m, rng: f"{m:.1f} ms [{rng[0]:.1f}, {rng[1]:.1f}]"
        print(f"| {r['figure']} | {fmt(r['project_ms'], r['project_range'])} | "
              f"{fmt(r['python_ms'], r['python_range'])} | {r['python_over_project']:.2f}× | "
              f"{fmt(r['python_mha_ms'], r['python_mha_range'])} | "
              f"{r['python_mha_over_project']:.2f}× |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
