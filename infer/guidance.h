// Interaction guidance (paper "Interaction Guided Motion Generation"). Two ways for trajectory
// constraints (infer.guidance): `project`, the posture edit of infer/projection.h, or
// `gradient`, after OmniControl: the constraints on the predicted clean motion as a loss
// L(x0) = sum_c alpha_c * mean_frames ||W (J(x0) - J~)||^2 through differentiable forward
// kinematics, followed by x0 <- x0 - grad L; and the similarity constraint that replaces the
// imitator's upper body by the imitated partner's motion.
#pragma once

#include <ATen/core/Tensor.h>
#include <Eigen/Core>

#include <memory>
#include <vector>

#include "core/infer_options.h"
#include "data/motion/motion.h"
#include "infer/round_constraints.h"

namespace sa {

class Guidance {
 public:
  // mean, std: [D] the feature normalisation; forward_local: the body's facing in its rest frame.
  Guidance(const Skeleton& skeleton, const at::Tensor& mean, const at::Tensor& std,
           const Eigen::Vector3d& forward_local, const GuidanceOptions& options,
           const RootDecodeOptions& root, int join_frames, double fps);
  ~Guidance();
  Guidance(Guidance&&) noexcept;

  // x0: [P, K, D] normalised predicted clean motions of the P people -> x0 after
  // options.updates gradient steps on the trajectory losses. known: the window's first
  // frames that are given (the inpainted prefix; a gaze aims from the root decoded after them).
  at::Tensor apply_trajectory(const at::Tensor& x0, const std::vector<RoundConstraints>& c,
                              int known = 0) const;
  // x0 [P, K, D] normalised -> x0 with the constraints met by the posture edit of
  // infer/projection.h (the same constraints, no loss); known as for apply_trajectory; nods:
  // add the nods' pitch (the last step).
  at::Tensor project(const at::Tensor& x0, const std::vector<RoundConstraints>& c, int known = 0,
                     bool nods = true) const;
  // Replaces each imitator's upper-body rotations on its imitation frames by its partner's.
  at::Tensor apply_imitation(const at::Tensor& x0, const std::vector<RoundConstraints>& c) const;

  // Head forward directions [P, K, 3] of (de-normalised) x0, canonical frame.
  at::Tensor head_directions(const at::Tensor& x0) const;
  // The joint whose direction gaze and nodding steer, and the facing they steer in its frame.
  int head_joint() const { return head_; }
  const GuidanceOptions& options() const { return config_; }
  Eigen::Vector3d head_axis() const;

 private:
  at::Tensor loss(const at::Tensor& x0, const std::vector<RoundConstraints>& c, int known) const;

  Skeleton skeleton_;
  at::Tensor mean_, std_, forward_, head_axis_;  // head_axis_: the head's facing, its own frame
  GuidanceOptions config_;
  int head_ = 0;
  std::vector<int64_t> upper_body_dims_;  // feature columns of the upper body's rotations
  std::unique_ptr<class Projection> projection_;
};

}  // namespace sa
