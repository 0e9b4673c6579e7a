#include "data/audio/wavlm/encoder_layer.h"

#include <torch/torch.h>

namespace sa {

EncoderLayerImpl::EncoderLayerImpl(const WavLMConfig& c, bool owns_bias)
    : pre_norm_(c.do_stable_layer_norm) {
  auto ln = [&] {
    return torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.hidden_size}).eps(c.layer_norm_eps));
  };
  attention_ = register_module("attention", WavLMAttention(c, owns_bias));
  layer_norm_ = register_module("layer_norm", ln());
  feed_forward_ = register_module("feed_forward", std::make_shared<torch::nn::Module>());
  intermediate_dense_ = feed_forward_->register_module(
      "intermediate_dense", torch::nn::Linear(c.hidden_size, c.intermediate_size));
  output_dense_ = feed_forward_->register_module(
      "output_dense", torch::nn::Linear(c.intermediate_size, c.hidden_size));
  final_layer_norm_ = register_module("final_layer_norm", ln());
}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& x, torch::Tensor& position_bias) {
  auto ff = [&](const torch::Tensor& h) {
    return output_dense_(torch::gelu(intermediate_dense_(h)));
  };
  if (pre_norm_) {
    auto h = x + attention_(layer_norm_(x), position_bias);
    return h + ff(final_layer_norm_(h));
  }
  auto h = layer_norm_(x + attention_(x, position_bias));
  return final_layer_norm_(h + ff(h));
}

}  // namespace sa
