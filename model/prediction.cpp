#include "model/prediction.h"

#include <torch/torch.h>

#include <stdexcept>

namespace sa {

Prediction parse_prediction(const std::string& name) {
  if (name == "eps") return Prediction::kEps;
  if (name == "x0") return Prediction::kX0;
  if (name == "v") return Prediction::kV;
  throw std::invalid_argument("diffusion.prediction: expected eps|x0|v, got '" + name + "'");
}

const char* prediction_name(Prediction p) {
  return p == Prediction::kEps ? "eps" : p == Prediction::kX0 ? "x0" : "v";
}

at::Tensor prediction_target(const NoiseSchedule& schedule, Prediction p, const at::Tensor& x0,
                             const at::Tensor& noise, const at::Tensor& t) {
  if (p == Prediction::kEps) return noise;
  if (p == Prediction::kX0) return x0;
  auto abar = schedule.abar(t, x0);
  return abar.sqrt() * noise - (1 - abar).sqrt() * x0;
}

Denoised from_prediction(const NoiseSchedule& schedule, Prediction p, const at::Tensor& x_t,
                         const at::Tensor& t, const at::Tensor& out) {
  if (p == Prediction::kEps) return {schedule.predict_x0(x_t, t, out), out};
  if (p == Prediction::kX0) return {out, schedule.predict_eps(x_t, t, out)};
  auto abar = schedule.abar(t, x_t);
  auto a = abar.sqrt(), s = (1 - abar).sqrt();
  return {a * x_t - s * out, s * x_t + a * out};
}

at::Tensor min_snr_weights(const NoiseSchedule& schedule, Prediction p, const at::Tensor& t,
                           double gamma) {
  auto abar = schedule.alphas_cumprod().to(t.device()).index_select(0, t).to(torch::kFloat32);
  if (gamma <= 0) return torch::ones_like(abar);
  auto snr = abar / (1 - abar);
  auto w = torch::clamp_max(snr, gamma);
  if (p == Prediction::kEps) return w / snr;
  if (p == Prediction::kV) return w / (snr + 1);
  return w;
}

}  // namespace sa
