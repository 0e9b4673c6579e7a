#include "agent/json_schema.h"

#include <fmt/format.h>

#include <cmath>

namespace sa::agent {
namespace {

bool has_type(const nlohmann::json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  if (type == "integer") {
    return v.is_number_integer() ||
           (v.is_number_float() && v.get<double>() == std::floor(v.get<double>()));
  }
  if (type == "number") return v.is_number();
  return false;
}

std::string check(const nlohmann::json& v, const nlohmann::json& s, const std::string& path) {
  if (s.contains("type")) {
    bool ok = false;
    if (s["type"].is_array()) {
      for (const auto& t : s["type"]) ok = ok || has_type(v, t.get<std::string>());
    } else {
      ok = has_type(v, s["type"].get<std::string>());
    }
    if (!ok) return fmt::format("{}: expected {}, got {}", path, s["type"].dump(), v.dump());
  }
  if (s.contains("enum")) {
    bool found = false;
    for (const auto& e : s["enum"]) found = found || e == v;
    if (!found) return fmt::format("{}: {} is not one of {}", path, v.dump(), s["enum"].dump());
  }
  if (v.is_number()) {
    double x = v.get<double>();
    if (s.contains("minimum") && x < s["minimum"].get<double>())
      return fmt::format("{}: {} is below the minimum {}", path, v.dump(), s["minimum"].dump());
    if (s.contains("maximum") && x > s["maximum"].get<double>())
      return fmt::format("{}: {} is above the maximum {}", path, v.dump(), s["maximum"].dump());
  }
  if (v.is_string()) {
    // Characters are code points (the parser has checked the UTF-8).
    size_t chars = 0;
    for (unsigned char c : v.get_ref<const std::string&>()) chars += (c & 0xC0) != 0x80;
    if (s.contains("minLength") && chars < s["minLength"].get<size_t>())
      return fmt::format("{}: shorter than {} characters", path, s["minLength"].dump());
    if (s.contains("maxLength") && chars > s["maxLength"].get<size_t>())
      return fmt::format("{}: {} characters, at most {} allowed", path, chars,
                         s["maxLength"].dump());
  }
  if (v.is_object()) {
    if (s.contains("required")) {
      for (const auto& key : s["required"]) {
        if (!v.contains(key.get<std::string>()))
          return fmt::format("{}: missing the required key '{}'", path, key.get<std::string>());
      }
    }
    const bool closed = s.value("additionalProperties", true) == false;
    for (const auto& [key, item] : v.items()) {
      std::string sub = path + "." + key;
      if (s.contains("properties") && s["properties"].contains(key)) {
        std::string e = check(item, s["properties"][key], sub);
        if (!e.empty()) return e;
      } else if (closed) {
        return fmt::format("{}: unexpected key", sub);
      }
    }
  }
  if (v.is_array()) {
    if (s.contains("minItems") && v.size() < s["minItems"].get<size_t>())
      return fmt::format("{}: {} items, at least {} expected", path, v.size(),
                         s["minItems"].dump());
    if (s.contains("maxItems") && v.size() > s["maxItems"].get<size_t>())
      return fmt::format("{}: {} items, at most {} expected", path, v.size(), s["maxItems"].dump());
    if (s.contains("items")) {
      for (size_t i = 0; i < v.size(); ++i) {
        std::string e = check(v[i], s["items"], fmt::format("{}[{}]", path, i));
        if (!e.empty()) return e;
      }
    }
  }
  return "";
}

}  // namespace

std::string validate_json(const nlohmann::json& value, const nlohmann::json& schema) {
  return check(value, schema, "$");
}

}  // namespace sa::agent
