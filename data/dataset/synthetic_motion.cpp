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

Motion person_motion(const Skeleton& s, const PersonPlan& plan, double seconds,
                     double facing_yaw_deg, const Eigen::Vector3d& origin, uint64_t seed,
                     std::vector<int>& states) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  const double ph1 = u(rng), ph2 = u(rng), ph3 = u(rng);
  Motion m;
  m.skeleton = s;
  m.fps = kFps;
  m.frames = static_cast<int>(std::lround(seconds * kFps));
  const int J = s.size();
  auto idx = [&](const char* n) { return s.find(n); };
  const int spine = idx("Spine"), spine1 = idx("Spine1"), neck = idx("Neck"), head = idx("Head");
  const int arm[2] = {idx("LeftArm"), idx("RightArm")},
            fore[2] = {idx("LeftForeArm"), idx("RightForeArm")};
  const int upleg[2] = {idx("LeftUpLeg"), idx("RightUpLeg")},
            leg[2] = {idx("LeftLeg"), idx("RightLeg")};
  const Eigen::Vector3d forward(std::sin(facing_yaw_deg * M_PI / 180), 0,
                                std::cos(facing_yaw_deg * M_PI / 180));
  states.assign(m.frames, plan.sit ? 2 : 0);
  auto swing_legs = [&](std::vector<Eigen::Quaterniond>& r, double ph) {
    for (int h = 0; h < 2; ++h) {
      double sgn = h ? -1 : 1;
      r[upleg[h]] = rxyz(-20 * sgn * std::sin(ph), 0, 0);
      r[leg[h]] = rxyz(15 * std::max(0.0, sgn * std::sin(ph)), 0, 0);
    }
  };
  for (int f = 0; f < m.frames; ++f) {
    const double t = double(f) / kFps;
    std::vector<Eigen::Quaterniond> r(J, Eigen::Quaterniond::Identity());
    // Toward the partner: the chest, neck and head share the turn (25/30/45%).
    const double look = look_yaw_deg(plan.partner_bearing_deg, attention(plan.attending, t));
    // Idle: breathing and sway in the spine, a slow head drift.
    double breathe = 1.5 * std::sin(2 * M_PI * 0.25 * t + ph1);
    double sway = 2.0 * std::sin(2 * M_PI * 0.13 * t + ph2);
    r[spine] = rxyz(breathe, 0, sway);
    r[spine1] = rxyz(0.5 * breathe, 1.5 * std::sin(2 * M_PI * 0.09 * t + ph3) + 0.25 * look, 0);
    double head_pitch = 0, head_yaw = 3 * std::sin(2 * M_PI * 0.07 * t + ph1);
    for (double n : plan.nods)
      head_pitch += plan.nod_deg * std::sin(2 * M_PI * plan.nod_hz * std::max(0.0, t - n)) *
                    bump(t, n, plan.nod_seconds);
    for (double b : plan.beats) head_pitch += 4 * bump(t, b, 0.3);
    for (auto [g, yaw] : plan.glances) head_yaw += yaw * bump(t, g, 1.2);
    r[neck] = rxyz(0.4 * head_pitch, 0.4 * head_yaw + 0.3 * look, 0);
    r[head] = rxyz(0.6 * head_pitch, 0.6 * head_yaw + 0.45 * look, 0);
    // Arms: a slight bend at rest, gesture strokes.
    double raise[2] = {0, 0};
    for (const Stroke& k : plan.strokes) raise[k.hand] += k.amplitude * bump(t, k.start, 0.9);
    for (int h = 0; h < 2; ++h) {
      double a = std::min(1.0, raise[h]);
      r[arm[h]] = rxyz(-5 - 40 * a, 0, (h ? -1 : 1) * (4 + 6 * a));
      r[fore[h]] = rxyz(-15 - 55 * a, 0, 0);
    }
    Eigen::Vector3d root = origin + Eigen::Vector3d(0, s.offsets[0].y(), 0);
    if (plan.sit) {
      // Thighs level, shins upright: the toes' End Sites 1 cm up, where standing puts them
      // (0.45 put them 2 cm under the floor on every seated frame).
      root.y() -= 0.42;
      for (int h = 0; h < 2; ++h) r[upleg[h]] = rxyz(-90, 0, 0), r[leg[h]] = rxyz(90, 0, 0);
    } else if (plan.pace_phase >= 0) {
      // A 3 s cycle: 0.3 m forward over 1 s, a 0.5 s pause, back over 1 s, a pause.
      const double c = std::fmod(t + plan.pace_phase, 3.0);
      double along = c < 1 ? ease(c) : c < 1.5 ? 1.0 : c < 2.5 ? 1 - ease(c - 1.5) : 0.0;
      root += 0.3 * along * forward;
      if (c < 1 || (c >= 1.5 && c < 2.5)) {
        swing_legs(r, 2 * M_PI * (c < 1 ? c : c - 1.5));
        states[f] = 1;
      }
    } else if (plan.step_at >= 0) {
      // 0.25 m forward over 1 s, back 3 s later; legs swing while moving.
      const double d = t - plan.step_at;
      root += 0.25 * (ease(d) - ease(d - 3.0)) * forward;
      if ((d > 0 && d < 1) || (d > 3 && d < 4)) {
        swing_legs(r, 2 * M_PI * d);
        states[f] = 1;
      }
    }
    r[0] = rxyz(0, facing_yaw_deg, 0);
    m.root_positions.push_back(root);
    for (int j = 0; j < J; ++j) m.rotations.push_back(r[j].normalized());
  }
  // A swinging leg's toe dips 0.6 cm under the floor (its End Site): the root lifted there,
  // eased over 0.05 s each side, so every foot point stays on or above it.
  keep_feet_above_floor(m, {idx("LeftFoot"), idx("RightFoot")}, 0.0,
                        static_cast<int>(std::lround(0.05 * kFps)));
  return m;
}

}  // namespace sa::synthetic
