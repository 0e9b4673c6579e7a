#include "data/motion/motion_state.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "core/fs_util.h"

namespace sa {

MotionState parse_motion_state(const std::string& text) {
  if (text == "stand" || text == "0") return MotionState::kStand;
  if (text == "walk" || text == "1") return MotionState::kWalk;
  if (text == "sit" || text == "2") return MotionState::kSit;
  throw std::invalid_argument("expected stand|walk|sit, got '" + text + "'");
}

const char* motion_state_name(MotionState s) {
  switch (s) {
    case MotionState::kStand:
      return "stand";
    case MotionState::kWalk:
      return "walk";
    case MotionState::kSit:
      return "sit";
  }
  return "?";
}

std::vector<MotionState> derive_states(const Motion& m, const StateThresholds& t) {
  std::vector<MotionState> states(m.frames, MotionState::kStand);
  if (m.frames == 0) return states;
  std::vector<Eigen::Vector3d> rest = rest_positions(m.skeleton);
  double rest_low = rest[0].y();
  for (const auto& p : rest) rest_low = std::min(rest_low, p.y());
  double rest_height = std::max(1e-6, rest[0].y() - rest_low);
  std::vector<Eigen::Vector3d> pos = world_positions(m);
  const int J = m.joints();
  int half = std::max(1, static_cast<int>(std::lround(0.25 * m.fps)));
  for (int f = 0; f < m.frames; ++f) {
    int a = std::max(0, f - half), b = std::min(m.frames - 1, f + half);
    Eigen::Vector3d d = m.root_positions[b] - m.root_positions[a];
    d.y() = 0;
    double speed = b > a ? d.norm() * m.fps / (b - a) : 0.0;
    double low = pos[static_cast<size_t>(f) * J].y();
    for (int j = 0; j < J; ++j) low = std::min(low, pos[static_cast<size_t>(f) * J + j].y());
    double height = (m.root_positions[f].y() - low) / rest_height;
    if (height < t.sit_height) {
      states[f] = MotionState::kSit;
    } else if (speed > t.walk_speed) {
      states[f] = MotionState::kWalk;
    }
  }
  return states;
}

std::vector<MotionState> read_states_csv(const std::string& path, double source_fps, int frames,
                                         double fps) {
  std::istringstream in(read_file(path));
  std::string line;
  int line_no = 0;
  std::vector<std::pair<double, MotionState>> marks;  // (time in s, state)
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || (line_no == 1 && line.rfind("frame", 0) == 0)) continue;
    auto comma = line.find(',');
    try {
      if (comma == std::string::npos) throw std::invalid_argument("expected 'frame,state'");
      size_t used = 0;
      long frame = std::stol(line.substr(0, comma), &used);
      if (used != comma || frame < 0) throw std::invalid_argument("bad frame number");
      marks.emplace_back(frame / source_fps, parse_motion_state(line.substr(comma + 1)));
    } catch (const std::exception& e) {
      throw InputError(fmt::format("{}:{}: {} in '{}'", path, line_no, e.what(), line));
    }
  }
  if (marks.empty()) throw InputError(fmt::format("{}: no state rows", path));
  std::sort(marks.begin(), marks.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MotionState> out(frames, marks.front().second);
  size_t k = 0;
  for (int f = 0; f < frames; ++f) {
    double time = f / fps + 1e-9;
    while (k + 1 < marks.size() && marks[k + 1].first <= time) ++k;
    out[f] = marks[k].second;
  }
  return out;
}

StatesAgreement states_agreement(const Motion& m, const std::vector<MotionState>& states) {
  StatesAgreement a;
  const int n = std::min<int>(m.frames, static_cast<int>(states.size()));
  for (int f = 1; f < n; ++f) {
    Eigen::Vector3d d = m.root_positions[f] - m.root_positions[f - 1];
    d.y() = 0;
    const double v = d.norm() * m.fps;
    if (states[f] == MotionState::kWalk) a.walk_speed += v, ++a.walk_frames;
    if (states[f] == MotionState::kStand) a.stand_speed += v, ++a.stand_frames;
  }
  if (a.walk_frames) a.walk_speed /= a.walk_frames;
  if (a.stand_frames) a.stand_speed /= a.stand_frames;
  a.suspect =
      a.walk_frames >= m.fps && a.stand_frames >= m.fps && a.stand_speed >= 0.5 * a.walk_speed;
  return a;
}

}  // namespace sa
