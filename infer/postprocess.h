// Post-processing (issue 47): what is done to the network's output before anyone sees it, as
// named steps with their parameters. The sampler (infer/sampler.h) returns the network's x0;
// each round's window then goes through filter_window (the round join, the upper body's
// low-pass, the still joints' low-pass), and the conversation's motion through the root decode
// (infer/root_decode.h) and the ground step (data/motion/ground.h). `generate` also writes the
// network's own frames, decoded but unfiltered, under raw/: evaluate scores them as the
// system's `raw` row.
#pragma once

#include <ATen/core/Tensor.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/infer_options.h"
#include "data/motion/motion.h"

namespace sa {

// The feature columns each window filter works on, from the training skeleton.
struct FilterColumns {
  // infer.output_smooth_s: the upper body's rotations (joints above the root at rest).
  std::vector<int64_t> smooth_dims;
  // infer.still_smooth_s: the rotation columns it may low-pass (whole joints, three columns
  // each) and each column's std (radians per normalised unit: its speed threshold is in rad/s).
  std::vector<int64_t> still_dims;
  std::vector<double> still_scale;
  // Columns the join continues in position alone (blend_join): the root's height and its
  // change, the translated joints' translations.
  std::vector<int64_t> position_only_join;
  double fps = 30;
};

// The columns for `skeleton` (its features: data/motion/features.h, `motion_dim` wide;
// `motion_std` the normalisation's std per column). infer.still_joints: "legs" (below the root
// at rest) or "all" (every joint but the root, the neck's and the head's: their small nods are
// the data's, 1.8 nods a minute left of 4.2 when low-passed).
// infer.output_smooth_head false (`smooth_head`): the upper-body low-pass leaves the talking
// joints (the head, below it, the neck above it) out, as the still joints' does.
FilterColumns filter_columns(const Skeleton& skeleton, const std::vector<float>& motion_std,
                             int64_t motion_dim, StillJoints still_joints, double fps,
                             bool smooth_head = true);

// The window filters of one round, in order, on x0 [P, K, D] normalised with `known` frames
// given (context only: they keep their values): the join (infer.join_frames), the upper-body
// low-pass (infer.output_smooth_s), the still joints' low-pass (infer.still_smooth_s,
// still_speed_deg_s). Returns the steps applied with their parameters (rounds.jsonl's
// "postprocess"; empty when every filter is off).
nlohmann::json filter_window(at::Tensor& x0, int64_t known, const PostprocessOptions& options,
                             const FilterColumns& columns);

// Every step of post-processing in order with its parameters, on or off (signals.json's
// "postprocess"): clamp_x0, root_decode, join, output_smooth, still_smooth, foot_lock, ground
// (without what they did: the generator adds that).
nlohmann::json postprocess_steps(const InferConfig& config);

// The steps after generation, over the whole conversation (not the live stream's).
inline const char* const kOfflineSteps[] = {"foot_lock", "ground"};

// The entry of `steps` (postprocess_steps) named `name`; throws std::logic_error without one.
nlohmann::json& postprocess_step(nlohmann::json& steps, const std::string& name);

// A Gaussian low-pass over frames (sigma in frames; the ends point-reflected, so a straight line
// stays one and the last frame keeps its value) of the columns `dims` of x0 [P, K, D], written
// to frames from `from` on (the others serve as context).
void smooth_frames(at::Tensor& x0, const std::vector<int64_t>& dims, double sigma, int64_t from);

// The low-pass of smooth_frames (sigma frames) over the columns `dims` (whole joints: three
// consecutive columns each) of x0 [P, K, D], mixed with the motion per joint and frame by how
// still the joint is there: w = 1 / (1 + (speed / still_speed)^4), the speed the joint's
// rotation's rate of change on the low-passed curve (`scale` per column turns x0's units into
// radians), still_speed in radians per frame. A joint at rest keeps its rest and loses its
// wobble; a moving one (a step) keeps its motion. Frames from `from` on; the others context.
void smooth_still(at::Tensor& x0, const std::vector<int64_t>& dims,
                  const std::vector<double>& scale, double sigma, double still_speed, int64_t from);

// The join of a round's known first frames and its new ones (infer.join_frames), after
// inertialization in game animation (Bollo 2016): the gap between the known motion continued
// one frame at its last velocity and the first new frame is added to the new frames, faded
// out with a quintic over `frames` frames, so the motion leaves the known part at its own
// position, velocity and acceleration. x0: [P, K, D] normalised, modified in place; `known`:
// frames given. The columns `position_only` join in position alone (the gap faded out with a
// smoothstep).
void blend_join(at::Tensor& x0, int64_t known, int frames,
                const std::vector<int64_t>& position_only = {});

}  // namespace sa
