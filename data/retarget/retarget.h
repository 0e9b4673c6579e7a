// Retargeting a motion onto another humanoid skeleton (a BVH's hierarchy and rest pose): each
// mapped target bone takes its source bone's world rotation, aligned through the two rest poses
// so that the bone points where the source's points (T-pose onto A-pose rigs); spine and neck
// chains of different lengths share the source chain's rotation by their place along it;
// unmapped target joints stay at rest; the root's path scales by the ratio of hip heights.
#pragma once

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include "data/retarget/humanoid.h"

namespace sa {

struct RetargetOptions {
  std::map<std::string, std::string> source_map, target_map;  // bone -> joint overrides
  // Legs solved by two-bone IK where the source's feet are in contact, so the target's stay
  // put (foot skating).
  bool foot_ik = false;
  // The source's ground contact kept: per frame the target is raised or lowered so its lowest
  // foot point (feet, toes and their End Sites) is as high above the floor (world y = 0, both
  // motions') as the source's, in the hip heights' ratio (a seated source whose feet rest on the
  // floor gives a target whose feet rest on it, whatever its legs' lengths), before the feet are
  // planted (foot_ik). false: the hips' height scaled by that ratio alone.
  bool ground = true;
  // A source foot is in contact below its rest height + contact_height and slower than
  // contact_speed per second, both in the source's hip heights (0.05 m and 0.5 m/s at 0.95 m).
  double contact_height = 0.053;
  double contact_speed = 0.53;
};

struct RetargetPlan {
  Humanoid source, target;
  // Per target joint: the source joints whose world rotations it takes (a, b blended by w: a
  // place along a chain; a = b for a one-to-one bone; a = -1: stays at rest) and the rest-pose
  // alignment applied after them.
  struct Take {
    int a = -1, b = -1;
    double w = 0;
    Eigen::Quaterniond align = Eigen::Quaterniond::Identity();
  };
  std::vector<Take> take;
  Eigen::Quaterniond frame = Eigen::Quaterniond::Identity();  // target rest frame -> source's
  double scale = 1;  // target hip height over the source's (units and size)
  double source_floor = 0, target_floor = 0;  // the rest poses' lowest points (height)
  double source_hip_height = 1;
  RetargetOptions options;
};

// Throws InputError (naming the file) when either skeleton has no recognisable humanoid.
RetargetPlan plan_retarget(const Skeleton& source, const std::string& source_file,
                           const Skeleton& target, const std::string& target_file,
                           const RetargetOptions& options = {});

// `source` on `target`'s skeleton, at the source's frame rate; the target's moving
// translations below the root are left at their offsets, but for a root above the hips that
// only carries the body over the floor in the target's capture (Talking With Hands'
// `body_world`, the hips' parent, with `b_root`'s translation moving): written so, the root on
// the floor under the hips and the hips' height in their own translation.
Motion retarget(const Motion& source, const Skeleton& target, const RetargetPlan& plan);

// What was matched (bone: source joint -> target joint), the chains, and what was left out, as
// `retarget --print-map` prints it.
std::string describe_retarget(const RetargetPlan& plan, const Skeleton& source,
                              const Skeleton& target);

}  // namespace sa
