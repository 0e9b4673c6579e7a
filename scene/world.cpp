#include "scene/world.h"

#include <cmath>

#include "data/motion/motion_ops.h"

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

namespace {
double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

RelativePlacement relative_placement(const TopView& first, const TopView& second) {
  RelativePlacement r;
  const double du = second.u - first.u, dv = second.v - first.v;
  r.distance = std::hypot(du, dv);
  r.theta = r.distance > 0 ? wrap_angle(std::atan2(dv, du) - first.alpha) : 0.0;
  r.phi = wrap_angle(first.alpha + r.theta + M_PI - second.alpha);
  return r;
}

TopView top_view_at(const Motion& m, int f, const Eigen::Vector3d& forward_local) {
  const Eigen::Vector3d& root = m.root_positions[f];
  return {root.x(), -root.z(), heading(m, f, forward_local)};
}

Layout layout_as_they_stood(const Motion& a, const Motion& b,
                            const Eigen::Vector3d& forward_local) {
  const RelativePlacement r =
      relative_placement(top_view_at(a, 0, forward_local), top_view_at(b, 0, forward_local));
  return Layout{r.theta * 180 / M_PI, r.phi * 180 / M_PI, r.distance};
}

Placement placement_of(const TopView& t) {
  Placement p;
  p.yaw = t.alpha;
  p.shift = Eigen::Vector3d(t.u, 0.0, -t.v);
  return p;
}

}  // namespace sa
