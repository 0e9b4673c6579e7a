#include "train/step_draws.h"

#include <torch/torch.h>

#include <algorithm>

namespace sa {

StepDraws draw_step(uint64_t seed, int64_t global, int64_t K, int64_t D, int T,
                    const DropoutRates& rates) {
  at::Generator gen = at::detail::createCPUGenerator(seed);
  StepDraws d;
  d.t = torch::randint(T, {global}, gen, torch::kLong);
  d.noise = torch::randn({global, K, D}, gen, torch::kFloat32);
  d.drop_self = torch::rand({global}, gen) < rates.stream;
  d.drop_partner = torch::rand({global}, gen) < rates.stream;
  d.drop_place = torch::rand({global}, gen) < rates.place;
  if (rates.both > 0) {
    const at::Tensor together = torch::rand({global}, gen) < rates.both;
    d.drop_self = d.drop_self | together;
    d.drop_partner = d.drop_partner | together;
  }
  d.drop_energy = rates.energy > 0 ? torch::rand({global}, gen) < rates.energy
                                   : torch::zeros({global}, torch::kBool);
  d.self_condition = rates.self_condition > 0 ? torch::rand({global}, gen) < rates.self_condition
                                              : torch::zeros({global}, torch::kBool);
  d.known = torch::zeros({global}, torch::kLong);
  if (rates.prefix > 0 && K > 1) {
    const at::Tensor given = torch::rand({global}, gen) < rates.prefix;
    const at::Tensor length = torch::randint(1, K, {global}, gen, torch::kLong);
    d.known = torch::where(given, length, d.known);
  }
  if (rates.partner_motion) {
    d.partner_noise = torch::randn({global, K, D}, gen, torch::kFloat32);
    d.drop_partner_motion = torch::rand({global}, gen) < rates.partner_motion_drop;
  }
  if (rates.low_t_share > 0) {
    const at::Tensor low = torch::rand({global}, gen) < rates.low_t_share;
    const int64_t hi = std::min<int64_t>(rates.low_t_max, T);
    d.t = torch::where(low, torch::randint(hi, {global}, gen, torch::kLong), d.t);
  }
  return d;
}

}  // namespace sa
