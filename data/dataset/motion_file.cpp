#include "data/dataset/motion_file.h"

#include "data/motion/bvh.h"
#include "data/smpl/smpl.h"

namespace sa {

bool is_smpl_take(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".npz") == 0;
}

MotionFile read_motion_file(const std::string& path) {
  MotionFile p;
  if (is_smpl_take(path)) {
    const SmplTake take = read_smpl_take(path);
    p.motion = smpl_take_to_motion(take, smpl_neutral_rest(take.model), 1.0);
    p.valid = take.valid;
    p.in_metres = true;
    return p;
  }
  const Bvh bvh = read_bvh(path);
  p.motion = bvh_to_motion(bvh);
  p.valid.assign(p.motion.frames, true);
  p.rotation_order = euler_order_name(bvh_rotation_order(bvh));
  return p;
}

}  // namespace sa
