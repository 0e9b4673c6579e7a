// Operations on whole motions: resampling to a frame rate, the body's facing direction, and
// canonicalising a clip (start at the horizontal origin, face +X). Y is up.
#pragma once

#include "data/motion/motion.h"

namespace sa {

// Resamples to `fps` by time: slerp for rotations, linear for root positions and
// translations. Output frame i
// sits at time i / fps; frames up to the source's last instant are kept.
Motion resample(const Motion& motion, double fps);

// The character's forward direction in the root's rest frame: horizontal, perpendicular to
// the left-minus-right direction of its paired joints (data/motion/mirror.h), so that left x up
// points forward. +Z when the skeleton has no pairs.
Eigen::Vector3d skeleton_forward(const Skeleton& skeleton,
                                 const std::vector<std::pair<int, int>>& left_right_pairs);

// Heading (radians about +Y, 0 = facing +X) of the root at frame `f`.
double heading(const Motion& motion, int f, const Eigen::Vector3d& forward_local);

// Rotates the motion about +Y by `yaw` and then translates it by `shift` (world units).
void transform_motion(Motion& motion, double yaw, const Eigen::Vector3d& shift);

// Rotates and translates so that at frame `ref` the root is at x = z = 0 facing +X (its
// height is kept).
void canonicalize(Motion& motion, int ref, const Eigen::Vector3d& forward_local);

}  // namespace sa
