// The motion metrics every table names, in their order: metrics.json's keys, the titles of
// metrics.md, the HTML report and the sweep's report, and which of them need two people with
// motion (a one-person session, as Photoreal's, has them "n/a").
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

namespace sa::eval {

struct MetricName {
  const char* key;       // metrics.json, report.csv
  const char* title;     // metrics.md and the HTML report (arrow: the better direction)
  const char* plain;     // ASCII, for the sweep's plot and report.md
  bool dyadic;           // needs both people's motion
  bool clip_mean;        // a mean of per-clip values (else a distance between sets)
  bool vs_real = false;  // reported with its ratio to the real row's (`ratio_to_real`)
};

inline constexpr MetricName kMotionMetrics[] = {
    {"fgd", "FGD ↓", "FGD (lower)", false, false},
    {"beat_align", "BeatAlign ↑", "BeatAlign (higher)", false, true},
    {"fdd", "FDD ↓", "FDD (lower)", true, false},
    {"dmss", "DMSS ↑", "DMSS (higher)", true, true},
    {"div_k", "Div_k (rad²)", "Div_k rad2", false, true},
    {"div_kinetic", "Div_kinetic", "Div_kinetic", false, true},
    {"foot_skate", "foot skate (m/s) ↓", "foot skate m/s (lower)", false, true},
    {"speed", "speed (m/s)", "speed m/s (x real)", false, true, true},
    {"accel", "accel (m/s²)", "accel m/s2 (x real)", false, true, true},
    {"jerk", "jerk (m/s³)", "jerk m/s3 (x real)", false, true, true}};

inline constexpr int kMotionMetricCount = sizeof(kMotionMetrics) / sizeof(kMotionMetrics[0]);

inline const MetricName* find_metric(std::string_view key) {
  for (const MetricName& m : kMotionMetrics)
    if (key == m.key) return &m;
  return nullptr;
}

// A metric's value as the tables print it: three decimals, four where it is below 0.1 (Div_k
// in rad² is a few thousandths), scientific below 0.001, 0 below 1e-6 (the real row's FDD
// against itself is 3e-10 of rounding).
inline std::string metric_number(double v) {
  const double a = std::abs(v);
  if (a < 1e-6 || a >= 0.1) return fmt::format("{:.3f}", a < 1e-6 ? 0.0 : v);  // rounding noise
  if (a >= 0.001) return fmt::format("{:.4f}", v);
  return fmt::format("{:.2e}", v);
}

}  // namespace sa::eval
