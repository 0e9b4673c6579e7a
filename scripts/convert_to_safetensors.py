#!/usr/bin/env python3
"""Converts a Hugging Face pytorch_model.bin (e.g. microsoft/wavlm-base-plus) to
model.safetensors, the file `socialagent` reads. Needs only torch (python3-torch).

usage: scripts/convert_to_safetensors.py DIR    (reads DIR/pytorch_model.bin)
"""
import json
import struct
import sys

import torch


def main(folder):
    state = torch.load(f"{folder}/pytorch_model.bin", map_location="cpu")
    header, blobs, offset = {}, [], 0
    for name, t in state.items():
        if not torch.is_tensor(t) or not t.is_floating_point():
            continue
        data = t.detach().contiguous().float().numpy().tobytes()
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        offset += len(data)
        blobs.append(data)
    raw = json.dumps(header).encode()
    raw += b" " * ((8 - len(raw) % 8) % 8)
    with open(f"{folder}/model.safetensors.tmp", "wb") as f:
        f.write(struct.pack("<Q", len(raw)))
        f.write(raw)
        for b in blobs:
            f.write(b)
    import os
    os.replace(f"{folder}/model.safetensors.tmp", f"{folder}/model.safetensors")
    print(f"wrote {folder}/model.safetensors: {len(header)} tensors")


if __name__ == "__main__":
    main(sys.argv[1])
