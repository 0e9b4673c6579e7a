"""Builds a small random wav2vec 2.0 / HuBERT-style model in torchaudio (the reference for the
C++ WavLM parts they share), exports it as a Hugging Face folder (config.json +
model.safetensors under transformers' key names) and writes its outputs.

usage: make_reference.py OUT_DIR base|large
"""
import json
import struct
import sys

import torch
from torchaudio.models import wav2vec2_model


def save_safetensors(path, tensors):
    header, blobs, offset = {}, [], 0
    for name, t in tensors.items():
        data = t.detach().contiguous().float().numpy().tobytes()
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        offset += len(data)
        blobs.append(data)
    raw = json.dumps(header).encode()
    raw += b" " * ((8 - len(raw) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(raw)))
        f.write(raw)
        for b in blobs:
            f.write(b)


def hf_name(name):
    # torchaudio's import_huggingface_model maps these sub-modules one to one.
    if name.startswith("encoder.feature_projection."):
        return name.replace("encoder.feature_projection.", "feature_projection.", 1)
    if name.startswith("encoder.transformer."):
        return name.replace("encoder.transformer.", "encoder.", 1)
    return name


def main(out, mode):
    torch.manual_seed(1234)
    large = mode == "large"
    conv = [(32, 10, 5), (32, 3, 2), (32, 3, 2), (32, 2, 2)]
    model = wav2vec2_model(
        extractor_mode="layer_norm" if large else "group_norm",
        extractor_conv_layer_config=conv, extractor_conv_bias=large,
        encoder_embed_dim=48, encoder_projection_dropout=0.0, encoder_pos_conv_kernel=16,
        encoder_pos_conv_groups=4, encoder_num_layers=3, encoder_num_heads=4,
        encoder_attention_dropout=0.0, encoder_ff_interm_features=96, encoder_ff_interm_dropout=0.0,
        encoder_dropout=0.0, encoder_layer_norm_first=large, encoder_layer_drop=0.0, aux_num_out=None)
    with torch.no_grad():
        for name, p in model.named_parameters():
            if "layer_norm" in name and name.endswith("weight"):
                p.copy_(1.0 + 0.2 * torch.randn_like(p))
            else:
                p.copy_(0.3 * torch.randn_like(p))
    model.eval()
    config = {
        "model_type": "wav2vec2", "conv_dim": [c[0] for c in conv], "conv_kernel": [c[1] for c in conv],
        "conv_stride": [c[2] for c in conv], "conv_bias": large,
        "feat_extract_norm": "layer" if large else "group", "hidden_size": 48, "num_hidden_layers": 3,
        "num_attention_heads": 4, "intermediate_size": 96, "num_conv_pos_embeddings": 16,
        "num_conv_pos_embedding_groups": 4, "do_stable_layer_norm": large, "layer_norm_eps": 1e-5,
    }
    with open(f"{out}/config.json", "w") as f:
        json.dump(config, f, indent=2)
    save_safetensors(f"{out}/model.safetensors", {hf_name(k): v for k, v in model.state_dict().items()})
    wave = 0.5 * torch.randn(1, 6400)
    with torch.no_grad():
        conv_out, _ = model.feature_extractor(wave, None)
        layers, _ = model.extract_features(wave)
        final, _ = model(wave)
    ref = {"input": wave, "conv_features": conv_out, "final": final}
    for i, h in enumerate(layers):
        ref[f"layer_{i + 1}"] = h
    save_safetensors(f"{out}/reference.safetensors", ref)
    print(f"wrote {out}: conv {tuple(conv_out.shape)}, {len(layers)} layers, final {tuple(final.shape)}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
