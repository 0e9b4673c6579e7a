#include "app/retarget_file.h"

#include <fmt/format.h>

#include <filesystem>

#include "core/errors.h"
#include "data/motion/bvh.h"
#include "data/motion/motion_ops.h"

namespace sa::app {
namespace {

Bvh read_existing(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(fmt::format("{}: no such BVH file", path));
  return read_bvh(path);
}

}  // namespace

RetargetTarget read_retarget_target(const std::string& path) {
  const Bvh t = read_existing(path);
  return {path, bvh_skeleton(t), bvh_rotation_order(t)};
}

RetargetedFile retarget_file(const std::string& motion, const std::string& target,
                             const RetargetOptions& options, double fps) {
  const Motion source = bvh_to_motion(read_existing(motion));
  const RetargetTarget t = read_retarget_target(target);
  const RetargetPlan plan = plan_retarget(source.skeleton, motion, t.skeleton, target, options);
  RetargetedFile r{retarget(source, t.skeleton, plan), t.order,
                   describe_retarget(plan, source.skeleton, t.skeleton)};
  if (fps > 0) r.motion = resample(r.motion, fps);
  return r;
}

}  // namespace sa::app
