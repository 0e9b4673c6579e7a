#include "model/noise_schedule.h"

#include <torch/torch.h>

#include <cmath>

namespace sa {

NoiseSchedule::NoiseSchedule(const DiffusionConfig& c) : steps_(c.steps) {
  auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  if (c.schedule == "cosine") {
    // Nichol & Dhariwal 2021: abar(t) = f(t) / f(0), f(t) = cos^2(((t/T) + s) / (1 + s) * pi/2).
    const double s = 0.008;
    auto f = [&](double t) {
      return std::pow(std::cos((t / c.steps + s) / (1 + s) * M_PI / 2), 2);
    };
    std::vector<double> b(c.steps);
    for (int i = 0; i < c.steps; ++i) b[i] = std::min(1 - f(i + 1) / f(i), 0.999);
    betas_ = torch::tensor(b, opts);
  } else {
    betas_ = torch::linspace(c.beta_start, c.beta_end, c.steps, opts);
  }
  alphas_cumprod_ = torch::cumprod(1.0 - betas_, 0);
}

at::Tensor NoiseSchedule::gather(const at::Tensor& table, const at::Tensor& t,
                                 const at::Tensor& like) const {
  auto v = table.to(like.device()).index_select(0, t.to(like.device())).to(like.scalar_type());
  std::vector<int64_t> shape(like.dim(), 1);
  shape[0] = t.size(0);
  return v.view(shape);
}

at::Tensor NoiseSchedule::q_sample(const at::Tensor& x0, const at::Tensor& t,
                                   const at::Tensor& noise) const {
  auto abar = gather(alphas_cumprod_, t, x0);
  return abar.sqrt() * x0 + (1 - abar).sqrt() * noise;
}

at::Tensor NoiseSchedule::predict_x0(const at::Tensor& x_t, const at::Tensor& t,
                                     const at::Tensor& eps) const {
  auto abar = gather(alphas_cumprod_, t, x_t);
  return (x_t - (1 - abar).sqrt() * eps) / abar.sqrt();
}

at::Tensor NoiseSchedule::predict_eps(const at::Tensor& x_t, const at::Tensor& t,
                                      const at::Tensor& x0) const {
  auto abar = gather(alphas_cumprod_, t, x_t);
  return (x_t - abar.sqrt() * x0) / (1 - abar).sqrt();
}

at::Tensor NoiseSchedule::ddim_step(const at::Tensor& x0, const at::Tensor& eps, int64_t t,
                                    int64_t t_prev, double eta, const at::Tensor& noise) const {
  const double abar = alphas_cumprod_[t].item<double>();
  const double abar_prev = t_prev >= 0 ? alphas_cumprod_[t_prev].item<double>() : 1.0;
  const double sigma = eta * std::sqrt((1 - abar_prev) / (1 - abar) * (1 - abar / abar_prev));
  auto x =
      std::sqrt(abar_prev) * x0 + std::sqrt(std::max(0.0, 1 - abar_prev - sigma * sigma)) * eps;
  if (sigma > 0 && noise.defined()) x = x + sigma * noise;
  return x;
}

}  // namespace sa
