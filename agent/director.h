// The Social Agent director (paper "LLM-based Social Agent System"): the Scene Designer runs
// once before the first round (the scene context and the initial layout); the Dynamic
// Controller runs at the start of every round (signals for the round). Two implementations:
// LlmDirector (agent/llm_director.h: the prompted modules through an LlmClient, `openai` or
// `mock`) and RulesDirector (agent/rules_director.h: the same theories as fixed rules, offline).
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

#include "agent/transcript.h"
#include "core/config.h"
#include "scene/round_view.h"
#include "scene/signals.h"

namespace sa::agent {

// The Dialogue Analyzer's output.
struct SceneContext {
  std::string scenario = "unknown", relationship = "unknown";
  std::string closeness = "neutral";  // intimate | friendly | neutral | formal | hostile
  std::string power = "equal";        // equal | a_higher | b_higher
  std::string formality = "neutral";  // informal | neutral | formal
  std::string emotion[2] = {"calm", "calm"};
  std::string character[2] = {"unknown", "unknown"};

  std::string text() const;  // the {scene_context} of the prompts
  nlohmann::json to_json() const;
  static SceneContext from_json(const nlohmann::json& j);  // the dialogue_analyzer schema
};

struct SceneDesign {
  SceneContext context;
  std::string formation = "vis_a_vis";
  std::string distance_class = "social";
  Layout layout;
  std::string posture[2] = {"stand", "stand"};
  nlohmann::json record;  // what the modules answered
};

class Director {
 public:
  virtual ~Director() = default;
  // The Scene Designer over the whole transcript.
  virtual SceneDesign design_scene(const Transcript& transcript) = 0;
  // The Dynamic Controller for one round; `record` receives the modules' inputs and outputs.
  virtual std::vector<Signal> direct_round(const SceneDesign& scene, const RoundView& view,
                                           const Transcript& transcript,
                                           nlohmann::json& record) = 0;
  virtual std::string name() const = 0;
  // Backend, model, prompt variants, token usage and cache hits (for provenance).
  virtual nlohmann::json summary() const = 0;
};

// The design without a Scene Designer: the config's infer.theta_deg, phi_deg, distance and
// state (record says the designer is off until a designer fills it).
SceneDesign default_scene(const Config& config);

// The director `agent.backend` names (auto: openai when agent.base_url is set, else rules).
std::unique_ptr<Director> make_director(const Config& config);
// Logs a director summary's token usage, one line per module (nothing for `rules`).
void log_usage(const nlohmann::json& summary);

// The backend `auto` resolves to.
std::string resolved_backend(const AgentConfig& config);

// Round lengths: rounds start every `hop_s` (infer.hop / fps); the first spans `first_s`
// (the window, clip_frames / fps).
struct RoundPlan {
  double first_s = 5.0, hop_s = 2.5;
};

// `socialagent direct`: the Scene Designer, then the Dynamic Controller for every round of a
// `duration_s` conversation without generating motion (the view of each round comes from the
// planned placement, moved by the previous rounds' move signals, with the heads facing
// forward). Returns the signals file (scene/signals.h format) with per-round records.
nlohmann::json direct_conversation(Director& director, const Transcript& transcript,
                                   double duration_s, const RoundPlan& plan,
                                   SignalSet* signals = nullptr);

}  // namespace sa::agent
