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
  at::Tensor partner;  // [P, 3] where each one's partner stands (NaN rows, undefined: unknown)
  at::Tensor energy;   // [P] how much each one moves (model.energy_condition; undefined: not given)
  // model.partner_motion: [P] int64, the row of each one's partner, whose x_t the network reads
  // beside its own at every step (-1: none). Undefined: two rows are each other's partners,
  // other counts have none.
  at::Tensor partner_rows;
};

struct SamplerTiming {
  double network_s = 0;  // the denoiser's forward passes
  double other_s = 0;    // everything else (guidance, DDIM arithmetic, inpainting)
};

// The DDIM timesteps from T-1 down: steps values spaced T/steps apart.
std::vector<int64_t> ddim_timesteps(int T, int steps);

// infer.seam_frames: x0's new frames (those after prefix [P, L, D]) shifted by the prefix's last
// frame less x0's estimate of it, the shift faded out over `frames` new frames by a raised
// cosine. x0 [P, K, D], in place; the known frames themselves are the caller's.
void continue_seam(at::Tensor& x0, const at::Tensor& prefix, int64_t frames);

// x0 [P, K, D] normalised. `prediction`: what the model predicts (model/prediction.h); the
// conditional and unconditional outputs are mixed in that space (all three are affine in the
// output at a given x_t, so the mix is the same in every space). `guidance` may be null (no
// trajectory or similarity constraints).
at::Tensor sample_round(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                        const Guidance* guidance, const DdimOptions& ddim, const RoundInput& in,
                        at::Generator& gen, SamplerTiming* timing = nullptr);

}  // namespace sa
