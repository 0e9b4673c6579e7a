#include "scene/world.h"

#include <cmath>

namespace sa {

Eigen::Vector3d Placement::to_world(const Eigen::Vector3d& c) const {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * c + shift;
}

Eigen::Vector3d Placement::to_canonical(const Eigen::Vector3d& w) const {
  return Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()) * (w - shift);
}

Eigen::Vector3d Placement::direction_to_canonical(const Eigen::Vector3d& w) const {
  return Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitY()) * w;
}

TopView place_partner(const TopView& first, double theta, double phi, double distance) {
  TopView t;
  t.u = first.u + distance * std::cos(first.alpha + theta);
  t.v = first.v + distance * std::sin(first.alpha + theta);
  t.alpha = first.alpha + theta + M_PI - phi;
  return t;
}

Placement placement_of(const TopView& t) {
  Placement p;
  p.yaw = t.alpha;
  p.shift = Eigen::Vector3d(t.u, 0.0, -t.v);
  return p;
}

}  // namespace sa
