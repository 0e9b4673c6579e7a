#include "infer/postprocess.h"

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>

#include "core/smoothing.h"
#include "data/motion/head_axis.h"
#include "data/motion/joint_sets.h"
#include "data/motion/motion_ops.h"

namespace sa {

FilterColumns filter_columns(const Skeleton& skeleton, const std::vector<float>& motion_std,
                             int64_t motion_dim, StillJoints still_joints, double fps,
                             bool smooth_head) {
  FilterColumns c;
  c.fps = fps;
  const int J = skeleton.size();
  const auto rest = rest_positions(skeleton);
  // The head, the joints below it and the neck above it: the talking joints.
  const int head = head_joint(skeleton);
  std::vector<bool> talking(J, false);
  for (int j = 0; j < J; ++j) {
    const int p = skeleton.parents[j];
    talking[j] = j == head || (p >= 0 && talking[p]);
  }
  const std::vector<int> chain = head_chain(skeleton, head);
  const std::vector<bool> neck = neck_joints(skeleton, chain);
  for (size_t i = 0; i < chain.size(); ++i)
    if (neck[i]) talking[chain[i]] = true;
  for (int j = 1; j < J; ++j)
    if (rest[j].y() > rest[0].y() + 0.05 && (smooth_head || !talking[j]))
      for (int k = 0; k < 3; ++k) c.smooth_dims.push_back(3 * j + k);
  for (int j = 1; j < J; ++j)
    if ((still_joints == StillJoints::kAll && !talking[j]) || rest[j].y() <= rest[0].y() + 0.05)
      for (int k = 0; k < 3; ++k) {
        c.still_dims.push_back(3 * j + k);
        c.still_scale.push_back(motion_std[3 * j + k]);
      }
  c.position_only_join = {3 * J + 1, 3 * J + 4};
  for (int64_t col = 3 * J + 6; col < motion_dim; ++col) c.position_only_join.push_back(col);
  return c;
}

nlohmann::json filter_window(at::Tensor& x0, int64_t known, const PostprocessOptions& post,
                             const FilterColumns& c) {
  nlohmann::json steps = nlohmann::json::array();
  if (known >= 2 && post.join_frames > 0) {
    blend_join(x0, known, post.join_frames, c.position_only_join);
    steps.push_back({{"step", "join"}, {"frames", post.join_frames}});
  }
  // The upper body's frame-to-frame shimmer low-passed after the join, the known frames as
  // context only (the join's own curve smoothed with the rest; before it, the join's jerk stood
  // out 1.3-2x over the smoothed frames' median).
  if (post.output_smooth_s > 0 && !c.smooth_dims.empty()) {
    smooth_frames(x0, c.smooth_dims, post.output_smooth_s * c.fps, known);
    steps.push_back({{"step", "output_smooth"},
                     {"sigma_s", post.output_smooth_s},
                     {"head", post.output_smooth_head}});
  }
  if (post.still_smooth_s > 0 && !c.still_dims.empty()) {
    smooth_still(x0, c.still_dims, c.still_scale, post.still_smooth_s * c.fps,
                 post.still_speed_deg_s * M_PI / 180 / c.fps, known);
    steps.push_back({{"step", "still_smooth"},
                     {"sigma_s", post.still_smooth_s},
                     {"speed_deg_s", post.still_speed_deg_s},
                     {"joints", mode_name(post.still_joints)}});
  }
  return steps;
}

nlohmann::json& postprocess_step(nlohmann::json& steps, const std::string& name) {
  for (auto& s : steps)
    if (s.value("step", "") == name) return s;
  throw std::logic_error("postprocess: no step named " + name);
}

nlohmann::json postprocess_steps(const InferConfig& ic) {
  return nlohmann::json::array(
      {{{"step", "clamp_x0"}, {"value", ic.ddim.clamp_x0}, {"where", "sampler"}},
       {{"step", "seam"},
        {"frames", ic.ddim.seam_frames},
        {"min_t", ic.ddim.seam_min_t},
        {"where", "sampler"}},
       {{"step", "root_decode"}, {"mode", mode_name(ic.root.mode)}, {"blend", ic.root.blend}},
       {{"step", "join"}, {"frames", ic.post.join_frames}},
       {{"step", "output_smooth"},
        {"sigma_s", ic.post.output_smooth_s},
        {"head", ic.post.output_smooth_head}},
       {{"step", "still_smooth"},
        {"sigma_s", ic.post.still_smooth_s},
        {"speed_deg_s", ic.post.still_speed_deg_s},
        {"joints", mode_name(ic.post.still_joints)}},
       {{"step", "foot_lock"},
        {"on", ic.post.foot_lock},
        {"speed_m_s", ic.post.foot_lock_speed},
        {"height_m", ic.post.foot_lock_height},
        {"smooth_s", ic.post.foot_lock_smooth_s}},
       {{"step", "ground"}, {"on", ic.post.ground}, {"ease_s", ic.post.ground_ease_s}}});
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
      const double fade = 1 - smoothstep(double(k) / n);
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
