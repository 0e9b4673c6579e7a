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

ConditionEncoderImpl::ConditionEncoderImpl(int audio_dim, int hidden, int num_states)
    : hidden_(hidden) {
  null_self_ = register_parameter("null_self", torch::zeros({audio_dim}));
  null_partner_ = register_parameter("null_partner", torch::zeros({audio_dim}));
  audio_in_ = register_module("audio_in", torch::nn::Linear(2 * audio_dim, hidden));
  audio_out_ = register_module("audio_out", torch::nn::Linear(hidden, hidden));
  time_in_ = register_module("time_in", torch::nn::Linear(hidden, hidden));
  time_out_ = register_module("time_out", torch::nn::Linear(hidden, hidden));
  state_ = register_module("state", torch::nn::Embedding(num_states, hidden));
}

torch::Tensor ConditionEncoderImpl::forward(const torch::Tensor& audio_self,
                                            const torch::Tensor& audio_partner,
                                            const torch::Tensor& t, const torch::Tensor& state,
                                            const torch::Tensor& drop_self,
                                            const torch::Tensor& drop_partner) {
  auto replace = [](const torch::Tensor& audio, const torch::Tensor& drop,
                    const torch::Tensor& null) {
    if (!drop.defined()) return audio;
    return torch::where(drop.view({-1, 1, 1}), null.view({1, 1, -1}).expand_as(audio), audio);
  };
  auto audio = torch::cat({replace(audio_self, drop_self, null_self_),
                           replace(audio_partner, drop_partner, null_partner_)},
                          -1);
  auto a = dense(audio_out_, torch::silu(dense(audio_in_, audio)));  // [B, K, H]
  auto s = dense(time_out_, torch::silu(dense(time_in_, timestep_embedding(t, hidden_))))
               .unsqueeze(1);  // [B, 1, H]
  return a + s + state_(state);
}

}  // namespace sa
