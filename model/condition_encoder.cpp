#include "model/condition_encoder.h"

#include <torch/torch.h>

#include "model/cpu_kernels.h"

#include <algorithm>
#include <cmath>

namespace sa {

torch::Tensor timestep_embedding(const torch::Tensor& t, int dim, double max_period) {
  const int half = dim / 2;
  auto freqs = torch::exp(-std::log(max_period) * torch::arange(half, torch::kFloat32) / half)
                   .to(t.device());
  auto args = t.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
  auto emb = torch::cat({torch::cos(args), torch::sin(args)}, 1);
  if (dim % 2) emb = torch::cat({emb, torch::zeros({t.size(0), 1}, emb.options())}, 1);
  return emb;
}

void ConditionEncoderImpl::set_audio_normalisation(const torch::Tensor& mean,
                                                   const torch::Tensor& std) {
  TORCH_CHECK(audio_mean_.defined(), "ConditionEncoder: built without audio_norm");
  TORCH_CHECK(mean.numel() == audio_mean_.numel() && std.numel() == audio_std_.numel(),
              "ConditionEncoder: audio normalisation of ", mean.numel(), " columns, the model has ",
              audio_mean_.numel());
  torch::NoGradGuard g;
  audio_mean_.copy_(mean.reshape({-1}));
  auto s = std.reshape({-1}).to(audio_std_.dtype());
  audio_std_.copy_(torch::where(s < 1e-6, torch::ones_like(s), s));
}

std::array<float, 3> partner_position_features(double x, double z) {
  const double d = std::hypot(x, z);
  if (d < 1e-9) return {0.0f, 0.0f, 0.0f};
  return {static_cast<float>(x / d), static_cast<float>(z / d), static_cast<float>(d)};
}

torch::Tensor motion_energy(const torch::Tensor& motion, const torch::Tensor& weights) {
  TORCH_CHECK(motion.dim() == 3 && motion.size(1) >= 2,
              "motion_energy: motion must be [B, K>=2, D], got ", motion.sizes());
  auto w = weights.to(motion.dtype()).view({1, 1, -1});
  auto change =
      (motion.narrow(1, 1, motion.size(1) - 1) - motion.narrow(1, 0, motion.size(1) - 1)).abs();
  const double channels = std::max<int64_t>(1, (weights != 0).sum().item<int64_t>());
  auto mean = (change * w).sum({1, 2}) / ((motion.size(1) - 1) * channels);
  return torch::log(mean + 1e-4);
}

void ConditionEncoderImpl::set_energy_channels(const torch::Tensor& weights) {
  TORCH_CHECK(has_energy(), "ConditionEncoder: built without energy");
  TORCH_CHECK(weights.numel() == energy_channels_.numel(), "ConditionEncoder: ", weights.numel(),
              " energy channel weights for motion of ", energy_channels_.numel());
  torch::NoGradGuard g;
  energy_channels_.copy_(weights.reshape({-1}));
}

void ConditionEncoderImpl::set_energy_distribution(const torch::Tensor& energies) {
  TORCH_CHECK(has_energy(), "ConditionEncoder: built without energy");
  TORCH_CHECK(energies.numel() > 0, "ConditionEncoder: no energies to set the distribution from");
  torch::NoGradGuard g;
  auto e = energies.reshape({-1}).to(torch::kFloat64);
  energy_mean_.fill_(e.mean().item<double>());
  const double sd = e.numel() > 1 ? e.std().item<double>() : 0.0;
  energy_std_.fill_(sd > 1e-6 ? sd : 1.0);
  energy_percentiles_.copy_(
      torch::quantile(e, torch::linspace(0, 1, 101, torch::kFloat64)).to(torch::kFloat32));
}

torch::Tensor ConditionEncoderImpl::energy_of(const torch::Tensor& motion) const {
  TORCH_CHECK(has_energy(), "ConditionEncoder: built without energy");
  TORCH_CHECK(energy_channels_.numel() == motion.size(-1), "ConditionEncoder: energy reads ",
              energy_channels_.numel(), " channels, the motion has ", motion.size(-1));
  return motion_energy(motion, energy_channels_.to(motion.device()));
}

double ConditionEncoderImpl::energy_at(double q) const {
  TORCH_CHECK(has_energy(), "ConditionEncoder: built without energy");
  const double x = std::clamp(q, 0.0, 1.0) * 100.0;
  const int i = std::min(99, static_cast<int>(x));
  const float* p = energy_percentiles_.data_ptr<float>();
  return p[i] + (x - i) * (p[i + 1] - p[i]);
}

ConditionEncoderImpl::ConditionEncoderImpl(int audio_dim, int hidden, int num_states,
                                           bool partner_position, bool audio_norm, int motion_dim)
    : hidden_(hidden) {
  if (audio_norm) {
    audio_mean_ = register_buffer("audio_mean", torch::zeros({audio_dim}));
    audio_std_ = register_buffer("audio_std", torch::ones({audio_dim}));
  }
  null_self_ = register_parameter("null_self", torch::zeros({audio_dim}));
  null_partner_ = register_parameter("null_partner", torch::zeros({audio_dim}));
  audio_in_ = register_module("audio_in", torch::nn::Linear(2 * audio_dim, hidden));
  audio_out_ = register_module("audio_out", torch::nn::Linear(hidden, hidden));
  time_in_ = register_module("time_in", torch::nn::Linear(hidden, hidden));
  time_out_ = register_module("time_out", torch::nn::Linear(hidden, hidden));
  state_ = register_module("state", torch::nn::Embedding(num_states, hidden));
  if (partner_position) {
    partner_in_ = register_module("partner_in", torch::nn::Linear(3, hidden));
    partner_out_ = register_module("partner_out", torch::nn::Linear(hidden, hidden));
    null_place_ = register_parameter("null_place", torch::zeros({hidden}));
  }
  if (motion_dim > 0) {
    energy_in_ = register_module("energy_in", torch::nn::Linear(1, hidden));
    energy_out_ = register_module("energy_out", torch::nn::Linear(hidden, hidden));
    null_energy_ = register_parameter("null_energy", torch::zeros({hidden}));
    energy_channels_ = register_buffer("energy_channels", torch::zeros({motion_dim}));
    energy_mean_ = register_buffer("energy_mean", torch::zeros({1}));
    energy_std_ = register_buffer("energy_std", torch::ones({1}));
    energy_percentiles_ = register_buffer("energy_percentiles", torch::zeros({101}));
  }
}

torch::Tensor ConditionEncoderImpl::forward(
    const torch::Tensor& audio_self, const torch::Tensor& audio_partner, const torch::Tensor& t,
    const torch::Tensor& state, const torch::Tensor& drop_self, const torch::Tensor& drop_partner,
    const torch::Tensor& partner, const torch::Tensor& energy) {
  auto replace = [](const torch::Tensor& audio, const torch::Tensor& drop,
                    const torch::Tensor& null) {
    if (!drop.defined()) return audio;
    return torch::where(drop.view({-1, 1, 1}), null.view({1, 1, -1}).expand_as(audio), audio);
  };
  auto standard = [&](const torch::Tensor& audio) {
    if (!audio_mean_.defined()) return audio;
    return (audio - audio_mean_.view({1, 1, -1})) / audio_std_.view({1, 1, -1});
  };
  auto audio = torch::cat({replace(standard(audio_self), drop_self, null_self_),
                           replace(standard(audio_partner), drop_partner, null_partner_)},
                          -1);
  auto a = dense(audio_out_, torch::silu(dense(audio_in_, audio)));  // [B, K, H]
  auto s = dense(time_out_, torch::silu(dense(time_in_, timestep_embedding(t, hidden_))))
               .unsqueeze(1);  // [B, 1, H]
  auto c = a + s + state_(state);
  const int64_t B = audio_self.size(0);
  // A per-clip input: an MLP of its features [B, F], the learned null where a row is NaN (or
  // all rows, undefined).
  auto clip_input = [&](const torch::Tensor& x, torch::nn::Linear& in, torch::nn::Linear& out,
                        const torch::Tensor& null) {
    at::Tensor r = null.view({1, -1}).expand({B, hidden_});
    if (!x.defined()) return r;
    auto known = torch::isnan(x.select(1, 0)).logical_not().view({-1, 1});
    auto e = dense(out, torch::silu(dense(in, torch::nan_to_num(x, 0.0))));
    return torch::where(known, e, r);
  };
  // The partner's place.
  if (!partner_in_.is_empty())
    c = c + clip_input(partner, partner_in_, partner_out_, null_place_).unsqueeze(1);
  // The clip's motion energy, standardised with the training clips'.
  if (!energy_in_.is_empty()) {
    at::Tensor z = energy.defined()
                       ? ((energy.to(c.dtype()) - energy_mean_) / energy_std_).view({-1, 1})
                       : at::Tensor();
    c = c + clip_input(z, energy_in_, energy_out_, null_energy_).unsqueeze(1);
  }
  return c;
}

}  // namespace sa
