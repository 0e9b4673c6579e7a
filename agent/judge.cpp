#include "agent/judge.h"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "agent/director.h"
#include "agent/pose_image.h"
#include "scene/world.h"

namespace sa::agent {

double JudgeScores::mean_behaviour() const {
  if (behaviour.empty()) return NAN;
  return std::accumulate(behaviour.begin(), behaviour.end(), 0.0) / behaviour.size();
}

JudgeScores judge_direction(LlmClient& client, const PromptLibrary& prompts,
                            const nlohmann::json& d) {
  JudgeScores s;
  SceneContext ctx;
  if (d.contains("scene"))
    ctx = SceneContext::from_json(d["scene"].value("context", nlohmann::json::object()));
  const auto& l = d.at("layout");
  const double theta = l.value("theta_deg", 0.0), phi = l.value("phi_deg", 0.0),
               dist = l.value("distance_m", 1.0);
  TopView a{0, 0, 0};
  TopView b = place_partner(a, theta * M_PI / 180, phi * M_PI / 180, dist);
  std::string posture = l.contains("posture") ? l["posture"].dump() : "unspecified";
  std::string layout_text = fmt::format(
      "Formation: {}. B stands {:.2f} m from A, at {:.0f} degrees to A's {} (0 = straight ahead); "
      "B faces {:.0f} degrees away from facing A straight on. Postures: {}.",
      d.contains("scene") ? d["scene"].value("formation", "unknown") : "unknown", dist,
      std::abs(theta), theta >= 0 ? "left" : "right", phi, posture);
  LlmRequest req =
      prompts.request("judge_layout", {{"scene_context", ctx.text()}, {"layout", layout_text}});
  req.messages.back().image_png = render_layout_png(a, b);
  LlmResult r = client.ask(req);
  s.record["layout"] = r.ok ? r.value : nlohmann::json();
  if (r.ok) s.layout = r.value["score"].get<int>();
  s.record["rounds"] = nlohmann::json::array();
  for (const auto& round : d.value("rounds", nlohmann::json::array())) {
    const auto& agent = round.contains("agent") ? round["agent"] : round;  // generate vs direct
    nlohmann::json signals = round.value("signals", nlohmann::json::array());
    LlmResult j = client.ask(prompts.request(
        "judge_behaviour", {{"scene_context", ctx.text()},
                            {"previous_motion", agent.value("context", "(not recorded)")},
                            {"transcript", agent.value("transcript", "(not recorded)")},
                            {"signals", signals.empty() ? "no adjustment" : signals.dump(1)}}));
    s.record["rounds"].push_back(j.ok ? j.value : nlohmann::json());
    if (j.ok) s.behaviour.push_back(j.value["score"].get<int>());
  }
  return s;
}

}  // namespace sa::agent
