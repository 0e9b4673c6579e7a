// Ground contact (issue 47): a body sunk a few centimetres puts its toes under the floor, which a
// viewer sees in any engine. Each frame's lowest foot point (the foot joints, every joint below
// them and their End Sites) is kept at or above the floor (world y = 0) by lifting the root,
// which leaves every rotation as it is: after generation (infer.ground: the network predicts
// the root's height itself) and in the synthetic corpus (a swinging leg's toe).
#pragma once

#include <vector>

#include "data/motion/motion.h"

namespace sa {

// The joints `feet` and every joint below them, ascending (the foot points are these and their
// End Sites).
std::vector<int> foot_point_joints(const Skeleton& skeleton, const std::vector<int>& feet);

// Per frame of `motion` (world coordinates), the lowest y of the joints `feet`, the joints below
// them and their End Sites.
std::vector<double> lowest_foot_points(const Motion& motion, const std::vector<int>& feet);

// The lift per frame that keeps each frame's lowest point at or above `floor`: the penetration
// max(0, floor - lowest), widened by a running maximum over +-ease frames, then averaged over
// +-ease frames: at least the penetration on every frame, eased in and out over ease frames
// each side instead of a step. 0 where nothing within 2 ease frames sinks.
std::vector<double> floor_lift(const std::vector<double>& lowest, double floor, int ease);

struct GroundReport {
  int frames_lifted = 0;  // frames whose root was raised
  double max_lift = 0;    // metres
};

// Both, the lift added to the root's height.
GroundReport keep_feet_above_floor(Motion& motion, const std::vector<int>& feet, double floor,
                                   int ease);

}  // namespace sa
