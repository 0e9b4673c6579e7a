// The vocabulary data/motion/, data/audio/ and data/dataset/ share: a per-frame feature matrix,
// one row per frame, row-major so that a row is one contiguous frame (motion features, audio
// features, a clip store's rows).
#pragma once

#include <Eigen/Core>

namespace sa {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace sa
