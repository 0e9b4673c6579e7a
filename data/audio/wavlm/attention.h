// Multi-head self-attention of a WavLM / wav2vec 2.0 transformer layer, with WavLM's gated
// relative position bias when the config has it.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/pimpl.h>

#include "data/audio/wavlm/wavlm_config.h"

namespace sa {

class WavLMAttentionImpl : public torch::nn::Module {
 public:
  // owns_bias: the layer holding the bucket embedding (the first).
  WavLMAttentionImpl(const WavLMConfig& config, bool owns_bias);
  // x: [B, T, H]; position_bias: [heads, T, T] (undefined: none, or computed here when this
  // layer owns the embedding). Returns [B, T, H]; `position_bias` is set for the next layers.
  torch::Tensor forward(const torch::Tensor& x, torch::Tensor& position_bias);

 private:
  WavLMConfig config_;
  torch::nn::Linear q_proj_{nullptr}, k_proj_{nullptr}, v_proj_{nullptr}, out_proj_{nullptr};
  torch::nn::Linear gru_rel_pos_linear_{nullptr};
  torch::Tensor gru_rel_pos_const_;
  torch::nn::Embedding rel_attn_embed_{nullptr};
};
TORCH_MODULE(WavLMAttention);

}  // namespace sa
