#include "data/audio/wavlm/feature_encoder.h"

#include <torch/torch.h>

namespace sa {
namespace {

// One conv layer; its norm is registered as "layer_norm" (a GroupNorm or a LayerNorm), the
// Hugging Face key names.
struct ConvLayerImpl : torch::nn::Module {
  ConvLayerImpl(const WavLMConfig& c, int i, bool group_norm, bool layer_norm) {
    int in = i == 0 ? 1 : c.conv_dim[i - 1];
    conv = register_module(
        "conv", torch::nn::Conv1d(torch::nn::Conv1dOptions(in, c.conv_dim[i], c.conv_kernel[i])
                                      .stride(c.conv_stride[i])
                                      .bias(c.conv_bias)));
    if (group_norm) {
      gn = register_module(
          "layer_norm",
          torch::nn::GroupNorm(
              torch::nn::GroupNormOptions(c.conv_dim[i], c.conv_dim[i]).eps(c.layer_norm_eps)));
    } else if (layer_norm) {
      ln = register_module(
          "layer_norm",
          torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.conv_dim[i]}).eps(c.layer_norm_eps)));
    }
  }
  // x: [B, C_in, T] -> [B, C_out, T']
  torch::Tensor forward(torch::Tensor x) {
    x = conv(x);
    if (gn) x = gn(x);
    if (ln) x = ln(x.transpose(1, 2)).transpose(1, 2);
    return torch::gelu(x);
  }
  torch::nn::Conv1d conv{nullptr};
  torch::nn::GroupNorm gn{nullptr};
  torch::nn::LayerNorm ln{nullptr};
};
TORCH_MODULE(ConvLayer);

}  // namespace

FeatureEncoderImpl::FeatureEncoderImpl(const WavLMConfig& config) : config_(config) {
  conv_layers_ = register_module("conv_layers", torch::nn::ModuleList());
  for (size_t i = 0; i < config.conv_dim.size(); ++i) {
    bool group = config.feat_extract_norm == "group" && i == 0;
    bool layer = config.feat_extract_norm == "layer";
    conv_layers_->push_back(ConvLayer(config, static_cast<int>(i), group, layer));
  }
}

torch::Tensor FeatureEncoderImpl::forward(const torch::Tensor& wave) {
  TORCH_CHECK(wave.dim() == 2, "FeatureEncoder: wave must be [B, samples], got ", wave.sizes());
  torch::Tensor x = wave.unsqueeze(1);
  for (const auto& layer : *conv_layers_) x = layer->as<ConvLayer>()->forward(x);
  return x;
}

int64_t encoder_frames(const WavLMConfig& config, int64_t samples) {
  int64_t n = samples;
  for (size_t i = 0; i < config.conv_kernel.size(); ++i) {
    n = n < config.conv_kernel[i] ? 0 : (n - config.conv_kernel[i]) / config.conv_stride[i] + 1;
  }
  return n;
}

}  // namespace sa
