// Retargeting from files, for `retarget` and `generate --retarget`: the target read and checked
// before anything is written.
#pragma once

#include <string>

#include "data/motion/motion.h"
#include "data/retarget/retarget.h"

namespace sa::app {

struct RetargetedFile {
  Motion motion;     // on the target's skeleton
  EulerOrder order;  // the target's rotation order
  std::string map;   // describe_retarget's text
};

// The skeleton of the BVH at `path`; InputError naming it when it is missing or not a BVH.
Skeleton read_retarget_target(const std::string& path);

// `source` (named `source_name` in errors) onto the BVH at `target`; resampled to `fps` when
// > 0. InputError naming the file for a missing or unreadable target or one without a humanoid.
RetargetedFile retarget_onto(const Motion& source, const std::string& source_name,
                             const std::string& target, const RetargetOptions& options,
                             double fps = 0);

// The same from a motion file.
RetargetedFile retarget_file(const std::string& motion, const std::string& target,
                             const RetargetOptions& options, double fps = 0);

}  // namespace sa::app
