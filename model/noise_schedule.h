// The DDPM forward process (Ho et al. 2020) and the DDIM update (Song et al. 2021), paper
// section "Full-body Motion Diffusion Model". The paper writes abar_t = prod beta_s; the
// standard (and this code) is abar_t = prod (1 - beta_s).
#pragma once

#include <ATen/core/Tensor.h>

#include "core/config.h"

namespace sa {

class NoiseSchedule {
 public:
  explicit NoiseSchedule(const DiffusionConfig& config);

  int steps() const { return steps_; }
  const at::Tensor& betas() const { return betas_; }                    // [T] float64
  const at::Tensor& alphas_cumprod() const { return alphas_cumprod_; }  // [T] float64, abar_t

  // abar_t for each element of t [B], shaped [B, 1, ...] to broadcast against `like`.
  at::Tensor abar(const at::Tensor& t, const at::Tensor& like) const {
    return gather(alphas_cumprod_, t, like);
  }
  // x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise. x0, noise: [B, ...]; t: [B] int64 in [0, T).
  at::Tensor q_sample(const at::Tensor& x0, const at::Tensor& t, const at::Tensor& noise) const;
  // The clean motion implied by x_t and the predicted noise eps.
  at::Tensor predict_x0(const at::Tensor& x_t, const at::Tensor& t, const at::Tensor& eps) const;
  // The noise implied by x_t and a clean motion x0.
  at::Tensor predict_eps(const at::Tensor& x_t, const at::Tensor& t, const at::Tensor& x0) const;
  // One DDIM step from t to t_prev (-1: to the clean motion) given x0 and eps (Song et al.,
  // eq. 12); eta = 0 is deterministic, otherwise `noise` [like x_t] adds sigma_t noise.
  at::Tensor ddim_step(const at::Tensor& x0, const at::Tensor& eps, int64_t t, int64_t t_prev,
                       double eta, const at::Tensor& noise = {}) const;

 private:
  // abar_t for each element of t, shaped to broadcast against `like`.
  at::Tensor gather(const at::Tensor& table, const at::Tensor& t, const at::Tensor& like) const;

  int steps_;
  at::Tensor betas_, alphas_cumprod_;
};

}  // namespace sa
