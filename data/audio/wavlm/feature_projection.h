// WavLM's feature projection: LayerNorm over the encoder channels, then a linear map to the
// transformer width.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

#include "data/audio/wavlm/wavlm_config.h"

namespace sa {

class FeatureProjectionImpl : public torch::nn::Module {
 public:
  explicit FeatureProjectionImpl(const WavLMConfig& config);
  // features: [B, T, conv_dim.back()] -> [B, T, hidden_size]
  torch::Tensor forward(const torch::Tensor& features);

 private:
  torch::nn::LayerNorm layer_norm_{nullptr};
  torch::nn::Linear projection_{nullptr};
};
TORCH_MODULE(FeatureProjection);

}  // namespace sa
