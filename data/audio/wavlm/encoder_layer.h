// One WavLM transformer layer: self-attention and a GELU feed-forward, both residual, with
// LayerNorm after each (Base) or before each (Large, "stable layer norm").
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

#include "data/audio/wavlm/attention.h"

namespace sa {

class EncoderLayerImpl : public torch::nn::Module {
 public:
  EncoderLayerImpl(const WavLMConfig& config, bool owns_bias);
  // x: [B, T, H] -> [B, T, H]; position_bias as in WavLMAttention.
  torch::Tensor forward(const torch::Tensor& x, torch::Tensor& position_bias);

 private:
  bool pre_norm_;
  WavLMAttention attention_{nullptr};
  torch::nn::LayerNorm layer_norm_{nullptr}, final_layer_norm_{nullptr};
  std::shared_ptr<torch::nn::Module> feed_forward_;
  torch::nn::Linear intermediate_dense_{nullptr}, output_dense_{nullptr};
};
TORCH_MODULE(EncoderLayer);

}  // namespace sa
