#include "data/audio/wavlm/wavlm_config.h"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"

namespace sa {

int WavLMConfig::total_stride() const {
  int s = 1;
  for (int v : conv_stride) s *= v;
  return s;
}

namespace {

template <typename T>
void get(const nlohmann::json& j, const char* key, T& out, const std::string& file) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    out = j[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(fmt::format("{}: {}: unexpected value {}", file, key, j[key].dump()));
  }
}

}  // namespace

WavLMConfig read_wavlm_config(const std::string& dir) {
  std::string file = dir + "/config.json";
  if (!std::filesystem::is_regular_file(file)) {
    throw InputError(
        fmt::format("{}: no config.json (docs/data.md, audio features: WavLM weights)", dir));
  }
  nlohmann::json j = read_json_file(file);
  WavLMConfig c;
  get(j, "model_type", c.model_type, file);
  get(j, "conv_dim", c.conv_dim, file);
  get(j, "conv_kernel", c.conv_kernel, file);
  get(j, "conv_stride", c.conv_stride, file);
  get(j, "conv_bias", c.conv_bias, file);
  get(j, "feat_extract_norm", c.feat_extract_norm, file);
  get(j, "hidden_size", c.hidden_size, file);
  get(j, "num_hidden_layers", c.num_hidden_layers, file);
  get(j, "num_attention_heads", c.num_attention_heads, file);
  get(j, "intermediate_size", c.intermediate_size, file);
  get(j, "num_conv_pos_embeddings", c.num_conv_pos_embeddings, file);
  get(j, "num_conv_pos_embedding_groups", c.num_conv_pos_embedding_groups, file);
  get(j, "do_stable_layer_norm", c.do_stable_layer_norm, file);
  get(j, "layer_norm_eps", c.layer_norm_eps, file);
  get(j, "num_buckets", c.num_buckets, file);
  get(j, "max_bucket_distance", c.max_bucket_distance, file);
  if (c.model_type != "wavlm" && c.model_type != "hubert" && c.model_type != "wav2vec2") {
    throw InputError(fmt::format("{}: model_type: expected wavlm|hubert|wav2vec2, got '{}'", file,
                                 c.model_type));
  }
  if (c.conv_dim.size() != c.conv_kernel.size() || c.conv_dim.size() != c.conv_stride.size() ||
      c.conv_dim.empty()) {
    throw InputError(
        fmt::format("{}: conv_dim, conv_kernel and conv_stride must have one equal length", file));
  }
  if (c.feat_extract_norm != "group" && c.feat_extract_norm != "layer") {
    throw InputError(fmt::format("{}: feat_extract_norm: expected group|layer, got '{}'", file,
                                 c.feat_extract_norm));
  }
  if (c.hidden_size % c.num_attention_heads != 0) {
    throw InputError(fmt::format("{}: hidden_size {} is not a multiple of num_attention_heads {}",
                                 file, c.hidden_size, c.num_attention_heads));
  }
  std::string pre = dir + "/preprocessor_config.json";
  if (std::filesystem::is_regular_file(pre))
    get(read_json_file(pre), "do_normalize", c.do_normalize, pre);
  return c;
}

}  // namespace sa
