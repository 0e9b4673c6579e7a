// The pipeline's motion: a skeleton (names, parents, rest offsets) and per-frame local joint
// rotations plus the root's world position. Built from a Bvh and written back as one.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "data/bvh.h"
#include "data/rotations.h"

namespace sa {

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;  // -1 for the root; parents precede children
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::optional<Eigen::Vector3d>> end_sites;

  int size() const { return static_cast<int>(names.size()); }
  // The joint's index, or -1 when there is none of that name.
  int find(const std::string& name) const;
};

struct Motion {
  Skeleton skeleton;
  double fps = 30.0;
  int frames = 0;
  std::vector<Eigen::Quaterniond> rotations;    // [frames, J] local (joint to parent)
  std::vector<Eigen::Vector3d> root_positions;  // [frames] world root position, offset included

  int joints() const { return skeleton.size(); }
  Eigen::Quaterniond& rot(int f, int j) { return rotations[static_cast<size_t>(f) * joints() + j]; }
  const Eigen::Quaterniond& rot(int f, int j) const {
    return rotations[static_cast<size_t>(f) * joints() + j];
  }
};

// Converts channel values to rotations. A non-root joint's position channels, when present,
// replace its offset by their first frame's value (retargeted releases carry constant bone
// vectors there).
Motion bvh_to_motion(const Bvh& bvh);

// A BVH with 6 channels on the root (position then rotation) and 3 rotation channels on every
// other joint, all in `order`.
Bvh motion_to_bvh(const Motion& motion, const EulerOrder& order);

// The rotation order of a BVH's root (the first joint with three rotation channels), "ZXY"
// when none has them; used to keep the source's order when writing.
EulerOrder bvh_rotation_order(const Bvh& bvh);

// Multiplies offsets, end sites and root positions by `factor` (e.g. 0.01 for cm -> m).
void scale_motion(Motion& motion, double factor);

// Frames [start, start + count) of `motion`.
Motion slice_motion(const Motion& motion, int start, int count);

// World joint positions [frames, J] by forward kinematics (the pipeline's Eigen version;
// data/fk_torch.h is the differentiable one).
std::vector<Eigen::Vector3d> world_positions(const Motion& motion);
// World joint rotations [frames, J].
std::vector<Eigen::Quaterniond> world_rotations(const Motion& motion);
// Joint positions [J] of the rest pose (all rotations identity, root at its offset).
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton);

}  // namespace sa
