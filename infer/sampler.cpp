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

namespace {

// The network's inputs for both classifier-free guidance passes: conditional first,
// unconditional second (both audio streams replaced by the null embedding). The partner's
// place conditions both passes: CFG mixes the audio only.
struct CfgInputs {
  CfgInputs(const RoundInput& in, const at::Device& device) : in(in) {
    const int64_t P = in.audio_self.size(0);
    auto keep = torch::zeros({P}, torch::kBool), drop = torch::ones({P}, torch::kBool);
    drop_mask = torch::cat({keep, drop}).to(device);
    audio_self = torch::cat({in.audio_self, in.audio_self});
    audio_partner = torch::cat({in.audio_partner, in.audio_partner});
    state = torch::cat({in.state, in.state});
    if (in.partner.defined()) {
      partner = in.partner.to(device);
      partner_both = torch::cat({partner, partner});
    }
  }
  // The network's output at x_t, mixed as scale * conditional + (1 - scale) * unconditional.
  at::Tensor operator()(Denoiser& model, const at::Tensor& x, const at::Tensor& tv,
                        double scale) const {
    if (scale == 1.0)  // the conditional pass alone
      return model(x, tv, in.audio_self, in.audio_partner, in.state, at::Tensor(), at::Tensor(),
                   partner);
    const int64_t P = x.size(0);
    auto out_both = model(torch::cat({x, x}), torch::cat({tv, tv}), audio_self, audio_partner,
                          state, drop_mask, drop_mask, partner_both);
    return scale * out_both.narrow(0, 0, P) + (1 - scale) * out_both.narrow(0, P, P);
  }

  const RoundInput& in;
  at::Tensor drop_mask, audio_self, audio_partner, state, partner, partner_both;
};

// Interaction guidance on the predicted x0 of step i (of `steps`, the first `guided_steps`
// guided). `carry`: the accumulated edit (gradient guidance of x0 and v models).
at::Tensor guide(at::Tensor x0, const Guidance& guidance, const InferConfig& config,
                 const RoundInput& in, Prediction prediction, size_t i, size_t steps,
                 int guided_steps, int64_t t, at::Tensor& carry) {
  const bool guided = static_cast<int>(i) < guided_steps;
  const int known = in.prefix.defined() ? static_cast<int>(in.prefix.size(1)) : 0;
  if (config.guidance == "project") {
    // The edit reaches the next step through x_t; the last step's x0 is edited too, so the
    // output meets the constraints whatever the network did with them.
    // A nod adds its pitch at the last step alone: added at every step, the network would keep
    // each addition and the nods would grow with the steps.
    const bool last = i + 1 == steps;
    if (guided || (guided_steps > 0 && last))
      x0 = guidance.project(x0, in.constraints, known, last);
    if (t > config.imitation_cutoff) x0 = guidance.apply_imitation(x0, in.constraints);
    return x0;
  }
  // An eps model carries an edit of x0 to the next step through x_t (its x0 is x_t minus the
  // predicted noise); an x0 or v model predicts x0 afresh and, at high noise, all but ignores
  // x_t. infer.guidance_carry adds the accumulated edit to later x0 predictions (all, or while
  // guided) for those models.
  const bool carry_all = config.guidance_carry == "all",
             carry_guided = config.guidance_carry == "guided";
  const at::Tensor predicted = x0;
  if (carry.defined() && (carry_all || guided)) x0 = x0 + carry;
  if (guided) x0 = guidance.apply_trajectory(x0, in.constraints, known);
  if (t > config.imitation_cutoff) x0 = guidance.apply_imitation(x0, in.constraints);
  if (prediction != Prediction::kEps && (carry_all || carry_guided)) carry = x0 - predicted;
  return x0;
}

}  // namespace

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
  const CfgInputs network(in, device);
  at::Tensor x0, carry;
  // What the network sees of the known frames is clamped like x0: dimensions that are (near)
  // constant in the data have a tiny std, and the previous round's deviations there (a head
  // the director turned) reach many stds. The output keeps them as they are, and the join
  // continues them, so the round starts where the last one ended.
  const at::Tensor prefix_in =
      L > 0 && config.clamp_x0 > 0 ? in.prefix.clamp(-config.clamp_x0, config.clamp_x0) : in.prefix;
  for (size_t i = 0; i < ts.size(); ++i) {
    auto start = Clock::now();
    const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
    auto tv = torch::full({P}, t, torch::kLong).to(device);
    if (L > 0) x.narrow(1, 0, L).copy_(schedule.q_sample(prefix_in, tv, randn({P, L, D})));
    auto net_start = Clock::now();
    const at::Tensor out = network(model, x, tv, t >= config.cfg_min_t ? config.cfg_scale : 1.0);
    auto net_end = Clock::now();
    Denoised den = from_prediction(schedule, prediction, x, tv, out);
    x0 = den.x0;
    if (config.clamp_x0 > 0) x0 = x0.clamp(-config.clamp_x0, config.clamp_x0);
    if (guidance)
      x0 = guide(x0, *guidance, config, in, prediction, i, ts.size(), guided_steps, t, carry);
    if (L > 0) x0.narrow(1, 0, L).copy_(in.prefix);
    // The network's eps is kept: the edited x0 then moves x_{t-1} by sqrt(abar_{t-1}) dx0
    // (recomputing eps from the edited x0 would cancel most of the edit at high noise).
    x = schedule.ddim_step(x0, den.eps, t, t_prev, config.eta,
                           config.eta > 0 ? randn({P, K, D}) : at::Tensor());
    if (timing) {
      double net = std::chrono::duration<double>(net_end - net_start).count();
      timing->network_s += net;
      timing->other_s += std::chrono::duration<double>(Clock::now() - start).count() - net;
    }
  }
  // The optional last step (infer.output_smooth_s: 0 in base.yaml, 0.04 s in configs/small.yaml;
  // docs/generation.md "Upper-body shimmer"): the upper
  // body's frame-to-frame shimmer low-passed after the join, the known frames as context only (the
  // join's own curve smoothed with the rest; before it, the join's jerk stood out 1.3-2x over
  // the smoothed frames' median).
  if (L >= 2 && config.join_frames > 0)
    blend_join(x0, L, config.join_frames, in.position_only_join);
  if (config.output_smooth_s > 0 && !in.smooth_dims.empty())
    smooth_frames(x0, in.smooth_dims, config.output_smooth_s * in.fps, L);
  if (config.still_smooth_s > 0 && !in.still_dims.empty())
    smooth_still(x0, in.still_dims, in.still_scale, config.still_smooth_s * in.fps,
                 config.still_speed_deg_s * M_PI / 180 / in.fps, L);
  return x0;
}

namespace {

// The columns `idx` of x0 [P, K, D] low-passed over frames: [P, K, d].
at::Tensor lowpass_columns(const at::Tensor& x0, const at::Tensor& idx, double sigma) {
  const int64_t K = x0.size(1);
  const int64_t r = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(3 * sigma)));
  auto k = torch::arange(-r, r + 1, torch::kFloat32);
  auto kernel = torch::exp(-0.5 * k * k / (sigma * sigma));
  kernel = (kernel / kernel.sum()).to(x0.device()).view({1, 1, -1});
  auto cols = x0.index_select(2, idx).permute({0, 2, 1}).contiguous();  // [P, d, K]
  const int64_t P = cols.size(0), d = cols.size(1);
  // Padded by point reflection about the end frames (2 x_end - x_(end -+ i)): a straight line
  // continues as itself and each end frame keeps its value. A replicated edge would bend a
  // moving part flat at the window's last frames, the next round's known frames, whose velocity
  // the join continues; a least-squares line through the last frames measured worse (generator
  // FGD 6.07 against 5.62, the join 1.23 against 1.00 over the median).
  auto flat = cols.view({P * d, 1, K});
  const int64_t rr = std::min<int64_t>(r, K - 1);
  auto first = flat.narrow(2, 0, 1), last = flat.narrow(2, K - 1, 1);
  auto head = 2 * first - flat.narrow(2, 1, rr).flip({2});
  auto tail = 2 * last - flat.narrow(2, K - 1 - rr, rr).flip({2});
  auto padded = torch::cat({head, flat, tail}, 2);
  if (rr < r)
    padded = torch::nn::functional::pad(
        padded, torch::nn::functional::PadFuncOptions({r - rr, r - rr}).mode(torch::kReplicate));
  return torch::conv1d(padded, kernel).view({P, d, K}).permute({0, 2, 1});
}

}  // namespace

void smooth_frames(at::Tensor& x0, const std::vector<int64_t>& dims, double sigma, int64_t from) {
  const int64_t K = x0.size(1);
  if (sigma <= 0 || dims.empty() || from >= K) return;
  auto idx = torch::tensor(dims, torch::kLong).to(x0.device());
  auto smooth = lowpass_columns(x0, idx, sigma);
  x0.narrow(1, from, K - from).index_copy_(2, idx, smooth.narrow(1, from, K - from).contiguous());
}

void smooth_still(at::Tensor& x0, const std::vector<int64_t>& dims,
                  const std::vector<double>& scale, double sigma, double still_speed,
                  int64_t from) {
  const int64_t K = x0.size(1), d = static_cast<int64_t>(dims.size());
  if (sigma <= 0 || still_speed <= 0 || d < 3 || d % 3 || scale.size() != dims.size() ||
      from >= K || K < 3)
    return;
  auto idx = torch::tensor(dims, torch::kLong).to(x0.device());
  auto raw = x0.index_select(2, idx);             // [P, K, d]
  auto smooth = lowpass_columns(x0, idx, sigma);  // [P, K, d]
  auto s = torch::tensor(std::vector<float>(scale.begin(), scale.end())).to(x0.device());
  // The rate of change (radians a frame): central differences, one-sided at the ends.
  auto y = smooth * s;
  auto rate = torch::cat(
      {y.narrow(1, 1, 1) - y.narrow(1, 0, 1), (y.narrow(1, 2, K - 2) - y.narrow(1, 0, K - 2)) / 2,
       y.narrow(1, K - 1, 1) - y.narrow(1, K - 2, 1)},
      1);
  const int64_t P = x0.size(0), joints = d / 3;
  auto speed = rate.view({P, K, joints, 3}).norm(2, 3);  // [P, K, joints]
  // Its envelope over twice the width: within a gait cycle the speed passes through zero at
  // every turn of a swing, and a weight that followed it would switch the low-pass on and off
  // there (the walk's leg jerk 103 -> 132 m/s³ at 0.25 s).
  speed = lowpass_columns(speed, torch::arange(joints, torch::kLong).to(x0.device()), 2 * sigma);
  auto w = 1 / (1 + (speed / still_speed).pow(4));
  w = w.unsqueeze(3).expand({P, K, joints, 3}).reshape({P, K, d});
  // After known frames the correction eases in from zero (a smootherstep over the filter's
  // reach, 3 sigma): the new frames leave the known ones at the join's position and velocity
  // (blend_join); a correction at full weight from the first new frame measured the join's
  // jerk 1.3x (legs) to 6x (upper body) over the median.
  if (from > 0) {
    const int64_t n = std::min<int64_t>(K - from, std::max<int64_t>(1, std::llround(3 * sigma)));
    auto u = torch::arange(1, n + 1, torch::kFloat32).to(x0.device()) / double(n);
    auto ease = torch::ones({K}, torch::kFloat32).to(x0.device());
    ease.narrow(0, 0, from).zero_();
    ease.narrow(0, from, n).copy_(u * u * u * (u * (u * 6 - 15) + 10));
    w = w * ease.view({1, K, 1});
  }
  auto out = raw + w * (smooth - raw);
  // A non-finite value upstream stays where it is: the low-pass and its envelope would spread
  // it over the joint's whole window.
  out = torch::where(torch::isfinite(out), out, raw);
  x0.narrow(1, from, K - from).index_copy_(2, idx, out.narrow(1, from, K - from).contiguous());
}

void blend_join(at::Tensor& x0, int64_t known, int frames,
                const std::vector<int64_t>& position_only) {
  const int64_t K = x0.size(1), n = std::min<int64_t>(frames, K - known);
  if (known < 2 || n <= 0) return;
  if (!position_only.empty()) {
    // These columns join in position alone: the gap to the known part continued one frame,
    // faded out with a smoothstep (their frame-to-frame noise in normalised units would throw
    // a velocity match far off).
    auto idx = torch::tensor(position_only, torch::kLong).to(x0.device());
    auto rest = x0.index_select(2, idx);
    auto offset = 2 * rest.select(1, known - 1) - rest.select(1, known - 2) - rest.select(1, known);
    for (int64_t k = 0; k < n; ++k) {
      const double u = double(k) / n, fade = 1 - u * u * (3 - 2 * u);
      rest.select(1, known + k).add_(offset, fade);
    }
    blend_join(x0, known, frames);
    x0.index_copy_(2, idx, rest);
    return;
  }
  auto at = [&](int64_t k) { return x0.select(1, k); };  // [P, D]
  // The known motion continued one frame from its last (position, velocity and acceleration per
  // frame by finite differences: the join must continue the frames as they are, noise and all),
  // against the new frames' own at their first.
  const at::Tensor v_known = at(known - 1) - at(known - 2);
  const at::Tensor a_known =
      known >= 3 ? v_known - (at(known - 2) - at(known - 3)) : torch::zeros_like(v_known);
  const at::Tensor p_known = at(known - 1) + v_known + a_known;
  const at::Tensor v_new = K - known >= 2 ? at(known + 1) - at(known) : v_known + a_known;
  const at::Tensor a_new = K - known >= 3 ? at(known + 2) - 2 * at(known + 1) + at(known) : a_known;
  const at::Tensor dp = p_known - at(known), dv = v_known + a_known - v_new, da = a_known - a_new;
  // The offset o(k) = dp + dv k + da k^2 / 2 + c3 k^3 + c4 k^4 + c5 k^5 that reaches 0 with zero
  // velocity and acceleration at k = n (the quintic of inertialization): added to the new
  // frames, it makes the join continuous in position, velocity and acceleration.
  const double N = static_cast<double>(n);
  const at::Tensor c3 = -(20 * dp + 12 * dv * N + 3 * da * N * N) / (2 * N * N * N);
  const at::Tensor c4 = (30 * dp + 16 * dv * N + 3 * da * N * N) / (2 * N * N * N * N);
  const at::Tensor c5 = -(12 * dp + 6 * dv * N + da * N * N) / (2 * N * N * N * N * N);
  for (int64_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    at(known + k).add_(dp + dv * x + da * (0.5 * x * x) + c3 * (x * x * x) + c4 * (x * x * x * x) +
                       c5 * (x * x * x * x * x));
  }
}

}  // namespace sa
