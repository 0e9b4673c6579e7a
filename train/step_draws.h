// What one training step draws for its global batch, from the step's seed alone (so every
// data-parallel rank draws the same and slices its part): diffusion steps, noise, and the
// classifier-free-guidance dropouts.
#pragma once

#include <ATen/ATen.h>

#include <cstdint>

namespace sa {

struct StepDraws {
  at::Tensor t, noise, drop_self, drop_partner;  // for the whole global batch
  at::Tensor drop_place;                         // the partner's place (model.partner_condition)
  at::Tensor drop_energy;  // the clip's motion energy (model.energy_condition); all false at rate 0
  // Which samples get the network's own estimate (model.self_condition); all false at rate 0.
  at::Tensor self_condition;
  // How many of each clip's first frames are given clean (model.prefix_condition): [global]
  // int64, 0 for the clips without a known prefix; all 0 at rate 0.
  at::Tensor known;
  // model.partner_motion: the noise of the partner's clip [global, K, D] and whose partner is
  // not given [global] (train.partner_motion_dropout); undefined without it.
  at::Tensor partner_noise, drop_partner_motion;
};

struct DropoutRates {
  double stream = 0;               // each audio stream alone (train.cond_dropout)
  double place = 0;                // the partner's place (train.partner_dropout)
  double both = 0;                 // both streams together besides (train.cond_dropout_both)
  double energy = 0;               // the clip's motion energy (train.energy_dropout)
  double self_condition = 0;       // given the network's own estimate (train.self_condition_rate)
  double prefix = 0;               // given a known prefix of 1 to K - 1 frames (train.prefix_rate)
  bool partner_motion = false;     // the partner's noisy motion (model.partner_motion)
  double partner_motion_drop = 0;  // not given (train.partner_motion_dropout)
  double low_t_share = 0;          // the step drawn from [0, low_t_max) (train.low_t_share)
  int low_t_max = 100;             // train.low_t_max
};

// [global] steps in [0, T), [global, K, D] noise, the dropout masks. `both`, then `energy`, then
// `self_condition`, then `prefix`, then the partner's motion, then the low steps, are drawn last
// and only at a rate above 0 (the partner's: when asked for), so a rate of 0 draws exactly what
// the draws without them did.
StepDraws draw_step(uint64_t seed, int64_t global, int64_t K, int64_t D, int T,
                    const DropoutRates& rates);

}  // namespace sa
