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

#include "core/config.h"
#include "data/motion/motion.h"

namespace sa {

// The constraints on one person in one round, in the window's canonical frame, frames
// counted from the window's first.
struct RoundConstraints {
  bool root = false;   // a position and facing target (a move signal)
  int root_frame = 0;  // the target holds here; frames from root_from ease toward it
  int root_from = 0;
  Eigen::Vector2d root_start = Eigen::Vector2d::Zero();  // where the trajectory starts
  double root_start_yaw = 0;
  Eigen::Vector2d root_xz = Eigen::Vector2d::Zero();
  double root_yaw = 0;
  std::vector<int> head_frames;               // gaze and nod: target head directions
  std::vector<Eigen::Vector3d> head_targets;  // unit vectors, canonical frame
  std::vector<double> head_weights;           // per head frame in [0, 1] (easing); empty: 1
  // Gaze: on these frames the head turns toward the partner's head as currently predicted;
  // the partner's canonical frame maps into this one by partner_yaw and partner_shift.
  std::vector<int> gaze_frames;
  std::vector<double> gaze_weights;  // per gaze frame in [0, 1] (easing); empty: 1
  // The gaze signal's frames [gaze_from, gaze_to) in this window (gaze_from < 0: it began in
  // an earlier round) and its easing in frames: projection guidance's body turn follows them.
  int gaze_from = 0, gaze_to = 0, gaze_ease = 0;
  bool seated = false;  // the round's state is sit: a body turn turns the torso, not the legs
  double partner_yaw = 0;
  Eigen::Vector3d partner_shift = Eigen::Vector3d::Zero();
  int imitate_from = -1, imitate_to = -1;  // frames copying the partner's upper body

  // A root, head or gaze target (what trajectory guidance acts on).
  bool trajectory() const { return root || !head_frames.empty() || !gaze_frames.empty(); }
  bool any() const { return trajectory() || imitate_from >= 0; }
};

class Guidance {
 public:
  // mean, std: [D] the feature normalisation; forward_local: the body's facing in its rest frame.
  Guidance(const Skeleton& skeleton, const at::Tensor& mean, const at::Tensor& std,
           const Eigen::Vector3d& forward_local, const InferConfig& config, double fps);
  ~Guidance();
  Guidance(Guidance&&) noexcept;

  // x0: [P, K, D] normalised predicted clean motions of the P people -> x0 after
  // config.guidance_updates gradient steps on the trajectory losses.
  at::Tensor apply_trajectory(const at::Tensor& x0, const std::vector<RoundConstraints>& c) const;
  // x0 [P, K, D] normalised -> x0 with the constraints met by the posture edit of
  // infer/projection.h (the same constraints, no loss).
  at::Tensor project(const at::Tensor& x0, const std::vector<RoundConstraints>& c) const;
  // Replaces each imitator's upper-body rotations on its imitation frames by its partner's.
  at::Tensor apply_imitation(const at::Tensor& x0, const std::vector<RoundConstraints>& c) const;

  // Head forward directions [P, K, 3] of (de-normalised) x0, canonical frame.
  at::Tensor head_directions(const at::Tensor& x0) const;
  // The joint whose direction gaze and nodding steer.
  int head_joint() const { return head_; }

 private:
  at::Tensor loss(const at::Tensor& x0, const std::vector<RoundConstraints>& c) const;

  Skeleton skeleton_;
  at::Tensor mean_, std_, forward_;
  InferConfig config_;
  int head_ = 0;
  std::vector<int64_t> upper_body_dims_;  // feature columns of the upper body's rotations
  std::unique_ptr<class Projection> projection_;
};

}  // namespace sa
