// One round of sampling (paper "Settings": 200-step DDIM, CFG scale 2): both people of the
// round and the conditional and unconditional pass go through the network as one batch;
// the first frames are inpainted with the previous round's end, noised to each step's level
// (appendix "Model Architecture", after EDGE), and interaction guidance edits x0.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <vector>

#include "infer/guidance.h"
#include "model/denoiser.h"
#include "model/noise_schedule.h"
#include "model/prediction.h"

namespace sa {

struct RoundInput {
  at::Tensor audio_self, audio_partner;  // [P, K, A]
  at::Tensor state;                      // [P, K] int64
  at::Tensor prefix;  // [P, L, D] normalised known first frames (unclamped), or undefined
  std::vector<RoundConstraints> constraints;  // per person (may be empty)
  // infer.output_smooth_s: the feature columns it low-passes (the upper body's rotations) and
  // the frame rate its width is in.
  std::vector<int64_t> smooth_dims;
  // infer.still_smooth_s: the rotation columns it may low-pass (whole joints, three columns
  // each) and each column's std (radians per normalised unit: its speed threshold is in rad/s).
  std::vector<int64_t> still_dims;
  std::vector<double> still_scale;
  double fps = 30;
  // Columns the join continues in position alone (blend_join): the root's height and its
  // change, the translated joints' translations.
  std::vector<int64_t> position_only_join;
  at::Tensor partner;  // [P, 3] where each one's partner stands (NaN rows, undefined: unknown)
};

struct SamplerTiming {
  double network_s = 0;  // the denoiser's forward passes
  double other_s = 0;    // everything else (guidance, DDIM arithmetic, inpainting)
};

// The DDIM timesteps from T-1 down: steps values spaced T/steps apart.
std::vector<int64_t> ddim_timesteps(int T, int steps);

// x0 [P, K, D] normalised. `prediction`: what the model predicts (model/prediction.h); the
// conditional and unconditional outputs are mixed in that space (all three are affine in the
// output at a given x_t, so the mix is the same in every space). `guidance` may be null (no
// trajectory or similarity constraints).
at::Tensor sample_round(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                        const Guidance* guidance, const InferConfig& config, const RoundInput& in,
                        at::Generator& gen, SamplerTiming* timing = nullptr);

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
// out with a smoothstep over `frames` frames, so the motion leaves the known part at its own
// position and velocity. x0: [P, K, D] normalised, modified in place; `known`: frames given.
// The columns `position_only` join in position alone (the gap faded out with a smoothstep).
void blend_join(at::Tensor& x0, int64_t known, int frames,
                const std::vector<int64_t>& position_only = {});

}  // namespace sa
