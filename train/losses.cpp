#include "train/losses.h"

#include <torch/torch.h>

#include "data/motion/fk_torch.h"

namespace sa {

bool any_aux_loss(const TrainConfig& t) {
  return t.loss_velocity > 0 || t.loss_fk > 0 || t.loss_fk_velocity > 0 || t.loss_foot > 0 ||
         t.loss_root_consistency > 0;
}

AuxLosses aux_losses(const at::Tensor& x0_hat, const at::Tensor& x0, const AuxLossContext& ctx,
                     const TrainConfig& w) {
  AuxLosses out;
  out.total = torch::zeros({}, x0_hat.options());
  const int64_t J = ctx.skeleton.size(), K = x0_hat.size(1);
  auto add = [&](const char* name, double weight, const at::Tensor& term) {
    out.values[name] = term.item<double>();
    out.total = out.total + weight * term;
  };
  if (w.loss_velocity > 0) {
    auto dv = x0_hat.narrow(1, 1, K - 1) - x0_hat.narrow(1, 0, K - 1);
    auto dt = x0.narrow(1, 1, K - 1) - x0.narrow(1, 0, K - 1);
    add("velocity", w.loss_velocity, torch::mse_loss(dv, dt));
  }
  const bool need_metres =
      w.loss_fk > 0 || w.loss_fk_velocity > 0 || w.loss_foot > 0 || w.loss_root_consistency > 0;
  if (!need_metres) return out;
  auto mean = ctx.mean.to(x0_hat.device()), std = ctx.std.to(x0_hat.device());
  auto f_hat = x0_hat * std + mean, f = x0 * std + mean;
  if (w.loss_root_consistency > 0) {
    auto pos = f_hat.narrow(2, 3 * J, 3), disp = f_hat.narrow(2, 3 * J + 3, 3);
    auto diff = pos.narrow(1, 1, K - 1) - pos.narrow(1, 0, K - 1);
    add("root_consistency", w.loss_root_consistency,
        torch::mse_loss(diff, disp.narrow(1, 1, K - 1)));
  }
  const bool foot = w.loss_foot > 0 && ctx.foot[0] >= 0;
  if (w.loss_fk > 0 || w.loss_fk_velocity > 0 || foot) {
    auto p_hat = forward_kinematics(f_hat, ctx.skeleton).positions;  // [B, K, J, 3]
    at::Tensor p;  // the data's joints, computed once for every term below
    {
      torch::NoGradGuard g;
      p = forward_kinematics(f, ctx.skeleton).positions;
    }
    if (w.loss_fk > 0) add("fk", w.loss_fk, torch::mse_loss(p_hat, p));
    auto velocity = [&](const at::Tensor& q) {
      return (q.narrow(1, 1, K - 1) - q.narrow(1, 0, K - 1)) * ctx.fps;
    };
    if (w.loss_fk_velocity > 0)
      add("fk_velocity", w.loss_fk_velocity, torch::mse_loss(velocity(p_hat), velocity(p)));
    if (foot) {
      auto idx = torch::tensor({int64_t(ctx.foot[0]), int64_t(ctx.foot[1])}).to(x0.device());
      at::Tensor contact;
      {
        torch::NoGradGuard g;
        auto feet = p.index_select(2, idx);  // [B, K, 2, 3]
        auto height = feet.select(3, 1);
        auto low = std::get<0>(height.min(1, true));
        auto near = (height - low).narrow(1, 1, K - 1) < ctx.contact_height_m;
        contact = ((velocity(feet).norm(2, 3) < ctx.contact_speed_mps) & near).to(x0.scalar_type());
      }
      auto vh = velocity(p_hat.index_select(2, idx));
      auto horiz = vh.select(3, 0).pow(2) + vh.select(3, 2).pow(2);  // [B, K-1, 2]
      add("foot", w.loss_foot, (horiz * contact).sum() / contact.sum().clamp_min(1.0));
    }
  }
  return out;
}

}  // namespace sa
