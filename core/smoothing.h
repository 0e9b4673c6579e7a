// Easing and smoothing curves shared by the generator, the metrics and the synthetic corpus.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace sa {

// 3u² - 2u³ of u clamped to [0, 1]: 0 -> 1 with zero slope at both ends.
inline double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// A Gaussian low-pass over samples (sigma in samples; the kernel cut at 3 sigma, the ends
// repeated, each output the kernel's normalised sum); sigma <= 0 returns `v`.
inline std::vector<double> gaussian_smooth(const std::vector<double>& v, double sigma) {
  if (sigma <= 0 || v.size() < 2) return v;
  const int n = static_cast<int>(v.size()), r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * r + 1);
  for (int i = -r; i <= r; ++i) kernel[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
  std::vector<double> out(n);
  for (int f = 0; f < n; ++f) {
    double sum = 0, wsum = 0;
    for (int i = -r; i <= r; ++i) {
      sum += kernel[i + r] * v[std::clamp(f + i, 0, n - 1)];
      wsum += kernel[i + r];
    }
    out[f] = sum / wsum;
  }
  return out;
}

}  // namespace sa
