// The one interface through which config sections describe their fields: the loader reads
// and validates with it, the writer dumps the resolved config with it.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sa {

// An allowed interval for a numeric field; bounds are inclusive unless marked open.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const;
  std::string describe() const;  // e.g. "> 0", "in [0, 1]"
};

inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
inline Range between(double lo, double hi) { return {lo, hi}; }

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void field(const char* key, bool& value) = 0;
  virtual void field(const char* key, int& value, Range range = {}) = 0;
  virtual void field(const char* key, int64_t& value, Range range = {}) = 0;
  virtual void field(const char* key, double& value, Range range = {}) = 0;
  // choices: when not empty, the only accepted values.
  virtual void field(const char* key, std::string& value,
                     std::vector<std::string> choices = {}) = 0;
  virtual void field(const char* key, std::vector<std::string>& value) = 0;
  virtual void field(const char* key, std::vector<double>& value) = 0;
  virtual void field(const char* key, std::map<std::string, std::string>& value) = 0;
  // A nested mapping whose fields `body` describes.
  virtual void section(const char* key, const std::function<void(FieldVisitor&)>& body) = 0;
};

// An enum field through its names: read, written and described as the string field of those
// choices, the enum set from the name the visitor leaves.
template <typename E>
void enum_field(FieldVisitor& v, const char* key, E& value,
                const std::vector<std::pair<std::string, E>>& names) {
  std::vector<std::string> choices;
  std::string text;
  for (const auto& [name, e] : names) {
    choices.push_back(name);
    if (e == value) text = name;
  }
  v.field(key, text, choices);
  for (const auto& [name, e] : names)
    if (name == text) value = e;
}

}  // namespace sa
