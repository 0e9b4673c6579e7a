// Differentiable forward kinematics in LibTorch, for guidance (gradients through head and
// root). Agrees with world_positions() in data/motion/motion.h.
#pragma once

#include <ATen/core/Tensor.h>

#include "data/motion/motion.h"

namespace sa {

// v: [..., 3] exponential maps -> [..., 3, 3] rotation matrices (Rodrigues; finite gradients
// at 0).
at::Tensor expmap_to_matrix_t(const at::Tensor& v);

struct FkResult {
  at::Tensor positions;  // [B, K, J, 3] world joint positions
  at::Tensor rotations;  // [B, K, J, 3, 3] world joint rotations
};

// features: [B, K, D] de-normalised motion features (data/motion/features.h) on `skeleton`, its
// translated joints' columns included.
FkResult forward_kinematics(const at::Tensor& features, const Skeleton& skeleton);

}  // namespace sa
