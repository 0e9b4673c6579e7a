#include "train/fused_adamw.h"

#include <ATen/Parallel.h>
#include <c10/util/string_utils.h>
#include <torch/csrc/autograd/grad_mode.h>
#include <torch/types.h>

#include <cmath>

namespace sa {
namespace {

bool fusable(const torch::Tensor& p, const torch::optim::AdamWOptions& o) {
  const auto& g = p.grad();
  return !o.amsgrad() && p.device().is_cpu() && p.scalar_type() == torch::kFloat &&
         p.is_contiguous() && g.scalar_type() == torch::kFloat && g.is_contiguous() &&
         !g.is_sparse();
}

}  // namespace

torch::Tensor FusedAdamW::step(LossClosure closure) {
  bool all = true;
  for (auto& group : param_groups_) {
    const auto& o = static_cast<const torch::optim::AdamWOptions&>(group.options());
    for (auto& p : group.params())
      if (p.grad().defined()) all = all && fusable(p, o);
  }
  if (!all) return torch::optim::AdamW::step(std::move(closure));

  torch::NoGradGuard no_grad;
  torch::Tensor loss;
  if (closure) {
    at::AutoGradMode enable_grad(true);
    loss = closure();
  }
  for (auto& group : param_groups_) {
    const auto& o = static_cast<const torch::optim::AdamWOptions&>(group.options());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      // The state as torch::optim::AdamW keeps it (key, step count, moments).
      const std::string key = c10::guts::to_string(p.unsafeGetTensorImpl());
      auto it = state_.find(key);
      if (it == state_.end()) {
        auto s = std::make_unique<torch::optim::AdamWParamState>();
        s->step(0);
        s->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        s->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        it = state_.emplace(key, std::move(s)).first;
      }
      auto& s = static_cast<torch::optim::AdamWParamState&>(*it->second);
      s.step(s.step() + 1);
      const double beta1 = std::get<0>(o.betas()), beta2 = std::get<1>(o.betas());
      // The same scalars, in the same order, as AdamW::step's tensor operations.
      const float decay = static_cast<float>(1 - o.lr() * o.weight_decay());  // 1 without
      const float b1 = static_cast<float>(beta1), a1 = static_cast<float>(1 - beta1);
      const float b2 = static_cast<float>(beta2), a2 = static_cast<float>(1 - beta2);
      const float root_bc2 = static_cast<float>(std::sqrt(1 - std::pow(beta2, s.step())));
      const float eps = static_cast<float>(o.eps());
      const float step_size = static_cast<float>(-(o.lr() / (1 - std::pow(beta1, s.step()))));
      float* __restrict w = p.data_ptr<float>();
      const float* __restrict g = p.grad().data_ptr<float>();
      float* __restrict m = s.exp_avg().data_ptr<float>();
      float* __restrict v = s.exp_avg_sq().data_ptr<float>();
      // Branch-free and unaliased, so the compiler vectorises it (the division and square root
      // one at a time made the step slower than AdamW's eight vectorised passes).
      at::parallel_for(0, p.numel(), 1 << 15, [=](int64_t begin, int64_t end) {
#pragma GCC ivdep
        for (int64_t i = begin; i < end; ++i) {
          const float mi = m[i] * b1 + a1 * g[i];
          const float vi = v[i] * b2 + a2 * g[i] * g[i];  // addcmul_'s order
          const float denom = std::sqrt(vi) / root_bc2 + eps;
          w[i] = w[i] * decay + step_size * mi / denom;  // addcdiv_'s order
          m[i] = mi;
          v[i] = vi;
        }
      });
    }
  }
  return loss;
}

}  // namespace sa
