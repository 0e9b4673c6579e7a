// What `socialagent stream` sends and keeps: each frame of both people as a JSON line, and the
// whole conversation written to --out as `generate` writes it (person_a.bvh, person_b.bvh,
// rounds.jsonl). Frames and rounds go to files in --out as they come (`.person_a.bvh.frames`,
// `.rounds.jsonl.part`), not to memory, so an hour's stream holds what a minute's does; finish()
// puts each BVH's header before its frames and renames the results into place.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/motion/feature_rig.h"
#include "infer/dyad_generator.h"

namespace sa::app {

// One frame of both people: {"frame", "time_s", "latency_s", "a": {"root": [x, y, z],
// "rotations": [[x, y, z, w] per joint], "translations": [...]}, "b": {...}} on the training
// skeleton, in the store's units. `f` is the conversation's frame.
nlohmann::json frame_json(const GeneratedDyad& d, int64_t f, double fps, double latency);

class StreamRecorder {
 public:
  StreamRecorder(const std::string& out, const FeatureRig& rig, const std::string& rotation_order);
  ~StreamRecorder();  // without finish(): removes the parts
  StreamRecorder(const StreamRecorder&) = delete;
  StreamRecorder& operator=(const StreamRecorder&) = delete;

  // Frames [first, first + count) of `d` (in d.motion at first - d.first_frame).
  void add_frames(const GeneratedDyad& d, int64_t first, int64_t count);
  void add_round(const nlohmann::json& round);
  // Writes person_a.bvh, person_b.bvh and rounds.jsonl; returns the frames written.
  int64_t finish();

 private:
  std::string out_;
  FeatureRig rig_;
  std::string order_;
  std::string frames_path_[2], rounds_path_;
  std::FILE* frames_[2] = {nullptr, nullptr};
  std::FILE* rounds_ = nullptr;
  // Each person's joints' last written angles: the next round's frames continue from them.
  std::vector<Eigen::Vector3d> angles_[2];
  std::string header_[2];  // from the first frames (the hierarchy does not change)
  int64_t written_ = 0;
};

}  // namespace sa::app
