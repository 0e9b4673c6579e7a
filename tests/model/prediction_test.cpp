// Known answers for the three parameterisations: the target of each, fed back as the
// network's output, gives the clean motion and the noise exactly; min-SNR weights.
#include "model/prediction.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace sa {
namespace {

TEST(Prediction, EachTargetRecoversTheCleanMotionAndTheNoise) {
  NoiseSchedule s(DiffusionConfig{});
  torch::manual_seed(3);
  auto x0 = torch::randn({4, 10, 6}), noise = torch::randn({4, 10, 6});
  auto t = torch::tensor({0, 250, 600, 999}, torch::kLong);
  auto x_t = s.q_sample(x0, t, noise);
  for (Prediction p : {Prediction::kEps, Prediction::kX0, Prediction::kV}) {
    auto out = prediction_target(s, p, x0, noise, t);
    Denoised d = from_prediction(s, p, x_t, t, out);
    // eps -> x0 divides by sqrt(abar) (1/0.0064 at t = 999), so its tolerance is looser.
    const double tol = p == Prediction::kEps ? 2e-3 : 1e-4;
    EXPECT_LT((d.x0 - x0).abs().max().item<double>(), tol) << prediction_name(p);
    EXPECT_LT((d.eps - noise).abs().max().item<double>(), 2e-3) << prediction_name(p);
  }
  // v at abar: sqrt(abar) eps - sqrt(1 - abar) x0.
  const double abar = s.alphas_cumprod()[250].item<double>();
  auto v = prediction_target(s, Prediction::kV, x0, noise, t);
  EXPECT_NEAR(v[1][0][0].item<double>(),
              std::sqrt(abar) * noise[1][0][0].item<double>() -
                  std::sqrt(1 - abar) * x0[1][0][0].item<double>(),
              1e-5);
  EXPECT_EQ(parse_prediction("x0"), Prediction::kX0);
  EXPECT_THROW(parse_prediction("noise"), std::invalid_argument);
}

TEST(Prediction, MinSnrWeights) {
  NoiseSchedule s(DiffusionConfig{});
  auto t = torch::tensor({0, 999}, torch::kLong);
  const double a0 = s.alphas_cumprod()[0].item<double>(),
               a1 = s.alphas_cumprod()[999].item<double>();
  const double snr0 = a0 / (1 - a0), snr1 = a1 / (1 - a1), g = 5;
  auto x0 = min_snr_weights(s, Prediction::kX0, t, g);
  EXPECT_NEAR(x0[0].item<double>(), g, 1e-4);  // SNR at t = 0 is ~1e4, clamped to gamma
  EXPECT_NEAR(x0[1].item<double>(), snr1, 1e-7);
  auto eps = min_snr_weights(s, Prediction::kEps, t, g);
  EXPECT_NEAR(eps[0].item<double>(), g / snr0, 1e-6);
  EXPECT_NEAR(eps[1].item<double>(), 1.0, 1e-6);
  auto v = min_snr_weights(s, Prediction::kV, t, g);
  EXPECT_NEAR(v[1].item<double>(), snr1 / (snr1 + 1), 1e-7);
  EXPECT_TRUE(min_snr_weights(s, Prediction::kV, t, 0).eq(1).all().item<bool>());
}

}  // namespace
}  // namespace sa
