#include "agent/llm_director.h"

#include <fmt/format.h>

#include <chrono>
#include <future>

#include "agent/context.h"
#include "agent/mapping.h"
#include "agent/pose_image.h"
#include "agent/signal_parser.h"
#include "core/config.h"
#include "core/log.h"

namespace sa::agent {
namespace {

constexpr double kSceneTranscriptS = 60.0;  // the Dialogue Analyzer reads the first minute
constexpr double kOpeningS = 20.0;          // the Spatial Relation Planner the first 20 s

nlohmann::json reply_or_null(const LlmResult& r) { return r.ok ? r.value : nlohmann::json(); }

std::chrono::steady_clock::time_point budget_end(const AgentConfig& ac) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(
             std::chrono::duration<double>(ac.round_budget_s));
}

// One LLM budget (agent.round_budget_s) for every request of a round or of the scene design.
struct Budget {
  std::chrono::steady_clock::time_point end;
  LlmRequest operator()(LlmRequest r) const {
    r.deadline = end;
    return r;
  }
  bool spent() const { return seconds_left(end) <= 0; }
};

}  // namespace

LlmDirector::LlmDirector(const Config& config)
    : LlmDirector(config, make_llm_client(config.agent, run_dir(config))) {}

LlmDirector::LlmDirector(const Config& config, std::unique_ptr<LlmClient> client)
    : config_(config), client_(std::move(client)), prompts_(config.agent) {}

SceneDesign LlmDirector::design_scene(const Transcript& transcript) {
  SceneDesign d = default_scene(config_);
  if (!config_.agent.scene_designer) return d;
  if (transcript.from_voice_activity) log::info("scene designer: working from voice activity only");
  std::string text = transcript_text(transcript, 0, kSceneTranscriptS);
  const Budget budget{budget_end(config_.agent)};
  LlmResult analysis =
      client_->ask(budget(prompts_.request("dialogue_analyzer", {{"transcript", text}})));
  if (analysis.ok) d.context = SceneContext::from_json(analysis.value);
  LlmResult plan = client_->ask(budget(prompts_.request(
      "spatial_planner", {{"scene_context", d.context.text()},
                          {"transcript", transcript_text(transcript, 0, kOpeningS)}})));
  if (budget.spent())
    log::warn("scene designer: the LLM budget of {} s (agent.round_budget_s) was spent",
              config_.agent.round_budget_s);
  if (plan.ok) parse_scene_design(plan.value, d);
  d.record = {{"dialogue_analyzer", reply_or_null(analysis)},
              {"spatial_planner", reply_or_null(plan)}};
  log::info("scene: {} ({}), {} at {:.2f} m, A {} / B {}", d.context.relationship,
            d.context.closeness, d.formation, d.layout.distance_m, d.posture[0], d.posture[1]);
  return d;
}

std::string LlmDirector::visual_description(const RoundView& view, const std::string& context,
                                            std::chrono::steady_clock::time_point deadline,
                                            nlohmann::json& record) {
  if (!config_.agent.visual_descriptor || !view.motion[0] || !view.motion[1]) return "";
  LlmRequest req = prompts_.request("visual_descriptor", {{"previous_motion", context}});
  req.deadline = deadline;
  req.messages.back().image_png = render_pose_png(
      *view.motion[0], *view.motion[1], static_cast<int>(view.last_frame - view.motion_first));
  req.model = config_.agent.vision_model;
  LlmResult r = client_->ask(req);
  record["visual_descriptor"] = reply_or_null(r);
  if (!r.ok) return "";
  return fmt::format("Gestures: A: {} B: {}", r.value.value("a", ""), r.value.value("b", ""));
}

std::vector<Signal> LlmDirector::direct_round(const SceneDesign& scene, const RoundView& view,
                                              const Transcript& transcript,
                                              nlohmann::json& record) {
  const AgentConfig& ac = config_.agent;
  if (!ac.dynamic_controller) {
    record["dynamic_controller"] = "off";
    return {};
  }
  const Budget budget{budget_end(ac)};
  const std::string context = describe_view(view);
  const std::string words = transcript_text(transcript, view.start_s, view.end_s);
  const std::string visual = visual_description(view, context, budget.end, record);
  std::map<std::string, std::string> values = {{"scene_context", scene.context.text()},
                                               {"previous_motion", context},
                                               {"visual_description", visual},
                                               {"transcript", words}};
  record["context"] = context;
  record["transcript"] = words;
  // The three predictors at once (their requests are independent).
  struct Predictor {
    const char* module;
    bool on;
    std::future<LlmResult> reply;
  };
  Predictor predictors[] = {{"spatial_predictor", ac.spatial_predictor, {}},
                            {"gesture_sync", ac.gesture_predictor, {}},
                            {"gaze_predictor", ac.gaze_predictor, {}}};
  for (Predictor& p : predictors) {
    if (!p.on) continue;
    LlmRequest req = budget(prompts_.request(p.module, values));
    p.reply = std::async(std::launch::async, [this, req] { return client_->ask(req); });
  }
  nlohmann::json replies = nlohmann::json::object();
  for (Predictor& p : predictors) {
    replies[p.module] = p.on ? reply_or_null(p.reply.get()) : nlohmann::json("off");
  }
  record["proposals"] = replies;
  auto over_budget = [&] {
    if (!budget.spent()) return false;
    log::warn(
        "round {}: the LLM budget of {} s (agent.round_budget_s) is spent; no adjustment "
        "this round",
        view.round, ac.round_budget_s);
    record["budget_spent"] = true;
    return true;
  };
  if (over_budget()) return {};
  // Proposals -> candidate signals per module.
  nlohmann::json notes = nlohmann::json::array();
  std::map<std::string, std::vector<Signal>> proposed;
  if (replies["spatial_predictor"].is_object())
    proposed["spatial"] = parse_spatial(replies["spatial_predictor"], view, notes);
  if (replies["gesture_sync"].is_object())
    proposed["gesture"] = parse_gesture(replies["gesture_sync"], transcript, view, notes);
  if (replies["gaze_predictor"].is_object())
    proposed["gaze"] = parse_gaze(replies["gaze_predictor"], transcript, view, notes);
  record["parsed"] = notes;
  bool any = false;
  for (const auto& [k, v] : proposed) any = any || !v.empty();
  if (!any) return {};
  // Decision Integrator: per person, which modules' signals apply (all, when it is off or fails).
  nlohmann::json decision;
  if (ac.decision_integrator) {
    values["proposals"] = replies.dump(2);
    LlmResult r = client_->ask(budget(prompts_.request("decision_integrator", values)));
    decision = reply_or_null(r);
    if (!r.ok && over_budget()) return {};
  }
  record["decision"] = decision.is_null() ? nlohmann::json("apply all") : decision;
  std::vector<Signal> out;
  for (const auto& [module, signals] : proposed) {
    for (const Signal& s : signals) {
      const char* who = s.person ? "b" : "a";
      if (decision.is_object() && !decision[who].value(module, false)) continue;
      out.push_back(s);
    }
  }
  return out;
}

nlohmann::json LlmDirector::summary() const {
  nlohmann::json usage = nlohmann::json::object();
  for (const auto& [module, u] : client_->usage()) {
    usage[module] = {{"calls", u.calls},
                     {"cache_hits", u.cache_hits},
                     {"failures", u.failures},
                     {"reasks", u.reasks},
                     {"prompt_tokens", u.prompt_tokens},
                     {"completion_tokens", u.completion_tokens}};
  }
  nlohmann::json variants = nlohmann::json::object();
  for (const char* m : {"dialogue_analyzer", "spatial_planner", "spatial_predictor", "gesture_sync",
                        "gaze_predictor", "decision_integrator"})
    variants[m] = prompts_.variant(m);
  return {{"backend", client_->backend_name()},
          {"model", client_->model()},
          {"prompt_variants", variants},
          {"usage", usage}};
}

}  // namespace sa::agent
