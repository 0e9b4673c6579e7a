#include "agent/director.h"

#include <fmt/format.h>

#include <cmath>

#include "agent/context.h"
#include "agent/llm_director.h"
#include "agent/rules_director.h"
#include "core/log.h"
#include "core/progress.h"
#include "scene/world.h"

namespace sa::agent {

std::string SceneContext::text() const {
  return fmt::format(
      "Scenario: {}\nRelationship: {} (closeness: {}; power: {}; formality: {})\n"
      "A: feels {}; {}\nB: feels {}; {}",
      scenario, relationship, closeness,
      power == "a_higher"   ? "A has more authority"
      : power == "b_higher" ? "B has more authority"
                            : "equal",
      formality, emotion[0], character[0], emotion[1], character[1]);
}

nlohmann::json SceneContext::to_json() const {
  return {{"scenario", scenario},
          {"relationship", relationship},
          {"closeness", closeness},
          {"power", power},
          {"formality", formality},
          {"emotion", {{"a", emotion[0]}, {"b", emotion[1]}}},
          {"character", {{"a", character[0]}, {"b", character[1]}}}};
}

SceneContext SceneContext::from_json(const nlohmann::json& j) {
  SceneContext c;
  c.scenario = j.value("scenario", c.scenario);
  c.relationship = j.value("relationship", c.relationship);
  c.closeness = j.value("closeness", c.closeness);
  c.power = j.value("power", c.power);
  c.formality = j.value("formality", c.formality);
  for (int p = 0; p < 2; ++p) {
    const char* k = p ? "b" : "a";
    if (j.contains("emotion")) c.emotion[p] = j["emotion"].value(k, c.emotion[p]);
    if (j.contains("character")) c.character[p] = j["character"].value(k, c.character[p]);
  }
  return c;
}

SceneDesign default_scene(const Config& config) {
  SceneDesign d;
  d.layout = Layout{config.infer.placement.theta_deg, config.infer.placement.phi_deg,
                    config.infer.placement.distance};
  d.posture[0] = d.posture[1] = config.infer.placement.state == "sit" ? "sit" : "stand";
  d.record = {{"scene_designer", "off"}};
  return d;
}

void log_usage(const nlohmann::json& summary) {
  // A named copy: iterating items() of the temporary that value() returns would outlive it.
  const nlohmann::json usage = summary.value("usage", nlohmann::json::object());
  if (!usage.is_object()) return;
  for (const auto& item : usage.items()) {
    const std::string& module = item.key();
    const nlohmann::json& u = item.value();
    auto count = [&u](const char* key) {
      auto it = u.find(key);
      return it != u.end() && it->is_number() ? it->get<long>() : 0L;
    };
    log::info("  {}: {} call(s), {} from cache, {} re-ask(s), {} failure(s), {}+{} tokens", module,
              count("calls"), count("cache_hits"), count("reasks"), count("failures"),
              count("prompt_tokens"), count("completion_tokens"));
  }
}

std::string resolved_backend(const AgentConfig& config) {
  if (config.backend != "auto") return config.backend;
  return config.base_url.empty() ? "rules" : "openai";
}

std::unique_ptr<Director> make_director(const Config& config) {
  std::string backend = resolved_backend(config.agent);
  log::info("director: {}{}", backend,
            backend == "rules" ? " (offline; set agent.base_url for an LLM)"
                               : fmt::format(" ({}, prompts '{}')", config.agent.model,
                                             config.agent.prompt_variant));
  if (backend == "rules") return std::make_unique<RulesDirector>(config);
  return std::make_unique<LlmDirector>(config);
}

nlohmann::json direct_conversation(Director& director, const Transcript& transcript,
                                   double duration_s, const RoundPlan& plan, SignalSet* out_set) {
  SceneDesign scene = director.design_scene(transcript);
  SignalSet set;
  set.has_layout = true;
  set.layout = scene.layout;
  set.posture[0] = scene.posture[0];
  set.posture[1] = scene.posture[1];
  TopView a{0, 0, 0};
  TopView b = place_partner(a, scene.layout.theta_deg * M_PI / 180,
                            scene.layout.phi_deg * M_PI / 180, scene.layout.distance_m);
  TopView body[2] = {a, b};
  const int rounds =
      duration_s <= plan.first_s
          ? 1
          : 1 + static_cast<int>(std::ceil((duration_s - plan.first_s) / plan.hop_s));
  nlohmann::json records = nlohmann::json::array();
  Progress progress("direct", rounds, "rounds");
  for (int r = 0; r < rounds; ++r) {
    RoundView view;
    view.round = r;
    view.start_s = r == 0 ? 0.0 : plan.first_s + (r - 1) * plan.hop_s;
    view.end_s = std::min(duration_s, r == 0 ? plan.first_s : view.start_s + plan.hop_s);
    view.last_frame = r == 0 ? -1 : 0;
    for (int p = 0; p < 2; ++p) {
      view.person[p].body = body[p];
      view.person[p].head_alpha = body[p].alpha;  // a neutral pose: the head faces forward
    }
    nlohmann::json record;
    std::vector<Signal> signals = director.direct_round(scene, view, transcript, record);
    for (const Signal& s : signals) {
      set.signals.push_back(s);
      if (s.type != SignalType::kMove) continue;
      // The planned placement follows the moves (the step is in the frame at the round start).
      TopView& t = body[s.person];
      t.u += s.forward_m * std::cos(t.alpha) - s.left_m * std::sin(t.alpha);
      t.v += s.forward_m * std::sin(t.alpha) + s.left_m * std::cos(t.alpha);
      t.alpha += s.turn_deg * M_PI / 180;
    }
    record["round"] = r;
    record["start_s"] = view.start_s;
    record["end_s"] = view.end_s;
    nlohmann::json list = nlohmann::json::array();
    for (const Signal& s : signals) list.push_back(signal_to_json(s));
    record["signals"] = list;
    records.push_back(record);
    progress.advance(1, fmt::format("{} signal(s)", signals.size()));
  }
  nlohmann::json j = signals_to_json(set, scene.layout);
  j["scene"] = {{"context", scene.context.to_json()},
                {"formation", scene.formation},
                {"distance_class", scene.distance_class},
                {"modules", scene.record}};
  j["rounds"] = records;
  j["agent"] = director.summary();
  j["transcript_source"] = transcript.from_voice_activity ? "voice activity" : "words";
  if (out_set) *out_set = set;
  return j;
}

}  // namespace sa::agent
