// The pipeline's motion: a skeleton (names, parents, rest offsets) and per-frame local joint
// rotations, the root's world position and the translations of any other joint whose position
// channels move. Built from a Bvh and written back as one.
//
// The reading is Blender's: a position channel replaces that axis of the joint's OFFSET, on the
// root as on any other joint.
#pragma once

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "data/motion/bvh.h"
#include "data/motion/rotations.h"

namespace sa {

struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;  // -1 for the root; parents precede children
  std::vector<Eigen::Vector3d> offsets;
  std::vector<std::optional<Eigen::Vector3d>> end_sites;
  // [J] or empty: the joint has position channels in its file (the writer keeps them). A joint
  // whose channels hold one value on every frame has that value as its offset.
  std::vector<bool> position_channels;
  // Joints below the root whose translation moves (per frame in Motion::translations; in
  // features, 3 columns each), ascending.
  std::vector<int> translated;

  bool has_position_channels(int j) const {
    return j < static_cast<int>(position_channels.size()) && position_channels[j];
  }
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
  // The local translations of skeleton.translated (they replace the joint's offset on that
  // frame): [frames, skeleton.translated.size()].
  std::vector<Eigen::Vector3d> translations;

  int joints() const { return skeleton.size(); }
  int translated_count() const { return static_cast<int>(skeleton.translated.size()); }
  Eigen::Vector3d& translation(int f, int k) {
    return translations[static_cast<size_t>(f) * skeleton.translated.size() + k];
  }
  const Eigen::Vector3d& translation(int f, int k) const {
    return translations[static_cast<size_t>(f) * skeleton.translated.size() + k];
  }
  // [J]: the index into skeleton.translated of each joint, -1 for joints with fixed offsets.
  std::vector<int> translation_slots() const;
  Eigen::Quaterniond& rot(int f, int j) { return rotations[static_cast<size_t>(f) * joints() + j]; }
  const Eigen::Quaterniond& rot(int f, int j) const {
    return rotations[static_cast<size_t>(f) * joints() + j];
  }
};

// Converts channel values to rotations and translations (Blender's reading, above). Position
// channels that hold one value throughout become the joint's offset; moving ones become
// per-frame translations.
Motion bvh_to_motion(const Bvh& bvh);

// bvh_to_motion's skeleton alone (which joints translate, the offsets constant position
// channels give), without converting the frames' rotations.
Skeleton bvh_skeleton(const Bvh& bvh);

// A BVH with 6 channels (position then rotation) on the root and on every joint that has
// position channels or moving translations, and 3 rotation channels on every other joint, all
// in `order`; each joint's angles continue from its previous frame's (no whole-turn wraps or
// 180-degree flips: rotations.h matrix_to_euler_near). `angles`, where given: each joint's
// angles (radians) the first frame continues from (empty: the principal angles), replaced by the
// last frame's — a BVH written in pieces (the stream's rounds) reads as one written whole.
Bvh motion_to_bvh(const Motion& motion, const EulerOrder& order,
                  std::vector<Eigen::Vector3d>* angles = nullptr);

// The rotation order of a BVH's root (the first joint with three rotation channels), "ZXY"
// when none has them; used to keep the source's order when writing.
EulerOrder bvh_rotation_order(const Bvh& bvh);

// Multiplies offsets, end sites, root positions and translations by `factor` (e.g. 0.01 for
// cm -> m).
void scale_motion(Motion& motion, double factor);

// Frames [start, start + count) of `motion`.
Motion slice_motion(const Motion& motion, int start, int count);

// World joint positions [frames, J] by forward kinematics (the pipeline's Eigen version;
// data/motion/fk_torch.h is the differentiable one).
std::vector<Eigen::Vector3d> world_positions(const Motion& motion);
// World joint rotations [frames, J].
std::vector<Eigen::Quaterniond> world_rotations(const Motion& motion);
// Joint positions [J] of the rest pose (all rotations identity, root at its offset).
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton);

}  // namespace sa
