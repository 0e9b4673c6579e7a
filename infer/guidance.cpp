#include "infer/guidance.h"

#include <torch/torch.h>

#include "core/smoothing.h"
#include "data/motion/fk_torch.h"
#include "infer/projection.h"

namespace sa {
namespace {

// The mean of per-frame errors [F], each weighted (empty weights: 1).
at::Tensor weighted_mean(const at::Tensor& errors, const std::vector<double>& weights,
                         const at::TensorOptions& options) {
  if (weights.empty()) return errors.mean();
  std::vector<float> w(weights.begin(), weights.end());
  return (errors * torch::tensor(w, options)).mean();
}

// A root trajectory's term: from the start to the target with a smoothstep easing, on the
// absolute channel and, integrated from the first frame, the displacement channel (the
// decoders that integrate it, infer/root_decode.h, then follow it too), and the facing.
// `feats` [K, D] one person's features, `rotations` [K, J, 3, 3] their FK rotations.
at::Tensor root_term(const at::Tensor& feats, const at::Tensor& rotations,
                     const RoundConstraints& c, int64_t J, const at::Tensor& fwd,
                     const GuidanceOptions& config) {
  const int n = c.root_frame - c.root_from + 1;
  std::vector<float> xz, yaw_vec;
  for (int k = 0; k < n; ++k) {
    const double e = smoothstep(n > 1 ? double(k) / (n - 1) : 1.0);
    Eigen::Vector2d q = (1 - e) * c.root_start + e * c.root_xz;
    double yaw = (1 - e) * c.root_start_yaw + e * c.root_yaw;
    xz.insert(xz.end(), {float(q.x()), float(q.y())});
    yaw_vec.insert(yaw_vec.end(), {float(std::cos(yaw)), float(-std::sin(yaw))});
  }
  auto target = torch::tensor(xz, feats.options()).view({n, 2});
  auto want = torch::tensor(yaw_vec, feats.options()).view({n, 2});
  auto root = feats.narrow(0, c.root_from, n).narrow(1, 3 * J, 3);  // [n, 3]
  auto got = torch::stack({root.select(1, 0), root.select(1, 2)}, 1);
  auto total = config.alpha_root_position * (got - target).pow(2).sum();
  if (n > 1) {
    auto disp = feats.narrow(0, c.root_from + 1, n - 1).narrow(1, 3 * J + 3, 3);
    auto path =
        got.narrow(0, 0, 1) + torch::stack({disp.select(1, 0), disp.select(1, 2)}, 1).cumsum(0);
    // Divided by n: a displacement moves every later frame of the path, so the sum's
    // curvature grows with n^2 and a unit gradient step would overshoot.
    total = total + config.alpha_root_position * (path - target.narrow(0, 1, n - 1)).pow(2).sum() /
                        double(n);
  }
  auto facing = torch::matmul(rotations.narrow(0, c.root_from, n).select(1, 0), fwd);  // [n, 3]
  auto face = torch::stack({facing.select(1, 0), facing.select(1, 2)}, 1);
  return total + config.alpha_root_rotation * (face - want).pow(2).sum(1).mean();
}

}  // namespace

Guidance::~Guidance() = default;
Guidance::Guidance(Guidance&&) noexcept = default;

Guidance::Guidance(const Skeleton& skeleton, const at::Tensor& mean, const at::Tensor& std,
                   const Eigen::Vector3d& forward_local, const GuidanceOptions& config,
                   const RootDecodeOptions& root, int join_frames, double fps)
    : skeleton_(skeleton), mean_(mean), std_(std), config_(config) {
  forward_ =
      torch::tensor({forward_local.x(), forward_local.y(), forward_local.z()}, torch::kFloat32);
  // The head: a joint named like it, else the highest joint of the rest pose.
  std::vector<Eigen::Vector3d> rest = rest_positions(skeleton);
  head_ = -1;
  for (int j = 0; j < skeleton.size() && head_ < 0; ++j) {
    std::string n = skeleton.names[j];
    for (auto& ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (n == "head" || n.find("head") != std::string::npos) head_ = j;
  }
  if (head_ < 0) {
    head_ = 0;
    for (int j = 1; j < skeleton.size(); ++j) {
      if (rest[j].y() > rest[head_].y()) head_ = j;
    }
  }
  // The head's facing in its own frame: on the model's mean pose (infer.head_axis).
  Eigen::Vector3d axis = forward_local;
  if (config.head_axis == HeadAxisMode::kData && mean.defined() &&
      mean.numel() >= 3 * skeleton.size()) {
    at::Tensor m = mean.to(torch::kCPU, torch::kFloat32).contiguous();
    axis = neutral_head_axis(
        skeleton, head_, std::vector<float>(m.data_ptr<float>(), m.data_ptr<float>() + m.numel()),
        forward_local);
  }
  head_axis_ = torch::tensor({axis.x(), axis.y(), axis.z()}, torch::kFloat32);
  projection_ = std::make_unique<Projection>(skeleton, head_, forward_local, config, root,
                                             join_frames, fps, axis);
  // The upper body: every non-root joint above the root in the rest pose.
  for (int j = 1; j < skeleton.size(); ++j) {
    if (rest[j].y() > rest[0].y()) {
      for (int k = 0; k < 3; ++k) upper_body_dims_.push_back(3 * j + k);
    }
  }
}

Eigen::Vector3d Guidance::head_axis() const {
  return Eigen::Vector3d(head_axis_[0].item<double>(), head_axis_[1].item<double>(),
                         head_axis_[2].item<double>());
}

at::Tensor Guidance::head_directions(const at::Tensor& x0) const {
  auto feats = x0 * std_.to(x0.device()) + mean_.to(x0.device());
  FkResult fk = forward_kinematics(feats, skeleton_);
  auto head_rot = fk.rotations.select(2, head_);               // [P, K, 3, 3]
  return torch::matmul(head_rot, head_axis_.to(x0.device()));  // [P, K, 3]
}

at::Tensor Guidance::loss(const at::Tensor& x0, const std::vector<RoundConstraints>& cs,
                          int known) const {
  const int64_t J = skeleton_.size();
  auto feats = x0 * std_.to(x0.device()) + mean_.to(x0.device());
  FkResult fk = forward_kinematics(feats, skeleton_);
  auto fwd = forward_.to(x0.device()), axis = head_axis_.to(x0.device());
  auto total = torch::zeros({}, x0.options());
  at::Tensor root_shift;  // [P, K, 3] the decoded root minus the absolute channel, once needed
  for (size_t p = 0; p < cs.size(); ++p) {
    const RoundConstraints& c = cs[p];
    if (c.root) total = total + root_term(feats[p], fk.rotations[p], c, J, fwd, config_);
    if (!c.head_frames.empty()) {
      std::vector<float> t;
      for (const auto& v : c.head_targets)
        t.insert(t.end(), {float(v.x()), float(v.y()), float(v.z())});
      auto target = torch::tensor(t, x0.options()).view({-1, 3});
      auto frames = torch::tensor(std::vector<int64_t>(c.head_frames.begin(), c.head_frames.end()),
                                  torch::kLong)
                        .to(x0.device());
      auto dirs =
          torch::matmul(fk.rotations[p].select(1, head_).index_select(0, frames), axis);  // [F, 3]
      total = total + config_.alpha_head * weighted_mean((dirs - target).pow(2).sum(1),
                                                         c.head_weights, x0.options());
    }
    if (!c.gaze_frames.empty() && cs.size() == 2) {
      auto frames = torch::tensor(std::vector<int64_t>(c.gaze_frames.begin(), c.gaze_frames.end()),
                                  torch::kLong)
                        .to(x0.device());
      // Where both heads are now, on the decoded root (as the output places them), the
      // partner's brought into this person's frame (no gradient).
      if (!root_shift.defined())
        root_shift =
            projection_->decoded_root_shift(feats.detach().to(torch::kCPU).contiguous(), known)
                .to(x0.device());
      auto head_at = [&](int64_t q) {
        return (fk.positions[q].select(1, head_) + root_shift[q]).index_select(0, frames).detach();
      };
      auto own = head_at(p), other = head_at(1 - p);  // [F, 3]
      const double cy = std::cos(c.partner_yaw), sy = std::sin(c.partner_yaw);
      auto rot =
          torch::tensor({cy, 0.0, sy, 0.0, 1.0, 0.0, -sy, 0.0, cy}, x0.options()).view({3, 3});
      auto shift = torch::tensor({c.partner_shift.x(), c.partner_shift.y(), c.partner_shift.z()},
                                 x0.options());
      auto target =
          torch::nn::functional::normalize(torch::matmul(other, rot.t()) + shift - own,
                                           torch::nn::functional::NormalizeFuncOptions().dim(1));
      auto dirs = torch::matmul(fk.rotations[p].select(1, head_).index_select(0, frames), axis);
      // The heading alone: both directions on the floor (a gaze leaves the pitch to the model).
      auto floor = torch::tensor({1.0, 0.0, 1.0}, x0.options());
      auto flat = [&](const at::Tensor& v) {
        return torch::nn::functional::normalize(
            v * floor, torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-6));
      };
      total = total + config_.alpha_head * weighted_mean((flat(dirs) - flat(target)).pow(2).sum(1),
                                                         c.gaze_weights, x0.options());
    }
  }
  return total;
}

at::Tensor Guidance::apply_trajectory(const at::Tensor& x0_in,
                                      const std::vector<RoundConstraints>& cs, int known) const {
  bool any = false;
  for (const auto& c : cs) any = any || c.trajectory();
  if (!any) return x0_in;
  at::Tensor x0 = x0_in.detach();
  for (int u = 0; u < config_.updates; ++u) {
    torch::AutoGradMode grad(true);
    auto x = x0.clone().set_requires_grad(true);
    auto l = loss(x, cs, known);
    auto g = torch::autograd::grad({l}, {x})[0];
    x0 = (x0 - g).detach();
  }
  return x0;
}

at::Tensor Guidance::project(const at::Tensor& x0, const std::vector<RoundConstraints>& cs,
                             int known, bool nods) const {
  bool any = false;
  for (const auto& c : cs) any = any || c.trajectory();
  if (!any) return x0;
  auto mean = mean_.to(x0.device()), std = std_.to(x0.device());
  auto feats = projection_->apply(x0 * std + mean, cs, known, nods);
  return (feats.to(x0.device()) - mean) / std;
}

at::Tensor Guidance::apply_imitation(const at::Tensor& x0,
                                     const std::vector<RoundConstraints>& cs) const {
  at::Tensor out = x0.clone();
  auto dims = torch::tensor(upper_body_dims_, torch::kLong).to(x0.device());
  for (size_t p = 0; p < cs.size(); ++p) {
    const RoundConstraints& c = cs[p];
    if (c.imitate_from < 0 || cs.size() < 2) continue;
    const int64_t from = c.imitate_from, len = c.imitate_to - c.imitate_from;
    if (len <= 0) continue;
    auto source = x0[1 - p].narrow(0, from, len).index_select(1, dims);
    out[p].narrow(0, from, len).index_copy_(1, dims, source);
  }
  return out;
}

}  // namespace sa
