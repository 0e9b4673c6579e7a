// The prompted director: Dialogue Analyzer and Spatial Relation Planner (Scene Designer);
// Interaction Context Collector, Visual Motion Descriptor (optional), the Spatial Relation,
// Gesture Sync and Gaze Predictors (concurrently) and the Decision Integrator (Dynamic
// Controller); replies through agent/signal_parser.h. A module that gives no usable reply
// counts as "no adjustment" for that module.
#pragma once

#include <memory>

#include "agent/director.h"
#include "agent/llm_client.h"
#include "agent/prompts.h"

namespace sa::agent {

class LlmDirector : public Director {
 public:
  explicit LlmDirector(const Config& config);
  LlmDirector(const Config& config, std::unique_ptr<LlmClient> client);

  SceneDesign design_scene(const Transcript& transcript) override;
  std::vector<Signal> direct_round(const SceneDesign& scene, const RoundView& view,
                                   const Transcript& transcript, nlohmann::json& record) override;
  std::string name() const override { return client_->backend_name(); }
  nlohmann::json summary() const override;

  LlmClient& client() { return *client_; }

 private:
  std::string visual_description(const RoundView& view, const std::string& context,
                                 std::chrono::steady_clock::time_point deadline,
                                 nlohmann::json& record);

  Config config_;
  std::unique_ptr<LlmClient> client_;
  PromptLibrary prompts_;
};

}  // namespace sa::agent
