#include "eval/gesture_peaks.h"

#include <algorithm>
#include <cmath>

#include "eval/breakdown.h"

namespace sa::eval {

namespace {
constexpr double kWindowS = 0.5;        // a peak is the largest this long either side
constexpr double kMinAmplitude = 0.02;  // m: smaller rises are rest motion
constexpr double kBaseQuantile = 20;    // the hand's rest height: this percentile of its take
}  // namespace

std::vector<GesturePeak> hand_peaks(const std::vector<double>& height,
                                    const std::vector<double>& speed, double fps) {
  std::vector<GesturePeak> out;
  const int64_t F = static_cast<int64_t>(height.size());
  if (F < 3) return out;
  const double base = percentile(height, kBaseQuantile);
  const int64_t w = std::max<int64_t>(1, std::llround(kWindowS * fps));
  for (int64_t f = 0; f < F; ++f) {
    const double r = height[f] - base;
    if (r <= kMinAmplitude) continue;
    const int64_t lo = std::max<int64_t>(0, f - w), hi = std::min<int64_t>(F - 1, f + w);
    bool top = true;
    for (int64_t g = lo; g <= hi && top; ++g)
      top = g < f ? height[g] < height[f] : height[g] <= height[f];  // the first of equal tops
    if (!top) continue;
    double v = 0;
    for (int64_t g = lo; g < std::min<int64_t>(hi, static_cast<int64_t>(speed.size())); ++g)
      v = std::max(v, speed[g]);
    out.push_back({r, v});
  }
  return out;
}

void GesturePeaks::add(const Motion& take, const JointSets& sets) {
  if (take.frames < 3) return;
  const auto pos = world_positions(take);
  const int J = take.joints();
  for (int h : sets.hand) {
    std::vector<double> height(take.frames), speed(take.frames - 1);
    Eigen::Vector3d last;
    for (int f = 0; f < take.frames; ++f) {
      const Eigen::Vector3d rel =
          pos[static_cast<size_t>(f) * J + h] - pos[static_cast<size_t>(f) * J + sets.root];
      height[f] = rel.y();
      if (f > 0) speed[f - 1] = (rel - last).norm() * take.fps;
      last = rel;
    }
    auto p = hand_peaks(height, speed, take.fps);
    peaks.insert(peaks.end(), p.begin(), p.end());
  }
  seconds += take.frames / take.fps;
}

nlohmann::json GesturePeaks::summary(double reference_amplitude, double full_share) const {
  std::vector<double> amp, speed;
  for (const GesturePeak& p : peaks) amp.push_back(p.amplitude), speed.push_back(p.speed);
  const double minutes = seconds / 60, median = percentile(amp, 50);
  const double threshold = full_share * (reference_amplitude > 0 ? reference_amplitude : median);
  const auto full = std::count_if(amp.begin(), amp.end(), [&](double a) { return a >= threshold; });
  auto per_minute = [&](double n) {
    return minutes > 0 ? nlohmann::json(n / minutes) : nlohmann::json();
  };
  return {{"count", amp.size()},
          {"minutes", minutes},
          {"per_minute", per_minute(static_cast<double>(amp.size()))},
          {"amplitude_p25", percentile(amp, 25)},
          {"amplitude_p50", median},
          {"amplitude_p75", percentile(amp, 75)},
          {"speed_p50", percentile(speed, 50)},
          {"full_threshold", threshold},
          {"full_per_minute", per_minute(static_cast<double>(full))}};
}

void add_peak_ratios(nlohmann::json& system, const nlohmann::json& real) {
  for (const char* k : {"per_minute", "full_per_minute", "amplitude_p50", "speed_p50"}) {
    const bool known = system.contains(k) && system[k].is_number() && real.contains(k) &&
                       real[k].is_number() && real[k].get<double>() > 0;
    system[std::string(k) + "_ratio_to_real"] =
        known ? nlohmann::json(system[k].get<double>() / real[k].get<double>()) : nlohmann::json();
  }
}

}  // namespace sa::eval
