// Planted feet that stay where they were put (issue 47, "foot skating"): a generated person who
// stands drifts on the floor by a few millimetres a second (the quickstart corpus's validation
// split: the hips' median horizontal speed 0.37 cm/s and the toes' 0.50 cm/s, where the capture's
// are 0), which a viewer sees as feet sliding on ice. Where a foot is planted (low and slow), the
// root is shifted on the floor so that the planted feet keep the place they landed on; every
// rotation and the height stay as sampled. After generation (infer.foot_lock), before the ground
// step; not the live stream.
#pragma once

#include <vector>

#include "data/motion/motion.h"

namespace sa {

struct FootLockOptions {
  double speed = 0.2;    // m/s: a foot slower than this on the floor ...
  double height = 0.05;  // m: ... and within this of its lowest over the motion is planted
  // s: the shift low-passed (a Gaussian of this sigma): the drift is slow, and a shift that
  // followed the feet's frame-to-frame jitter would put it on the whole body. 0: as held.
  double smooth_s = 0.25;
};

struct FootLockReport {
  int frames_planted = 0;  // frames with at least one planted foot
  double max_shift = 0;    // metres: the root's largest shift on the floor
  // The planted feet's mean horizontal speed (m/s) before and after.
  double slide_before = 0, slide_after = 0;
};

// Per frame of `motion` (world) and foot joint `feet[i]`, whether it is planted.
std::vector<std::vector<bool>> planted_feet(const Motion& motion, const std::vector<int>& feet,
                                            const FootLockOptions& o);

// Shifts the root on the floor: frame by frame, each planted foot that stays planted is held at
// the place it was planted at (the mean of their errors when both are), and the shift carries on
// while no foot is planted; a foot's landing sets its place. The shift is then low-passed
// (o.smooth_s) and added to the root.
FootLockReport lock_planted_feet(Motion& motion, const std::vector<int>& feet,
                                 const FootLockOptions& o);

}  // namespace sa
