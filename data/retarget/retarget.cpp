#include "data/retarget/retarget.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/errors.h"
#include "data/motion/ground.h"
#include "data/motion/rotations.h"

namespace sa {
namespace {

using Quat = Eigen::Quaterniond;
using Vec = Eigen::Vector3d;

// The rest pose's own frame: columns left, up, forward (left x up), from the hips to the head
// and the left limbs against the right ones.
Eigen::Matrix3d rest_frame(const Humanoid& h, const std::vector<Vec>& rest) {
  Vec up = (rest[h.at("head")] - rest[h.at("hips")]).normalized();
  Vec left = rest[h.at("left_upper_arm")] - rest[h.at("right_upper_arm")];
  if (h.at("left_thigh") >= 0 && h.at("right_thigh") >= 0)
    left += rest[h.at("left_thigh")] - rest[h.at("right_thigh")];
  left = (left - up * left.dot(up)).normalized();
  Eigen::Matrix3d f;
  f.col(0) = left;
  f.col(1) = up;
  f.col(2) = left.cross(up);
  return f;
}

// The rest position of the joint's first child, else of its end site.
std::optional<Vec> child_point(const Skeleton& s, const std::vector<Vec>& rest, int j) {
  for (int c = 0; c < s.size(); ++c)
    if (s.parents[c] == j) return rest[c];
  if (j < static_cast<int>(s.end_sites.size()) && s.end_sites[j]) return rest[j] + *s.end_sites[j];
  return std::nullopt;
}

double rest_floor(const Skeleton& s, const std::vector<Vec>& rest) {
  double floor = rest[0].y();
  for (int j = 0; j < s.size(); ++j) {
    floor = std::min(floor, rest[j].y());
    if (j < static_cast<int>(s.end_sites.size()) && s.end_sites[j])
      floor = std::min(floor, (rest[j] + *s.end_sites[j]).y());
  }
  return floor;
}

// The bone that follows each canonical one along its limb (the bone's direction points to it).
std::vector<std::string> next_bones(const std::string& bone) {
  const bool left = bone.rfind("left_", 0) == 0, right = bone.rfind("right_", 0) == 0;
  if (!left && !right) return {};
  const std::string side = left ? "left_" : "right_", b = bone.substr(side.size());
  if (b == "shoulder") return {side + "upper_arm"};
  if (b == "upper_arm") return {side + "forearm"};
  if (b == "forearm") return {side + "hand"};
  if (b == "hand") return {side + "middle1", side + "index1", side + "ring1"};
  if (b == "thigh") return {side + "shin"};
  if (b == "shin") return {side + "foot"};
  if (b == "foot") return {side + "toe"};
  if (!b.empty() && std::isdigit(static_cast<unsigned char>(b.back())) && b.back() < '3')
    return {side + b.substr(0, b.size() - 1) + static_cast<char>(b.back() + 1)};
  return {};
}

struct Rig {
  const Skeleton& s;
  const Humanoid& h;
  std::vector<Vec> rest;
};

// The rest direction of a canonical bone in one rig: to the next bone both rigs have, else to
// its own child or end site (when both rigs have one).
std::optional<std::pair<Vec, Vec>> bone_directions(const std::string& bone, const Rig& src,
                                                   const Rig& tgt) {
  const int s = src.h.at(bone), t = tgt.h.at(bone);
  for (const std::string& next : next_bones(bone)) {
    const int sn = src.h.at(next), tn = tgt.h.at(next);
    if (sn >= 0 && tn >= 0)
      return std::make_pair(src.rest[sn] - src.rest[s], tgt.rest[tn] - tgt.rest[t]);
  }
  auto sc = child_point(src.s, src.rest, s), tc = child_point(tgt.s, tgt.rest, t);
  if (sc && tc) return std::make_pair(*sc - src.rest[s], *tc - tgt.rest[t]);
  return std::nullopt;
}

// The minimal rotation taking the target's rest direction (in the source's frame) onto the
// source's, times the frame change: the target bone then points where the source bone points.
Quat alignment(const Vec& source_dir, const Vec& target_dir, const Quat& frame) {
  if (source_dir.norm() < 1e-9 || target_dir.norm() < 1e-9) return frame;
  return (Quat::FromTwoVectors(frame * target_dir, source_dir) * frame).normalized();
}

// A target chain's joints take the source chain's rotations by their place along it: joint i of
// n sits at (i + 1) / n of the source chain [start, joints...].
void take_chain(const std::vector<int>& target, int source_start, const std::vector<int>& source,
                const Quat& align, std::vector<RetargetPlan::Take>& take) {
  std::vector<int> chain = {source_start};
  chain.insert(chain.end(), source.begin(), source.end());
  const int n = static_cast<int>(target.size()), m = static_cast<int>(source.size());
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i + 1) * m / n;
    const int a = std::min(static_cast<int>(std::floor(u)), m);
    take[target[i]] = {chain[a], chain[std::min(a + 1, m)], u - a, align};
  }
}

}  // namespace

RetargetPlan plan_retarget(const Skeleton& source, const std::string& source_file,
                           const Skeleton& target, const std::string& target_file,
                           const RetargetOptions& options) {
  RetargetPlan plan;
  plan.options = options;
  plan.source = find_humanoid(source, source_file, options.source_map);
  plan.target = find_humanoid(target, target_file, options.target_map);
  const Rig src{source, plan.source, rest_positions(source)};
  const Rig tgt{target, plan.target, rest_positions(target)};
  plan.frame =
      Quat(rest_frame(plan.source, src.rest) * rest_frame(plan.target, tgt.rest).transpose())
          .normalized();
  plan.source_floor = rest_floor(source, src.rest);
  plan.target_floor = rest_floor(target, tgt.rest);
  const double hs = src.rest[plan.source.at("hips")].y() - plan.source_floor,
               ht = tgt.rest[plan.target.at("hips")].y() - plan.target_floor;
  if (hs <= 0 || ht <= 0)
    throw InputError(
        fmt::format("{}: the hips are not above the feet in the rest pose ({} {:.3f}, "
                    "{} {:.3f}): expected a Y-up skeleton",
                    hs <= 0 ? source_file : target_file, source_file, hs, target_file, ht));
  plan.scale = ht / hs;
  plan.source_hip_height = hs;
  plan.take.assign(target.size(), {});
  // The chains: the overall direction (hips to the neck, the neck to the head) aligned once.
  const int s_hips = plan.source.at("hips"), t_hips = plan.target.at("hips");
  const int s_head = plan.source.at("head"), t_head = plan.target.at("head");
  const int s_top = plan.source.neck.empty() ? s_head : plan.source.neck.front(),
            t_top = plan.target.neck.empty() ? t_head : plan.target.neck.front();
  const Quat spine_align =
      alignment(src.rest[s_top] - src.rest[s_hips], tgt.rest[t_top] - tgt.rest[t_hips], plan.frame);
  const Quat neck_align =
      alignment(src.rest[s_head] - src.rest[s_top], tgt.rest[t_head] - tgt.rest[t_top], plan.frame);
  take_chain(plan.target.spine, s_hips, plan.source.spine, spine_align, plan.take);
  const int s_chest = plan.source.spine.empty() ? s_hips : plan.source.spine.back();
  take_chain(plan.target.neck, s_chest, plan.source.neck, neck_align, plan.take);
  for (const auto& [bone, t] : plan.target.bones) {
    const int s = plan.source.at(bone);
    if (s < 0) continue;
    Quat align = plan.frame;
    if (bone == "head") {
      align = neck_align;
      if (auto d = bone_directions(bone, src, tgt))
        align = alignment(d->first, d->second, plan.frame);
    } else if (bone != "hips") {
      if (auto d = bone_directions(bone, src, tgt))
        align = alignment(d->first, d->second, plan.frame);
    }
    plan.take[t] = {s, s, 0.0, align};
  }
  return plan;
}

namespace {

// World rotations and positions of the target, frame by frame ([frames][J]).
struct Pose {
  std::vector<std::vector<Quat>> rot;
  std::vector<std::vector<Vec>> pos;
};

void positions_from(const Skeleton& t, const Vec& root, const std::vector<Quat>& wt,
                    std::vector<Vec>& pos) {
  for (int j = 0; j < t.size(); ++j) {
    const int p = t.parents[j];
    pos[j] = p < 0 ? root : Vec(pos[p] + wt[p] * t.offsets[j]);
  }
}

// Joints that follow their parent (no source of their own) take its world rotation again.
void follow_parents(const Skeleton& t, const RetargetPlan& plan, std::vector<Quat>& wt) {
  for (int j = 0; j < t.size(); ++j)
    if (plan.take[j].a < 0 && t.parents[j] >= 0) wt[j] = wt[t.parents[j]];
}

// Frames where the source's foot is in contact: low and slow (RetargetOptions).
std::vector<bool> contacts(const Motion& source, const std::vector<Vec>& ps, int foot,
                           const RetargetPlan& plan) {
  const int F = source.frames, J = source.joints();
  const double rest_h = rest_positions(source.skeleton)[foot].y() - plan.source_floor;
  const double h = plan.source_hip_height;
  std::vector<bool> c(F, false);
  for (int f = 0; f < F; ++f) {
    const Vec& p = ps[static_cast<size_t>(f) * J + foot];
    const Vec& a = ps[static_cast<size_t>(std::max(f - 1, 0)) * J + foot];
    const Vec& b = ps[static_cast<size_t>(std::min(f + 1, F - 1)) * J + foot];
    Vec v = (b - a) * source.fps / std::max(1, std::min(f + 1, F - 1) - std::max(f - 1, 0));
    v.y() = 0;
    c[f] = p.y() - plan.source_floor < rest_h + plan.options.contact_height * h &&
           v.norm() < plan.options.contact_speed * h;
  }
  return c;
}

// Two-bone IK (thigh a, shin b, foot c): the knee bends in its own plane to the distance of
// `goal`, then the thigh turns the foot onto it; the foot keeps its world rotation.
void solve_leg(const Skeleton& t, const RetargetPlan& plan, int a, int b, int c, const Vec& goal,
               std::vector<Quat>& wt, std::vector<Vec>& pos) {
  const Vec pa = pos[a], pb = pos[b], pc = pos[c];
  const double l1 = (pb - pa).norm(), l2 = (pc - pb).norm();
  if (l1 < 1e-9 || l2 < 1e-9) return;
  const double d = std::clamp((goal - pa).norm(), std::abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6);
  Vec n = (pc - pa).cross(pb - pa);
  if (n.norm() < 1e-9) n = wt[a] * Vec::UnitX();
  n.normalize();
  const double want = std::acos(std::clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1.0, 1.0));
  const double now = std::acos(std::clamp((pa - pb).dot(pc - pb) / (l1 * l2), -1.0, 1.0));
  Quat knee = Quat(Eigen::AngleAxisd(now - want, n));
  if (std::abs((pb + knee * (pc - pb) - pa).norm() - d) >
      std::abs((pb + knee.conjugate() * (pc - pb) - pa).norm() - d))
    knee = knee.conjugate();
  const Vec c_new = pb + knee * (pc - pb);
  const Quat hip = Quat::FromTwoVectors(c_new - pa, goal - pa);
  const Quat foot_world = wt[c];
  wt[a] = (hip * wt[a]).normalized();
  wt[b] = (hip * knee * wt[b]).normalized();
  follow_parents(t, plan, wt);
  wt[c] = foot_world;
  follow_parents(t, plan, wt);
  positions_from(t, pos[0], wt, pos);
}

// Each contact of the source's foot holds the target's foot where it was at its first frame,
// eased in and out over `ramp` frames.
void plant_feet(const Motion& source, const std::vector<Vec>& ps, const Skeleton& t,
                const RetargetPlan& plan, Pose& pose) {
  const int F = source.frames, ramp = 3;
  for (const char* side : {"left_", "right_"}) {
    const std::string s = side;
    const int sf = plan.source.at(s + "foot"), a = plan.target.at(s + "thigh"),
              b = plan.target.at(s + "shin"), c = plan.target.at(s + "foot");
    if (sf < 0 || a < 0 || b < 0 || c < 0) continue;
    const std::vector<bool> on = contacts(source, ps, sf, plan);
    std::vector<double> weight(F, 0.0);
    std::vector<Vec> lock(F, Vec::Zero());
    for (int f0 = 0; f0 < F;) {
      if (!on[f0]) {
        ++f0;
        continue;
      }
      int f1 = f0;
      while (f1 + 1 < F && on[f1 + 1]) ++f1;
      const Vec held = pose.pos[f0][c];
      for (int f = std::max(0, f0 - ramp); f <= std::min(F - 1, f1 + ramp); ++f) {
        const int outside = f < f0 ? f0 - f : f > f1 ? f - f1 : 0;
        const double w = 1.0 - static_cast<double>(outside) / (ramp + 1);
        if (w > weight[f]) weight[f] = w, lock[f] = held;
      }
      f0 = f1 + 1;
    }
    for (int f = 0; f < F; ++f)
      if (weight[f] > 0) {
        const Vec goal = pose.pos[f][c] + weight[f] * (lock[f] - pose.pos[f][c]);
        solve_leg(t, plan, a, b, c, goal, pose.rot[f], pose.pos[f]);
      }
  }
}

// The feet of a humanoid (left and right, those it has).
std::vector<int> feet_of(const Humanoid& h) {
  std::vector<int> feet;
  for (const char* side : {"left_foot", "right_foot"})
    if (h.at(side) >= 0) feet.push_back(h.at(side));
  return feet;
}

// RetargetOptions::ground: per frame, how far to move the target vertically so its lowest foot
// point stands as far above the floor (world y = 0, both motions') as the source's, scaled.
std::vector<double> ground_shift(const Motion& source, const RetargetPlan& plan,
                                 const Motion& target) {
  const std::vector<int> sf = feet_of(plan.source), tf = feet_of(plan.target);
  std::vector<double> dy(target.frames, 0.0);
  if (sf.empty() || tf.empty()) return dy;
  const std::vector<double> low_s = lowest_foot_points(source, sf);
  const std::vector<double> low_t = lowest_foot_points(target, tf);
  for (int f = 0; f < target.frames; ++f) dy[f] = plan.scale * low_s[f] - low_t[f];
  return dy;
}

// The root over the floor under the hips, its rotation kept; the hips' place relative to it in
// their own (moving) translation.
void root_on_floor(const RetargetPlan& plan, int hips, Motion& out) {
  const std::vector<Vec> wp = world_positions(out);
  const int J = out.joints();
  out.skeleton.translated = {hips};
  out.translations.assign(static_cast<size_t>(out.frames), Vec::Zero());
  for (int f = 0; f < out.frames; ++f) {
    const Vec h = wp[static_cast<size_t>(f) * J + hips];
    const Vec root(h.x(), plan.target_floor, h.z());
    out.translations[f] = out.rot(f, 0).conjugate() * (h - root);
    out.root_positions[f] = root;
  }
}

}  // namespace

Motion retarget(const Motion& source, const Skeleton& target, const RetargetPlan& plan) {
  const int J = target.size(), JS = source.joints(), F = source.frames;
  const std::vector<Quat> ws = world_rotations(source);
  const std::vector<Vec> ps = world_positions(source);
  const int s_hips = plan.source.at("hips"), t_hips = plan.target.at("hips");
  Pose pose{std::vector<std::vector<Quat>>(F, std::vector<Quat>(J)),
            std::vector<std::vector<Vec>>(F, std::vector<Vec>(J))};
  for (int f = 0; f < F; ++f) {
    const Quat* w = &ws[static_cast<size_t>(f) * JS];
    std::vector<Quat>& wt = pose.rot[f];
    for (int j = 0; j < J; ++j) {
      const int p = target.parents[j];
      const RetargetPlan::Take& t = plan.take[j];
      if (t.a >= 0) {
        wt[j] = (quat_slerp(w[t.a], w[t.b], t.w) * t.align).normalized();
      } else {
        wt[j] = p < 0 ? Quat::Identity() : wt[p];
      }
    }
    // The hips where the source's are, scaled about the floor by the hip heights' ratio.
    positions_from(target, Vec::Zero(), wt, pose.pos[f]);
    const Vec& h = ps[static_cast<size_t>(f) * JS + s_hips];
    const Vec want(plan.scale * h.x(), plan.target_floor + plan.scale * (h.y() - plan.source_floor),
                   plan.scale * h.z());
    positions_from(target, want - pose.pos[f][t_hips], wt, pose.pos[f]);
  }
  // The motion of `pose`: local rotations, the root's world position.
  auto motion_of = [&](const Pose& p) {
    Motion out;
    out.skeleton = target;
    out.skeleton.translated.clear();  // the target's own motion is not kept
    out.fps = source.fps;
    out.frames = F;
    out.rotations.resize(static_cast<size_t>(F) * J);
    out.root_positions.resize(F);
    for (int f = 0; f < F; ++f) {
      const std::vector<Quat>& wt = p.rot[f];
      for (int j = 0; j < J; ++j) {
        const int q = target.parents[j];
        out.rot(f, j) = q < 0 ? wt[j] : (wt[q].conjugate() * wt[j]).normalized();
      }
      out.root_positions[f] = p.pos[f][0];
    }
    return out;
  };
  // The ground first, so the planted feet are planted where they stand.
  if (plan.options.ground) {
    const std::vector<double> dy = ground_shift(source, plan, motion_of(pose));
    for (int f = 0; f < F; ++f)
      for (Vec& p : pose.pos[f]) p.y() += dy[f];
  }
  if (plan.options.foot_ik) plant_feet(source, ps, target, plan, pose);
  Motion out = motion_of(pose);
  if (t_hips > 0 && target.parents[t_hips] == 0 &&
      std::find(target.translated.begin(), target.translated.end(), t_hips) !=
          target.translated.end())
    root_on_floor(plan, t_hips, out);
  return out;
}

std::string describe_retarget(const RetargetPlan& plan, const Skeleton& source,
                              const Skeleton& target) {
  std::string out = fmt::format("{:<16} {:<28} {}\n", "bone", "source", "target");
  std::vector<bool> s_used(source.size(), false), t_used(target.size(), false);
  std::vector<std::string> one_sided;
  for (const std::string& bone : humanoid_bones()) {
    const int s = plan.source.at(bone), t = plan.target.at(bone);
    if (s >= 0 && t >= 0) {
      out += fmt::format("{:<16} {:<28} {}\n", bone, source.names[s], target.names[t]);
      s_used[s] = t_used[t] = true;
    } else if (s >= 0 || t >= 0) {
      one_sided.push_back(fmt::format("{} ({} only: {})", bone, s >= 0 ? "source" : "target",
                                      s >= 0 ? source.names[s] : target.names[t]));
    }
  }
  auto names = [](const Skeleton& sk, const std::vector<int>& js, std::vector<bool>& used) {
    std::vector<std::string> n;
    for (int j : js) n.push_back(sk.names[j]), used[j] = true;
    return n.empty() ? std::string("(none)") : fmt::format("{}", fmt::join(n, ", "));
  };
  out += fmt::format(
      "spine chain: {} -> {} (each target joint takes the source chain's rotation "
      "at its place along it)\n",
      names(source, plan.source.spine, s_used), names(target, plan.target.spine, t_used));
  out += fmt::format("neck chain: {} -> {}\n", names(source, plan.source.neck, s_used),
                     names(target, plan.target.neck, t_used));
  out += fmt::format("root path scaled by {:.4f} (the hip heights' ratio)\n", plan.scale);
  if (!one_sided.empty())
    out += fmt::format("in one skeleton only: {}\n", fmt::join(one_sided, ", "));
  std::vector<std::string> rest, unused;
  for (int j = 0; j < target.size(); ++j)
    if (!t_used[j]) rest.push_back(target.names[j]);
  for (int j = 0; j < source.size(); ++j)
    if (!s_used[j]) unused.push_back(source.names[j]);
  out += fmt::format("target joints left at rest ({}): {}\n", rest.size(), fmt::join(rest, ", "));
  out += fmt::format("source joints not used ({}): {}\n", unused.size(), fmt::join(unused, ", "));
  return out;
}

}  // namespace sa
