// The synthetic corpus's motion (data/dataset/synthetic.h): one person's procedural body
// motion from a behaviour plan, on the built-in skeleton. Internal to the corpus writer.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <utility>
#include <vector>

#include "data/motion/motion.h"

namespace sa::synthetic {

constexpr int kFps = 30;

struct Stroke {
  double start = 0;        // seconds
  int hand = 0;            // 0 left, 1 right
  double amplitude = 1.0;  // 1: a full beat gesture; a mirroring listener's is smaller
};

struct PersonPlan {
  std::vector<Stroke> strokes;                       // gesture strokes (0.9 s each)
  std::vector<double> nods;                          // nod starts (nod_seconds each)
  double nod_deg = 10, nod_hz = 2, nod_seconds = 1;  // a nod's pitch, oscillation and length
  std::vector<double> beats;                         // head beats
  std::vector<std::pair<double, double>> glances;    // (start, yaw degrees)
  std::vector<std::pair<double, double>> attending;  // [start, end): turned to the partner
  double partner_bearing_deg = 0;  // the partner's direction from the body's forward (+: left)
  double step_at = -1;             // a step toward the partner and back
  bool sit = false;
  double pace_phase = -1;  // >= 0: pacing forward and back all session (walk)
};

// How far a person attending to the partner has turned toward them at `t`, in [0, 1]: each
// interval eases in over its first 0.5 s and out over 0.6 s after its end.
double attention(const std::vector<std::pair<double, double>>& attending, double t);

// The head turn toward the partner (degrees, around the vertical) at attention `a`: 45% of the
// bearing while not attending (speakers look roughly toward the partner), 85% when attending.
double look_yaw_deg(double partner_bearing_deg, double a);

// One person's motion: facing `facing_yaw_deg` (0: +Z) at `origin`; `states` gets each
// frame's motion state (0 stand, 1 walk, 2 sit).
Motion person_motion(const Skeleton& s, const PersonPlan& plan, double seconds,
                     double facing_yaw_deg, const Eigen::Vector3d& origin, uint64_t seed,
                     std::vector<int>& states);

}  // namespace sa::synthetic
