#include "agent/signal_parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "agent/context.h"
#include "agent/mapping.h"
#include "core/log.h"

namespace sa::agent {
namespace {

const char* who(int p) { return p ? "b" : "a"; }

// A reply's number held to [lo, hi] (a non-number is `lo`); the JSON schemas bound these too,
// but a reply is data: nothing reaches the sampler unbounded. `clamped` is set when it moved.
double bounded(const nlohmann::json& v, double lo, double hi, bool& clamped) {
  double x = v.is_number() ? v.get<double>() : lo;
  double y = std::isfinite(x) ? std::clamp(x, lo, hi) : lo;
  clamped = clamped || y != x;
  return y;
}

Clock clock_of(const nlohmann::json& pair, bool& clamped) {
  return {static_cast<int>(std::lround(bounded(pair.at(0), 0, 12, clamped))),
          static_cast<int>(std::lround(bounded(pair.at(1), 0, 59, clamped)))};
}

int person_of(const nlohmann::json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : "";
  return s == "a" ? 0 : s == "b" ? 1 : -1;
}

}  // namespace

double gaze_seconds(const std::string& c) {
  if (c == "long") return 2.15;
  if (c == "short") return 0.7;
  return 1.4;
}

void parse_scene_design(const nlohmann::json& j, SceneDesign& d) {
  d.formation = j.value("formation", d.formation);
  d.distance_class = j.value("distance_class", d.distance_class);
  DistanceClass dc = parse_distance_class(d.distance_class).value_or(DistanceClass::kSocial);
  bool clamped = false;
  double cm = j.contains("distance_cm") ? bounded(j["distance_cm"], 0, 1000, clamped) : 0.0;
  double metres = distance_for(dc, cm / 100.0);
  Clock b_from_a = clock_of(j.at("b_clock"), clamped),
        a_from_b = clock_of(j.at("a_clock"), clamped);
  if (clamped) log::warn("spatial planner: a value outside its range was clamped ({})", j.dump());
  d.layout = layout_from_clocks(b_from_a, a_from_b, metres);
  d.posture[0] = j.value("posture_a", "stand");
  d.posture[1] = j.value("posture_b", "stand");
}

double trigger_time(const Transcript& t, const std::string& phrase, const RoundView& view,
                    nlohmann::json& note) {
  auto found = find_trigger(t, phrase, view.start_s, view.end_s);
  note["trigger"] = phrase;
  note["trigger_found"] = found.has_value();
  double at = found.value_or(view.start_s);
  note["trigger_s"] = at;
  if (!found) {
    log::debug("round {}: trigger '{}' not in the round's words; using the round start {:.2f} s",
               view.round, phrase, view.start_s);
  }
  return at;
}

std::vector<Signal> parse_spatial(const nlohmann::json& reply, const RoundView& view,
                                  nlohmann::json& notes) {
  std::vector<Signal> out;
  for (int p = 0; p < 2; ++p) {
    const auto& r = reply.at(who(p));
    if (!r.value("adjust", false)) {
      notes.push_back({{"module", "spatial"}, {"person", who(p)}, {"applied", false}});
      continue;
    }
    Signal s;
    s.type = SignalType::kMove;
    s.person = p;
    s.start_s = view.start_s;
    s.duration_s = view.end_s - view.start_s;
    double current = partner_angle(view.person[p], view.person[1 - p]);
    bool clamped = false;
    double target = clock_to_radians(clock_of(r.at("partner_clock"), clamped));
    double turn = std::atan2(std::sin(current - target), std::cos(current - target)) * 180 / M_PI;
    s.turn_deg = std::clamp(turn, -kMaxTurnDeg, kMaxTurnDeg);
    auto [fwd, left] = movement_to_metres(bounded(r.at("move").at(0), 0, 360, clamped),
                                          bounded(r.at("move").at(1), 0, 1000, clamped));
    double len = std::hypot(fwd, left);
    if (len > kMaxStepM) fwd *= kMaxStepM / len, left *= kMaxStepM / len;
    s.forward_m = fwd, s.left_m = left;
    out.push_back(s);
    notes.push_back({{"module", "spatial"},
                     {"person", who(p)},
                     {"applied", true},
                     {"partner_clock_now", clock_text(radians_to_clock(current))},
                     {"partner_clock_target", clock_text(radians_to_clock(target))},
                     {"turn_deg", s.turn_deg},
                     {"forward_m", fwd},
                     {"left_m", left},
                     {"clamped", clamped}});
  }
  return out;
}

std::vector<Signal> parse_gesture(const nlohmann::json& reply, const Transcript& t,
                                  const RoundView& view, nlohmann::json& notes) {
  std::string kind = reply.value("synchrony", "none");
  int responder = person_of(reply.value("responder", nlohmann::json("none")));
  int initiator = person_of(reply.value("initiator", nlohmann::json("none")));
  nlohmann::json note = {{"module", "gesture"}, {"synchrony", kind}};
  if (kind == "none" || responder < 0 || responder == initiator) {
    note["applied"] = false;
    if (kind != "none") note["why"] = "no distinct responder";
    notes.push_back(note);
    return {};
  }
  Signal s;
  s.person = responder;
  s.type = kind == "matching" ? SignalType::kImitate : SignalType::kNod;
  s.duration_s = kind == "matching" ? kImitationSeconds : kNodSeconds;
  s.start_s = trigger_time(t, reply.value("trigger", ""), view, note);
  note["person"] = who(responder);
  note["applied"] = true;
  notes.push_back(note);
  return {s};
}

std::vector<Signal> parse_gaze(const nlohmann::json& reply, const Transcript& t,
                               const RoundView& view, nlohmann::json& notes) {
  std::vector<Signal> out;
  for (int p = 0; p < 2; ++p) {
    const auto& r = reply.at(who(p));
    std::string action = r.value("action", "none");
    nlohmann::json note = {{"module", "gaze"}, {"person", who(p)}, {"action", action}};
    if (action != "look_at_partner") {
      // Aversion has no constraint in infer/: the head stays free (noted, not applied).
      note["applied"] = false;
      notes.push_back(note);
      continue;
    }
    Signal s;
    s.type = SignalType::kGaze;
    s.person = p;
    s.duration_s = gaze_seconds(r.value("duration", "medium"));
    s.start_s = trigger_time(t, r.value("trigger", ""), view, note);
    note["duration_s"] = s.duration_s;
    note["applied"] = true;
    notes.push_back(note);
    out.push_back(s);
  }
  return out;
}

}  // namespace sa::agent
