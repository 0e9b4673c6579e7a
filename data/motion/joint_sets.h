// The joints the metrics and the training losses read, found by name on any skeleton
// (eval/README.md):
//   head      the first joint whose name contains "head" (else the highest at rest);
//   hands     the first left/right pair (data/motion/mirror.h rules) named *hand* or *wrist*,
//             excluding fingers (thumb, index, middle, ring, pinky, finger);
//   feet      the first pair named *foot* or *ankle* (else *toe*);
//   upper     every joint higher than the root at rest by more than 5 cm (spine, neck,
//             head, arms), the root excluded;
//   key       root, head, left hand, right hand, left foot, right foot (for FDD).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

struct JointSets {
  int root = 0, head = 0;
  int hand[2] = {0, 0}, foot[2] = {0, 0};
  std::vector<int> upper;
  std::vector<int> key() const { return {root, head, hand[0], hand[1], foot[0], foot[1]}; }
};

// The head by the rule above (any skeleton has one).
int head_joint(const Skeleton& skeleton);

// Throws InputError naming the skeleton's joints when hands or feet cannot be found.
JointSets joint_sets(const Skeleton& skeleton,
                     const std::map<std::string, std::string>& mirror_pairs = {});

}  // namespace sa
