#include "data/dataset/synthetic_motion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/smoothing.h"
#include "data/motion/ground.h"

namespace sa::synthetic {
namespace {

// Smooth 0 -> 1 -> 0 bump over [t0, t0 + len] (raised cosine), evaluated at t.
double bump(double t, double t0, double len) {
  if (t < t0 || t > t0 + len) return 0.0;
  return 0.5 - 0.5 * std::cos(2 * M_PI * (t - t0) / len);
}

double ease(double x) { return smoothstep(x); }

Eigen::Quaterniond rxyz(double x_deg, double y_deg, double z_deg) {
  const double k = M_PI / 180;
  return Eigen::AngleAxisd(y_deg * k, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(x_deg * k, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(z_deg * k, Eigen::Vector3d::UnitZ());
}

}  // namespace

double attention(const std::vector<std::pair<double, double>>& attending, double t) {
  double a = 0;
  for (auto [from, to] : attending) {
    if (t < from || t > to + 0.6) continue;
    a = std::max(a, std::min(ease((t - from) / 0.5), 1.0 - ease((t - to) / 0.6)));
  }
  return a;
}

double look_yaw_deg(double partner_bearing_deg, double a) {
  return partner_bearing_deg * (0.45 + 0.4 * a);
}

namespace {

struct BodyJoints {
  int spine, spine1, neck, head, arm[2], fore[2], upleg[2], leg[2];
};

BodyJoints body_joints(const Skeleton& s) {
  auto idx = [&](const char* n) { return s.find(n); };
  return {idx("Spine"),
          idx("Spine1"),
          idx("Neck"),
          idx("Head"),
          {idx("LeftArm"), idx("RightArm")},
          {idx("LeftForeArm"), idx("RightForeArm")},
          {idx("LeftUpLeg"), idx("RightUpLeg")},
          {idx("LeftLeg"), idx("RightLeg")}};
}

void swing_legs(std::vector<Eigen::Quaterniond>& r, const BodyJoints& b, double ph) {
  for (int h = 0; h < 2; ++h) {
    double sgn = h ? -1 : 1;
    r[b.upleg[h]] = rxyz(-20 * sgn * std::sin(ph), 0, 0);
    r[b.leg[h]] = rxyz(15 * std::max(0.0, sgn * std::sin(ph)), 0, 0);
  }
}

// The spine, neck, head and arms at time t: toward the partner (the chest, neck and head share
// the turn, 25/30/45%), idle breathing and sway in the spine, a slow head drift, nods, head
// beats and glances, the arms slightly bent at rest and raised in gesture strokes.
void upper_body(std::vector<Eigen::Quaterniond>& r, const BodyJoints& b, const PersonPlan& plan,
                double t, const double ph[3]) {
  const double look = look_yaw_deg(plan.partner_bearing_deg, attention(plan.attending, t));
  double breathe = 1.5 * std::sin(2 * M_PI * 0.25 * t + ph[0]);
  double sway = 2.0 * std::sin(2 * M_PI * 0.13 * t + ph[1]);
  r[b.spine] = rxyz(breathe, 0, sway);
  r[b.spine1] = rxyz(0.5 * breathe, 1.5 * std::sin(2 * M_PI * 0.09 * t + ph[2]) + 0.25 * look, 0);
  double head_pitch = 0, head_yaw = 3 * std::sin(2 * M_PI * 0.07 * t + ph[0]);
  for (double n : plan.nods)
    head_pitch += plan.nod_deg * std::sin(2 * M_PI * plan.nod_hz * std::max(0.0, t - n)) *
                  bump(t, n, plan.nod_seconds);
  for (double beat : plan.beats) head_pitch += 4 * bump(t, beat, 0.3);
  for (auto [g, yaw] : plan.glances) head_yaw += yaw * bump(t, g, 1.2);
  r[b.neck] = rxyz(0.4 * head_pitch, 0.4 * head_yaw + 0.3 * look, 0);
  r[b.head] = rxyz(0.6 * head_pitch, 0.6 * head_yaw + 0.45 * look, 0);
  double raise[2] = {0, 0};
  for (const Stroke& k : plan.strokes) raise[k.hand] += k.amplitude * bump(t, k.start, 0.9);
  for (int h = 0; h < 2; ++h) {
    double a = std::min(1.0, raise[h]);
    r[b.arm[h]] = rxyz(-5 - 40 * a, 0, (h ? -1 : 1) * (4 + 6 * a));
    r[b.fore[h]] = rxyz(-15 - 55 * a, 0, 0);
  }
}

// The root and the legs at time t, seated, pacing or stepping; `walking` set while the legs
// swing. `root` comes in standing at the person's place.
void lower_body(std::vector<Eigen::Quaterniond>& r, const BodyJoints& b, const PersonPlan& plan,
                double t, const Eigen::Vector3d& forward, Eigen::Vector3d& root, bool& walking) {
  walking = false;
  if (plan.sit) {
    // Thighs level, shins upright: the toes' End Sites 1 cm up, where standing puts them
    // (0.45 put them 2 cm under the floor on every seated frame).
    root.y() -= 0.42;
    for (int h = 0; h < 2; ++h) r[b.upleg[h]] = rxyz(-90, 0, 0), r[b.leg[h]] = rxyz(90, 0, 0);
  } else if (plan.pace_phase >= 0) {
    // A 3 s cycle: 0.3 m forward over 1 s, a 0.5 s pause, back over 1 s, a pause.
    const double c = std::fmod(t + plan.pace_phase, 3.0);
    double along = c < 1 ? ease(c) : c < 1.5 ? 1.0 : c < 2.5 ? 1 - ease(c - 1.5) : 0.0;
    root += 0.3 * along * forward;
    if (c < 1 || (c >= 1.5 && c < 2.5)) {
      swing_legs(r, b, 2 * M_PI * (c < 1 ? c : c - 1.5));
      walking = true;
    }
  } else if (plan.step_at >= 0) {
    // 0.25 m forward over 1 s, back 3 s later; legs swing while moving.
    const double d = t - plan.step_at;
    root += 0.25 * (ease(d) - ease(d - 3.0)) * forward;
    if ((d > 0 && d < 1) || (d > 3 && d < 4)) {
      swing_legs(r, b, 2 * M_PI * d);
      walking = true;
    }
  }
}

}  // namespace

Motion person_motion(const Skeleton& s, const PersonPlan& plan, double seconds,
                     double facing_yaw_deg, const Eigen::Vector3d& origin, uint64_t seed,
                     std::vector<int>& states) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  double ph[3];
  for (double& x : ph) x = u(rng);
  Motion m;
  m.skeleton = s;
  m.fps = kFps;
  m.frames = static_cast<int>(std::lround(seconds * kFps));
  const int J = s.size();
  const BodyJoints b = body_joints(s);
  const Eigen::Vector3d forward(std::sin(facing_yaw_deg * M_PI / 180), 0,
                                std::cos(facing_yaw_deg * M_PI / 180));
  states.assign(m.frames, plan.sit ? 2 : 0);
  for (int f = 0; f < m.frames; ++f) {
    const double t = double(f) / kFps;
    std::vector<Eigen::Quaterniond> r(J, Eigen::Quaterniond::Identity());
    upper_body(r, b, plan, t, ph);
    Eigen::Vector3d root = origin + Eigen::Vector3d(0, s.offsets[0].y(), 0);
    bool walking = false;
    lower_body(r, b, plan, t, forward, root, walking);
    if (walking) states[f] = 1;
    r[0] = rxyz(0, facing_yaw_deg, 0);
    m.root_positions.push_back(root);
    for (int j = 0; j < J; ++j) m.rotations.push_back(r[j].normalized());
  }
  // A swinging leg's toe dips 0.6 cm under the floor (its End Site): the root lifted there,
  // eased over 0.05 s each side, so every foot point stays on or above it.
  keep_feet_above_floor(m, {s.find("LeftFoot"), s.find("RightFoot")}, 0.0,
                        static_cast<int>(std::lround(0.05 * kFps)));
  return m;
}

}  // namespace sa::synthetic
