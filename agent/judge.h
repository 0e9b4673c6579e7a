// LLM-as-a-judge for the prompt ablation (paper appendix "Details of Prompt Ablation
// Experiment"): Layout Plausibility (the Scene Designer's layout drawn from above, with the
// scene context) and Behaviour Appropriateness (a round's signals with its interaction
// context), each 1-5 through prompts/judge_layout.md and prompts/judge_behaviour.md, on any
// agent backend (agent/llm_client.h). A judge that gives no usable reply scores nothing
// (the score is absent, never invented).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>

#include "agent/llm_client.h"
#include "agent/prompts.h"

namespace sa::agent {

struct JudgeScores {
  std::optional<int> layout;
  std::vector<int> behaviour;  // one per judged round
  nlohmann::json record;       // every request's reply
  double mean_behaviour() const;
};

// `direction`: a signals file as `direct` or `generate` write it (scene, layout, rounds).
JudgeScores judge_direction(LlmClient& client, const PromptLibrary& prompts,
                            const nlohmann::json& direction);

}  // namespace sa::agent
