// 95% intervals shared by the metrics (eval/README.md "Clips, intervals").
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <vector>

namespace sa::eval {

// The 2.5% and 97.5% percentiles of `v` (nearest rank), as [lo, hi]; null when empty.
inline nlohmann::json percentile_interval(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace sa::eval
