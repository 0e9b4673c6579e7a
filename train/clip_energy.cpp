#include "train/clip_energy.h"

#include <torch/torch.h>

#include <algorithm>

#include "data/motion/joint_sets.h"
#include "model/condition_encoder.h"
#include "train/clip_dataset.h"

namespace sa {

at::Tensor energy_channel_weights(const Skeleton& skeleton, const at::Tensor& std,
                                  const std::map<std::string, std::string>& mirror_pairs) {
  const at::Tensor s = std.reshape({-1}).to(torch::kFloat32);
  at::Tensor w = torch::zeros_like(s);
  for (int j : joint_sets(skeleton, mirror_pairs).upper)
    w.narrow(0, 3 * j, 3).copy_(s.narrow(0, 3 * j, 3));
  return w;
}

at::Tensor clip_energies(const ClipDataset& data, const std::vector<int64_t>& idx,
                         const at::Tensor& weights) {
  std::vector<at::Tensor> parts;
  for (size_t i = 0; i < idx.size(); i += 256) {
    std::vector<int64_t> chunk(idx.begin() + i, idx.begin() + std::min(idx.size(), i + 256));
    parts.push_back(motion_energy(data.batch(chunk).motion, weights));
  }
  return parts.empty() ? torch::zeros({0}) : torch::cat(parts);
}

}  // namespace sa
