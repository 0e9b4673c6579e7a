#include "data/motion/fk_torch.h"

#include <torch/torch.h>

namespace sa {

at::Tensor expmap_to_matrix_t(const at::Tensor& v) {
  auto theta2 = (v * v).sum(-1, true);  // [..., 1]
  auto small = theta2 < 1e-8;
  auto theta2_safe = torch::where(small, torch::ones_like(theta2), theta2);
  auto theta = theta2_safe.sqrt();
  // sin(t)/t and (1 - cos t)/t^2 with their Taylor series near 0.
  auto a = torch::where(small, 1 - theta2 / 6, torch::sin(theta) / theta);
  auto b = torch::where(small, 0.5 - theta2 / 24, (1 - torch::cos(theta)) / theta2_safe);
  auto x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  auto zero = torch::zeros_like(x);
  // K = [v]_x, R = I + a K + b K^2.
  std::vector<int64_t> shape = v.sizes().vec();
  shape.back() = 3;
  shape.push_back(3);
  auto Km = torch::stack({zero, -z, y, z, zero, -x, -y, x, zero}, -1).view(shape);
  auto eye = torch::eye(3, v.options()).expand(shape);
  auto a3 = a.unsqueeze(-1), b3 = b.unsqueeze(-1);
  return eye + a3 * Km + b3 * torch::matmul(Km, Km);
}

FkResult forward_kinematics(const at::Tensor& features, const Skeleton& skeleton) {
  const int64_t J = skeleton.size(), T = static_cast<int64_t>(skeleton.translated.size());
  TORCH_CHECK(features.dim() == 3 && features.size(2) == 3 * J + 6 + 3 * T,
              "forward_kinematics: features must be [B, K, 3J+6+3T] with J=", J, ", T=", T,
              ", got ", features.sizes());
  const int64_t B = features.size(0), K = features.size(1);
  auto rot = expmap_to_matrix_t(features.narrow(2, 0, 3 * J).reshape({B, K, J, 3}));
  auto root = features.narrow(2, 3 * J, 3);
  std::vector<float> off(static_cast<size_t>(J) * 3);
  for (int64_t j = 0; j < J; ++j) {
    for (int k = 0; k < 3; ++k) off[j * 3 + k] = static_cast<float>(skeleton.offsets[j][k]);
  }
  auto offsets =
      torch::from_blob(off.data(), {J, 3}, torch::kFloat32).clone().to(features.options());
  std::vector<int64_t> slot(J, -1);
  for (int64_t t = 0; t < T; ++t) slot[skeleton.translated[t]] = t;
  std::vector<at::Tensor> world_rot(J), world_pos(J);
  for (int64_t j = 0; j < J; ++j) {
    int p = skeleton.parents[j];
    auto r = rot.select(2, j);
    if (p < 0) {
      world_rot[j] = r;
      world_pos[j] = root;
    } else {
      world_rot[j] = torch::matmul(world_rot[p], r);
      if (slot[j] < 0) {
        world_pos[j] = world_pos[p] + torch::matmul(world_rot[p], offsets[j]);
      } else {  // the joint's translation columns replace its offset
        auto t = features.narrow(2, 3 * J + 6 + 3 * slot[j], 3).unsqueeze(-1);  // [B, K, 3, 1]
        world_pos[j] = world_pos[p] + torch::matmul(world_rot[p], t).squeeze(-1);
      }
    }
  }
  return {torch::stack(world_pos, 2), torch::stack(world_rot, 2)};
}

}  // namespace sa
