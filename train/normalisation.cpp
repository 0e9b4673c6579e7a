#include "train/normalisation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sa {

std::vector<float> normalisation_std(const std::vector<float>& raw, const std::string& mode,
                                     double floor) {
  const size_t D = raw.size();
  if (D < 6 || (D - 6) % 3 != 0)
    throw std::invalid_argument("normalisation_std: expected 3J + 6 dimensions, got " +
                                std::to_string(D));
  const size_t R = D - 6;  // rotation channels
  std::vector<float> out = raw;
  if (mode == "dim") return out;
  if (mode == "group") {
    for (size_t j = 0; j < R; j += 3) {
      double ms = 0;
      for (size_t k = 0; k < 3; ++k) ms += double(raw[j + k]) * raw[j + k];
      float s = static_cast<float>(std::sqrt(ms / 3));
      for (size_t k = 0; k < 3; ++k) out[j + k] = std::max(s, 1e-4f);
    }
    return out;
  }
  if (mode == "floor") {
    auto floor_range = [&](size_t from, size_t to) {
      double mean = 0;
      for (size_t d = from; d < to; ++d) mean += raw[d];
      mean /= double(to - from);
      for (size_t d = from; d < to; ++d)
        out[d] = std::max(out[d], static_cast<float>(floor * mean));
    };
    if (R > 0) floor_range(0, R);
    floor_range(R, R + 3);
    floor_range(R + 3, R + 6);
    return out;
  }
  throw std::invalid_argument("train.normalisation: expected dim|group|floor, got '" + mode + "'");
}

}  // namespace sa
