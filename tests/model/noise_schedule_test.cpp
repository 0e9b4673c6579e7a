#include "model/noise_schedule.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

namespace sa {
namespace {

TEST(NoiseSchedule, LinearBetasAndCumulativeProductKnownAnswers) {
  NoiseSchedule s(DiffusionConfig{});
  ASSERT_EQ(s.steps(), 1000);
  EXPECT_NEAR(s.betas()[0].item<double>(), 1e-4, 1e-15);
  EXPECT_NEAR(s.betas()[999].item<double>(), 0.02, 1e-15);
  // abar_t = prod_{s <= t} (1 - beta_s), the standard form (not prod beta_s).
  double abar = 1;
  for (int t = 0; t < 1000; ++t) {
    abar *= 1 - (1e-4 + (0.02 - 1e-4) * t / 999.0);
    if (t == 0 || t == 499 || t == 999)
      EXPECT_NEAR(s.alphas_cumprod()[t].item<double>(), abar, 1e-12) << t;
  }
  EXPECT_NEAR(s.alphas_cumprod()[999].item<double>(), 4.0358e-5, 1e-8);
  EXPECT_TRUE(
      (s.alphas_cumprod().slice(0, 1) < s.alphas_cumprod().slice(0, 0, -1)).all().item<bool>());
}

TEST(NoiseSchedule, CosineScheduleIsValid) {
  DiffusionConfig c;
  c.schedule = "cosine";
  NoiseSchedule s(c);
  EXPECT_GT(s.alphas_cumprod()[0].item<double>(), 0.999);
  EXPECT_LT(s.alphas_cumprod()[999].item<double>(), 1e-3);
  EXPECT_LE(s.betas().max().item<double>(), 0.999);
}

TEST(NoiseSchedule, QSampleStatistics) {
  NoiseSchedule s(DiffusionConfig{});
  torch::manual_seed(0);
  const int64_t n = 200000;
  auto x0 = torch::full({n, 1}, 2.0);
  auto t = torch::full({n}, 500, torch::kLong);
  auto x = s.q_sample(x0, t, torch::randn({n, 1}));
  double abar = s.alphas_cumprod()[500].item<double>();
  EXPECT_NEAR(x.mean().item<double>(), 2 * std::sqrt(abar), 0.01);
  EXPECT_NEAR(x.var().item<double>(), 1 - abar, 0.01);
}

TEST(NoiseSchedule, InversesAndDeterministicDdim) {
  NoiseSchedule s(DiffusionConfig{});
  torch::manual_seed(1);
  auto x0 = torch::randn({4, 5, 3}, torch::kFloat64),
       eps = torch::randn({4, 5, 3}, torch::kFloat64);
  auto t = torch::tensor({0, 10, 500, 999}, torch::kLong);
  auto x_t = s.q_sample(x0, t, eps);
  EXPECT_LT((s.predict_x0(x_t, t, eps) - x0).abs().max().item<double>(), 1e-9);
  EXPECT_LT((s.predict_eps(x_t, t, x0) - eps).abs().max().item<double>(), 1e-9);
  // With the true x0 and eps, a deterministic DDIM step lands on q_sample at t_prev.
  auto one = torch::full({4}, 300, torch::kLong);
  auto expected = s.q_sample(x0, one, eps);
  EXPECT_LT((s.ddim_step(x0, eps, 600, 300, 0.0) - expected).abs().max().item<double>(), 1e-12);
  EXPECT_LT((s.ddim_step(x0, eps, 5, -1, 0.0) - x0).abs().max().item<double>(), 1e-12);
}

}  // namespace
}  // namespace sa
