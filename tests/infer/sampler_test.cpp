// The output filters on hand-made windows (infer/postprocess.h): the join of rounds continuous
// in position, velocity and acceleration; the output low-pass; the low-pass of still joints. And
// the sampler's seam edit (infer/sampler.h, infer.seam_frames).
#include "infer/sampler.h"
#include "infer/postprocess.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

namespace sa {
namespace {

// A known part moving at 0.1 a frame, new frames 5 higher moving at 0.3: after the join the
// motion leaves the known part at its position, velocity and acceleration, and the new frames'
// own motion holds after the join's frames.
TEST(Sampler, JoinIsContinuousInPositionVelocityAndAcceleration) {
  const int K = 60, L = 20, n = 15;
  auto x0 = torch::zeros({1, K, 1});
  for (int k = 0; k < K; ++k) x0[0][k][0] = k < L ? 0.1 * k : 5 + 0.3 * (k - L);
  auto original = x0.clone();
  blend_join(x0, L, n);
  auto v = [&](int k) { return (x0[0][k][0] - x0[0][k - 1][0]).item<double>(); };
  EXPECT_NEAR(v(L), 0.1, 0.02);
  EXPECT_NEAR(v(L + 1), 0.1, 0.03);
  // Acceleration at the join (the change of velocity a frame): none to speak of, where a join
  // continuous in position alone changes velocity by 0.2 at once (0.1 -> 0.3).
  EXPECT_LT(std::abs(v(L) - v(L - 1)), 0.01);
  EXPECT_LT(std::abs(v(L + 1) - v(L)), 0.03);
  EXPECT_TRUE(torch::allclose(x0.slice(1, L + n), original.slice(1, L + n)));
  EXPECT_TRUE(torch::equal(x0.slice(1, 0, L), original.slice(1, 0, L)));
}

// infer.seam_frames: the network's estimate of the last known frame is 1.5 where the known frame
// is 2; the new frames are raised by that 0.5 at the seam, by half of it half-way and not at all
// from the n-th on (a raised cosine), each sample and column by its own residual; the known
// frames are the caller's and left as they are.
TEST(Sampler, SeamContinuedOverItsFrames) {
  const int K = 30, L = 10, n = 8;
  auto x0 = torch::zeros({2, K, 2});
  auto prefix = torch::zeros({2, L, 2});
  prefix[0][L - 1][0] = 2.0;
  x0[0][L - 1][0] = 1.5;
  prefix[1][L - 1][1] = -1.0;  // the second sample's second column: residual -1
  for (int k = L; k < K; ++k) x0[0][k][0] = 1.5 + 0.1 * (k - L);
  auto before = x0.clone();
  continue_seam(x0, prefix, n);
  auto shift = [&](int p, int k, int c) { return (x0 - before)[p][k][c].item<double>(); };
  EXPECT_NEAR(shift(0, L, 0), 0.5, 1e-6);
  EXPECT_NEAR(shift(0, L + n / 2, 0), 0.25, 1e-6);
  EXPECT_NEAR(shift(0, L + n - 1, 0), 0.5 * 0.5 * (1 + std::cos(M_PI * (n - 1) / n)), 1e-6);
  EXPECT_EQ(shift(0, L + n, 0), 0.0);
  EXPECT_NEAR(shift(1, L, 1), -1.0, 1e-6);
  EXPECT_EQ(shift(1, L, 0), 0.0);
  EXPECT_EQ(shift(0, L, 1), 0.0);
  // The first new frame now continues the known frame, at the new frames' own velocity.
  EXPECT_NEAR(x0[0][L][0].item<double>(), 2.0, 1e-6);
  EXPECT_TRUE(torch::equal(x0.slice(1, 0, L), before.slice(1, 0, L)));
  // More frames than the window holds: faded over what there is; none known: unchanged.
  auto wide = before.clone();
  continue_seam(wide, prefix, 1000);
  EXPECT_NEAR((wide - before)[0][L][0].item<double>(), 0.5, 1e-6);
  auto none = before.clone();
  continue_seam(none, torch::zeros({2, 0, 2}), n);
  EXPECT_TRUE(torch::equal(none, before));
}

// The output low-pass: frame-to-frame jitter on a ramp is removed, the ramp itself kept to its
// last frame (the ends point-reflected: a replicated edge bends a moving line flat there),
// columns not named and frames before `from` untouched.
TEST(Sampler, OutputLowPassRemovesJitterAndKeepsAMovingLine) {
  const int K = 40, from = 10;
  auto x0 = torch::zeros({1, K, 2});
  for (int k = 0; k < K; ++k) {
    x0[0][k][0] = 0.1 * k + (k % 2 ? 0.01 : -0.01);  // a ramp with +-0.01 of jitter
    x0[0][k][1] = 0.1 * k + (k % 2 ? 0.01 : -0.01);
  }
  auto original = x0.clone();
  smooth_frames(x0, {0}, 1.2, from);
  EXPECT_TRUE(torch::equal(x0.select(2, 1), original.select(2, 1)));            // not named
  EXPECT_TRUE(torch::equal(x0.slice(1, 0, from), original.slice(1, 0, from)));  // context
  double worst = 0;
  for (int k = from; k < K; ++k)
    worst = std::max(worst, std::abs(x0[0][k][0].item<double>() - 0.1 * k));
  // The Gaussian's response at the alternating frequency, exp(-2 pi^2 sigma^2 / 4), is 0.1%,
  // away from the end; the last frame keeps its value (the reflection's centre) and the frames
  // beside it part of their jitter.
  double inner = 0;
  for (int k = from; k < K - 4; ++k)
    inner = std::max(inner, std::abs(x0[0][k][0].item<double>() - 0.1 * k));
  EXPECT_LT(inner, 2e-4);
  EXPECT_FLOAT_EQ(x0[0][K - 1][0].item<float>(), original[0][K - 1][0].item<float>());
  EXPECT_LT(worst, 0.0101);
  // A still end stays still and a straight line stays straight, to its last frame.
  auto line = torch::arange(K, torch::kFloat32).view({1, K, 1}) * 0.1;
  auto smoothed = line.clone();
  smooth_frames(smoothed, {0}, 2.0, 0);
  EXPECT_TRUE(torch::allclose(smoothed, line, 1e-5, 1e-5));
}

// The still joints' low-pass: a joint at rest with a wobble of 0.002 rad at 4 Hz (a normalised
// unit is 0.1 rad) loses it; a joint turning at 90 degrees/s (18x the half-weight speed of 5) keeps
// its motion; the frames before `from` are context, and the correction eases in after them, so the
// first new frame is the raw one to within its small weight.
TEST(Sampler, StillJointsLoseTheirWobbleAndMovingOnesKeepTheirMotion) {
  const int K = 150, from = 75;
  const double fps = 30, still = 5 * M_PI / 180 / fps, sigma = 0.15 * fps;
  auto x0 = torch::zeros({1, K, 6});
  for (int k = 0; k < K; ++k) {
    const double wobble = 0.02 * std::sin(2 * M_PI * 4 * k / fps);  // 4 Hz, 0.002 rad
    x0[0][k][0] = 1.0 + wobble;                                     // joint 0: still
    x0[0][k][3] = (M_PI / 2 / fps) / 0.1 * k + wobble;              // joint 1: 90 deg/s
  }
  auto original = x0.clone();
  smooth_still(x0, {0, 1, 2, 3, 4, 5}, std::vector<double>(6, 0.1), sigma, still, from);
  EXPECT_TRUE(torch::equal(x0.slice(1, 0, from), original.slice(1, 0, from)));
  // The still joint, past the ease (3 sigma) and away from the window's end: the wobble under
  // 2% of its amplitude (a 4 Hz sine through a Gaussian of 0.15 s keeps exp(-2 pi^2 sigma^2
  // f^2) = 8e-4 of it, sigma 4.5 frames, f 0.133 a frame).
  const int reach = static_cast<int>(std::llround(3 * sigma));
  double still_left = 0, moving_change = 0;
  for (int k = from + reach; k < K - reach; ++k) {
    still_left = std::max(still_left, std::abs(x0[0][k][0].item<double>() - 1.0));
    moving_change = std::max(
        moving_change, std::abs(x0[0][k][3].item<double>() - original[0][k][3].item<double>()));
  }
  EXPECT_LT(still_left, 0.02 * 0.02);
  // The moving joint: weight 1 / (1 + 18^4) ~ 1e-5 of a correction of about the wobble.
  EXPECT_LT(moving_change, 1e-4);
  // The first new frame: the ease's first weight ((1/n)^3 (...) ~ 1e-3) times the correction.
  EXPECT_NEAR(x0[0][from][0].item<double>(), original[0][from][0].item<double>(), 1e-4);
  // A non-finite value (upstream) stays on its frame, not spread over the joint's window.
  auto bad = original.clone();
  bad[0][100][0] = NAN;
  smooth_still(bad, {0, 1, 2, 3, 4, 5}, std::vector<double>(6, 0.1), sigma, still, from);
  EXPECT_EQ(torch::isnan(bad).sum().item<int64_t>(), 1);
  // Columns not named are untouched; nothing at all without a width or a speed.
  auto y = original.clone();
  smooth_still(y, {0, 1, 2}, std::vector<double>(3, 0.1), 0, still, from);
  EXPECT_TRUE(torch::equal(y, original));
  smooth_still(y, {3, 4, 5}, std::vector<double>(3, 0.1), sigma, still, from);
  EXPECT_TRUE(torch::equal(y.select(2, 0), original.select(2, 0)));
}

}  // namespace
}  // namespace sa
