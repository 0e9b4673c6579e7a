#include "train/losses.h"

#include <torch/torch.h>

#include "data/fk_torch.h"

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
  if (w.loss_fk > 0 || w.loss_fk_velocity > 0 || (w.loss_foot > 0 && ctx.foot[0] >= 0)) {
    auto p_hat = forward_kinematics(f_hat, ctx.skeleton).positions;  // [B, K, J, 3]
    if (w.loss_fk > 0 || w.loss_fk_velocity > 0) {
      at::Tensor p;
      {
        torch::NoGradGuard g;
        p = forward_kinematics(f, ctx.skeleton).positions;
      }
      if (w.loss_fk > 0) add("fk", w.loss_fk, torch::mse_loss(p_hat, p));
      if (w.loss_fk_velocity > 0) {
        auto v_hat = (p_hat.narrow(1, 1, K - 1) - p_hat.narrow(1, 0, K - 1)) * ctx.fps;
        auto v = (p.narrow(1, 1, K - 1) - p.narrow(1, 0, K - 1)) * ctx.fps;
        add("fk_velocity", w.loss_fk_velocity, torch::mse_loss(v_hat, v));
      }
    }
    if (w.loss_foot > 0 && ctx.foot[0] >= 0) {
      at::Tensor contact, speed_hat;
      {
        torch::NoGradGuard g;
        auto feet = forward_kinematics(f, ctx.skeleton)
                        .positions.index_select(
                            2, torch::tensor({int64_t(ctx.foot[0]), int64_t(ctx.foot[1])})
                                   .to(x0.device()));  // [B, K, 2, 3]
        auto v = (feet.narrow(1, 1, K - 1) - feet.narrow(1, 0, K - 1)) * ctx.fps;
        auto height = feet.select(3, 1);
        auto low = std::get<0>(height.min(1, true));
        auto near = (height - low).narrow(1, 1, K - 1) < ctx.contact_height_m;
        contact = ((v.norm(2, 3) < ctx.contact_speed_mps) & near).to(x0.scalar_type());
      }
      auto fh = p_hat.index_select(
          2, torch::tensor({int64_t(ctx.foot[0]), int64_t(ctx.foot[1])}).to(x0.device()));
      auto vh = (fh.narrow(1, 1, K - 1) - fh.narrow(1, 0, K - 1)) * ctx.fps;
      auto horiz = vh.select(3, 0).pow(2) + vh.select(3, 2).pow(2);  // [B, K-1, 2]
      add("foot", w.loss_foot, (horiz * contact).sum() / contact.sum().clamp_min(1.0));
    }
  }
  return out;
}

}  // namespace sa
