// What the denoiser predicts (diffusion.prediction) and how its output becomes the clean motion
// and the noise. eps: the noise (Ho et al. 2020; the paper); x0: the clean motion (MDM, EDGE);
// v: sqrt(abar) eps - sqrt(1 - abar) x0 (Salimans & Ho 2022, "Progressive Distillation").
#pragma once

#include <ATen/core/Tensor.h>

#include <string>

#include "model/noise_schedule.h"

namespace sa {

enum class Prediction { kEps, kX0, kV };

// "eps" | "x0" | "v"; throws std::invalid_argument naming the value otherwise.
Prediction parse_prediction(const std::string& name);
const char* prediction_name(Prediction p);

// The diffusion process of a model (diffusion.*): its noise schedule and what the network
// predicts, the config's string turned into its enum here only.
struct Diffusion {
  explicit Diffusion(const DiffusionConfig& config)
      : schedule(config), prediction(parse_prediction(config.prediction)) {}
  NoiseSchedule schedule;
  Prediction prediction;
};

// The network's training target. x0, noise: [B, K, D] normalised; t: [B] int64.
at::Tensor prediction_target(const NoiseSchedule& schedule, Prediction p, const at::Tensor& x0,
                             const at::Tensor& noise, const at::Tensor& t);

struct Denoised {
  at::Tensor x0;   // [B, K, D] the implied clean motion
  at::Tensor eps;  // [B, K, D] the implied noise
};

// The clean motion and noise implied by the network's output `out` at x_t (all [B, K, D]).
Denoised from_prediction(const NoiseSchedule& schedule, Prediction p, const at::Tensor& x_t,
                         const at::Tensor& t, const at::Tensor& out);

// Per-sample loss weights [B] of min-SNR-gamma (Hang et al. 2023), expressed for each
// prediction's own loss: x0 min(SNR, g); eps min(SNR, g) / SNR; v min(SNR, g) / (SNR + 1).
// gamma <= 0: all ones.
at::Tensor min_snr_weights(const NoiseSchedule& schedule, Prediction p, const at::Tensor& t,
                           double gamma);

}  // namespace sa
