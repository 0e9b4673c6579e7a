// The head and its neck, and the head's facing in its own frame, as the director steers it
// (infer/projection.h) and `evaluate` reads it (eval/interaction.h, eval/constraint_errors.h): one
// definition for both.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

// The joints from the root's child to `head`, root-most first.
std::vector<int> head_chain(const Skeleton& skeleton, int head);

// Which joints of a head chain (root's child first, the head last) are the neck: those whose
// name has the word "neck" (data/motion/joint_names.h: Neck, neck_01, b_neck0, Bip01 Neck);
// with none so named, on a chain of three or more, the joint below the head. The chain's first
// joint (the one above the hips) is the spine's, and the head is neither.
std::vector<bool> neck_joints(const Skeleton& skeleton, const std::vector<int>& chain);

// The head's facing in its own frame on the mean pose of `mean` ([D] de-normalised feature
// means: a checkpoint's or a store's): the body's rest forward `forward_local` seen from the
// head when every joint from the root's child to the head holds its mean rotation,
// R_chain^T forward. Where the data's heads look level, a rig whose head bone is tilted at rest
// has its facing tilted as much (the quickstart's rig: 0.6 degrees; the PyMO walk rig under a
// retargeted corpus: 8 degrees down). Unit length; forward_local when the mean is too short.
Eigen::Vector3d neutral_head_axis(const Skeleton& skeleton, int head,
                                  const std::vector<float>& mean,
                                  const Eigen::Vector3d& forward_local);

// The head's facing in its own frame that a drawing shows (the video's, the viewer's and the
// glTF's nose and gaze ray): `given` (the generator's head axis) made unit where set, else the
// body's rest forward (motion_ops.h skeleton_forward).
Eigen::Vector3d drawn_head_axis(const Skeleton& skeleton,
                                const std::optional<Eigen::Vector3d>& given);

}  // namespace sa
