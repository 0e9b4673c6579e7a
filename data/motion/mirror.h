// Mirror augmentation: left/right joint pairs found by name, and the reflection of a motion
// across the character's sagittal plane (the rest pose's plane between its left and right).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

// (left, right) joint index pairs. A name is split into words (at `_ . : - |` and spaces, at
// camelCase and digit boundaries, and "LArm" -> L, Arm); two joints pair when their names
// differ in one side word: l/r or left/right in any case, anywhere in the name (b_l_shoulder,
// mixamorig:LeftHand, hand.L, Bip01 L Thigh, LeftHandIndex1, l_eye). `extra` (left name ->
// right name) adds pairs for anything else and comes first.
std::vector<std::pair<int, int>> find_mirror_pairs(
    const Skeleton& skeleton, const std::map<std::string, std::string>& extra = {});

// Joints whose names have a side word but that found no partner (worth a warning).
std::vector<int> unpaired_sided_joints(const Skeleton& skeleton,
                                       const std::vector<std::pair<int, int>>& pairs);

struct MirrorPlan {
  std::vector<int> counterpart;  // [J] the paired joint, or the joint itself
  std::vector<std::pair<int, int>> pairs;
  int axis = 0;  // the world axis the reflection negates (the rest pose's left-right axis)
};

// Throws InputError when the skeleton has no pairs (name them in data.mirror_pairs).
MirrorPlan plan_mirror(const Skeleton& skeleton,
                       const std::map<std::string, std::string>& extra = {});

// The mirrored motion: positions reflected across the plane normal to plan.axis, each joint's
// rotation the reflection of its counterpart's, offsets and moving translations swapped likewise.
// mirror(mirror(m)) = m.
Motion mirror_motion(const Motion& motion, const MirrorPlan& plan);

}  // namespace sa
