#!/usr/bin/env python3
"""The project's denoiser written as a Python PyTorch user would write it, timed the way
bench/model_bench times the C++ one: one forward (eval, no grad) and one training step (AdamW,
epsilon loss) of the small configuration at batch 16 and the paper's at batch 2, 150 frames,
48 joints (motion 3*48+6), mel audio (82), the same threads. The baseline of issue 16's
"faster than the same model in Python" (scripts/bench.sh --python runs both, one after the
other). Needs Python's torch (Debian: /usr/bin/python3 with python3-torch).

Two ways to write the attention: `--attention matmul` (default) spells it out (q k^T, softmax,
times v), as the C++ model computes it; `--attention mha` uses nn.MultiheadAttention, as most
PyTorch users write it (in eval without grad it takes PyTorch's fused inference path).

    /usr/bin/python3 bench/python_twin.py [--threads N] [--min-time S] [--attention A] [--json]
"""
import argparse
import json
import math
import os
import sys
import time

import torch
from torch import nn
import torch.nn.functional as F

FRAMES, MOTION_DIM, AUDIO_DIM = 150, 3 * 48 + 6, 82
SMALL = dict(hidden=128, blocks=2, heads=4, ff_mult=2)
PAPER = dict(hidden=1280, blocks=6, heads=8, ff_mult=4)


def layer_norm(hidden):
    return nn.LayerNorm(hidden, elementwise_affine=False, eps=1e-6)


def zero(linear):
    nn.init.zeros_(linear.weight)
    nn.init.zeros_(linear.bias)
    return linear


class Block(nn.Module):
    """AdaLN-Zero transformer block (model/adaln_block.cpp)."""

    def __init__(self, hidden, heads, ff_mult, attention="matmul"):
        super().__init__()
        self.heads = heads
        self.norm1, self.norm2 = layer_norm(hidden), layer_norm(hidden)
        if attention == "mha":  # the same projections: in_proj [3h, h] and out_proj [h, h]
            self.mha = nn.MultiheadAttention(hidden, heads, batch_first=True)
        else:
            self.mha = None
            self.qkv = nn.Linear(hidden, 3 * hidden)
            self.attn_out = nn.Linear(hidden, hidden)
        self.ff_in = nn.Linear(hidden, ff_mult * hidden)
        self.ff_out = nn.Linear(ff_mult * hidden, hidden)
        self.modulation = zero(nn.Linear(hidden, 6 * hidden))

    def forward(self, x, c):
        shift1, scale1, gate1, shift2, scale2, gate2 = self.modulation(c).chunk(6, -1)
        b, k, h = x.shape
        m = self.norm1(x) * (1 + scale1) + shift1
        if self.mha is not None:
            y = x + gate1 * self.mha(m, m, m, need_weights=False)[0]
        else:
            q, key, v = self.qkv(m).view(b, k, 3, self.heads, h // self.heads).permute(2, 0, 3, 1, 4)
            att = torch.softmax(q @ key.transpose(-1, -2) / math.sqrt(h // self.heads), -1)
            y = x + gate1 * self.attn_out((att @ v).transpose(1, 2).reshape(b, k, h))
        f = self.ff_out(F.gelu(self.ff_in(self.norm2(y) * (1 + scale2) + shift2),
                               approximate="tanh"))
        return y + gate2 * f


class Condition(nn.Module):
    """Both speakers' audio, the diffusion step and the motion state (condition_encoder.cpp)."""

    def __init__(self, audio_dim, hidden, states=3):
        super().__init__()
        self.hidden = hidden
        self.audio_in = nn.Linear(2 * audio_dim, hidden)
        self.audio_out = nn.Linear(hidden, hidden)
        self.time_in = nn.Linear(hidden, hidden)
        self.time_out = nn.Linear(hidden, hidden)
        self.state = nn.Embedding(states, hidden)

    def forward(self, audio_self, audio_partner, t, state):
        half = self.hidden // 2
        freqs = torch.exp(-math.log(10000.0) * torch.arange(half, dtype=torch.float32) / half)
        args = t.float()[:, None] * freqs[None]
        emb = torch.cat([torch.cos(args), torch.sin(args)], 1)
        a = self.audio_out(F.silu(self.audio_in(torch.cat([audio_self, audio_partner], -1))))
        s = self.time_out(F.silu(self.time_in(emb)))[:, None]
        return a + s + self.state(state)


class Denoiser(nn.Module):
    """Temporal CNN (two Conv1d, kernel 3), AdaLN-Zero blocks, zero-initialised output."""

    def __init__(self, hidden, blocks, heads, ff_mult, attention="matmul"):
        super().__init__()
        self.cnn1 = nn.Conv1d(MOTION_DIM, hidden, 3, padding=1)
        self.cnn2 = nn.Conv1d(hidden, hidden, 3, padding=1)
        self.position = nn.Parameter(torch.randn(FRAMES, hidden) * 0.02)
        self.condition = Condition(AUDIO_DIM, hidden)
        self.blocks = nn.ModuleList(Block(hidden, heads, ff_mult, attention)
                                    for _ in range(blocks))
        self.final_norm = layer_norm(hidden)
        self.final_modulation = zero(nn.Linear(hidden, 2 * hidden))
        self.final_out = zero(nn.Linear(hidden, MOTION_DIM))

    def forward(self, x, t, audio_self, audio_partner, state):
        h = F.gelu(self.cnn2(F.gelu(self.cnn1(x.transpose(1, 2))))).transpose(1, 2)
        h = h + self.position[: x.shape[1]]
        c = F.silu(self.condition(audio_self, audio_partner, t, state))
        for block in self.blocks:
            h = block(h, c)
        shift, scale = self.final_modulation(c).chunk(2, -1)
        return self.final_out(self.final_norm(h) * (1 + scale) + shift)


def timed(step, min_time):
    """Mean seconds per call after two warm-up calls, over at least min_time and 3 calls."""
    for _ in range(2):
        step()
    n, start = 0, time.perf_counter()
    while n < 3 or time.perf_counter() - start < min_time:
        step()
        n += 1
    return (time.perf_counter() - start) / n


def measure(config, batch, min_time, attention):
    torch.manual_seed(0)
    model = Denoiser(**config, attention=attention)
    x0 = torch.randn(batch, FRAMES, MOTION_DIM)
    a, p = torch.randn(batch, FRAMES, AUDIO_DIM), torch.randn(batch, FRAMES, AUDIO_DIM)
    s = torch.zeros(batch, FRAMES, dtype=torch.long)
    betas = torch.linspace(1e-4, 0.02, 1000, dtype=torch.float64)
    abar = torch.cumprod(1 - betas, 0).float()

    model.eval()
    t_fixed = torch.randint(1000, (batch,))

    def forward():
        with torch.no_grad():
            model(x0, t_fixed, a, p, s)

    forward_s = timed(forward, min_time)
    model.train()
    opt = torch.optim.AdamW(model.parameters(), lr=1e-4)

    def train_step():
        t = torch.randint(1000, (batch,))
        noise = torch.randn_like(x0)
        ab = abar[t].view(-1, 1, 1)
        loss = F.mse_loss(model(ab.sqrt() * x0 + (1 - ab).sqrt() * noise, t, a, p, s), noise)
        opt.zero_grad()
        loss.backward()
        opt.step()

    return forward_s, timed(train_step, min_time)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", 0)) or
                        len(os.sched_getaffinity(0)))
    parser.add_argument("--min-time", type=float, default=2.0,
                        help="seconds per figure (paper size: 1.5 times as long)")
    parser.add_argument("--attention", choices=["matmul", "mha"], default="matmul",
                        help="spelled out (as the C++ model) or nn.MultiheadAttention")
    parser.add_argument("--json", action="store_true", help="one JSON object instead of a table")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    rows = []
    for name, config, batch, min_time in (("small", SMALL, 16, args.min_time),
                                          ("paper", PAPER, 2, 1.5 * args.min_time)):
        forward_s, step_s = measure(config, batch, min_time, args.attention)
        rows.append({"config": name, "batch": batch, "forward_ms": forward_s * 1e3,
                     "train_step_ms": step_s * 1e3})
    result = {"torch": torch.__version__, "threads": torch.get_num_threads(), "frames": FRAMES,
              "attention": args.attention,
              "motion_dim": MOTION_DIM, "audio_dim": AUDIO_DIM, "rows": rows}
    if args.json:
        print(json.dumps(result))
        return
    print(f"Python PyTorch {result['torch']}, {result['threads']} threads, {FRAMES} frames, "
          f"attention {args.attention}")
    print(f"{'config':8} {'batch':>5} {'forward ms':>11} {'train step ms':>14}")
    for r in rows:
        print(f"{r['config']:8} {r['batch']:5d} {r['forward_ms']:11.1f} {r['train_step_ms']:14.1f}")


if __name__ == "__main__":
    sys.exit(main())
