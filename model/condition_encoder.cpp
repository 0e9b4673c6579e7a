#include "model/condition_encoder.h"

#include <torch/torch.h>

#include "model/cpu_kernels.h"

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

ConditionEncoderImpl::ConditionEncoderImpl(int audio_dim, int hidden, int num_states,
                                           bool partner_position, bool audio_norm)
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
}

torch::Tensor ConditionEncoderImpl::forward(const torch::Tensor& audio_self,
                                            const torch::Tensor& audio_partner,
                                            const torch::Tensor& t, const torch::Tensor& state,
                                            const torch::Tensor& drop_self,
                                            const torch::Tensor& drop_partner,
                                            const torch::Tensor& partner) {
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
  if (partner_in_.is_empty()) return c;
  // The partner's place: an MLP of its features, the learned null where it is unknown.
  const int64_t B = audio_self.size(0);
  at::Tensor place = null_place_.view({1, -1}).expand({B, hidden_});
  if (partner.defined()) {
    auto known = torch::isnan(partner.select(1, 0)).logical_not().view({-1, 1});
    auto e = dense(partner_out_, torch::silu(dense(partner_in_, torch::nan_to_num(partner, 0.0))));
    place = torch::where(known, e, place);
  }
  return c + place.unsqueeze(1);
}

}  // namespace sa
