#include "infer/pacer.h"

#include <algorithm>

namespace sa {
namespace {

// `value` moved to `to`, said as the change of `kind`.
PaceChange move_to(PaceChange::Kind kind, int& value, int to) {
  const PaceChange c{kind, value, to};
  value = to;
  return c;
}

}  // namespace

Pacer::Pacer(const PacerOptions& options)
    : o_(options), hop_(std::max(1, options.hop)), steps_(std::max(1, options.ddim_steps)) {
  o_.hop = hop_;
  o_.max_hop = std::max(hop_, options.max_hop);
  o_.ddim_steps = steps_;
  o_.min_steps = std::clamp(options.min_steps, 1, steps_);
}

PaceChange Pacer::after_round(bool behind, double round_s, double fps) {
  using Kind = PaceChange::Kind;
  if (behind) {
    easy_ = 0;
    if (steps_ > o_.min_steps) {
      return move_to(Kind::kFewerSteps, steps_, std::max(o_.min_steps, steps_ * 2 / 3));
    }
    if (hop_ < o_.max_hop) {
      return move_to(Kind::kLongerHop, hop_, std::min(o_.max_hop, hop_ + std::max(1, hop_ / 2)));
    }
    return {Kind::kAtLongestHop, hop_, hop_};
  }
  if (hop_ == o_.hop && steps_ == o_.ddim_steps) return {};
  easy_ = round_s < o_.easy_share * hop_ / fps ? easy_ + 1 : 0;
  if (easy_ < o_.easy_rounds) return {};
  easy_ = 0;
  if (hop_ > o_.hop) return move_to(Kind::kShorterHop, hop_, std::max(o_.hop, hop_ * 2 / 3));
  return move_to(Kind::kMoreSteps, steps_, std::min(o_.ddim_steps, steps_ * 3 / 2 + 1));
}

}  // namespace sa
