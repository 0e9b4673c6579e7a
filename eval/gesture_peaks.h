// The hands' gesture peaks (eval/README.md "Gesture peaks"): how often a hand rises and how far.
// A pooled speed percentile cannot tell a stroke made half-way from a stroke not made; the
// peaks can. A hand's height over the root, less its 20th percentile over the person's take, has
// a peak where it is the largest within half a second on either side and above 2 cm; the peak's
// amplitude is that height and its speed the hand's largest speed (relative to the root) in the
// same second.
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "data/motion/joint_sets.h"
#include "data/motion/motion.h"

namespace sa::eval {

struct GesturePeak {
  double amplitude = 0;  // m over the hand's 20th-percentile height
  double speed = 0;      // m/s, the hand's largest relative to the root within the window
};

struct GesturePeaks {
  std::vector<GesturePeak> peaks;  // both hands, every take added
  double seconds = 0;              // the takes' length, summed (once per take, not per hand)
  // Both hands' peaks of one person's take, in the world's up axis (y).
  void add(const Motion& take, const JointSets& sets);
  // {"count", "minutes", "per_minute", "amplitude_p25", "amplitude_p50", "amplitude_p75",
  //  "speed_p50", "full_threshold", "full_per_minute"}: "full" peaks reach `full_share` of
  // `reference_amplitude` (the real motion's median; <= 0: this set's own median).
  nlohmann::json summary(double reference_amplitude, double full_share = 0.8) const;
};

// Adds KEY_ratio_to_real beside `system`'s per_minute, full_per_minute, amplitude_p50 and
// speed_p50 (a summary), from `real`'s (null where the real one is 0 or null).
void add_peak_ratios(nlohmann::json& system, const nlohmann::json& real);

// One hand's peaks: `height` [F] over the root (m), `speed` [F - 1] relative to it (m/s).
std::vector<GesturePeak> hand_peaks(const std::vector<double>& height,
                                    const std::vector<double>& speed, double fps);

}  // namespace sa::eval
