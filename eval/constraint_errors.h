// How far a generated conversation is from the director's constraints (eval/README.md
// "Constraint errors"): the gaze angle on the frames a person was asked to look at the partner,
// and the root's distance and facing error where a move was asked to end. Read from a generated
// session's signals.json and rounds.jsonl; the same targets can be scored on another system's
// motion of the session (the undirected generator), which tells what the direction changed.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa::eval {

struct SessionTargets {
  std::vector<std::pair<int, int>> gaze[2];  // frames [from, to) person a, b looks at the other
  struct Move {
    int person = 0, frame = 0;
    double x = 0, z = 0, yaw = 0;  // world target: root position (m) and heading (rad)
  };
  std::vector<Move> moves;
  bool empty() const { return gaze[0].empty() && gaze[1].empty() && moves.empty(); }
};

// The targets of one generated session folder (signals.json for gaze, rounds.jsonl for moves);
// empty when the folder has neither file. Throws InputError naming the file for bad content.
SessionTargets read_session_targets(const std::string& session_dir, double fps);

// Sums over sessions; to_json gives means.
struct ConstraintErrors {
  int64_t gaze_frames[2] = {0, 0};
  double gaze_deg_sum[2] = {0, 0};
  std::vector<double> gaze_deg;  // every frame's angle, both people
  int moves = 0;
  double position_m_sum = 0, yaw_deg_sum = 0;
  nlohmann::json to_json() const;
};

// Adds one session: m[2] the two people's world motion; head the gaze joint; forward_local the
// body's facing in its rest frame (the root's heading); head_axis the head's facing in its own
// frame (data/motion/head_axis.h; default forward_local). The gaze angle is horizontal: between
// the head's facing and the direction to the partner's head, both projected on the floor.
void add_constraint_errors(ConstraintErrors& e, const Motion m[2], const SessionTargets& t,
                           int head, const Eigen::Vector3d& forward_local,
                           const std::optional<Eigen::Vector3d>& head_axis = std::nullopt);

}  // namespace sa::eval
