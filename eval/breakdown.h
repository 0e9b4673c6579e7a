// Where a motion's acceleration and jerk sit (eval/README.md "Breakdowns"): per joint group, and
// by phase within the generation hop (round joins show up as a peak at one phase).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "data/motion/joint_sets.h"
#include "data/motion/motion.h"

namespace sa::eval {

// The joint groups, in this order: torso_head (the root, the chain from it to the head and the
// head's children), arms (the rest of the upper body: shoulders to wrists), hands (each hand and
// its children) and legs_feet (everything else). Every joint is in exactly one group; a group
// may be empty on an unusual skeleton.
struct JointGroups {
  std::vector<std::string> names;
  std::vector<std::vector<int>> joints;
};
JointGroups joint_groups(const Skeleton& skeleton, const JointSets& sets);

// Per frame and joint, the norm of the n-th finite difference of the positions [F, 3J] times
// fps^n: [F - n, J]; row f spans frames f .. f + n. Empty when F <= n.
Eigen::MatrixXd difference_norms(const Eigen::MatrixXd& positions, double fps, int order);

// Accumulates per-frame jerk (mean over joints) by phase: frame index modulo `hop`. A row f of
// a clip starting at session frame `start` is centred between frames start + f + 1 and
// start + f + 2 for jerk (order 3); its phase is (start + f + 1) mod hop, the frame before that
// centre.
struct PhaseProfile {
  int hop = 0;
  std::vector<double> sum;
  std::vector<int64_t> count;
  explicit PhaseProfile(int hop_ = 0) : hop(hop_), sum(hop_, 0.0), count(hop_, 0) {}
  void add(const Eigen::MatrixXd& jerk_norms, int64_t start);
  std::vector<double> means() const;
};

// One person's clip for the breakdown: its per-frame difference norms and where it starts.
struct KinematicsSample {
  const Eigen::MatrixXd* speed;  // [F - 1, J], m/s
  const Eigen::MatrixXd* accel;  // [F - 2, J]
  const Eigen::MatrixXd* jerk;   // [F - 3, J]
  int64_t start;                 // the clip's first frame in its session
};

// {"by_group": {group: {"speed", "speed_p90", "speed_p95", "accel", "jerk", "joints"}},
//  "speed_per_joint",
//  "accel_per_joint": {name: value},
//  "jerk_per_joint": {...}, "jerk_by_phase": {"hop", "values", "median", "max", "max_phase",
//  "max_over_median", "boundary_over_median"}}: means over every frame of every sample; the
//  speed's 90th and 95th percentiles over every frame and joint of the group (a gesture's
//  strokes, which a mean hides).
nlohmann::json kinematics_breakdown(const std::vector<KinematicsSample>& samples,
                                    const JointGroups& groups, const Skeleton& skeleton, int hop);

// Per session (sessions[i] is samples[i]'s): {session: {"person_clips", "speed", "accel",
// "jerk", "by_group": {group: {"speed", "accel", "jerk"}}}}, each the mean over every frame and
// joint of that session's samples. A pooled mean is the moving sessions' (a walk's jerk is ten
// times a seated talk's), so a still session's jitter shows only here.
nlohmann::json session_breakdown(const std::vector<KinematicsSample>& samples,
                                 const std::vector<std::string>& sessions,
                                 const JointGroups& groups, const Skeleton& skeleton);

// The rows of a per-session table of a metrics.json: for each session of the first system that
// has them (the real row), in its order, each system that has that session, with its
// by_session entry.
struct SessionRow {
  std::string session, system;
  const nlohmann::json* figures;
};
std::vector<SessionRow> session_rows(const nlohmann::json& metrics);

// Below this (m/s, m/s², m/s³: a micrometre a second) a real value is still: its ratios are
// null (metrics.md: "real still").
inline constexpr double kStill = 1e-6;

// The q-th percentile (0-100) of `values`, linear between the two nearest ranks (numpy's
// default); 0 when empty.
double percentile(std::vector<double> values, double q);

// Adds "ratio_to_real" beside each group's and joint's values of `system` (a breakdown) from
// `real`'s (null where the real one is still, kStill); per session too ("by_session", against the
// same session's real motion), with the largest session jerk ratio as "by_session_jerk_ratio_max":
// {"session", "value"}.
void add_breakdown_ratios(nlohmann::json& system, const nlohmann::json& real);

}  // namespace sa::eval
