// The LLM reply path: an HTTP body read as a chat completion, its content as JSON, validated
// against each Dynamic Controller and Scene Designer schema, and what validates parsed into
// signals, which must come out bounded (what the sampler would get).
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "agent/json_schema.h"
#include "agent/llm_client.h"
#include "agent/signal_parser.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

nlohmann::json schema(const char* module) {
  std::ifstream in(std::string(SA_SOURCE_DIR) + "/prompts/schemas/" + module + ".json");
  std::stringstream ss;
  ss << in.rdbuf();
  return nlohmann::json::parse(ss.str());
}

void check_bounded(const std::vector<sa::Signal>& signals, const sa::RoundView& view) {
  for (const sa::Signal& s : signals) {
    const double values[] = {s.start_s, s.duration_s, s.forward_m, s.left_m, s.turn_deg};
    for (double v : values)
      if (!std::isfinite(v)) std::abort();
    if (s.start_s < view.start_s || s.start_s > view.end_s || s.duration_s < 0 ||
        s.duration_s > 10 || std::hypot(s.forward_m, s.left_m) > sa::agent::kMaxStepM + 1e-9 ||
        std::abs(s.turn_deg) > sa::agent::kMaxTurnDeg + 1e-9 || s.person < 0 || s.person > 1)
      std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const nlohmann::json spatial = schema("spatial_predictor"),
                              gesture = schema("gesture_sync"), gaze = schema("gaze_predictor"),
                              planner = schema("spatial_planner");
  const std::string text(reinterpret_cast<const char*>(data), size);
  // As a whole HTTP body (exceptions there are the client's "not a chat completion").
  try {
    sa::agent::ChatReply reply;
    sa::agent::parse_chat_completion(text, reply);
  } catch (const std::exception&) {
  }
  nlohmann::json value = nlohmann::json::parse(sa::agent::unfence(text), nullptr, false);
  if (value.is_discarded()) return 0;
  sa::Transcript t;
  t.words = {{0, "so", 1.0, 1.2}, {1, "right", 2.0, 2.3}, {0, "well", 3.5, 3.9}};
  sa::RoundView view;
  view.round = 1, view.start_s = 0.5, view.end_s = 4.5;
  view.person[1].body.u = 1.2;
  return sa::fuzz::run([&] {
    nlohmann::json notes = nlohmann::json::array();
    if (sa::agent::validate_json(value, spatial).empty())
      check_bounded(sa::agent::parse_spatial(value, view, notes), view);
    if (sa::agent::validate_json(value, gesture).empty())
      check_bounded(sa::agent::parse_gesture(value, t, view, notes), view);
    if (sa::agent::validate_json(value, gaze).empty())
      check_bounded(sa::agent::parse_gaze(value, t, view, notes), view);
    if (sa::agent::validate_json(value, planner).empty()) {
      sa::agent::SceneDesign d;
      sa::agent::parse_scene_design(value, d);
      if (!std::isfinite(d.layout.distance_m) || d.layout.distance_m <= 0 ||
          d.layout.distance_m > 10)
        std::abort();
    }
    (void)notes.dump();
  });
}
