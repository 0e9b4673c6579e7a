// The C++ WavLM parts against torchaudio's wav2vec 2.0 / HuBERT reference (the feature
// encoder, feature projection, convolutional positional embedding and transformer layers
// WavLM shares), on small random configurations exported under Hugging Face key names.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/errors.h"
#include "data/audio/safetensors.h"
#include "data/audio/wavlm/wavlm_features.h"
#include "data/audio/wavlm/wavlm_model.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

double relative_error(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).abs().max() / b.abs().max()).item<double>();
}

// Builds the reference folder with torchaudio; empty when python3-torchaudio is missing.
std::string make_reference(const test::TempDir& dir, const std::string& mode) {
  auto probe = test::run_shell("/usr/bin/python3 -c 'import torchaudio'");
  if (probe.exit_code != 0) return "";
  std::string out = dir / mode;
  std::filesystem::create_directories(out);
  auto r = test::run_shell(std::string("/usr/bin/python3 ") + SA_SOURCE_DIR +
                           "/tests/data/audio/wavlm/make_reference.py " + out + " " + mode);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

void check_against_reference(const std::string& mode) {
  test::TempDir dir;
  std::string ref_dir = make_reference(dir, mode);
  if (ref_dir.empty())
    SA_SKIP_WITHOUT_SETUP("python3-torchaudio is missing: the reference test did not run");
  WavLMModel model = load_wavlm(ref_dir);
  auto ref = read_safetensors(ref_dir + "/reference.safetensors");
  torch::NoGradGuard no_grad;
  auto wave = ref.at("input");
  EXPECT_LT(relative_error(model->encode(wave), ref.at("conv_features")), 1e-4) << mode;
  auto states = model->hidden_states(wave);
  ASSERT_EQ(states.size(), 4u);
  for (int i = 1; i <= 3; ++i) {
    auto expected = ref.at("layer_" + std::to_string(i));
    // For pre-norm models the last hidden state also passes the final LayerNorm.
    if (mode == "large" && i == 3) expected = ref.at("final");
    EXPECT_LT(relative_error(states[i], expected), 1e-4) << mode << " layer " << i;
  }
  EXPECT_LT(relative_error(states.back(), ref.at("final")), 1e-4) << mode;
}

TEST(WavLMReference, BaseConfigurationMatchesTorchaudio) { check_against_reference("base"); }
TEST(WavLMReference, LargeConfigurationMatchesTorchaudio) { check_against_reference("large"); }

TEST(WavLMReference, ChunkedFeaturesCoverEveryFrameAndAlignTo30Fps) {
  test::TempDir dir;
  std::string ref_dir = make_reference(dir, "base");
  if (ref_dir.empty()) SA_SKIP_WITHOUT_SETUP("python3-torchaudio is missing");
  WavLMModel model = load_wavlm(ref_dir);
  Audio audio;
  audio.samples.resize(16000 * 3 + 123);
  for (size_t i = 0; i < audio.samples.size(); ++i) audio.samples[i] = 0.3f * std::sin(0.01f * i);
  WavLMFeatureOptions whole;
  whole.chunk_seconds = 10;
  whole.overlap_seconds = 10;
  WavLMFeatureOptions chunked;
  chunked.chunk_seconds = 1;
  chunked.overlap_seconds = 0.5;
  FeatureMatrix a = wavlm_hidden_states(model, audio, whole),
                b = wavlm_hidden_states(model, audio, chunked);
  ASSERT_EQ(a.rows(), encoder_frames(model->config(), static_cast<int64_t>(audio.samples.size())));
  ASSERT_EQ(b.rows(), a.rows());
  // The conv front end sees the same samples in both; the transformer sees less context in
  // chunks, so the rows agree only roughly - but every row is filled.
  EXPECT_TRUE(b.allFinite());
  EXPECT_GT(b.cwiseAbs().rowwise().sum().minCoeff(), 0.0f);
  FeatureMatrix f = wavlm_features(model, audio, 30, chunked);
  EXPECT_EQ(f.rows(), std::llround(audio.duration() * 30));
  EXPECT_EQ(f.cols(), 48);
}

TEST(WavLMLoad, MissingFilesAndWeightsNameThem) {
  test::TempDir dir;
  try {
    load_wavlm(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no config.json"), std::string::npos) << e.what();
  }
  test::write_text(dir / "config.json",
                   R"({"model_type": "wavlm", "hidden_size": 16, "num_hidden_layers": 1,
    "num_attention_heads": 2, "intermediate_size": 8, "conv_dim": [8], "conv_kernel": [10], "conv_stride": [5],
    "num_conv_pos_embeddings": 4, "num_conv_pos_embedding_groups": 2})");
  write_safetensors(dir / "model.safetensors",
                    {{"feature_extractor.conv_layers.0.conv.weight", torch::zeros({8, 1, 10})}});
  try {
    load_wavlm(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "missing weight 'feature_extractor.conv_layers.0.layer_norm.weight'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sa
