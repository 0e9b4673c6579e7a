#include "data/motion/features.h"

#include <fmt/format.h>

#include <stdexcept>

namespace sa {

FeatureMatrix motion_to_features(const Motion& m,
                                 const std::optional<Eigen::Vector3d>& previous_root) {
  const int J = m.joints();
  const int T = m.translated_count();
  FeatureMatrix out(m.frames, feature_dim(m.skeleton));
  for (int f = 0; f < m.frames; ++f) {
    float* row = out.row(f).data();
    for (int j = 0; j < J; ++j) {
      Eigen::Vector3d e = quat_log(m.rot(f, j));
      row[3 * j] = static_cast<float>(e.x());
      row[3 * j + 1] = static_cast<float>(e.y());
      row[3 * j + 2] = static_cast<float>(e.z());
    }
    const Eigen::Vector3d& p = m.root_positions[f];
    Eigen::Vector3d prev = f > 0 ? m.root_positions[f - 1] : previous_root.value_or(p);
    Eigen::Vector3d vel = p - prev;
    for (int k = 0; k < 3; ++k) {
      row[3 * J + k] = static_cast<float>(p[k]);
      row[3 * J + 3 + k] = static_cast<float>(vel[k]);
    }
    for (int t = 0; t < T; ++t) {
      const Eigen::Vector3d& tr = m.translation(f, t);
      for (int k = 0; k < 3; ++k) row[3 * J + 6 + 3 * t + k] = static_cast<float>(tr[k]);
    }
  }
  return out;
}

Motion features_to_motion(const FeatureMatrix& features, const Skeleton& skeleton, double fps) {
  const int J = skeleton.size();
  const int T = static_cast<int>(skeleton.translated.size());
  if (features.cols() != feature_dim(skeleton)) {
    throw std::invalid_argument(fmt::format("features have {} columns, the skeleton needs {}",
                                            features.cols(), feature_dim(skeleton)));
  }
  Motion m;
  m.skeleton = skeleton;
  m.fps = fps;
  m.frames = static_cast<int>(features.rows());
  m.rotations.resize(static_cast<size_t>(m.frames) * J);
  m.root_positions.resize(m.frames);
  m.translations.resize(static_cast<size_t>(m.frames) * T);
  for (int f = 0; f < m.frames; ++f) {
    const float* row = features.row(f).data();
    for (int j = 0; j < J; ++j) {
      m.rot(f, j) = quat_exp(Eigen::Vector3d(row[3 * j], row[3 * j + 1], row[3 * j + 2]));
    }
    m.root_positions[f] = Eigen::Vector3d(row[3 * J], row[3 * J + 1], row[3 * J + 2]);
    for (int t = 0; t < T; ++t) {
      const float* c = row + 3 * J + 6 + 3 * t;
      m.translation(f, t) = Eigen::Vector3d(c[0], c[1], c[2]);
    }
  }
  return m;
}

}  // namespace sa
