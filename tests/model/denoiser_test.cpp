#include "model/denoiser.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>

#include "model/adaln_block.h"
#include "model/condition_encoder.h"

namespace sa {
namespace {

ModelConfig tiny() {
  ModelConfig m;
  m.hidden = 32;
  m.blocks = 2;
  m.heads = 4;
  m.ff_mult = 2;
  return m;
}

TEST(AdaLNZero, UntrainedBlockIsTheIdentity) {
  torch::manual_seed(0);
  AdaLNZeroBlock block(AdaLNBlockOptions{32, 4, 2, 0.0});
  auto x = torch::randn({2, 7, 32}), c = torch::randn({2, 7, 32});
  EXPECT_TRUE(torch::equal(block(x, c), x));
  // Once the modulation is not zero, it is not.
  torch::NoGradGuard g;
  for (auto& p : block->named_parameters()) {
    if (p.key().rfind("modulation", 0) == 0) p.value().normal_(0, 0.1);
  }
  EXPECT_GT((block(x, c) - x).abs().max().item<float>(), 1e-3);
}

TEST(Denoiser, UntrainedPredictsZeroNoiseAndShapesHold) {
  Denoiser d(DenoiserOptions{21, 10, tiny()});
  auto x = torch::randn({3, 150, 21});
  auto t = torch::tensor({0, 500, 999}, torch::kLong);
  auto a = torch::randn({3, 150, 10}), b = torch::randn({3, 150, 10});
  auto s = torch::zeros({3, 150}, torch::kLong);
  auto eps = d(x, t, a, b, s);
  EXPECT_EQ(eps.sizes(), x.sizes());
  EXPECT_EQ(eps.abs().max().item<float>(), 0.0f);  // zero-initialised output layer
}

TEST(Denoiser, TheOutputLayerOverFramesSeesOnlyItsNeighbours) {
  ModelConfig m = tiny();
  m.output_kernel = 5;
  Denoiser d(DenoiserOptions{21, 10, m});
  auto x = torch::randn({1, 40, 21});
  auto t = torch::tensor({300}, torch::kLong);
  auto a = torch::randn({1, 40, 10}), b = torch::randn({1, 40, 10});
  auto s = torch::zeros({1, 40}, torch::kLong);
  EXPECT_EQ(d(x, t, a, b, s).abs().max().item<float>(), 0.0f);  // zero-initialised too
  // The layer's weight reads 5 frames of the hidden features.
  for (auto& p : d->named_parameters())
    if (p.key() == "final_out.weight") EXPECT_EQ(p.value().size(1), 5 * m.hidden);
  // Without blocks (no attention mixing every frame) the receptive field is the front end's
  // two kernel-3 convolutions (+-2 frames) and the output layer's (+-2 more): a change of the
  // input at frame 20 reaches frames 16..24 with output_kernel 5, 18..22 with 1.
  torch::NoGradGuard g;
  for (int kernel : {1, 5}) {
    ModelConfig flat = tiny();
    flat.blocks = 0, flat.output_kernel = kernel;
    Denoiser e(DenoiserOptions{21, 10, flat});
    for (auto& p : e->parameters()) p.normal_(0, 0.2);  // as if trained
    auto x2 = x.clone();
    x2[0][20] += 1;
    auto changed = (e(x2, t, a, b, s) - e(x, t, a, b, s)).abs().sum(-1).squeeze(0);  // [40]
    const int reach = kernel == 5 ? 4 : 2;
    for (int f = 0; f < 40; ++f)
      EXPECT_EQ(changed[f].item<float>() > 0, std::abs(f - 20) <= reach) << kernel << " " << f;
  }
}

TEST(Denoiser, DroppedAudioIsReplacedByTheNullEmbedding) {
  torch::manual_seed(3);
  Denoiser d(DenoiserOptions{21, 10, tiny()});
  torch::NoGradGuard g;
  for (auto& p : d->parameters()) p.normal_(0, 0.2);  // as if trained
  auto x = torch::randn({2, 30, 21});
  auto t = torch::tensor({100, 700}, torch::kLong);
  auto s = torch::ones({2, 30}, torch::kLong);
  auto a1 = torch::randn({2, 30, 10}), a2 = torch::randn({2, 30, 10}),
       p = torch::randn({2, 30, 10});
  auto drop = torch::ones({2}, torch::kBool), keep = torch::zeros({2}, torch::kBool);
  EXPECT_TRUE(torch::allclose(d(x, t, a1, p, s, drop, keep), d(x, t, a2, p, s, drop, keep)));
  EXPECT_FALSE(torch::allclose(d(x, t, a1, p, s, keep, keep), d(x, t, a2, p, s, keep, keep)));
  // The partner stream is dropped on its own.
  EXPECT_TRUE(torch::allclose(d(x, t, p, a1, s, keep, drop), d(x, t, p, a2, s, keep, drop)));
  // The motion state conditions the output.
  EXPECT_FALSE(torch::allclose(d(x, t, a1, p, s), d(x, t, a1, p, torch::zeros_like(s))));
}

TEST(Denoiser, PaperConfigurationSize) {
  ModelConfig paper;  // the defaults: 6 blocks, 8 heads, hidden 1280
  Denoiser d(DenoiserOptions{3 * 48 + 6, 1024, paper});
  int64_t n = parameter_count(*d);
  EXPECT_GT(n, 100'000'000);  // each block alone holds 6H^2 (modulation) + 12H^2 (attention, FF)
  EXPECT_LT(n, 200'000'000);
}

// model.partner_condition: the partner's place reaches the prediction; an unknown place (a
// NaN row, or no tensor) is the learned null, the same for both; the features are direction
// and distance. Without the option the argument changes nothing.
TEST(Denoiser, ThePartnersPlaceConditionsOnlyWhenAsked) {
  const auto f = partner_position_features(0.0, -1.2);
  EXPECT_FLOAT_EQ(f[0], 0.0f);
  EXPECT_FLOAT_EQ(f[1], -1.0f);
  EXPECT_FLOAT_EQ(f[2], 1.2f);
  ModelConfig m = tiny();
  m.partner_condition = true;
  torch::manual_seed(1);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  // Zero-initialised layers (the output, every AdaLN modulation) made live, so the condition
  // reaches the prediction.
  auto live = [](Denoiser& m) {
    for (auto& p : m->named_parameters())
      if (p.key().find("final_out") != std::string::npos ||
          p.key().find("modulation") != std::string::npos)
        p.value().normal_(0, 0.1);
  };
  live(d);
  auto x = torch::randn({2, 20, 21});
  auto t = torch::tensor({300, 300}, torch::kLong);
  auto a = torch::randn({1, 20, 10}).repeat({2, 1, 1}),
       b = torch::randn({1, 20, 10}).repeat({2, 1, 1});
  x = x.narrow(0, 0, 1).repeat({2, 1, 1});
  auto s = torch::zeros({2, 20}, torch::kLong);
  for (auto& p : d->named_parameters())
    if (p.key().find("null_place") != std::string::npos) p.value().normal_(0, 1.0);
  auto place = torch::tensor({f[0], f[1], f[2], 1.0f, 0.0f, 1.0f}).view({2, 3});
  auto out = d(x, t, a, b, s, at::Tensor(), at::Tensor(), place);
  EXPECT_GT((out[0] - out[1]).abs().max().item<float>(), 1e-4);  // left vs ahead
  auto unknown = torch::full({2, 3}, NAN);
  auto u = d(x, t, a, b, s, at::Tensor(), at::Tensor(), unknown), none = d(x, t, a, b, s);
  EXPECT_TRUE(torch::allclose(u, none));
  EXPECT_FALSE(torch::isnan(u).any().item<bool>());
  EXPECT_GT((u[0] - out[0]).abs().max().item<float>(), 1e-4);
  // One known, one unknown: each row as it would be alone.
  auto mixed = d(x, t, a, b, s, at::Tensor(), at::Tensor(),
                 torch::cat({place.narrow(0, 0, 1), unknown.narrow(0, 0, 1)}));
  EXPECT_TRUE(torch::allclose(mixed[0], out[0], 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(mixed[1], u[1], 1e-5, 1e-6));
  // Without the option: no parameters for it, the argument ignored.
  torch::manual_seed(1);
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  for (auto& p : plain->named_parameters())
    EXPECT_EQ(p.key().find("partner_in"), std::string::npos) << p.key();
  live(plain);
  EXPECT_TRUE(
      torch::equal(plain(x, t, a, b, s, at::Tensor(), at::Tensor(), place), plain(x, t, a, b, s)));
}

// model.audio_norm: the audio is standardised per column before the condition's MLP, so a model
// given audio a and the statistics (m, s) predicts what it predicts from (a - m) / s with the
// identity's; the statistics are buffers, saved and loaded with the weights, not trained.
TEST(Denoiser, AudioNormStandardisesEachColumnAndTravelsWithTheWeights) {
  ModelConfig m = tiny();
  m.audio_norm = true;
  torch::manual_seed(2);
  Denoiser d(DenoiserOptions{21, 10, m});
  torch::NoGradGuard g;
  for (auto& p : d->named_parameters())
    if (p.key().find("final_out") != std::string::npos ||
        p.key().find("modulation") != std::string::npos)
      p.value().normal_(0, 0.1);
  for (auto& p : d->named_parameters()) EXPECT_EQ(p.key().find("audio_mean"), std::string::npos);
  auto x = torch::randn({2, 20, 21});
  auto t = torch::tensor({300, 700}, torch::kLong);
  auto a = torch::randn({2, 20, 10}), b = torch::randn({2, 20, 10});
  auto s = torch::zeros({2, 20}, torch::kLong);
  const auto identity = d(x, t, a, b, s);  // mean 0, std 1 until set
  auto mean = torch::linspace(-10, 10, 10), std = torch::linspace(0.1, 8, 10);
  std[3] = 0;  // a column constant in training: divided by 1
  d->set_audio_normalisation(mean, std);
  auto shown = [&](const torch::Tensor& z) {
    auto unit = std.clone();
    unit[3] = 1;
    return z * unit + mean;
  };
  EXPECT_TRUE(torch::allclose(d(x, t, shown(a), shown(b), s), identity, 1e-4, 1e-5));
  EXPECT_FALSE(torch::allclose(d(x, t, a, b, s), identity, 1e-3, 1e-3));
  // Saved and loaded with the module.
  std::stringstream buffer;
  {
    torch::serialize::OutputArchive out;
    d->save(out);
    out.save_to(buffer);
  }
  Denoiser e(DenoiserOptions{21, 10, m});
  torch::serialize::InputArchive in;
  in.load_from(buffer);
  e->load(in);
  EXPECT_TRUE(torch::allclose(e(x, t, shown(a), shown(b), s), identity, 1e-4, 1e-5));
  // Without the option there is nothing to set.
  Denoiser plain(DenoiserOptions{21, 10, tiny()});
  EXPECT_THROW(plain->set_audio_normalisation(mean, std), c10::Error);
}

}  // namespace
}  // namespace sa
