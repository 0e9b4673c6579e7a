// WavLM's convolutional relative positional embedding: a grouped 1-D convolution over time
// (kernel 128, 16 groups, weight-normalised in training; the normalised weight is loaded),
// the last frame dropped for an even kernel, GELU.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/pimpl.h>

#include "data/audio/wavlm/wavlm_config.h"

namespace sa {

class PositionalConvEmbeddingImpl : public torch::nn::Module {
 public:
  explicit PositionalConvEmbeddingImpl(const WavLMConfig& config);
  // x: [B, T, H] -> the positional term [B, T, H] (added to x by the encoder)
  torch::Tensor forward(const torch::Tensor& x);

 private:
  torch::nn::Conv1d conv_{nullptr};
  bool even_kernel_;
};
TORCH_MODULE(PositionalConvEmbedding);

// The weight of a weight-normalised convolution (dim=2): g * v / ||v|| with the norm over
// every axis but 2. g: [1, 1, k], v: [out, in/groups, k].
torch::Tensor weight_norm_dim2(const torch::Tensor& g, const torch::Tensor& v);

}  // namespace sa
