// What the director sees at the start of a round (paper "Dynamic Controller Agent"): both
// people's placement and head direction at the last generated frame, the round's time span
// and, during generation, the world motion so far. No torch here: agent/ includes it.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <functional>
#include <vector>

#include "data/motion/motion.h"
#include "scene/signals.h"
#include "scene/world.h"

namespace sa {

struct PersonView {
  TopView body;              // floor position (u = x, v = -z) and facing alpha
  double head_alpha = 0;     // the head's facing on the floor plane (same convention)
  double head_height = 1.6;  // metres above the floor
};

struct RoundView {
  int round = 0;
  double start_s = 0, end_s = 0;  // the round's new frames
  PersonView person[2];
  // The world motion generated so far (nullptr when directing without generating).
  const Motion* motion[2] = {nullptr, nullptr};
  int last_frame = -1;       // the frame the view describes (-1: the planned initial layout)
  int64_t motion_first = 0;  // the conversation frame of motion[p]'s first frame
};

// Called at the start of every round; returns the round's signals (absolute times) and may
// fill `record` with what it decided and why (written to signals.json).
using RoundDirector = std::function<std::vector<Signal>(const RoundView&, nlohmann::json& record)>;

}  // namespace sa
