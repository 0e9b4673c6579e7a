// The WavLM (and HuBERT / wav2vec 2.0) architecture as a Hugging Face config.json states it;
// defaults are WavLM Base / Base+ (Chen et al. 2022, "WavLM", table 1).
#pragma once

#include <string>
#include <vector>

namespace sa {

struct WavLMConfig {
  std::string model_type = "wavlm";  // wavlm | hubert | wav2vec2 (no relative position bias)
  std::vector<int> conv_dim = std::vector<int>(7, 512);
  std::vector<int> conv_kernel = {10, 3, 3, 3, 3, 2, 2};
  std::vector<int> conv_stride = {5, 2, 2, 2, 2, 2, 2};
  bool conv_bias = false;
  std::string feat_extract_norm = "group";  // group (Base) | layer (Large)
  int hidden_size = 768;
  int num_hidden_layers = 12;
  int num_attention_heads = 12;
  int intermediate_size = 3072;
  int num_conv_pos_embeddings = 128;
  int num_conv_pos_embedding_groups = 16;
  bool do_stable_layer_norm = false;  // pre-norm layers (Large)
  double layer_norm_eps = 1e-5;
  int num_buckets = 320;
  int max_bucket_distance = 800;
  bool do_normalize = false;  // zero-mean unit-variance input (preprocessor_config.json)

  bool relative_position_bias() const { return model_type == "wavlm"; }
  // Samples per output frame (320 for the standard encoder: 20 ms at 16 kHz).
  int total_stride() const;
};

// Reads `dir`/config.json (and preprocessor_config.json when present); throws InputError
// naming the file and key for a missing file or a bad value.
WavLMConfig read_wavlm_config(const std::string& dir);

}  // namespace sa
