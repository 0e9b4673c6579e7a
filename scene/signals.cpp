#include "scene/signals.h"

#include <cmath>

#include <fmt/format.h>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"

namespace sa {

std::string signal_type_name(SignalType t) {
  switch (t) {
    case SignalType::kGaze:
      return "gaze";
    case SignalType::kNod:
      return "nod";
    case SignalType::kMove:
      return "move";
    case SignalType::kImitate:
      return "imitate";
  }
  return "?";
}

nlohmann::json signal_to_json(const Signal& s) {
  nlohmann::json o = {
      {"type", signal_type_name(s.type)}, {"person", s.person ? "b" : "a"}, {"start_s", s.start_s}};
  if (s.type == SignalType::kMove) {
    o["forward_m"] = s.forward_m, o["left_m"] = s.left_m, o["turn_deg"] = s.turn_deg;
  } else {
    o["duration_s"] = s.duration_s;
  }
  return o;
}

nlohmann::json signals_to_json(const SignalSet& set, const Layout& layout) {
  nlohmann::json list = nlohmann::json::array();
  for (const Signal& s : set.signals) list.push_back(signal_to_json(s));
  const Layout& l = set.has_layout ? set.layout : layout;
  nlohmann::json lj = {
      {"theta_deg", l.theta_deg}, {"phi_deg", l.phi_deg}, {"distance_m", l.distance_m}};
  if (!set.posture[0].empty() || !set.posture[1].empty())
    lj["posture"] = {{"a", set.posture[0]}, {"b", set.posture[1]}};
  return {{"layout", lj}, {"signals", list}};
}

namespace {

// Typed reads of a signals file's JSON, each naming the file and the key path of a bad value.
struct SignalsReader {
  const std::string& path;

  void object(const nlohmann::json& o, const std::string& where) const {
    if (!o.is_object())
      throw InputError(
          fmt::format("{}: {}: expected an object, got {}", path, where, o.dump().substr(0, 60)));
  }
  double number(const nlohmann::json& o, const char* key, const std::string& where,
                double fallback) const {
    if (!o.contains(key)) return fallback;
    if (!o[key].is_number() || !std::isfinite(o[key].get<double>()))
      throw InputError(fmt::format("{}: {}.{}: expected a number, got {}", path, where, key,
                                   o[key].dump().substr(0, 60)));
    return o[key].get<double>();
  }
  std::string text(const nlohmann::json& o, const char* key, const std::string& where) const {
    if (!o.contains(key)) return std::string();
    if (!o[key].is_string())
      throw InputError(fmt::format("{}: {}.{}: expected a string, got {}", path, where, key,
                                   o[key].dump().substr(0, 60)));
    return o[key].get<std::string>();
  }

  void layout(const nlohmann::json& l, SignalSet& set) const {
    object(l, "layout");
    set.has_layout = true;
    set.layout.theta_deg = number(l, "theta_deg", "layout", 0);
    set.layout.phi_deg = number(l, "phi_deg", "layout", 0);
    set.layout.distance_m = number(l, "distance_m", "layout", 1.0);
    if (!(set.layout.distance_m > 0))
      throw InputError(fmt::format("{}: layout.distance_m: must be > 0", path));
    if (!l.contains("posture")) return;
    for (int p = 0; p < 2; ++p) {
      const char* who = p ? "b" : "a";
      object(l["posture"], "layout.posture");
      std::string v = text(l["posture"], who, "layout.posture");
      if (v != "" && v != "stand" && v != "sit")
        throw InputError(
            fmt::format("{}: layout.posture.{}: expected stand|sit, got '{}'", path, who, v));
      set.posture[p] = v;
    }
  }

  Signal signal(const nlohmann::json& o, const std::string& where) const {
    object(o, where);
    Signal s;
    const std::string type = text(o, "type", where);
    if (type == "gaze")
      s.type = SignalType::kGaze;
    else if (type == "nod")
      s.type = SignalType::kNod;
    else if (type == "move")
      s.type = SignalType::kMove;
    else if (type == "imitate")
      s.type = SignalType::kImitate;
    else
      throw InputError(
          fmt::format("{}: {}.type: expected gaze|nod|move|imitate, got '{}'", path, where, type));
    const std::string person = text(o, "person", where);
    if (person != "a" && person != "b")
      throw InputError(fmt::format("{}: {}.person: expected a|b, got '{}'", path, where, person));
    s.person = person == "a" ? 0 : 1;
    s.start_s = number(o, "start_s", where, 0);
    s.duration_s = number(o, "duration_s", where, 0);
    s.forward_m = number(o, "forward_m", where, 0);
    s.left_m = number(o, "left_m", where, 0);
    s.turn_deg = number(o, "turn_deg", where, 0);
    if (s.start_s < 0 || s.duration_s < 0)
      throw InputError(fmt::format("{}: {}: start_s and duration_s must be >= 0", path, where));
    return s;
  }
};

}  // namespace

SignalSet read_signals(const std::string& path) {
  nlohmann::json j = read_json_file(path);
  const SignalsReader r{path};
  SignalSet set;
  r.object(j, "the file");
  if (j.contains("layout")) r.layout(j["layout"], set);
  if (!j.contains("signals")) return set;
  if (!j["signals"].is_array()) throw InputError(fmt::format("{}: signals: expected a list", path));
  for (size_t i = 0; i < j["signals"].size(); ++i)
    set.signals.push_back(r.signal(j["signals"][i], fmt::format("signals[{}]", i)));
  return set;
}

}  // namespace sa
