// A WavLM (with the relative position bias) saved under its own parameter names loads back
// to the same outputs, and its features go through the CLI and preprocess.
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "data/audio/safetensors.h"
#include "data/audio/wavlm/wavlm_model.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/hdf5_file.h"
#include "data/dataset/preprocess.h"
#include "tests/data/dataset/dataset_fixtures.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

// A tiny random WavLM in `dir`: config.json (model_type wavlm) and model.safetensors, with
// the positional convolution stored weight-normalised (weight_g, weight_v) as released.
WavLMModel write_tiny_wavlm(const std::string& dir) {
  nlohmann::json cfg = {{"model_type", "wavlm"},
                        {"conv_dim", {16, 16, 16}},
                        {"conv_kernel", {10, 3, 2}},
                        {"conv_stride", {5, 4, 16}},
                        {"hidden_size", 24},
                        {"num_hidden_layers", 2},
                        {"num_attention_heads", 3},
                        {"intermediate_size", 32},
                        {"num_conv_pos_embeddings", 8},
                        {"num_conv_pos_embedding_groups", 4},
                        {"num_buckets", 16},
                        {"max_bucket_distance", 40}};
  test::write_text(dir + "/config.json", cfg.dump());
  torch::manual_seed(5);
  WavLMModel model(read_wavlm_config(dir));
  std::map<std::string, at::Tensor> weights;
  for (auto& p : model->named_parameters()) {
    torch::NoGradGuard g;
    p.value().normal_(0, 0.3);
    if (p.key() == "encoder.pos_conv_embed.conv.weight") {
      auto v = p.value().clone();
      auto norm = v.pow(2).sum(at::IntArrayRef{0, 1}, true).sqrt();
      weights["encoder.pos_conv_embed.conv.weight_v"] = v;
      weights["encoder.pos_conv_embed.conv.weight_g"] = norm;  // g = ||v||: weight = v
    } else {
      weights["wavlm." + p.key()] = p.value();
    }
  }
  write_safetensors(dir + "/model.safetensors", weights);
  model->eval();
  return model;
}

TEST(WavLMModel, SavedWeightsLoadToTheSameOutputs) {
  test::TempDir dir;
  WavLMModel original = write_tiny_wavlm(dir.path());
  WavLMModel loaded = load_wavlm(dir.path());
  torch::NoGradGuard no_grad;
  auto wave = torch::randn({1, 16000});
  auto a = original->hidden_states(wave), b = loaded->hidden_states(wave);
  ASSERT_EQ(a.size(), 3u);
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_LT((a[i] - b[i]).abs().max().item<float>(), 1e-5) << i;
  // The bias changes the output: without the bucket embedding the last layer differs.
  torch::NoGradGuard g;
  for (auto& p : loaded->named_parameters()) {
    if (p.key().find("rel_attn_embed") != std::string::npos) p.value().zero_();
  }
  EXPECT_GT((loaded->hidden_states(wave).back() - a.back()).abs().max().item<float>(), 1e-3);
}

TEST(WavLMModel, SpeechThroughTheCliAndPreprocess) {
  test::TempDir dir;
  write_tiny_wavlm(dir / "wavlm");
  auto r =
      test::run_shell("espeak-ng -w " + (dir / "s.wav") + " 'Nice to meet you, how was the trip?'");
  if (r.exit_code != 0) SA_SKIP_WITHOUT_SETUP("espeak-ng missing");
  r = test::run_shell(test::cli() + " audio features --audio " + (dir / "s.wav") + " --wavlm " +
                      (dir / "wavlm") + " --out " + (dir / "s.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  h5::File f(dir / "s.h5", 'r');
  auto dims = f.dims("features");
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[1], 24u);
  EXPECT_NE(f.read_attr_string("audio_features").find("wavlm:layer=-1"), std::string::npos);

  Config c;
  c.data.manifest = test::make_generic_dataset(dir / "data", 1);
  c.data.store = dir / "store.h5";
  c.data.val_fraction = c.data.test_fraction = 0;
  c.audio.features = "wavlm";
  c.audio.wavlm_dir = dir / "wavlm";
  preprocess(c);
  ClipStore store(c.data.store);
  EXPECT_EQ(store.meta().audio_dim, 24);
  EXPECT_EQ(store.meta().audio_features.rfind("wavlm:", 0), 0u);
}

}  // namespace
}  // namespace sa
