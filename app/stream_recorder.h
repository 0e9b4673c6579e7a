// What `socialagent stream` sends and keeps: each frame of both people as a JSON line, and the
// whole conversation written to --out as `generate` writes it, spooled as it comes
// (scene/conversation.h's ConversationSpool: the frames on the source's hierarchy, each round's
// record).
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/motion/feature_rig.h"
#include "infer/dyad_generator.h"
#include "scene/conversation.h"

namespace sa::app {

// One frame of both people: {"frame", "time_s", "latency_s", "a": {"root": [x, y, z],
// "rotations": [[x, y, z, w] per joint], "translations": [...]}, "b": {...}} on the training
// skeleton, in the store's units. `f` is the conversation's frame.
nlohmann::json frame_json(const GeneratedDyad& d, int64_t f, double fps, double latency);

class StreamRecorder {
 public:
  // Without finish(), the parts are removed.
  StreamRecorder(const std::string& out, const FeatureRig& rig, const std::string& rotation_order);

  // Frames [first, first + count) of `d` (in d.motion at first - d.first_frame).
  void add_frames(const GeneratedDyad& d, int64_t first, int64_t count);
  void add_round(const nlohmann::json& round);
  // Writes person_a.bvh, person_b.bvh and rounds.jsonl; returns the frames written.
  int64_t finish();

 private:
  FeatureRig rig_;
  std::string order_;
  ConversationSpool spool_;
  // Each person's joints' last written angles: the next round's frames continue from them.
  std::vector<Eigen::Vector3d> angles_[2];
};

}  // namespace sa::app
