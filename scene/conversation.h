// The generated conversation, the project's main output, and its one owner: a folder that
// `generate` and `stream` write and that evaluate, constraints, report, sweep and the viewer read.
//   person_a.bvh, person_b.bvh   both people on the source's hierarchy (what a user imports)
//   raw/person_{a,b}.bvh         the network's own frames before post-processing (generate only)
//   signals.json                 the signals file (scene/signals.h) with the layout, the seed,
//                                the checkpoint, the head's facing that gaze steered
//                                (`head_axis`), the agent's record, the post-processing steps
//                                and the rounds' records
//   rounds.jsonl                 one JSON record per round, as it was made
// Every file is written through a temporary file and a rename; a stream spools its frames and
// rounds beside them as they come (ConversationSpool) and renames them into place at the end.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "data/motion/bvh.h"

namespace sa {

// The folder's files (person 0 = a, 1 = b; `raw`: under raw/).
std::string conversation_bvh_path(const std::string& dir, int person, bool raw = false);
std::string conversation_signals_path(const std::string& dir);
std::string conversation_rounds_path(const std::string& dir);

struct Conversation {
  Bvh person[2];
  Bvh raw[2];                          // frames == 0: not written (the stream has none)
  nlohmann::json signals;              // signals.json, whole (null: not written)
  std::vector<nlohmann::json> rounds;  // rounds.jsonl
};

// Writes the BVH pair, raw/ when it has frames, signals.json when it is not null and
// rounds.jsonl.
void write_conversation(const std::string& dir, const Conversation& c);
void write_conversation_signals(const std::string& dir, const nlohmann::json& signals);

// What read_conversation reads besides signals.json and rounds.jsonl (each empty when absent).
struct ConversationParts {
  bool motion = true;  // the BVH pair: InputError naming the missing file
  bool raw = false;    // raw/ when it is there (else frames 0)
};
Conversation read_conversation(const std::string& dir, ConversationParts parts = {});
// signals.json as JSON; null when the folder has none; InputError naming the file when it is
// not JSON.
nlohmann::json read_conversation_signals(const std::string& dir);
// rounds.jsonl's records; empty when the folder has none; InputError naming file:line.
std::vector<nlohmann::json> read_conversation_rounds(const std::string& dir);
// Whether raw/ holds both people.
bool has_raw_conversation(const std::string& dir);

// The head's facing in its own frame that the generator steered (`head_axis`); nullopt for an
// output older than the field. InputError naming `path` when it is not a direction.
std::optional<Eigen::Vector3d> steered_head_axis(const nlohmann::json& signals,
                                                 const std::string& path);

// A conversation written as it is made: each add_frames appends both people's frame lines and
// each add_round a record to hidden parts in the folder (`.person_a.bvh.frames`,
// `.rounds.jsonl.part`), so an hour's stream holds what a minute's does; finish() puts each
// BVH's header before its frames and renames the BVH pair and rounds.jsonl into place. Without
// finish() the destructor removes the parts.
class ConversationSpool {
 public:
  explicit ConversationSpool(const std::string& dir);
  ~ConversationSpool();
  ConversationSpool(const ConversationSpool&) = delete;
  ConversationSpool& operator=(const ConversationSpool&) = delete;

  // Both people's next frames (the same count; the hierarchy of the first call is kept).
  void add_frames(const Bvh& a, const Bvh& b);
  void add_round(const nlohmann::json& round);
  // The frames written; InputError when there were none.
  int64_t finish();
  int64_t frames() const { return written_; }

 private:
  std::string dir_;
  std::string frames_path_[2], rounds_path_;
  std::FILE* frames_[2] = {nullptr, nullptr};
  std::FILE* rounds_ = nullptr;
  std::string header_[2];
  int64_t written_ = 0;
};

}  // namespace sa
