// The offline director: the behavioural theories of the prompts as fixed rules (agent/README.md
// lists every rule and word list). Deterministic; the default without an LLM endpoint.
//   Scene: closeness, setting and posture from word lists; formation and distance from them.
//   Rounds: the listener (who talks less in the round) looks at the speaker from the speaker's
//   first word; the listener nods where the speaker's phrase ends (agent.nod_cue pause), or at
//   affirming or emotionally salient words of the speaker and at their own backchannels (words);
//   close partners imitate an emphatic speaker every other round; a person whose partner has
//   drifted out of the formation's direction turns back toward it, and a distance outside the
//   class's range is corrected by the listener's step.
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
  // The nods 0.2 s into each of the partner's phrase ends that fall in the round (agent.nod_cue
  // pause or both), at most one a second per person.
  void pause_nods(const RoundView& view, const Transcript& t, std::vector<Signal>& out,
                  nlohmann::json& notes);

  Config config_;
  int last_imitation_round_ = -10;
  std::vector<double> nod_times_[2];  // each person's nods so far (phrase-end rule)
};

}  // namespace sa::agent
