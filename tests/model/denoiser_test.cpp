#include "model/denoiser.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "model/adaln_block.h"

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

}  // namespace
}  // namespace sa
