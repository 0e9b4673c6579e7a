#include "data/audio/wavlm/relative_position_bias.h"

#include <torch/torch.h>

#include <cmath>

namespace sa {

at::Tensor relative_position_buckets(int64_t query_len, int64_t key_len, int64_t num_buckets,
                                     int64_t max_distance) {
  auto q = torch::arange(query_len, torch::kLong).unsqueeze(1);
  auto k = torch::arange(key_len, torch::kLong).unsqueeze(0);
  auto rel = k - q;
  const int64_t half = num_buckets / 2, max_exact = half / 2;
  auto buckets = (rel > 0).to(torch::kLong) * half;
  auto dist = rel.abs();
  auto large = (torch::log(dist.to(torch::kFloat32) / max_exact) /
                std::log(double(max_distance) / max_exact) * (half - max_exact))
                   .to(torch::kLong) +
               max_exact;
  large = torch::clamp_max(large, half - 1);
  return buckets + torch::where(dist < max_exact, dist, large);
}

int64_t relative_position_bucket(int64_t offset, int64_t num_buckets, int64_t max_distance) {
  const int64_t half = num_buckets / 2, max_exact = half / 2;
  int64_t base = offset > 0 ? half : 0;
  int64_t dist = std::abs(offset);
  if (dist < max_exact) return base + dist;
  double scaled = std::log(double(dist) / max_exact) / std::log(double(max_distance) / max_exact) *
                  (half - max_exact);
  return base +
         std::min<int64_t>(max_exact + static_cast<int64_t>(static_cast<float>(scaled)), half - 1);
}

at::Tensor relative_position_gate(const at::Tensor& proj, const at::Tensor& c) {
  auto sizes = proj.sizes().vec();
  sizes.back() = 2;
  sizes.push_back(4);
  auto gates = torch::sigmoid(proj.view(sizes).sum(-1));  // [B, H, T, 2]
  auto a = gates.narrow(-1, 0, 1), b = gates.narrow(-1, 1, 1);
  return a * (b * c - 1.0) + 2.0;
}

}  // namespace sa
