// Motion features as in the paper's appendix "Data Process": per frame, each joint's local
// rotation as an exponential map (J x 3, root first, skeleton order), the root's absolute
// position (3) and its displacement since the previous frame (3), then, for skeletons whose
// other joints translate (skeleton.translated, data/motion/feature_rig.h), each such joint's local
// translation (3 each): D = 3J + 6 + 3T, in metres.
#pragma once

#include <optional>

#include "data/feature_matrix.h"
#include "data/motion/motion.h"

namespace sa {

inline int feature_dim(int joints, int translated = 0) { return 3 * joints + 6 + 3 * translated; }
inline int feature_dim(const Skeleton& s) {
  return feature_dim(s.size(), static_cast<int>(s.translated.size()));
}

// features: [frames, D]. `previous_root` is the root position of the frame before the first
// (its velocity is zero when absent).
FeatureMatrix motion_to_features(const Motion& motion,
                                 const std::optional<Eigen::Vector3d>& previous_root = {});

// The motion that `features` [frames, D] encode on `skeleton` (velocity is redundant and
// ignored: the absolute root position is used).
Motion features_to_motion(const FeatureMatrix& features, const Skeleton& skeleton, double fps);

}  // namespace sa
