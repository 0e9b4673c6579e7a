// The hands' gesture peaks on hand-made heights (eval/gesture_peaks.h).
#include "eval/gesture_peaks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sa::eval {
namespace {

// A raised-cosine bump of `amplitude`, `width` s wide, centred at `at`.
double bump(double t, double at, double width, double amplitude) {
  const double u = (t - at) / (width / 2);
  return std::abs(u) < 1 ? amplitude * 0.5 * (1 + std::cos(M_PI * u)) : 0.0;
}

std::vector<double> speeds(const std::vector<double>& h, double fps) {
  std::vector<double> v;
  for (size_t f = 1; f < h.size(); ++f) v.push_back(std::abs(h[f] - h[f - 1]) * fps);
  return v;
}

// 12 s at 30 fps resting at 0.1 m: full rises of 0.4 m at 2 and 5 s, a half rise of 0.2 m at
// 8 s, a 1-cm twitch at 10 s (rest motion), and at 11 s a 0.3-m rise 0.3 s after a 0.1-m one
// (one peak: the larger, within half a second).
TEST(GesturePeaks, FindsEachRiseItsHeightAndItsSpeed) {
  const double fps = 30;
  std::vector<double> h;
  for (int f = 0; f < 12 * 30 + 15; ++f) {
    const double t = f / fps;
    h.push_back(0.1 + bump(t, 2, 0.9, 0.4) + bump(t, 5, 0.9, 0.4) + bump(t, 8, 0.9, 0.2) +
                bump(t, 10, 0.9, 0.01) + bump(t, 10.7, 0.6, 0.1) + bump(t, 11, 0.9, 0.3));
  }
  const auto v = speeds(h, fps);
  const auto p = hand_peaks(h, v, fps);
  ASSERT_EQ(p.size(), 4u);
  const double amplitudes[] = {0.4, 0.4, 0.2, 0.3};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p[i].amplitude, amplitudes[i], 1e-9) << i;
  // A bump's fastest rise: amplitude * pi / width, sampled at 30 fps.
  EXPECT_NEAR(p[0].speed, 0.4 * M_PI / 0.9, 0.02);
  EXPECT_NEAR(p[2].speed, 0.2 * M_PI / 0.9, 0.01);

  // Summed over two such takes, 12.5 s each; full against a real median of 0.4 m (0.32 m).
  GesturePeaks g;
  g.peaks = p;
  g.peaks.insert(g.peaks.end(), p.begin(), p.end());
  g.seconds = 2 * h.size() / fps;
  auto s = g.summary(0.4);
  EXPECT_EQ(s["count"].get<int>(), 8);
  EXPECT_NEAR(s["per_minute"].get<double>(), 8 / (25.0 / 60), 1e-9);
  EXPECT_NEAR(s["full_threshold"].get<double>(), 0.32, 1e-12);
  EXPECT_NEAR(s["full_per_minute"].get<double>(), 4 / (25.0 / 60), 1e-9);
  EXPECT_NEAR(s["amplitude_p50"].get<double>(), 0.35, 1e-9);
  // Its own median when there is no reference: 0.8 * 0.35 = 0.28, so the 0.3-m rises count too.
  EXPECT_NEAR(g.summary(0)["full_per_minute"].get<double>(), 6 / (25.0 / 60), 1e-9);
  // Ratios against a real summary; null against a real 0.
  nlohmann::json real = s;
  real["per_minute"] = 2 * s["per_minute"].get<double>();
  real["speed_p50"] = 0.0;
  add_peak_ratios(s, real);
  EXPECT_NEAR(s["per_minute_ratio_to_real"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(s["amplitude_p50_ratio_to_real"].get<double>(), 1.0, 1e-12);
  EXPECT_TRUE(s["speed_p50_ratio_to_real"].is_null());
  // Nothing to find in a still take.
  EXPECT_TRUE(hand_peaks(std::vector<double>(100, 0.3), std::vector<double>(99, 0.0), fps).empty());
}

}  // namespace
}  // namespace sa::eval
