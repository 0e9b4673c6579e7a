// Auxiliary losses on the predicted clean motion (train.loss_*), after EDGE (Tseng et al. 2023,
// "Editable Dance Generation", section 3.2): they see x0 through the features' meaning, which
// the plain diffusion loss does not. Each is a mean over its elements; units in the comments.
#pragma once

#include <ATen/core/Tensor.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/config.h"
#include "data/motion/motion.h"

namespace sa {

struct AuxLossContext {
  Skeleton skeleton;
  at::Tensor mean, std;    // [D] the normalisation
  int foot[2] = {-1, -1};  // joint indices of the feet (data/motion/joint_sets.h); -1: no foot loss
  int head = -1;           // the head joint (data/motion/joint_sets.h); -1: no head loss
  // With loss_floor: the foot points, the feet and every joint below them (data/motion/ground.h
  // foot_point_joints), and the End Sites among them as (joint, offset in metres).
  std::vector<int> foot_points;
  std::vector<std::pair<int, Eigen::Vector3d>> foot_ends;
  double fps = 30;
  // Contact: the data's foot moves slower than this (m/s) and lies within contact_height_m of
  // its lowest point in the clip.
  double contact_speed_mps = 0.3;
  double contact_height_m = 0.05;
};

struct AuxLosses {
  at::Tensor total;                      // scalar: the weighted sum (0 when every weight is 0)
  std::map<std::string, double> values;  // each unweighted term, for the log
};

// x0_hat, x0: [B, K, D] normalised (prediction and data). Weights from `train`:
//   loss_velocity         MSE of frame differences, normalised units^2;
//   loss_acceleration     MSE of second frame differences, normalised units^2: the frame-to-
//                         frame jitter an x0 prediction leaks from the noise it is given;
//   loss_fk               MSE of joint world positions through forward kinematics, m^2;
//   loss_fk_velocity      MSE of the joints' velocities (frame differences x fps), (m/s)^2:
//                         jitter in metres, whatever the normalisation of the channel causing it;
//   loss_fk_acceleration  MSE of the joints' accelerations (second differences x fps^2), (m/s^2)^2;
//                         both acceleration terms, with loss_acceleration_max_t > 0 and `t`
//                         given, over the samples drawn at t < loss_acceleration_max_t alone
//                         (the mean over their elements; 0 when there are none);
//   loss_foot             mean squared horizontal foot speed at the data's contact frames, (m/s)^2;
//   loss_floor            mean over the foot points (ctx.foot_points and their End Sites) and
//                         frames of the squared depth by which a point sinks under the floor
//                         (world y = 0), or under the data's own point where that is lower, m^2;
//   loss_root_consistency MSE between the root position's frame differences and the root
//                         displacement channel, both predicted, m^2;
//   loss_head             MSE of the head joint's world rotation matrix, about rad^2 (twice the
//                         squared angle between the two, for small angles);
//   loss_head_velocity    MSE of its frame differences x fps, about (rad/s)^2.
// t: [B] the samples' diffusion steps (undefined: every sample counts for every term).
AuxLosses aux_losses(const at::Tensor& x0_hat, const at::Tensor& x0, const AuxLossContext& ctx,
                     const TrainConfig& train, const at::Tensor& t = {});

// ctx.foot_points and ctx.foot_ends for loss_floor: the joints `feet`, every joint below them
// and the End Sites among them (none where there is no foot, feet[0] < 0).
void set_foot_points(AuxLossContext& ctx, const std::vector<int>& feet);

// True when any auxiliary weight is set.
bool any_aux_loss(const TrainConfig& train);

}  // namespace sa
