// Known answers for the part only WavLM has: the gated relative position bias.
#include "data/audio/wavlm/relative_position_bias.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "core/errors.h"
#include "data/audio/safetensors.h"
#include "data/audio/wavlm/attention.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

TEST(RelativePositionBias, BucketsKnownAnswers) {
  // WavLM Base: 320 buckets, max distance 800 -> 160 a side, exact below 80.
  EXPECT_EQ(relative_position_bucket(0, 320, 800), 0);
  EXPECT_EQ(relative_position_bucket(1, 320, 800), 161);
  EXPECT_EQ(relative_position_bucket(-1, 320, 800), 1);
  EXPECT_EQ(relative_position_bucket(79, 320, 800), 239);
  EXPECT_EQ(relative_position_bucket(-80, 320, 800), 80);  // log(1) = 0: the first log bucket
  // 100: 80 + floor(log(1.25) / log(10) * 80) = 80 + 7 = 87, on the positive side.
  EXPECT_EQ(relative_position_bucket(100, 320, 800), 160 + 87);
  EXPECT_EQ(relative_position_bucket(-800, 320, 800), 159);  // clamped to the last
  EXPECT_EQ(relative_position_bucket(5000, 320, 800), 319);
}

TEST(RelativePositionBias, TensorBucketsMatchTheScalarRule) {
  auto b = relative_position_buckets(40, 40, 32, 30);
  for (int q = 0; q < 40; q += 3) {
    for (int k = 0; k < 40; k += 7) {
      EXPECT_EQ(b[q][k].item<int64_t>(), relative_position_bucket(k - q, 32, 30)) << q << "," << k;
    }
  }
}

TEST(RelativePositionBias, GateKnownAnswers) {
  // All projections 0: a = b = 1/2, gate = 1/2 (1/2 c - 1) + 2.
  auto proj = torch::zeros({1, 2, 3, 8});
  auto c = torch::tensor({1.0f, 3.0f}).view({1, 2, 1, 1});
  auto g = relative_position_gate(proj, c);
  EXPECT_NEAR(g[0][0][0][0].item<float>(), 1.75f, 1e-6);
  EXPECT_NEAR(g[0][1][2][0].item<float>(), 2.25f, 1e-6);
  // a from the sum of the first four, b from the last four.
  proj[0][0][1].copy_(torch::tensor({1.0f, 1.0f, 0.0f, 0.0f, -2.0f, 0.0f, 0.0f, 0.0f}));
  g = relative_position_gate(proj, c);
  double a = 1 / (1 + std::exp(-2.0)), b = 1 / (1 + std::exp(2.0));
  EXPECT_NEAR(g[0][0][1][0].item<float>(), a * (b * 1.0 - 1) + 2, 1e-6);
}

// A hand-computed tiny case: one head of width 2, two frames, identity projections.
TEST(RelativePositionBias, AttentionAddsTheGatedBias) {
  WavLMConfig c;
  c.hidden_size = 2;
  c.num_attention_heads = 1;
  c.num_buckets = 4;  // 2 a side, exact below 1: offsets <= 0 -> bucket 0/1, > 0 -> 2/3
  c.max_bucket_distance = 4;
  WavLMAttention att(c, true);
  torch::NoGradGuard no_grad;
  for (auto& p : att->named_parameters()) {
    const std::string& n = p.key();
    if (n.find("_proj.weight") != std::string::npos)
      p.value().copy_(torch::eye(2));
    else if (n.find("_proj.bias") != std::string::npos)
      p.value().zero_();
    else if (n == "gru_rel_pos_linear.weight" || n == "gru_rel_pos_linear.bias")
      p.value().zero_();
    else if (n == "gru_rel_pos_const")
      p.value().fill_(1.0);
    else if (n == "rel_attn_embed.weight")
      p.value().copy_(torch::tensor({0.0f, 0.5f, 1.0f, 1.5f}).view({4, 1}));
  }
  auto x = torch::tensor({1.0f, 0.0f, 0.0f, 1.0f}).view({1, 2, 2});
  torch::Tensor bias;
  auto y = att(x, bias);
  // Offsets k - q: (0,0)=0 -> bucket 0, (0,1)=+1 -> bucket 2+min(1, ...)... computed by the rule:
  auto bucket = [&](int off) { return relative_position_bucket(off, 4, 4); };
  const double table[4] = {0.0, 0.5, 1.0, 1.5}, gate = 1.75, s = 1 / std::sqrt(2.0);
  double xv[2][2] = {{1, 0}, {0, 1}};
  for (int q = 0; q < 2; ++q) {
    double logit[2], sum = 0;
    for (int k = 0; k < 2; ++k) {
      double dot = xv[q][0] * xv[k][0] + xv[q][1] * xv[k][1];
      logit[k] = std::exp(dot * s + gate * table[bucket(k - q)]);
      sum += logit[k];
    }
    for (int d = 0; d < 2; ++d) {
      double expected = (logit[0] * xv[0][d] + logit[1] * xv[1][d]) / sum;
      EXPECT_NEAR(y[0][q][d].item<float>(), expected, 1e-6) << q << "," << d;
    }
  }
  ASSERT_TRUE(bias.defined());
  EXPECT_EQ(bias.sizes(), (std::vector<int64_t>{1, 2, 2}));
}

TEST(Safetensors, RoundTripAndCorruptFiles) {
  test::TempDir dir;
  auto a = torch::randn({3, 4}), b = torch::arange(5).to(torch::kFloat32);
  write_safetensors(dir / "t.safetensors", {{"a", a}, {"b.c", b}});
  auto back = read_safetensors(dir / "t.safetensors");
  EXPECT_TRUE(torch::equal(back.at("a"), a));
  EXPECT_TRUE(torch::equal(back.at("b.c"), b));
  test::write_text(dir / "bad.safetensors", std::string("\xff\x00\x00\x00\x00\x00\x00\x00{}", 10));
  EXPECT_THROW(read_safetensors(dir / "bad.safetensors"), InputError);
  std::string good = test::read_text(dir / "t.safetensors");
  test::write_text(dir / "short.safetensors", good.substr(0, good.size() - 8));
  EXPECT_THROW(read_safetensors(dir / "short.safetensors"), InputError);
}

}  // namespace
}  // namespace sa
