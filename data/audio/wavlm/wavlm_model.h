// The WavLM model (Chen et al. 2022) in LibTorch, loading the Hugging Face release
// (config.json + model.safetensors, key names as in transformers' WavLMModel). HuBERT and
// wav2vec 2.0 checkpoints load too (the same network without the relative position bias).
#pragma once

#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/normalization.h>
#include <torch/nn/pimpl.h>

#include <string>
#include <vector>

#include "data/audio/wavlm/encoder_layer.h"
#include "data/audio/wavlm/feature_encoder.h"
#include "data/audio/wavlm/feature_projection.h"
#include "data/audio/wavlm/positional_embedding.h"

namespace sa {

class WavLMModelImpl : public torch::nn::Module {
 public:
  explicit WavLMModelImpl(const WavLMConfig& config);
  // wave: [B, samples] at 16 kHz -> hidden states [B, T, H] at 50 Hz for layers 0..L: 0 the
  // transformer input, i the output of layer i (for pre-norm models the last one after the
  // final LayerNorm, as transformers reports it). `up_to`: stop after that layer (-1 = all).
  std::vector<torch::Tensor> hidden_states(const torch::Tensor& wave, int up_to = -1);
  // The output of the conv feature encoder [B, T, C], for tests.
  torch::Tensor encode(const torch::Tensor& wave);
  const WavLMConfig& config() const { return config_; }

 private:
  WavLMConfig config_;
  FeatureEncoder feature_extractor_{nullptr};
  FeatureProjection feature_projection_{nullptr};
  std::shared_ptr<torch::nn::Module> encoder_;
  PositionalConvEmbedding pos_conv_embed_{nullptr};
  torch::nn::LayerNorm layer_norm_{nullptr};
  torch::nn::ModuleList layers_{nullptr};
};
TORCH_MODULE(WavLMModel);

// Builds the model of `dir`/config.json and loads `dir`/model.safetensors. Throws
// InputError naming the file and the first missing or mis-shaped weight.
WavLMModel load_wavlm(const std::string& dir);

}  // namespace sa
