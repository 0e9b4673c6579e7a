// The stream's pacing (socialagent stream): how many DDIM steps a round takes and how many new
// frames it makes (the hop). A round that ends behind (the next round's audio is already there)
// steps down: fewer DDIM steps first (a round costs about as many network passes), down to the
// fewest, then a longer hop (a longer round costs less per frame), up to the longest. After
// `easy_rounds` rounds in a row that took under `easy_share` of their hop, one step back toward
// the configured setting: the hop first, then the steps. No clock and no logging here: the
// caller measures the round and reports the change.
#pragma once

#include <string>

namespace sa {

// The caller sets the first four from stream.* (run_live: LiveOptions; their one default each is
// core/config.h StreamConfig's).
struct PacerOptions {
  int hop = 0, max_hop = 0;  // frames: the configured hop and the longest
  int ddim_steps = 0, min_steps = 0;
  int easy_rounds = 10;     // rounds in a row with time to spare before a step back
  double easy_share = 0.5;  // ... each under this share of its hop's time
};

// What one round changed: nothing, or one of hop / steps from `from` to `to`.
struct PaceChange {
  enum class Kind { kNone, kFewerSteps, kLongerHop, kAtLongestHop, kShorterHop, kMoreSteps };
  Kind kind = Kind::kNone;
  int from = 0, to = 0;
  bool behind() const {
    return kind == Kind::kFewerSteps || kind == Kind::kLongerHop || kind == Kind::kAtLongestHop;
  }
};

class Pacer {
 public:
  explicit Pacer(const PacerOptions& options);

  int hop() const { return hop_; }
  int ddim_steps() const { return steps_; }
  // After a round: `behind` when the next round's audio had all arrived as it ended; `round_s`
  // the round's own time and `fps` the frame rate (a hop's time is hop / fps).
  PaceChange after_round(bool behind, double round_s, double fps);

 private:
  PacerOptions o_;
  int hop_, steps_;
  int easy_ = 0;  // rounds in a row with time to spare, while stepped down
};

}  // namespace sa
