#include "infer/sampler.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>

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
// place, the motion energy and the partner's motion condition both passes: CFG mixes the audio
// only.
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
    if (in.energy.defined()) {
      energy = in.energy.to(device);
      energy_both = torch::cat({energy, energy});
    }
    if (in.partner_rows.defined()) {
      partner_rows = in.partner_rows.to(torch::kLong);
    } else if (P == 2) {
      partner_rows = torch::tensor({1, 0}, torch::kLong);
    } else {
      partner_rows = torch::full({P}, -1, torch::kLong);
    }
    partner_rows = partner_rows.to(device);
  }
  // model.partner_motion: each row's partner's x_t, NaN rows where it has none.
  at::Tensor partner_motion(Denoiser& model, const at::Tensor& x) const {
    if (!model->partner_motion_conditioned()) return {};
    const at::Tensor rows = partner_rows.clamp_min(0), none = (partner_rows < 0).view({-1, 1, 1});
    return torch::where(none, torch::full_like(x, NAN), x.index_select(0, rows));
  }
  // model.prefix_condition: each sample's count of known frames, x_t holding them clean.
  void set_known(int64_t P, int64_t L, const at::Device& device) {
    known = torch::full({P}, L, torch::kLong).to(device);
    known_both = torch::cat({known, known});
  }
  // The network's output at x_t, mixed as scale * conditional + (1 - scale) * unconditional.
  // x0_self: the estimate both passes read (model.self_condition; undefined: zeros).
  at::Tensor operator()(Denoiser& model, const at::Tensor& x, const at::Tensor& tv, double scale,
                        const at::Tensor& x0_self) const {
    const at::Tensor partner_x = partner_motion(model, x);
    if (scale == 1.0)  // the conditional pass alone
      return model(x, tv, in.audio_self, in.audio_partner, in.state, at::Tensor(), at::Tensor(),
                   partner, energy, x0_self, known, partner_x);
    const int64_t P = x.size(0);
    auto both = [](const at::Tensor& v) { return v.defined() ? torch::cat({v, v}) : v; };
    auto out_both = model(both(x), both(tv), audio_self, audio_partner, state, drop_mask, drop_mask,
                          partner_both, energy_both, both(x0_self), known_both, both(partner_x));
    return scale * out_both.narrow(0, 0, P) + (1 - scale) * out_both.narrow(0, P, P);
  }

  const RoundInput& in;
  at::Tensor drop_mask, audio_self, audio_partner, state, partner, partner_both, energy,
      energy_both, known, known_both, partner_rows;
};

// Interaction guidance on the predicted x0 of step i (of `steps`, the first `guided_steps`
// guided). `carry`: the accumulated edit (gradient guidance of x0 and v models).
at::Tensor guide(at::Tensor x0, const Guidance& guidance, const RoundInput& in,
                 Prediction prediction, size_t i, size_t steps, int guided_steps, int64_t t,
                 at::Tensor& carry) {
  const bool guided = static_cast<int>(i) < guided_steps;
  const int known = in.prefix.defined() ? static_cast<int>(in.prefix.size(1)) : 0;
  if (guidance.options().mode == GuidanceMode::kProject) {
    // The edit reaches the next step through x_t; the last step's x0 is edited too, so the
    // output meets the constraints whatever the network did with them.
    // A nod adds its pitch at the last step alone: added at every step, the network would keep
    // each addition and the nods would grow with the steps.
    const bool last = i + 1 == steps;
    if (guided || (guided_steps > 0 && last))
      x0 = guidance.project(x0, in.constraints, known, last);
    if (t > guidance.options().imitation_cutoff) x0 = guidance.apply_imitation(x0, in.constraints);
    return x0;
  }
  // An eps model carries an edit of x0 to the next step through x_t (its x0 is x_t minus the
  // predicted noise); an x0 or v model predicts x0 afresh and, at high noise, all but ignores
  // x_t. infer.guidance_carry adds the accumulated edit to later x0 predictions (all, or while
  // guided) for those models.
  const bool carry_all = guidance.options().carry == GuidanceCarry::kAll,
             carry_guided = guidance.options().carry == GuidanceCarry::kGuided;
  const at::Tensor predicted = x0;
  if (carry.defined() && (carry_all || guided)) x0 = x0 + carry;
  if (guided) x0 = guidance.apply_trajectory(x0, in.constraints, known);
  if (t > guidance.options().imitation_cutoff) x0 = guidance.apply_imitation(x0, in.constraints);
  if (prediction != Prediction::kEps && (carry_all || carry_guided)) carry = x0 - predicted;
  return x0;
}

}  // namespace

void continue_seam(at::Tensor& x0, const at::Tensor& prefix, int64_t frames) {
  const int64_t L = prefix.size(1), K = x0.size(1), n = std::min<int64_t>(frames, K - L);
  if (L == 0 || n <= 0) return;
  const auto residual = prefix.narrow(1, L - 1, 1) - x0.narrow(1, L - 1, 1);  // [P, 1, D]
  const auto j = torch::arange(n, x0.options());
  const auto w = (0.5 * (1 + torch::cos(M_PI * j / n))).view({1, n, 1});
  x0.narrow(1, L, n).add_(residual * w);
}

at::Tensor sample_round(Denoiser& model, const NoiseSchedule& schedule, Prediction prediction,
                        const Guidance* guidance, const DdimOptions& ddim, const RoundInput& in,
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
  const auto ts = ddim_timesteps(schedule.steps(), ddim.steps);
  const int guided_steps =
      guidance ? static_cast<int>(guidance->options().tau * ts.size() + 1e-9) : 0;
  CfgInputs network(in, device);
  // model.prefix_condition: the known frames enter x_t clean and flagged; otherwise noised to
  // each step's level (inpainting by replacement).
  const bool clean_prefix = L > 0 && model->prefix_conditioned();
  if (clean_prefix) network.set_known(P, L, device);
  at::Tensor x0, carry, own;
  // What the network sees of the known frames is clamped like x0: dimensions that are (near)
  // constant in the data have a tiny std, and the previous round's deviations there (a head
  // the director turned) reach many stds. The output keeps them as they are, and the join
  // continues them, so the round starts where the last one ended.
  const at::Tensor prefix_in =
      L > 0 && ddim.clamp_x0 > 0 ? in.prefix.clamp(-ddim.clamp_x0, ddim.clamp_x0) : in.prefix;
  for (size_t i = 0; i < ts.size(); ++i) {
    auto start = Clock::now();
    const int64_t t = ts[i], t_prev = i + 1 < ts.size() ? ts[i + 1] : -1;
    auto tv = torch::full({P}, t, torch::kLong).to(device);
    if (clean_prefix)
      x.narrow(1, 0, L).copy_(prefix_in);
    else if (L > 0)
      x.narrow(1, 0, L).copy_(schedule.q_sample(prefix_in, tv, randn({P, L, D})));
    auto net_start = Clock::now();
    // model.self_condition: the network reads its own x0 of the last step (clamped, before the
    // guidance and the known frames: what training gave it), none at the first step. The edits
    // reach it through x_t, as without self-conditioning. Fed the edited x0 instead, the
    // directed FGD on the quickstart corpus's validation split was 6.32 against 5.01, and 3.28
    // against 2.88 on the pause corpus's (docs/generation.md "Strokes made half-way").
    const at::Tensor out = network(model, x, tv, t >= ddim.cfg_min_t ? ddim.cfg_scale : 1.0,
                                   model->self_conditioned() ? own : at::Tensor());
    auto net_end = Clock::now();
    Denoised den = from_prediction(schedule, prediction, x, tv, out);
    x0 = den.x0;
    if (ddim.clamp_x0 > 0) x0 = x0.clamp(-ddim.clamp_x0, ddim.clamp_x0);
    if (model->self_conditioned()) own = x0.clone();  // the edits below are in place
    if (guidance) x0 = guide(x0, *guidance, in, prediction, i, ts.size(), guided_steps, t, carry);
    if (L > 0 && ddim.seam_frames > 0 && t >= ddim.seam_min_t)
      continue_seam(x0, in.prefix, ddim.seam_frames);
    if (L > 0) x0.narrow(1, 0, L).copy_(in.prefix);
    // The network's eps is kept: the edited x0 then moves x_{t-1} by sqrt(abar_{t-1}) dx0
    // (recomputing eps from the edited x0 would cancel most of the edit at high noise).
    x = schedule.ddim_step(x0, den.eps, t, t_prev, ddim.eta,
                           ddim.eta > 0 ? randn({P, K, D}) : at::Tensor());
    if (timing) {
      double net = std::chrono::duration<double>(net_end - net_start).count();
      timing->network_s += net;
      timing->other_s += std::chrono::duration<double>(Clock::now() - start).count() - net;
    }
  }
  // The network's output: the output filters are the caller's (infer/postprocess.h).
  return x0;
}

}  // namespace sa
