#include "data/audio/wavlm/feature_projection.h"

#include <torch/torch.h>

namespace sa {

FeatureProjectionImpl::FeatureProjectionImpl(const WavLMConfig& c) {
  layer_norm_ = register_module(
      "layer_norm",
      torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.conv_dim.back()}).eps(c.layer_norm_eps)));
  projection_ = register_module("projection", torch::nn::Linear(c.conv_dim.back(), c.hidden_size));
}

torch::Tensor FeatureProjectionImpl::forward(const torch::Tensor& features) {
  return projection_(layer_norm_(features));
}

}  // namespace sa
