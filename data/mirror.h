// Mirror augmentation: left/right joint pairs found by name, and the reflection of a motion
// across the character's sagittal plane (the rest pose's plane between its left and right).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "data/motion.h"

namespace sa {

// (left, right) joint index pairs. Names pair by the rules Left*/Right*, left*/right*,
// L*/R* (followed by an upper-case letter or '_'), l_*/r_*, *_L/*_R, *_l/*_r, *.L/*.R,
// and by `extra` (left name -> right name) for anything else.
std::vector<std::pair<int, int>> find_mirror_pairs(
    const Skeleton& skeleton, const std::map<std::string, std::string>& extra = {});

struct MirrorPlan {
  std::vector<int> counterpart;  // [J] the paired joint, or the joint itself
  std::vector<std::pair<int, int>> pairs;
  int axis = 0;  // the world axis the reflection negates (the rest pose's left-right axis)
};

// Throws InputError when the skeleton has no pairs (name them in data.mirror_pairs).
MirrorPlan plan_mirror(const Skeleton& skeleton,
                       const std::map<std::string, std::string>& extra = {});

// The mirrored motion: positions reflected across the plane normal to plan.axis, each joint's
// rotation the reflection of its counterpart's, offsets swapped likewise. mirror(mirror(m)) = m.
Motion mirror_motion(const Motion& motion, const MirrorPlan& plan);

}  // namespace sa
