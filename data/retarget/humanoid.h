// A skeleton's humanoid bones, found by the words of its joint names (data/motion/joint_names.h):
// Mixamo (mixamorig:LeftForeArm), Unreal (lowerarm_l), Unity / HumanIK (LeftForeArm), Blender
// (forearm.L), Talking With Hands (b_l_forearm), Biped (Bip01 L Forearm). A map (canonical bone
// -> joint name) overrides or completes what the names give.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

// The canonical bones besides the spine and neck chains: "hips", "head", then per side
// ("left_", "right_") "shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot", "toe"
// and the fingers "thumb1".."thumb3", "index1".., "middle1".., "ring1".., "pinky1"..
const std::vector<std::string>& humanoid_bones();

struct Humanoid {
  std::map<std::string, int> bones;  // canonical bone -> joint index
  std::vector<int> spine;            // hips (exclusive) to the neck (exclusive), root-most first
  std::vector<int> neck;             // the neck (root-most) to the head (exclusive)

  int at(const std::string& bone) const {
    auto it = bones.find(bone);
    return it == bones.end() ? -1 : it->second;
  }
};

// The humanoid of `skeleton`: each joint classified by its name's words, the root-most joint of
// each bone kept, a bone dropped when it does not descend from the one above it (a forearm not
// under its upper arm); `overrides` (bone -> joint name, "" to leave a bone out) first. Throws
// InputError naming `file` when an override names a bone or joint that is not there, or when
// hips, head or an upper arm is missing.
Humanoid find_humanoid(const Skeleton& skeleton, const std::string& file,
                       const std::map<std::string, std::string>& overrides = {});

// True when `joint` is `ancestor` or below it.
bool descends_from(const Skeleton& skeleton, int joint, int ancestor);

}  // namespace sa
