#include "infer/sampler.h"

#include <torch/torch.h>

#include <chrono>

namespace sa {

std::vector<int64_t> ddim_timesteps(int T, int steps) {
  std::vector<int64_t> ts;
  const double stride = double(T) / steps;
  for (int i = steps - 1; i >= 0; --i)
    ts.push_back(std::min<int64_t>(T - 1, static_cast<int64_t>(i * stride)));
  ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
  return ts;
}

at::Tensor sample_round(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                        const Guidance* guidance, const InferConfig& config, const RoundInput& in,
                        at::Generator& gen, SamplerTiming* timing) {
  using Clock = std::chrono::steady_clock;
  torch::NoGradGuard no_grad;
  const auto device = in.audio_self.device();
  const int64_t P = in.audio_self.size(0), K = in.audio_self.size(1),
                D = model->options().motion_dim;
  const int64_t L = in.prefix.defined() ? in.prefix.size(1) : 0;
  auto randn = [&](std::vector<int64_t> shape) {
    return torch::randn(shape, gen, torch::kFloat32).to(device);
  };
  auto x = randn({P, K, D});
  const auto ts = ddim_timesteps(schedule.steps(), config.ddim_steps);
  const int guided_steps = static_cast<int>(config.tau * ts.size() + 1e-9);
  // Conditional first, unconditional second (both audio streams replaced by the null embedding).
  auto keep = torch::zeros({P}, torch::kBool), drop = torch::ones({P}, torch::kBool);
  auto drop_mask = torch::cat({keep, drop}).to(device);
  auto audio_self = torch::cat({in.audio_self, in.audio_self}),
       audio_partner = torch::cat({in.audio_partner, in.audio_partner});
  auto state = torch::cat({in.state, in.state});
  at::Tensor x0, carry;
  for (size_t i = 0; i < ts.size(); ++i) {
    auto start = Clock::now();
    const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
    auto tv = torch::full({P}, t, torch::kLong).to(device);
    if (L > 0) x.narrow(1, 0, L).copy_(schedule.q_sample(in.prefix, tv, randn({P, L, D})));
    auto net_start = Clock::now();
    const double scale = t >= config.cfg_min_t ? config.cfg_scale : 1.0;
    at::Tensor out;
    if (scale == 1.0) {  // the conditional pass alone
      out = model(x, tv, in.audio_self, in.audio_partner, in.state);
    } else {
      auto out_both = model(torch::cat({x, x}), torch::cat({tv, tv}), audio_self, audio_partner,
                            state, drop_mask, drop_mask);
      out = scale * out_both.narrow(0, 0, P) + (1 - scale) * out_both.narrow(0, P, P);
    }
    auto net_end = Clock::now();
    Denoised den = from_prediction(schedule, prediction, x, tv, out);
    x0 = den.x0;
    const at::Tensor& eps = den.eps;
    if (config.clamp_x0 > 0) x0 = x0.clamp(-config.clamp_x0, config.clamp_x0);
    if (guidance) {
      // An eps model carries an edit of x0 to the next step through x_t (its x0 is x_t minus
      // the predicted noise); an x0 or v model predicts x0 afresh and, at high noise, all but
      // ignores x_t, so each step would lose the edits before it. Those models carry the
      // accumulated edit forward explicitly.
      const at::Tensor predicted = x0;
      if (carry.defined()) x0 = x0 + carry;
      if (static_cast<int>(i) < guided_steps) x0 = guidance->apply_trajectory(x0, in.constraints);
      if (t > config.imitation_cutoff) x0 = guidance->apply_imitation(x0, in.constraints);
      if (prediction != Prediction::kEps) carry = x0 - predicted;
    }
    if (L > 0) x0.narrow(1, 0, L).copy_(in.prefix);
    // The network's eps is kept: the edited x0 then moves x_{t-1} by sqrt(abar_{t-1}) dx0
    // (recomputing eps from the edited x0 would cancel most of the edit at high noise).
    x = schedule.ddim_step(x0, eps, t, t_prev, config.eta,
                           config.eta > 0 ? randn({P, K, D}) : at::Tensor());
    if (timing) {
      double net = std::chrono::duration<double>(net_end - net_start).count();
      timing->network_s += net;
      timing->other_s += std::chrono::duration<double>(Clock::now() - start).count() - net;
    }
  }
  if (L >= 2 && config.join_frames > 0) blend_join(x0, L, config.join_frames);
  return x0;
}

void blend_join(at::Tensor& x0, int64_t known, int frames) {
  const int64_t K = x0.size(1), n = std::min<int64_t>(frames, K - known);
  if (known < 2 || n <= 0) return;
  auto continued = 2 * x0.select(1, known - 1) - x0.select(1, known - 2);  // [P, D]
  auto offset = continued - x0.select(1, known);
  for (int64_t k = 0; k < n; ++k) {
    const double u = double(k) / n, fade = 1 - u * u * (3 - 2 * u);
    x0.select(1, known + k).add_(offset, fade);
  }
}

}  // namespace sa
