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

Skeleton read_retarget_target(const std::string& path) { return bvh_skeleton(read_existing(path)); }

RetargetedFile retarget_onto(const Motion& source, const std::string& source_name,
                             const std::string& target, const RetargetOptions& options,
                             double fps) {
  const Bvh t = read_existing(target);
  const Skeleton ts = bvh_skeleton(t);
  const RetargetPlan plan = plan_retarget(source.skeleton, source_name, ts, target, options);
  RetargetedFile r{retarget(source, ts, plan), bvh_rotation_order(t),
                   describe_retarget(plan, source.skeleton, ts)};
  if (fps > 0) r.motion = resample(r.motion, fps);
  return r;
}

RetargetedFile retarget_file(const std::string& motion, const std::string& target,
                             const RetargetOptions& options, double fps) {
  return retarget_onto(bvh_to_motion(read_existing(motion)), motion, target, options, fps);
}

}  // namespace sa::app
