#include "data/audio/wavlm/wavlm_model.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <torch/torch.h>

#include <filesystem>

#include "core/errors.h"
#include "core/log.h"
#include "data/audio/safetensors.h"

namespace sa {

WavLMModelImpl::WavLMModelImpl(const WavLMConfig& c) : config_(c) {
  feature_extractor_ = register_module("feature_extractor", FeatureEncoder(c));
  feature_projection_ = register_module("feature_projection", FeatureProjection(c));
  encoder_ = register_module("encoder", std::make_shared<torch::nn::Module>());
  pos_conv_embed_ = encoder_->register_module("pos_conv_embed", PositionalConvEmbedding(c));
  layer_norm_ = encoder_->register_module(
      "layer_norm",
      torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.hidden_size}).eps(c.layer_norm_eps)));
  layers_ = encoder_->register_module("layers", torch::nn::ModuleList());
  for (int i = 0; i < c.num_hidden_layers; ++i) layers_->push_back(EncoderLayer(c, i == 0));
}

torch::Tensor WavLMModelImpl::encode(const torch::Tensor& wave) {
  return feature_extractor_(wave).transpose(1, 2);
}

std::vector<torch::Tensor> WavLMModelImpl::hidden_states(const torch::Tensor& wave, int up_to) {
  torch::Tensor input = wave;
  if (config_.do_normalize) {
    input = (wave - wave.mean(1, true)) / torch::sqrt(wave.var(1, false, true) + 1e-7);
  }
  torch::Tensor h = feature_projection_(encode(input));
  h = h + pos_conv_embed_(h);
  if (!config_.do_stable_layer_norm) h = layer_norm_(h);
  std::vector<torch::Tensor> states{h};
  torch::Tensor position_bias;
  const int last =
      up_to < 0 ? config_.num_hidden_layers : std::min(up_to, config_.num_hidden_layers);
  for (int i = 0; i < last; ++i) {
    h = layers_[i]->as<EncoderLayer>()->forward(h, position_bias);
    states.push_back(h);
  }
  if (config_.do_stable_layer_norm && last == config_.num_hidden_layers)
    states.back() = layer_norm_(h);
  return states;
}

namespace {

// The checkpoint's key for one of our parameter names, trying the prefixes that
// transformers adds when a model is saved from a task head.
const at::Tensor* find_weight(const std::map<std::string, at::Tensor>& w, const std::string& name) {
  for (const char* prefix : {"", "wavlm.", "hubert.", "wav2vec2."}) {
    auto it = w.find(prefix + name);
    if (it != w.end()) return &it->second;
  }
  return nullptr;
}

}  // namespace

WavLMModel load_wavlm(const std::string& dir) {
  WavLMConfig config = read_wavlm_config(dir);
  std::string file = dir + "/model.safetensors";
  if (!std::filesystem::is_regular_file(file)) {
    throw InputError(fmt::format(
        "{}: missing; convert pytorch_model.bin with scripts/convert_to_safetensors.py", file));
  }
  auto weights = read_safetensors(file);
  WavLMModel model(config);
  torch::NoGradGuard no_grad;
  const std::string pos = "encoder.pos_conv_embed.conv.weight";
  for (auto& item : model->named_parameters()) {
    const std::string& name = item.key();
    const at::Tensor* w = find_weight(weights, name);
    at::Tensor derived;
    if (!w && name == pos) {
      const at::Tensor* g = find_weight(weights, "encoder.pos_conv_embed.conv.weight_g");
      const at::Tensor* v = find_weight(weights, "encoder.pos_conv_embed.conv.weight_v");
      if (!g)
        g = find_weight(weights, "encoder.pos_conv_embed.conv.parametrizations.weight.original0");
      if (!v)
        v = find_weight(weights, "encoder.pos_conv_embed.conv.parametrizations.weight.original1");
      if (g && v) derived = weight_norm_dim2(*g, *v), w = &derived;
    }
    if (!w) throw InputError(fmt::format("{}: missing weight '{}'", file, name));
    if (w->sizes() != item.value().sizes()) {
      throw InputError(fmt::format("{}: weight '{}' has shape {}, the config needs {}", file, name,
                                   fmt::join(w->sizes(), "x"),
                                   fmt::join(item.value().sizes(), "x")));
    }
    item.value().copy_(*w);
  }
  model->eval();
  log::info("loaded {} ({} layers, hidden {}) from {}", config.model_type, config.num_hidden_layers,
            config.hidden_size, dir);
  return model;
}

}  // namespace sa
