// The offline director: the behavioural theories of the prompts as fixed rules (agent/README.md
// lists every rule and word list). Deterministic; the default without an LLM endpoint.
//   Scene: closeness, setting and posture from word lists; formation and distance from them.
//   Rounds: the listener (who talks less in the round) looks at the speaker from the speaker's
//   first word; the listener nods at affirming or emotionally salient words of the speaker and
//   at their own backchannels; close partners imitate an emphatic speaker every other round;
//   a person whose partner has drifted out of the formation's direction turns back toward it,
//   and a distance outside the class's range is corrected by the listener's step.
#pragma once

#include "agent/director.h"

namespace sa::agent {

class RulesDirector : public Director {
 public:
  explicit RulesDirector(const Config& config);
  SceneDesign design_scene(const Transcript& transcript) override;
  std::vector<Signal> direct_round(const SceneDesign& scene, const RoundView& view,
                                   const Transcript& transcript, nlohmann::json& record) override;
  std::string name() const override { return "rules"; }
  nlohmann::json summary() const override;

 private:
  Config config_;
  int last_imitation_round_ = -10;
};

}  // namespace sa::agent
