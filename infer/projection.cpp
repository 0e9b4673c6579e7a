#include "infer/projection.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "core/smoothing.h"
#include "data/motion/fk_torch.h"
#include "data/motion/rotations.h"
#include "infer/root_decode.h"

namespace sa {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Mat3 yaw_matrix(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
double yaw_of(const Vec3& v) { return std::atan2(-v.z(), v.x()); }  // 0 = +X, as heading()
double wrap(double a) { return std::remainder(a, 2 * M_PI); }

std::vector<double> unwrap(std::vector<double> v) {
  for (size_t i = 1; i < v.size(); ++i) v[i] = v[i - 1] + wrap(v[i] - v[i - 1]);
  return v;
}

// Reads and writes one person's features [K, D] (CPU float, contiguous).
struct Rows {
  float* data;
  int64_t D;
  Vec3 get(int64_t k, int64_t col) const {
    const float* r = data + k * D + col;
    return Vec3(r[0], r[1], r[2]);
  }
  void set(int64_t k, int64_t col, const Vec3& v) {
    float* r = data + k * D + col;
    for (int a = 0; a < 3; ++a) r[a] = static_cast<float>(v[a]);
  }
  Mat3 rotation(int64_t k, int j) const { return expmap_to_matrix(get(k, 3 * j)); }
  void set_rotation(int64_t k, int j, const Mat3& m) { set(k, 3 * j, matrix_to_expmap(m)); }
};

struct Fk {
  at::Tensor rot, pos;  // [P, K, J, 3, 3], [P, K, J, 3] (CPU float)
  Mat3 R(int64_t p, int64_t k, int j) const {
    auto a = rot.accessor<float, 5>();
    Mat3 m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = a[p][k][j][r][c];
    return m;
  }
  Vec3 X(int64_t p, int64_t k, int j) const {
    auto a = pos.accessor<float, 4>();
    return Vec3(a[p][k][j][0], a[p][k][j][1], a[p][k][j][2]);
  }
};

// Projection::apply's passes over a gaze: at most this many, until no gaze target moves by
// more than kGazeSettled (radians) from one pass to the next.
constexpr int kGazePasses = 5;
constexpr double kGazeSettled = 0.5 * M_PI / 180;

// The next move of a gaze target angle toward its fixed point (the target seen from the heads
// its edit turns), from this pass's residual r and the last one's: the targets settle linearly
// (each pass leaves a steady share q of the last one's move, two thirds when the heads are half
// a metre apart), so the move is r / (1 - q), q estimated as r / r_prev, the step at most 5 r.
double secant_step(double r, double r_prev) {
  if (std::abs(r_prev) < 1e-9) return r;
  const double q = std::clamp(r / r_prev, -0.8, 0.8);
  return r / (1 - q);
}

Fk run_fk(const at::Tensor& feats, const Skeleton& s) {
  FkResult r = forward_kinematics(feats, s);
  return {r.rotations.contiguous(), r.positions.contiguous()};
}

}  // namespace

Projection::Projection(const Skeleton& skeleton, int head, const Eigen::Vector3d& forward_local,
                       const GuidanceOptions& config, const RootDecodeOptions& root,
                       int join_frames, double fps, const std::optional<Eigen::Vector3d>& head_axis)
    : skeleton_(skeleton),
      head_(head),
      forward_(forward_local),
      head_axis_(head_axis.value_or(forward_local)),
      sigma_frames_(config.smooth_s * fps),
      root_decode_(root.mode),
      root_blend_(root.blend),
      join_frames_(join_frames),
      turn_max_(config.head_turn_max_deg * M_PI / 180),
      gaze_tolerance_(config.gaze_tolerance_deg * M_PI / 180) {
  chain_ = head_chain(skeleton, head);
  const std::vector<bool> neck = neck_joints(skeleton, chain_);
  const int n = static_cast<int>(chain_.size());
  const int necks = static_cast<int>(std::count(neck.begin(), neck.end(), true));
  const int spines = n - 1 - necks;
  yaw_share_.assign(n, 0.0);
  pitch_share_.assign(n, 0.0);
  if (n == 0) return;
  // The head's share; the neck's over its joints (a rig without one has its head carry the
  // neck's turn, as a retargeted motion's head does); the spine's the rest; a nod's pitch by the
  // head and the neck, never the spine.
  const double rest = std::max(0.0, 1.0 - config.head_turn_share - config.neck_turn_share);
  yaw_share_[n - 1] = config.head_turn_share + (necks ? 0.0 : config.neck_turn_share);
  pitch_share_[n - 1] = necks ? 0.6 : 1.0;
  for (int i = 0; i + 1 < n; ++i) {
    if (neck[i]) {
      yaw_share_[i] = config.neck_turn_share / necks, pitch_share_[i] = 0.4 / necks;
    } else {
      yaw_share_[i] = rest / spines;
    }
  }
  for (auto* shares : {&yaw_share_, &pitch_share_}) {
    double sum = 0;
    for (double s : *shares) sum += s;
    for (double& s : *shares) s = sum > 0 ? s / sum : 1.0 / n;
  }
}

namespace {

// The root: the model's own path and facing, plus a correction that reaches the move's target
// at root_frame, eased in with a smoothstep from zero at the last known frame (root_from - 1),
// so the round leaves the known motion at its own velocity. (Replacing the path by one from
// the last known position to the target stalled a walking person there: the first new frame
// put back on the last known one, the root's jerk 37-40x its median at that join.)
void move_root(Rows r, const RoundConstraints& c, int64_t K, int J, const Vec3& forward) {
  // The correction is smooth by construction: the target is measured against the frame itself.
  const int64_t end = std::clamp<int64_t>(c.root_frame, c.root_from, K - 1);
  const Vec3 at_end = r.get(end, 3 * J);
  const Eigen::Vector2d miss = c.root_xz - Eigen::Vector2d(at_end.x(), at_end.z());
  const double miss_yaw = wrap(c.root_yaw - yaw_of(r.rotation(end, 0) * forward));
  const double span = static_cast<double>(end - c.root_from + 1);
  Eigen::Vector2d prev_edit = Eigen::Vector2d::Zero();
  for (int64_t k = c.root_from; k < K; ++k) {
    const double e = smoothstep((k - c.root_from + 1) / span);
    const Eigen::Vector2d edit = e * miss;
    Vec3 pos = r.get(k, 3 * J), disp = r.get(k, 3 * J + 3);
    pos.x() += edit.x(), pos.z() += edit.y();
    disp.x() += edit.x() - prev_edit.x(), disp.z() += edit.y() - prev_edit.y();
    r.set(k, 3 * J, pos);
    r.set(k, 3 * J + 3, disp);
    prev_edit = edit;
    r.set_rotation(k, 0, yaw_matrix(e * miss_yaw) * r.rotation(k, 0));
  }
}

// Per frame: the heading the head should have (a gaze: toward the partner's head, on the floor)
// with its weight, and the elevation a nod adds (weighted). A gaze leaves the pitch alone, so
// the model's own nods stay; a nod adds to whatever the head does, wherever it faces.
struct HeadTargets {
  std::vector<double> w, yaw, add_pitch;
};

HeadTargets head_targets(const RoundConstraints& c, const Fk& fk, const at::Tensor& root_shift,
                         int64_t p, int64_t P, int64_t K, int head, bool nods) {
  auto shift = root_shift.accessor<float, 3>();
  auto head_at = [&](int64_t q, int64_t k) -> Vec3 {
    return fk.X(q, k, head) + Vec3(shift[q][k][0], shift[q][k][1], shift[q][k][2]);
  };
  HeadTargets t{std::vector<double>(K, 0.0), std::vector<double>(K, 0.0),
                std::vector<double>(K, 0.0)};
  if (P == 2 && !c.gaze_frames.empty()) {
    const Mat3 to_own = yaw_matrix(c.partner_yaw);
    for (size_t i = 0; i < c.gaze_frames.size(); ++i) {
      const int k = c.gaze_frames[i];
      if (k < 0 || k >= K) continue;
      Vec3 other = to_own * head_at(1 - p, k) + c.partner_shift;
      Vec3 d = other - head_at(p, k);
      if (d.norm() < 1e-6) continue;
      t.yaw[k] = yaw_of(d);
      // Overlapping gaze signals: the strongest weight holds.
      t.w[k] = std::max(t.w[k], i < c.gaze_weights.size() ? c.gaze_weights[i] : 1.0);
    }
  }
  for (size_t i = 0; nods && i < c.head_frames.size() && i < c.nod_pitch.size(); ++i) {
    const int k = c.head_frames[i];
    if (k < 0 || k >= K) continue;
    t.add_pitch[k] += (i < c.head_weights.size() ? c.head_weights[i] : 1.0) * c.nod_pitch[i];
  }
  return t;
}

// How much of a heading error `err` a gaze corrects: a soft dead band, err - tol tanh(err / tol),
// about err^3 / (3 tol^2) inside the tolerance (the model's own heading kept) and err -+ tol
// beyond it (the head brought to the tolerance's edge), smooth in err so the edit has no kink.
double beyond_tolerance(double err, double tolerance) {
  return tolerance > 0 ? err - tolerance * std::tanh(err / tolerance) : err;
}

// The body's part of a gaze turn: eased in over twice the head's easing (the head leads, the
// body follows; a seated person's torso as fast as the head) and held from the gaze's end on
// (a listener who turned toward the speaker stays turned; the next rounds continue a turned
// body, a seated torso relaxes back). `upper`: the upper body's part during the gaze (NaN
// elsewhere). `yaw`: the head's smoothed heading.
struct BodyTurn {
  std::vector<double> body, upper;
};

BodyTurn body_turn(const RoundConstraints& c, const HeadTargets& t, const std::vector<double>& yaw,
                   int64_t K, double turn_max, double tolerance) {
  BodyTurn b{std::vector<double>(K, 0.0), std::vector<double>(K, std::nan(""))};
  if (c.gaze_frames.empty() || c.gaze_to <= c.gaze_from) return b;
  const int ease = std::max(1, (c.seated ? 1 : 2) * c.gaze_ease);
  for (int64_t k = std::max<int64_t>(0, c.gaze_from); k < K; ++k) {
    if (k >= c.gaze_to) {
      b.body[k] = c.gaze_to >= 1 && c.gaze_to <= K ? b.body[c.gaze_to - 1] : 0.0;
      continue;
    }
    if (t.w[k] <= 0) {  // between two gaze signals of the window: the turn holds
      b.body[k] = k > 0 ? b.body[k - 1] : 0.0;
      continue;
    }
    const double u = double(k - c.gaze_from + 1) / ease;
    const double err = beyond_tolerance(wrap(t.yaw[k] - yaw[k]), tolerance);
    const double upper = turn_max > 0 ? turn_max * std::tanh(err / turn_max) : err;
    b.body[k] = smoothstep(u) * (err - upper);
    b.upper[k] = upper;
  }
  return b;
}

// The chain that shares a head turn and how.
struct TurnChain {
  const std::vector<int>& joints;  // the root's child first, the head last
  const std::vector<double>& yaw_share;
  const std::vector<double>& pitch_share;
  int head = 0;
  int chain_parent = 0;  // the first joint's parent: the root
  Vec3 forward;          // the head's facing in its own frame
  double turn_max = 0;
};

// Frame k of person p turned by the body's part `body`, the upper body's part of the gaze
// (`upper_gaze`, NaN: what is left, softly limited to turn_max) and the pitch `dpitch`.
void turn_frame(Rows r, const Fk& fk, int64_t p, int64_t k, const TurnChain& chain, bool seated,
                double body, double rest, double w, double upper_gaze, double dpitch) {
  // The upper body's part: during a gaze, what the body's part leaves at full weight (up to
  // turn_max); elsewhere (after the gaze, around the held body turn) the rest of the way,
  // softly limited to turn_max.
  const double upper = w * (!std::isnan(upper_gaze) ? upper_gaze
                            : chain.turn_max > 0 ? chain.turn_max * std::tanh(rest / chain.turn_max)
                                                 : rest);
  const double dyaw = body + upper;
  // The lateral axis of the head once turned: pitching about it raises the gaze.
  Vec3 h = yaw_matrix(dyaw) * (fk.R(p, k, chain.head) * chain.forward);
  h.y() = 0;
  const bool pitch = h.norm() > 1e-6;
  const Vec3 lateral = pitch ? h.normalized().cross(Vec3::UnitY()) : Vec3::UnitZ();
  Mat3 parent_new = fk.R(p, k, chain.chain_parent);
  if (body != 0 && !seated) {
    // The root's parent is the canonical frame: its world rotation is its local one. (A
    // seated person turns above the hips instead: the chain's first joint takes the body's
    // part, the legs stay on the chair.)
    const Mat3 root_world = yaw_matrix(body) * fk.R(p, k, 0);
    r.set_rotation(k, 0, root_world);
    parent_new = root_world;  // the chain starts at a child of the root
  }
  double yaw_sum = body, pitch_sum = 0;
  for (size_t i = 0; i < chain.joints.size(); ++i) {
    const int j = chain.joints[i];
    yaw_sum += chain.yaw_share[i] * upper;
    pitch_sum += pitch ? chain.pitch_share[i] * dpitch : 0.0;
    Mat3 world = Eigen::AngleAxisd(pitch_sum, lateral).toRotationMatrix() * yaw_matrix(yaw_sum) *
                 fk.R(p, k, j);
    r.set_rotation(k, j, parent_new.transpose() * world);
    parent_new = world;
  }
}

// The features with every person's head turned toward `targets` (each person's smoothed
// heading `yaw` and elevation `elev` now: what the turn starts from).
at::Tensor turn_heads(const at::Tensor& feats, const Fk& fk,
                      const std::vector<RoundConstraints>& cs,
                      const std::vector<HeadTargets>& targets,
                      const std::vector<std::vector<double>>& yaw, const TurnChain& chain,
                      double turn_max, double tolerance) {
  at::Tensor out = feats.clone();
  const int64_t K = feats.size(1), D = feats.size(2);
  for (size_t p = 0; p < targets.size(); ++p) {
    const RoundConstraints& c = cs[p];
    const HeadTargets& t = targets[p];
    const BodyTurn b = body_turn(c, t, yaw[p], K, turn_max, tolerance);
    for (int64_t k = 0; k < K; ++k) {
      if (t.w[k] <= 0 && t.add_pitch[k] == 0 && b.body[k] == 0) continue;
      const double rest = beyond_tolerance(wrap(t.yaw[k] - yaw[p][k]), tolerance) - b.body[k];
      turn_frame(Rows{out[p].data_ptr<float>(), D}, fk, p, k, chain, c.seated, b.body[k], rest,
                 t.w[k], b.upper[k], t.add_pitch[k]);
    }
  }
  return out;
}

// One pass's update of a person's gaze targets `t` toward the ones `seen` from the heads they
// turned: taken as seen, but on the second pass a secant step. `moved`: the last pass's moves
// in, this pass's out. Returns the largest move (radians).
double settle_targets(HeadTargets& t, const HeadTargets& seen, HeadTargets& moved, int pass) {
  const size_t K = t.yaw.size();
  moved.yaw.resize(K);
  double largest = 0;
  for (size_t k = 0; k < K; ++k) {
    if (seen.w[k] <= 0) continue;
    const double ry = wrap(seen.yaw[k] - t.yaw[k]);
    largest = std::max(largest, std::abs(ry));
    t.yaw[k] = pass == 1 ? t.yaw[k] + secant_step(ry, moved.yaw[k]) : seen.yaw[k];
    moved.yaw[k] = ry;
  }
  return largest;
}

}  // namespace

at::Tensor Projection::decoded_root_shift(const at::Tensor& feats, int known) const {
  const int64_t P = feats.size(0), K = feats.size(1), D = feats.size(2), J = skeleton_.size();
  at::Tensor shift = torch::zeros({P, K, 3}, torch::kFloat32);
  for (int64_t p = 0; p < P; ++p) {
    const float* in = feats[p].data_ptr<float>();
    FeatureMatrix f = Eigen::Map<const FeatureMatrix>(in, K, D);
    decode_root(f, static_cast<int>(J), root_decode_, root_blend_, known, join_frames_);
    float* s = shift[p].data_ptr<float>();
    for (int64_t k = 0; k < K; ++k)
      for (int a = 0; a < 3; ++a) s[3 * k + a] = f(k, 3 * J + a) - in[k * D + 3 * J + a];
  }
  return shift;
}

at::Tensor Projection::apply(const at::Tensor& feats_in, const std::vector<RoundConstraints>& cs,
                             int known, bool nods) const {
  at::Tensor feats = feats_in.to(torch::kCPU, torch::kFloat32).contiguous().clone();
  const int64_t P = feats.size(0), K = feats.size(1), D = feats.size(2);
  const int64_t people = std::min<int64_t>(P, static_cast<int64_t>(cs.size()));
  auto rows = [&](int64_t p) { return Rows{feats[p].data_ptr<float>(), D}; };
  for (int64_t p = 0; p < people; ++p) {
    if (cs[p].root && cs[p].root_from < K) move_root(rows(p), cs[p], K, skeleton_.size(), forward_);
  }
  bool any_head = false;
  for (const auto& c : cs)
    any_head = any_head || (nods && !c.nod_pitch.empty()) || !c.gaze_frames.empty();
  if (!any_head || chain_.empty()) return feats.to(feats_in.device());
  // The head: a direction per frame (gaze: toward the partner's head; nods: given), weighted.
  const Fk fk = run_fk(feats, skeleton_);
  // The heads where the output will put them: the root as infer.root_decode decodes it.
  const at::Tensor root_shift = decoded_root_shift(feats, known);
  const TurnChain chain{
      chain_,     yaw_share_, pitch_share_, head_, skeleton_.parents[chain_.front()],
      head_axis_, turn_max_};
  bool any_gaze = false;
  for (const auto& c : cs) any_gaze = any_gaze || !c.gaze_frames.empty();
  // Each head's heading now, smoothed: what the edit turns from.
  std::vector<std::vector<double>> yaw(people);
  for (int64_t p = 0; p < people; ++p) {
    yaw[p].resize(K);
    for (int64_t k = 0; k < K; ++k) yaw[p][k] = yaw_of(fk.R(p, k, head_) * head_axis_);
    yaw[p] = gaussian_smooth(unwrap(yaw[p]), sigma_frames_);
  }
  std::vector<HeadTargets> targets;
  for (int64_t p = 0; p < people; ++p)
    targets.push_back(head_targets(cs[p], fk, root_shift, p, P, K, head_, nods));
  // A gaze aims from where the heads are once turned: a body turned about the hips swings a
  // head that leans ahead of them (a walking person's, by tens of centimetres) and the
  // partner's head moves with the partner's own turn. So the edit is made again from the same
  // features with the targets seen from the turned heads, until they settle.
  at::Tensor out;
  std::vector<HeadTargets> moved(people);  // each person's target moves on the last pass
  at::Tensor best;                         // the edit whose targets moved least, and by how much
  double best_change = INFINITY;
  for (int pass = 0; pass < kGazePasses; ++pass) {
    out = turn_heads(feats, fk, cs, targets, yaw, chain, turn_max_, gaze_tolerance_);
    if (!any_gaze) break;
    const Fk turned = run_fk(out, skeleton_);
    double change = 0;
    for (int64_t p = 0; p < people; ++p) {
      const HeadTargets seen = head_targets(cs[p], turned, root_shift, p, P, K, head_, false);
      change = std::max(change, settle_targets(targets[p], seen, moved[p], pass));
    }
    if (change < best_change) best_change = change, best = out;
    if (change < kGazeSettled) break;
  }
  // Where the targets do not settle (a partner straight behind, the turn flipping between
  // left and right), the pass whose targets moved least.
  if (best.defined()) out = best;
  return out.to(feats_in.device());
}

}  // namespace sa
