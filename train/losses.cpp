#include "train/losses.h"

#include <torch/torch.h>

#include "data/motion/fk_torch.h"
#include "data/motion/ground.h"

namespace sa {
namespace {

// The MSE over every element, or with `counts` [B] (1 or 0 per sample) over the elements of the
// samples that count (0 when none does).
at::Tensor samples_mse(const at::Tensor& a_hat, const at::Tensor& a, const at::Tensor& counts) {
  if (!counts.defined()) return torch::mse_loss(a_hat, a);
  auto per_sample = (a_hat - a).pow(2).flatten(1).mean(1);  // [B]
  return (per_sample * counts).sum() / counts.sum().clamp_min(1.0);
}

// Frame differences along time (dim 1), times `scale`.
at::Tensor time_diff(const at::Tensor& q, double scale = 1.0) {
  const int64_t n = q.size(1);
  return (q.narrow(1, 1, n - 1) - q.narrow(1, 0, n - 1)) * scale;
}

// loss_foot: the predicted feet's mean squared horizontal speed over the frames where the data's
// feet (p: [B, K, J, 3] world positions) are in contact.
at::Tensor contact_foot_speed(const at::Tensor& p_hat, const at::Tensor& p,
                              const AuxLossContext& ctx) {
  const int64_t K = p.size(1);
  auto velocity = [&](const at::Tensor& q) { return time_diff(q, ctx.fps); };
  auto idx = torch::tensor({int64_t(ctx.foot[0]), int64_t(ctx.foot[1])}).to(p.device());
  at::Tensor contact;
  {
    torch::NoGradGuard g;
    auto feet = p.index_select(2, idx);  // [B, K, 2, 3]
    auto height = feet.select(3, 1);
    auto low = std::get<0>(height.min(1, true));
    auto near = (height - low).narrow(1, 1, K - 1) < ctx.contact_height_m;
    contact = ((velocity(feet).norm(2, 3) < ctx.contact_speed_mps) & near).to(p.scalar_type());
  }
  auto vh = velocity(p_hat.index_select(2, idx));
  auto horiz = vh.select(3, 0).pow(2) + vh.select(3, 2).pow(2);  // [B, K-1, 2]
  return (horiz * contact).sum() / contact.sum().clamp_min(1.0);
}

// [B, K, P] the world heights of the foot points: the joints ctx.foot_points, then the End Sites
// ctx.foot_ends (the joint's position plus its world rotation times the offset).
at::Tensor foot_point_heights(const FkResult& fk, const AuxLossContext& ctx) {
  const auto device = fk.positions.device();
  auto idx = torch::tensor(std::vector<int64_t>(ctx.foot_points.begin(), ctx.foot_points.end()))
                 .to(device);
  std::vector<at::Tensor> heights{fk.positions.index_select(2, idx).select(3, 1)};
  for (const auto& [j, offset] : ctx.foot_ends) {
    auto o = torch::tensor({offset.x(), offset.y(), offset.z()}, fk.positions.options());
    auto row = fk.rotations.select(2, j).select(2, 1);  // [B, K, 3]: y of R times the offset
    heights.push_back((fk.positions.select(2, j).select(2, 1) + (row * o).sum(-1)).unsqueeze(-1));
  }
  return torch::cat(heights, -1);
}

}  // namespace

void set_foot_points(AuxLossContext& ctx, const std::vector<int>& feet) {
  ctx.foot_points.clear(), ctx.foot_ends.clear();
  if (feet.empty() || feet[0] < 0) return;
  ctx.foot_points = foot_point_joints(ctx.skeleton, feet);
  const Skeleton& s = ctx.skeleton;
  for (int j : ctx.foot_points)
    if (j < static_cast<int>(s.end_sites.size()) && s.end_sites[j])
      ctx.foot_ends.emplace_back(j, *s.end_sites[j]);
}

bool any_aux_loss(const TrainConfig& t) {
  return t.loss_velocity > 0 || t.loss_acceleration > 0 || t.loss_fk > 0 ||
         t.loss_fk_velocity > 0 || t.loss_fk_acceleration > 0 || t.loss_foot > 0 ||
         t.loss_floor > 0 || t.loss_root_consistency > 0 || t.loss_head > 0 ||
         t.loss_head_velocity > 0;
}

AuxLosses aux_losses(const at::Tensor& x0_hat, const at::Tensor& x0, const AuxLossContext& ctx,
                     const TrainConfig& w, const at::Tensor& t) {
  AuxLosses out;
  out.total = torch::zeros({}, x0_hat.options());
  const int64_t J = ctx.skeleton.size(), K = x0_hat.size(1);
  auto add = [&](const char* name, double weight, const at::Tensor& term) {
    out.values[name] = term.item<double>();
    out.total = out.total + weight * term;
  };
  // Frame differences along time (dim 1), once or twice, times `scale`.
  auto diff = [](const at::Tensor& q, double scale = 1.0) { return time_diff(q, scale); };
  auto diff2 = [](const at::Tensor& q, double scale = 1.0) {
    return time_diff(time_diff(q), scale);
  };
  // loss_acceleration_max_t: the acceleration terms over the low-noise samples alone.
  at::Tensor low_noise;  // [B] 1 where the sample counts
  if (w.loss_acceleration_max_t > 0 && t.defined())
    low_noise = (t.to(x0_hat.device()) < w.loss_acceleration_max_t).to(x0_hat.scalar_type());
  if (w.loss_velocity > 0)
    add("velocity", w.loss_velocity, torch::mse_loss(diff(x0_hat), diff(x0)));
  if (w.loss_acceleration > 0 && K >= 3)
    add("acceleration", w.loss_acceleration, samples_mse(diff2(x0_hat), diff2(x0), low_noise));
  const bool fk_terms = w.loss_fk > 0 || w.loss_fk_velocity > 0 || w.loss_fk_acceleration > 0;
  const bool head = (w.loss_head > 0 || w.loss_head_velocity > 0) && ctx.head >= 0;
  const bool floor = w.loss_floor > 0 && !ctx.foot_points.empty();
  const bool need_metres =
      fk_terms || head || floor || w.loss_foot > 0 || w.loss_root_consistency > 0;
  if (!need_metres) return out;
  auto mean = ctx.mean.to(x0_hat.device()), std = ctx.std.to(x0_hat.device());
  auto f_hat = x0_hat * std + mean, f = x0 * std + mean;
  if (w.loss_root_consistency > 0) {
    auto pos = f_hat.narrow(2, 3 * J, 3), disp = f_hat.narrow(2, 3 * J + 3, 3);
    add("root_consistency", w.loss_root_consistency,
        torch::mse_loss(diff(pos), disp.narrow(1, 1, K - 1)));
  }
  const bool foot = w.loss_foot > 0 && ctx.foot[0] >= 0;
  if (fk_terms || foot || head || floor) {
    FkResult fk_hat = forward_kinematics(f_hat, ctx.skeleton);
    auto p_hat = fk_hat.positions;  // [B, K, J, 3]
    at::Tensor p, r, floor_bound;   // the data's, computed once for every term below
    {
      torch::NoGradGuard g;
      FkResult fk = forward_kinematics(f, ctx.skeleton);
      p = fk.positions;
      if (head) r = fk.rotations.select(2, ctx.head);  // [B, K, 3, 3]
      if (floor) floor_bound = foot_point_heights(fk, ctx).clamp_max(0.0);
    }
    if (floor)
      add("floor", w.loss_floor,
          torch::relu(floor_bound - foot_point_heights(fk_hat, ctx)).pow(2).mean());
    if (head) {
      auto r_hat = fk_hat.rotations.select(2, ctx.head);
      if (w.loss_head > 0) add("head", w.loss_head, torch::mse_loss(r_hat, r));
      if (w.loss_head_velocity > 0)
        add("head_velocity", w.loss_head_velocity,
            torch::mse_loss(diff(r_hat, ctx.fps), diff(r, ctx.fps)));
    }
    if (w.loss_fk > 0) add("fk", w.loss_fk, torch::mse_loss(p_hat, p));
    auto velocity = [&](const at::Tensor& q) { return diff(q, ctx.fps); };
    if (w.loss_fk_velocity > 0)
      add("fk_velocity", w.loss_fk_velocity, torch::mse_loss(velocity(p_hat), velocity(p)));
    if (w.loss_fk_acceleration > 0 && K >= 3) {
      const double fps2 = double(ctx.fps) * ctx.fps;
      add("fk_acceleration", w.loss_fk_acceleration,
          samples_mse(diff2(p_hat, fps2), diff2(p, fps2), low_noise));
    }
    if (foot) add("foot", w.loss_foot, contact_foot_speed(p_hat, p, ctx));
  }
  return out;
}

}  // namespace sa
