// Known answers for the root decoders: consistent features decode to themselves, the
// velocity decoder integrates the displacement, the blend removes frame-to-frame noise of the
// position channel and keeps the known frames.
#include "infer/root_decode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sa {
namespace {

constexpr int kJ = 1, kP = 3 * kJ, kV = kP + 3, kK = 150;

// A smooth walk along x with a sway in z, height 0.9 m: consistent position and displacement.
FeatureMatrix walk() {
  FeatureMatrix f = FeatureMatrix::Zero(kK, 3 * kJ + 6);
  for (int k = 0; k < kK; ++k) {
    f(k, kP) = 0.02f * k;
    f(k, kP + 1) = 0.9f;
    f(k, kP + 2) = 0.1f * std::sin(0.05f * k);
    for (int a = 0; a < 3 && k > 0; ++a) f(k, kV + a) = f(k, kP + a) - f(k - 1, kP + a);
  }
  return f;
}

double mean_accel(const FeatureMatrix& f) {
  double s = 0;
  for (int k = 1; k + 1 < kK; ++k)
    s += std::hypot(f(k + 1, kP) - 2 * f(k, kP) + f(k - 1, kP),
                    f(k + 1, kP + 2) - 2 * f(k, kP + 2) + f(k - 1, kP + 2));
  return s / (kK - 2);
}

TEST(RootDecode, ConsistentFeaturesDecodeToThemselves) {
  for (RootDecode mode :
       {RootDecode::kPosition, RootDecode::kVelocity, RootDecode::kBlend, RootDecode::kDrift}) {
    FeatureMatrix f = walk(), g = f;
    decode_root(g, kJ, mode, 0.05, 0);
    EXPECT_LT((g - f).cwiseAbs().maxCoeff(), 1e-5) << mode_name(mode);
  }
}

TEST(RootDecode, BlendRemovesPositionNoiseAndKeepsKnownFrames) {
  FeatureMatrix clean = walk(), noisy = clean;
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0, 0.03f);  // 3 cm of noise on the absolute channel only
  for (int k = 0; k < kK; ++k)
    for (int a = 0; a < 3; ++a) noisy(k, kP + a) += n(rng);
  FeatureMatrix blended = noisy, integrated = noisy;
  decode_root(blended, kJ, RootDecode::kBlend, 0.05, 0);
  decode_root(integrated, kJ, RootDecode::kVelocity, 0.05, 0);
  std::printf("mean root accel (m/frame^2): clean %.5f, noisy %.5f, blend %.5f, velocity %.5f\n",
              mean_accel(clean), mean_accel(noisy), mean_accel(blended), mean_accel(integrated));
  EXPECT_LT(mean_accel(blended), 0.1 * mean_accel(noisy));
  // The blend stays near the true path (noise averages out); integration from a noisy first
  // frame is off by that frame's noise everywhere.
  double err = 0;
  for (int k = 0; k < kK; ++k) err += std::abs(blended(k, kP) - clean(k, kP));
  EXPECT_LT(err / kK, 0.02);
  // Known frames: the first 75 are given and kept; the velocity decoder anchors at the last.
  FeatureMatrix known = noisy;
  decode_root(known, kJ, RootDecode::kBlend, 0.05, 75);
  for (int k = 0; k < 75; ++k) EXPECT_NEAR(known(k, kP), noisy(k, kP), 5e-3) << k;
  FeatureMatrix anchored = noisy;
  decode_root(anchored, kJ, RootDecode::kVelocity, 0.05, 75);
  EXPECT_EQ(anchored(74, kP), noisy(74, kP));
  EXPECT_NEAR(anchored(100, kP), noisy(74, kP) + 26 * 0.02f, 1e-4);
}

TEST(RootDecode, BlendLeavesKnownFramesAtTheDisplacementsVelocity) {
  // The absolute channel of the new frames 5 cm off the path (the network's two root channels
  // disagree), the displacement consistent with the known walk: without easing, the pinned
  // known frames make the least-squares correction start with a slope at once.
  FeatureMatrix f = walk();
  for (int k = 75; k < kK; ++k) f(k, kP + 2) += 0.05f;
  auto velocity_step = [](const FeatureMatrix& g, int a) {  // change of velocity at the join
    return (g(75, kP + a) - g(74, kP + a)) - (g(74, kP + a) - g(73, kP + a));
  };
  FeatureMatrix sharp = f, eased = f;
  decode_root(sharp, kJ, RootDecode::kBlend, 0.05, 75, 0);
  decode_root(eased, kJ, RootDecode::kBlend, 0.05, 75, 15);
  std::printf("velocity change at the join (m/frame): z sharp %.5f, eased %.6f\n",
              velocity_step(sharp, 2), velocity_step(eased, 2));
  EXPECT_GT(std::abs(velocity_step(sharp, 2)), 2e-3);
  // Eased: the first new frame moves by the displacement (the walk's 0.02 m in x, its sway in
  // z) within the smootherstep's first value, 10/15^3 of the correction.
  EXPECT_LT(std::abs(velocity_step(eased, 2)), 2e-4);
  EXPECT_LT(std::abs(velocity_step(eased, 0)), 1e-5);
  // After the easing the two decodes agree: the path still reaches the blend's solution.
  for (int k = 90; k < kK; ++k) EXPECT_NEAR(eased(k, kP + 2), sharp(k, kP + 2), 1e-6) << k;
  // The known frames are kept.
  for (int k = 0; k < 75; ++k) EXPECT_NEAR(eased(k, kP + 2), f(k, kP + 2), 1e-3) << k;
}

TEST(RootDecode, DriftEndsOnTheAbsoluteChannelAndBendsOnceARound) {
  // The absolute channel of the new frames 5 cm off the path in z with 1 cm of frame-to-frame
  // noise, the displacement consistent with the known walk.
  FeatureMatrix f = walk();
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0, 0.01f);
  for (int k = 75; k < kK; ++k) f(k, kP + 2) += 0.05f + n(rng);
  FeatureMatrix d = f;
  decode_root(d, kJ, RootDecode::kDrift, 0.05, 75);
  const FeatureMatrix clean = walk();
  // Known frames kept; the first new frame moves by the displacement (the correction starts
  // with zero value, slope and curvature: 10 / 75^3 of it at the first frame).
  for (int k = 0; k < 75; ++k) EXPECT_EQ(d(k, kP + 2), f(k, kP + 2)) << k;
  EXPECT_NEAR(d(75, kP + 2) - d(74, kP + 2), clean(75, kP + 2) - clean(74, kP + 2), 1e-5);
  EXPECT_NEAR(d(75, kP) - d(74, kP), 0.02, 1e-5);
  // The last frame: the path plus the absolute channel's mean offset over the last 15 frames
  // (5 cm, within the noise's mean over 15 frames: 3 sigma = 0.8 cm).
  EXPECT_NEAR(d(kK - 1, kP + 2) - clean(kK - 1, kP + 2), 0.05, 0.008);
  // One smooth bend: the correction's acceleration stays under 5.77 x 5.8 cm / 74^2 a frame^2
  // (the smootherstep's peak); the blend follows the channel's noise.
  double worst = 0;
  for (int k = 76; k + 1 < kK; ++k) {
    auto acc = [&](const FeatureMatrix& g) {
      return g(k + 1, kP + 2) - 2 * g(k, kP + 2) + g(k - 1, kP + 2);
    };
    worst = std::max(worst, std::abs(double(acc(d) - acc(clean))));
  }
  EXPECT_LT(worst, 5.77 * 0.058 / (74.0 * 74.0));
  FeatureMatrix b = f;
  decode_root(b, kJ, RootDecode::kBlend, 0.05, 75, 15);
  // Mean acceleration over the clean path's (m/frame^2, this test: drift 1.4e-5, blend 1.6e-4).
  const double c = mean_accel(clean);
  std::printf("excess root accel (m/frame^2): drift %.2g, blend %.2g\n", mean_accel(d) - c,
              mean_accel(b) - c);
  EXPECT_GT(mean_accel(b) - c, 5 * (mean_accel(d) - c));
}

}  // namespace
}  // namespace sa
