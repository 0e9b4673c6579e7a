#include "data/motion/motion_ops.h"

#include <cmath>

namespace sa {

Motion resample(const Motion& m, double fps) {
  Motion out;
  out.skeleton = m.skeleton;
  out.fps = fps;
  const int J = m.joints();
  double duration = (m.frames - 1) / m.fps;
  out.frames = static_cast<int>(std::floor(duration * fps + 1e-6)) + 1;
  out.rotations.resize(static_cast<size_t>(out.frames) * J);
  out.root_positions.resize(out.frames);
  const int T = m.translated_count();
  out.translations.resize(static_cast<size_t>(out.frames) * T);
  for (int i = 0; i < out.frames; ++i) {
    double t = i * m.fps / fps;
    int k = std::min(static_cast<int>(std::floor(t + 1e-9)), m.frames - 1);
    double a = std::clamp(t - k, 0.0, 1.0);
    int k1 = std::min(k + 1, m.frames - 1);
    if (a < 1e-9) {
      for (int j = 0; j < J; ++j) out.rot(i, j) = m.rot(k, j);
      out.root_positions[i] = m.root_positions[k];
      for (int q = 0; q < T; ++q) out.translation(i, q) = m.translation(k, q);
      continue;
    }
    for (int j = 0; j < J; ++j) out.rot(i, j) = quat_slerp(m.rot(k, j), m.rot(k1, j), a);
    out.root_positions[i] = (1 - a) * m.root_positions[k] + a * m.root_positions[k1];
    for (int q = 0; q < T; ++q)
      out.translation(i, q) = (1 - a) * m.translation(k, q) + a * m.translation(k1, q);
  }
  return out;
}

Eigen::Vector3d skeleton_forward(const Skeleton& s,
                                 const std::vector<std::pair<int, int>>& left_right_pairs) {
  std::vector<Eigen::Vector3d> rest = rest_positions(s);
  Eigen::Vector3d left = Eigen::Vector3d::Zero();
  for (auto [l, r] : left_right_pairs) left += rest[l] - rest[r];
  left.y() = 0;
  if (left.norm() < 1e-9) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d forward = left.normalized().cross(Eigen::Vector3d::UnitY());
  return forward.normalized();
}

double heading(const Motion& m, int f, const Eigen::Vector3d& forward_local) {
  Eigen::Vector3d fw = m.rot(f, 0) * forward_local;
  return std::atan2(-fw.z(), fw.x());
}

void transform_motion(Motion& m, double yaw, const Eigen::Vector3d& shift) {
  Eigen::Quaterniond r = quat_from_yaw(yaw);
  for (int f = 0; f < m.frames; ++f) {
    m.rot(f, 0) = (r * m.rot(f, 0)).normalized();
    m.root_positions[f] = r * m.root_positions[f] + shift;
  }
}

void canonicalize(Motion& m, int ref, const Eigen::Vector3d& forward_local) {
  double yaw = -heading(m, ref, forward_local);
  Eigen::Vector3d p = quat_from_yaw(yaw) * m.root_positions[ref];
  transform_motion(m, yaw, Eigen::Vector3d(-p.x(), 0.0, -p.z()));
}

}  // namespace sa
