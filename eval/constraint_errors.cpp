#include "eval/constraint_errors.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.h"
#include "data/motion/motion_ops.h"
#include "eval/interaction.h"
#include "scene/conversation.h"
#include "scene/signals.h"

namespace sa::eval {

SessionTargets read_session_targets(const std::string& dir, double fps) {
  SessionTargets t;
  const std::string signals = conversation_signals_path(dir),
                    rounds = conversation_rounds_path(dir);
  if (std::filesystem::is_regular_file(signals)) {
    for (const Signal& s : read_signals(signals).signals) {
      if (s.type != SignalType::kGaze) continue;
      const int from = static_cast<int>(std::lround(s.start_s * fps));
      t.gaze[s.person].push_back({from, from + static_cast<int>(std::lround(s.duration_s * fps))});
    }
  }
  int n = 0;  // the record's place in rounds.jsonl
  for (const nlohmann::json& r : read_conversation_rounds(dir)) {
    ++n;
    if (!r.contains("constraints")) continue;
    try {
      for (const auto& c : r["constraints"]) {
        if (!c.contains("world_frame")) continue;
        SessionTargets::Move m;
        m.person = c.at("person").get<std::string>() == "b" ? 1 : 0;
        m.frame = c.at("world_frame").get<int>();
        m.x = c.at("world_xz").at(0).get<double>();
        m.z = c.at("world_xz").at(1).get<double>();
        m.yaw = c.at("world_yaw_deg").get<double>() * M_PI / 180;
        t.moves.push_back(m);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{}: record {}: {}", rounds, n, e.what()));
    }
  }
  return t;
}

void add_constraint_errors(ConstraintErrors& e, const Motion m[2], const SessionTargets& t,
                           int head, const Eigen::Vector3d& forward_local,
                           const std::optional<Eigen::Vector3d>& head_axis) {
  const Eigen::Vector3d axis = head_axis.value_or(forward_local);
  const int frames = std::min(m[0].frames, m[1].frames);
  bool any_gaze = !t.gaze[0].empty() || !t.gaze[1].empty();
  std::vector<Eigen::Vector3d> pos[2];
  std::vector<Eigen::Quaterniond> rot[2];
  if (any_gaze) {
    for (int p = 0; p < 2; ++p) pos[p] = world_positions(m[p]), rot[p] = world_rotations(m[p]);
  }
  for (int p = 0; p < 2 && any_gaze; ++p) {
    const int J[2] = {m[0].joints(), m[1].joints()};
    for (auto [from, to] : t.gaze[p]) {
      for (int f = std::max(0, from); f < std::min(to, frames); ++f) {
        const Eigen::Vector3d own = pos[p][size_t(f) * J[p] + head];
        const Eigen::Vector3d other = pos[1 - p][size_t(f) * J[1 - p] + head];
        const Eigen::Vector3d facing = rot[p][size_t(f) * J[p] + head] * axis;
        const double deg = horizontal_angle(facing, other - own) * 180 / M_PI;
        e.gaze_frames[p] += 1;
        e.gaze_deg_sum[p] += deg;
        e.gaze_deg.push_back(deg);
      }
    }
  }
  for (const auto& mv : t.moves) {
    const Motion& mo = m[mv.person];
    if (mv.frame < 0 || mv.frame >= mo.frames) continue;
    const Eigen::Vector3d& r = mo.root_positions[mv.frame];
    e.position_m_sum += std::hypot(r.x() - mv.x, r.z() - mv.z);
    e.yaw_deg_sum +=
        std::abs(std::remainder(heading(mo, mv.frame, forward_local) - mv.yaw, 2 * M_PI)) * 180 /
        M_PI;
    ++e.moves;
  }
}

nlohmann::json ConstraintErrors::to_json() const {
  nlohmann::json j;
  const int64_t n = gaze_frames[0] + gaze_frames[1];
  auto mean = [](double s, int64_t k) { return k ? nlohmann::json(s / k) : nlohmann::json(); };
  std::vector<double> sorted = gaze_deg;
  std::sort(sorted.begin(), sorted.end());
  j["gaze"] = {{"frames", n},
               {"angle_deg", mean(gaze_deg_sum[0] + gaze_deg_sum[1], n)},
               {"angle_deg_median",
                sorted.empty() ? nlohmann::json() : nlohmann::json(sorted[sorted.size() / 2])},
               {"angle_deg_a", mean(gaze_deg_sum[0], gaze_frames[0])},
               {"angle_deg_b", mean(gaze_deg_sum[1], gaze_frames[1])}};
  j["root"] = {{"moves", moves},
               {"position_error_m", mean(position_m_sum, moves)},
               {"yaw_error_deg", mean(yaw_deg_sum, moves)}};
  return j;
}

}  // namespace sa::eval
