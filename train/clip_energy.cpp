#include "train/clip_energy.h"

#include <torch/torch.h>

#include <algorithm>

#include "data/motion/joint_sets.h"
#include "model/condition_encoder.h"
#include "train/clip_dataset.h"

namespace sa {

std::vector<int> arm_joints(const Skeleton& skeleton,
                            const std::map<std::string, std::string>& mirror_pairs) {
  const JointSets js = joint_sets(skeleton, mirror_pairs);
  std::vector<int> children(skeleton.size(), 0), out;
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.parents[j] >= 0) ++children[skeleton.parents[j]];
  for (int hand : js.hand) {
    out.push_back(hand);  // its fingers, if any, are its other children
    for (int j = skeleton.parents[hand]; j >= 0 && children[j] <= 1; j = skeleton.parents[j])
      out.push_back(j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

at::Tensor energy_channel_weights(const Skeleton& skeleton, const at::Tensor& std,
                                  const std::map<std::string, std::string>& mirror_pairs) {
  const at::Tensor s = std.reshape({-1}).to(torch::kFloat32);
  at::Tensor w = torch::zeros_like(s);
  for (int j : arm_joints(skeleton, mirror_pairs))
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
