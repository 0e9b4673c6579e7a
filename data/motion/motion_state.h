// The motion state condition (paper "Dual-person Gesture Generative Model"): stand, walk or
// sit, per frame, from a dataset's annotations or derived from root speed and hip height.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/motion/motion.h"

namespace sa {

enum class MotionState : uint8_t { kStand = 0, kWalk = 1, kSit = 2 };

// "stand" | "walk" | "sit" (or "0" | "1" | "2"); throws std::invalid_argument otherwise.
MotionState parse_motion_state(const std::string& text);
const char* motion_state_name(MotionState s);

struct StateThresholds {
  double walk_speed = 0.25;  // m/s: horizontal root speed (0.5 s moving average) above -> walk
  double sit_height = 0.65;  // hip height above the lowest joint below this fraction of the
                             // rest pose's -> sit (checked before walk)
};

// Per-frame states of a motion in metres.
std::vector<MotionState> derive_states(const Motion& motion, const StateThresholds& t = {});

// Whether annotated states agree with the motion they annotate: the root's mean horizontal
// speed (m/s) on the `walk` frames and on the `stand` frames. A file whose frames are at another
// rate than the motion's (a 30 fps annotation beside 60 fps BVH) labels moving frames `stand`
// and still ones `walk`: the two speeds come out alike. `suspect` when both have at least a
// second of frames and the standing ones move at half the walking speed or more.
struct StatesAgreement {
  double walk_speed = 0, stand_speed = 0;  // m/s
  int walk_frames = 0, stand_frames = 0;
  bool suspect = false;
};
StatesAgreement states_agreement(const Motion& motion, const std::vector<MotionState>& states);

// Reads a states CSV: a header `frame,state`, then rows `frame,state` (source frames at
// `source_fps`); each row's state holds until the next row. Returns the state of each of
// `frames` frames at `fps`. Throws InputError naming file:line and the bad value.
std::vector<MotionState> read_states_csv(const std::string& path, double source_fps, int frames,
                                         double fps);

}  // namespace sa
