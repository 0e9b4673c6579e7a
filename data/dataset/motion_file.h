// A person's motion file as the manifest names it: a BVH, or an SMPL-H / SMPL-X take (.npz:
// Seamless Interaction's or BEAT2's layout, data/smpl/smpl.h) read through the converter on the
// neutral skeleton. Everything that reads a manifest's motion (preprocess, evaluate) reads it
// here, so both formats go through the whole pipeline.
#pragma once

#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

struct MotionFile {
  Motion motion;
  // The frames the file marks valid (Seamless' is_valid; all for a BVH): preprocess leaves
  // out every clip with an invalid frame and says how many.
  std::vector<bool> valid;
  bool in_metres = false;              // an .npz's lengths are metres whatever the manifest's unit
  std::string rotation_order = "ZXY";  // the file's (a BVH's own; ZXY for an .npz)
};

// InputError naming the file for an unreadable one.
MotionFile read_motion_file(const std::string& path);

// Whether `path` names an SMPL take (.npz).
bool is_smpl_take(const std::string& path);

}  // namespace sa
