// Retargeting from files, for `retarget` and `generate --retarget`: the target read and checked
// before anything is written.
#pragma once

#include <string>

#include "data/motion/motion.h"
#include "data/retarget/retarget.h"

namespace sa::app {

// A target character as read from its BVH.
struct RetargetTarget {
  std::string path;
  Skeleton skeleton;
  EulerOrder order;  // its rotation order, which the output keeps
};

// InputError naming `path` when it is missing or not a BVH.
RetargetTarget read_retarget_target(const std::string& path);

struct RetargetedFile {
  Motion motion;     // on the target's skeleton
  EulerOrder order;  // the target's rotation order
  std::string map;   // describe_retarget's text
};

// The motion file at `motion` onto the BVH at `target`; resampled to `fps` when > 0. InputError
// naming the file for a missing or unreadable file or a skeleton without a humanoid.
RetargetedFile retarget_file(const std::string& motion, const std::string& target,
                             const RetargetOptions& options, double fps = 0);

}  // namespace sa::app
