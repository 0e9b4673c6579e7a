// World placement of the two people (paper appendix "Global Spatial Information
// Calculation"): each person is generated in a canonical frame (the window starts at the
// origin facing +X, Y up) carried by a yaw about +Y and a horizontal shift. 2-D top-view
// coordinates (u, v) are world (x = u, z = -v), so a yaw alpha faces (cos alpha, sin alpha).
#pragma once

#include <Eigen/Geometry>

#include "data/motion/motion.h"
#include "scene/signals.h"

namespace sa {

struct Placement {
  double yaw = 0;  // radians about +Y
  Eigen::Vector3d shift =
      Eigen::Vector3d::Zero();  // world position of the canonical origin (y = 0)

  Eigen::Vector3d to_world(const Eigen::Vector3d& canonical) const;
  Eigen::Vector3d to_canonical(const Eigen::Vector3d& world) const;
  // A world direction in the canonical frame (rotation only).
  Eigen::Vector3d direction_to_canonical(const Eigen::Vector3d& world) const;
};

struct TopView {
  double u = 0, v = 0, alpha = 0;  // position and facing on the floor plane
};

// p_II = p_I + d [cos(alpha_I + theta), sin(alpha_I + theta)], alpha_II = alpha_I + theta + pi -
// phi.
TopView place_partner(const TopView& first, double theta, double phi, double distance);

Placement placement_of(const TopView& t);

// place_partner's inverse: the theta, phi (radians, wrapped to (-pi, pi]) and distance that put
// `second` where it stands from `first`.
struct RelativePlacement {
  double theta = 0, phi = 0, distance = 0;
};
RelativePlacement relative_placement(const TopView& first, const TopView& second);

// A person's place and facing on the floor at frame f (`forward_local`: the body's rest facing).
TopView top_view_at(const Motion& m, int f, const Eigen::Vector3d& forward_local);
// The layout (degrees, metres) that puts two people where they stood at their first frames: a
// test session generated as its people stood (infer.data_layout).
Layout layout_as_they_stood(const Motion& a, const Motion& b, const Eigen::Vector3d& forward_local);

}  // namespace sa
