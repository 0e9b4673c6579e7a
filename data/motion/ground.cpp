#include "data/motion/ground.h"

#include <algorithm>

namespace sa {

std::vector<int> foot_point_joints(const Skeleton& s, const std::vector<int>& feet) {
  const int J = s.size();
  std::vector<bool> below(J, false);  // a foot or a joint under one (parents come first)
  std::vector<int> out;
  for (int j = 0; j < J; ++j) {
    const int p = s.parents[j];
    below[j] = std::find(feet.begin(), feet.end(), j) != feet.end() || (p >= 0 && below[p]);
    if (below[j]) out.push_back(j);
  }
  return out;
}

std::vector<double> lowest_foot_points(const Motion& motion, const std::vector<int>& feet) {
  const Skeleton& s = motion.skeleton;
  const int J = s.size();
  const std::vector<int> points = foot_point_joints(s, feet);
  const std::vector<Eigen::Vector3d> pos = world_positions(motion);
  const std::vector<Eigen::Quaterniond> rot = world_rotations(motion);
  std::vector<double> out(motion.frames, 0.0);
  for (int f = 0; f < motion.frames; ++f) {
    double low = 1e300;
    for (int j : points) {
      const Eigen::Vector3d& p = pos[size_t(f) * J + j];
      low = std::min(low, p.y());
      if (j < int(s.end_sites.size()) && s.end_sites[j])
        low = std::min(low, (p + rot[size_t(f) * J + j] * *s.end_sites[j]).y());
    }
    out[f] = low;
  }
  return out;
}

std::vector<double> floor_lift(const std::vector<double>& lowest, double floor, int ease) {
  const int n = static_cast<int>(lowest.size());
  std::vector<double> sink(n), widened(n), out(n, 0.0);
  for (int f = 0; f < n; ++f) sink[f] = std::max(0.0, floor - lowest[f]);
  if (ease <= 0) return sink;
  for (int f = 0; f < n; ++f) {
    double m = 0;
    for (int k = std::max(0, f - ease); k <= std::min(n - 1, f + ease); ++k)
      m = std::max(m, sink[k]);
    widened[f] = m;
  }
  // The mean over the window, each end's frame repeated past the motion's ends: every frame in
  // a window of frame f has widened >= sink[f], so the mean is too.
  for (int f = 0; f < n; ++f) {
    double sum = 0;
    for (int k = f - ease; k <= f + ease; ++k) sum += widened[std::clamp(k, 0, n - 1)];
    out[f] = sum / (2 * ease + 1);
  }
  return out;
}

GroundReport keep_feet_above_floor(Motion& motion, const std::vector<int>& feet, double floor,
                                   int ease) {
  const std::vector<double> lift = floor_lift(lowest_foot_points(motion, feet), floor, ease);
  GroundReport r;
  for (int f = 0; f < motion.frames; ++f) {
    if (lift[f] <= 0) continue;
    motion.root_positions[f].y() += lift[f];
    ++r.frames_lifted;
    r.max_lift = std::max(r.max_lift, lift[f]);
  }
  return r;
}

}  // namespace sa
