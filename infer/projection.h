// Projection guidance (infer.guidance = project): the director's trajectory constraints written
// into the predicted clean motion as a posture edit that meets them, instead of gradient steps
// on a loss. At each guided denoising step the edit is applied to x0 and reaches the next step
// through x_t, as inpainting does; the last step's x0 is edited too, so the output holds the
// constraint.
//
// The edit keeps the model's own motion: the current head direction and root trajectory are
// measured through forward kinematics, smoothed over frames (a Gaussian of
// infer.guidance_smooth_s), and only the smooth difference to the target is added back, weighted
// per frame (the constraints' easing in and out). So the output's high-frequency motion is the
// model's, its low-frequency pose the target's.
//   root  a horizontal offset added to both root channels (absolute position and displacement)
//         and a yaw about the vertical composed onto the root's rotation;
//   head  a gaze sets the heading alone (the partner's head seen on the floor; within
//         infer.gaze_tolerance_deg the model's own heading kept, a soft dead band), a nod adds
//         its pitch to the model's (the last step only); the turn is split as people make one: up
//         to about infer.head_turn_max_deg by the upper body, shared along the chain from the
//         root's child to the head (InferConfig head/neck shares, the spine joints the rest; the
//         neck the joints so named, a rig without one its head taking the neck's share), and the
//         remainder by turning the whole body (the root; a seated person's torso, from the
//         chain's first joint, so the legs stay) about the vertical; each joint turned
//         about the world vertical through it, so the head's heading changes by exactly the
//         sum; then a nod's pitch shared by the head (0.6) and the neck (0.4; all of it by the
//         head on a rig without a neck) about the head's lateral axis.
//         A gaze aims from where the output puts both heads: the root as infer.root_decode
//         decodes it, and each head once turned (a body turned about the hips swings a head that
//         leans ahead of them by tens of centimetres). The edit is made again from the same
//         features with the targets seen from the turned heads until no target moves by more
//         than 0.5 degrees (a secant step on the second pass; at most 5 passes, else the one
//         whose targets moved least).
#pragma once

#include <ATen/core/Tensor.h>
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "core/infer_options.h"
#include "data/motion/head_axis.h"
#include "data/motion/motion.h"
#include "infer/round_constraints.h"

namespace sa {

class Projection {
 public:
  // forward_local: the body's facing in its rest frame; head: the joint gaze and nods steer;
  // head_axis: the head's facing in its own frame (neutral_head_axis; default forward_local).
  Projection(const Skeleton& skeleton, int head, const Eigen::Vector3d& forward_local,
             const GuidanceOptions& guidance, const RootDecodeOptions& root, int join_frames,
             double fps, const std::optional<Eigen::Vector3d>& head_axis = std::nullopt);

  // feats: [P, K, D] de-normalised features (any device); returns the edited features.
  // known: the window's first frames that are given (the root decodes from the last of them).
  // nods: add the nods' pitch (the sampler's last step: an addition made at every guided step
  // would add up, the network keeping what the last step added).
  at::Tensor apply(const at::Tensor& feats, const std::vector<RoundConstraints>& c, int known = 0,
                   bool nods = true) const;

  // The chain that shares a head turn (root's child first, the head last) and each joint's
  // share of the yaw and of the pitch (each sums to 1).
  const std::vector<int>& chain() const { return chain_; }
  const std::vector<double>& yaw_shares() const { return yaw_share_; }
  const std::vector<double>& pitch_shares() const { return pitch_share_; }

  // feats [P, K, D] de-normalised (CPU float, contiguous) -> per person [P, K, 3] the root as
  // infer.root_decode decodes it (after the `known` given frames) minus the absolute channel.
  at::Tensor decoded_root_shift(const at::Tensor& feats, int known) const;

 private:
  Skeleton skeleton_;
  int head_;
  Eigen::Vector3d forward_, head_axis_;
  double sigma_frames_;
  RootDecode root_decode_ = RootDecode::kPosition;
  double root_blend_;
  int join_frames_;
  double turn_max_;
  double gaze_tolerance_;
  std::vector<int> chain_;
  std::vector<double> yaw_share_, pitch_share_;
};

}  // namespace sa
