// WavLM's convolutional feature encoder: 7 strided 1-D convolutions from 16 kHz samples to
// 50 Hz frames, GroupNorm on the first (Base) or LayerNorm on each (Large), GELU.
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/pimpl.h>

#include "data/audio/wavlm/wavlm_config.h"

namespace sa {

class FeatureEncoderImpl : public torch::nn::Module {
 public:
  explicit FeatureEncoderImpl(const WavLMConfig& config);
  // wave: [B, samples] -> [B, conv_dim.back(), frames]
  torch::Tensor forward(const torch::Tensor& wave);

 private:
  WavLMConfig config_;
  torch::nn::ModuleList conv_layers_;
};
TORCH_MODULE(FeatureEncoder);

// The number of encoder frames for `samples` input samples.
int64_t encoder_frames(const WavLMConfig& config, int64_t samples);

}  // namespace sa
