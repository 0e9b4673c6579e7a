// Loading configs: YAML with `base:` inheritance, `--set` overrides, typed binding that
// rejects unknown keys, wrong types and out-of-range values with the key path.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "core/config.h"
#include "core/errors.h"

namespace fs = std::filesystem;

namespace sa {

bool Range::contains(double v) const {
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return fmt::format("in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
  if (has_lo) return fmt::format("{} {}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {}", hi_open ? "<" : "<=", hi);
  return "any number";
}

namespace {

std::string describe_node(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsMap()) return "a mapping";
  if (n.IsSequence()) return "a list";
  return "'" + n.Scalar() + "'";
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diag = up;
    }
  }
  return row[b.size()];
}

// Reads one mapping into typed fields, remembering which keys it knows.
class YamlReader : public FieldVisitor {
 public:
  YamlReader(YAML::Node node, std::string prefix, const std::string& file)
      : node_(std::move(node)), prefix_(std::move(prefix)), file_(file) {
    if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
      fail_at(prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1),
              "expected a mapping, got " + describe_node(node_));
    }
  }

  void field(const char* key, bool& value) override {
    YAML::Node n = get(key);
    if (!n) return;
    std::string s = scalar(key, n, "true or false");
    std::string l = s;
    std::transform(l.begin(), l.end(), l.begin(), ::tolower);
    if (l == "true" || l == "yes" || l == "on") {
      value = true;
    } else if (l == "false" || l == "no" || l == "off") {
      value = false;
    } else {
      fail(key, "expected true or false, got '" + s + "'");
    }
  }

  void field(const char* key, int& value, Range range) override {
    int64_t wide = value;
    field(key, wide, range);
    if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
      fail(key, fmt::format("value {} does not fit a 32-bit integer", wide));
    }
    value = static_cast<int>(wide);
  }

  void field(const char* key, int64_t& value, Range range) override {
    YAML::Node n = get(key);
    if (!n) return;
    std::string s = scalar(key, n, "an integer");
    errno = 0;
    char* end = nullptr;
    long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno == ERANGE) {
      fail(key, "expected an integer, got '" + s + "'");
    }
    check_range(key, static_cast<double>(v), range, s);
    value = v;
  }

  void field(const char* key, double& value, Range range) override {
    YAML::Node n = get(key);
    if (!n) return;
    std::string s = scalar(key, n, "a number");
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) {
      fail(key, "expected a number, got '" + s + "'");
    }
    check_range(key, v, range, s);
    value = v;
  }

  void field(const char* key, std::string& value, std::vector<std::string> choices) override {
    YAML::Node n = get(key);
    if (!n) return;
    if (n.IsNull()) {
      value.clear();
    } else {
      value = scalar(key, n, "a string");
    }
    if (!choices.empty() && std::find(choices.begin(), choices.end(), value) == choices.end()) {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
      fail(key, fmt::format("expected one of {}, got '{}'", list, value));
    }
  }

  void field(const char* key, std::vector<std::string>& value) override {
    YAML::Node n = get(key);
    if (!n) return;
    value.clear();
    if (n.IsNull()) return;
    if (!n.IsSequence()) fail(key, "expected a list, got " + describe_node(n));
    for (const auto& item : n) value.push_back(scalar(key, item, "a string"));
  }

  void field(const char* key, std::vector<double>& value) override {
    YAML::Node n = get(key);
    if (!n) return;
    value.clear();
    if (n.IsNull()) return;
    if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describe_node(n));
    for (const auto& item : n) {
      std::string s = scalar(key, item, "a number");
      char* end = nullptr;
      double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(v)) {
        fail(key, "expected a list of numbers, got '" + s + "' in it");
      }
      value.push_back(v);
    }
  }

  void field(const char* key, std::map<std::string, std::string>& value) override {
    YAML::Node n = get(key);
    if (!n) return;
    value.clear();
    if (n.IsNull()) return;
    if (!n.IsMap()) fail(key, "expected a mapping of names, got " + describe_node(n));
    for (const auto& kv : n) {
      value[kv.first.Scalar()] = scalar(key, kv.second, "a string");
    }
  }

  void section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    YAML::Node n = get(key);
    YamlReader inner(n ? n : YAML::Node(), prefix_ + key + ".", file_);
    body(inner);
    inner.reject_unknown();
  }

  // Throws for the first key of this mapping that no field claimed.
  void reject_unknown() const {
    if (!node_.IsDefined() || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (known_.count(key)) continue;
      std::string hint;
      size_t best = 3;
      for (const auto& k : known_) {
        size_t d = edit_distance(key, k);
        if (d < best) best = d, hint = fmt::format(" (did you mean '{}{}'?)", prefix_, k);
      }
      fail_at(prefix_ + key, "unknown key" + hint);
    }
  }

 private:
  YAML::Node get(const char* key) {
    known_.insert(key);
    if (!node_.IsDefined() || !node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& cnode = node_;
    YAML::Node n = cnode[key];
    return n.IsDefined() ? n : YAML::Node(YAML::NodeType::Undefined);
  }

  std::string scalar(const char* key, const YAML::Node& n, const char* expected) const {
    if (!n.IsScalar()) fail(key, fmt::format("expected {}, got {}", expected, describe_node(n)));
    return n.Scalar();
  }

  void check_range(const char* key, double v, const Range& range, const std::string& text) const {
    if (!range.contains(v)) fail(key, fmt::format("must be {}, got {}", range.describe(), text));
  }

  [[noreturn]] void fail(const char* key, const std::string& what) const {
    fail_at(prefix_ + key, what);
  }
  [[noreturn]] void fail_at(const std::string& path, const std::string& what) const {
    throw ConfigError(fmt::format("{}: {}: {}", file_, path, what));
  }

  YAML::Node node_;
  std::string prefix_;
  const std::string& file_;
  std::set<std::string> known_;
};

// Writes every field into a YAML mapping.
class YamlWriter : public FieldVisitor {
 public:
  explicit YamlWriter(YAML::Node node) : node_(std::move(node)) {}
  void field(const char* key, bool& value) override { node_[key] = value ? "true" : "false"; }
  void field(const char* key, int& value, Range) override { node_[key] = std::to_string(value); }
  void field(const char* key, int64_t& value, Range) override {
    node_[key] = std::to_string(value);
  }
  void field(const char* key, double& value, Range) override {
    node_[key] = fmt::format("{}", value);
  }
  void field(const char* key, std::string& value, std::vector<std::string>) override {
    node_[key] = value;
  }
  void field(const char* key, std::vector<std::string>& value) override {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (const auto& s : value) seq.push_back(s);
    node_[key] = seq;
  }
  void field(const char* key, std::vector<double>& value) override {
    YAML::Node seq(YAML::NodeType::Sequence);
    for (double d : value) seq.push_back(fmt::format("{}", d));
    seq.SetStyle(YAML::EmitterStyle::Flow);
    node_[key] = seq;
  }
  void field(const char* key, std::map<std::string, std::string>& value) override {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : value) map[k] = v;
    node_[key] = map;
  }
  void section(const char* key, const std::function<void(FieldVisitor&)>& body) override {
    YAML::Node child(YAML::NodeType::Map);
    YamlWriter inner(child);
    body(inner);
    node_[key] = child;
  }

 private:
  YAML::Node node_;
};

// Deep merge: mappings merge key by key, anything else in `over` replaces `base`.
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& cout_node = out;
    YAML::Node existing = cout_node[key];
    out[key] = existing.IsDefined() ? merge(existing, kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

YAML::Node parse_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw InputError(fmt::format("{}: no such config file", path.string()));
  }
  try {
    YAML::Node root = YAML::LoadFile(path.string());
    if (root.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) {
      throw ConfigError(fmt::format("{}: expected a mapping at the top level", path.string()));
    }
    return root;
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        fmt::format("{}:{}:{}: {}", path.string(), e.mark.line + 1, e.mark.column + 1, e.msg));
  }
}

YAML::Node load_with_bases(const fs::path& path, std::vector<std::string>& stack) {
  std::string key = fs::weakly_canonical(path).string();
  if (std::find(stack.begin(), stack.end(), key) != stack.end()) {
    throw ConfigError(fmt::format("{}: base: inheritance cycle through this file", path.string()));
  }
  stack.push_back(key);
  YAML::Node node = parse_file(path);
  YAML::Node merged(YAML::NodeType::Map);
  if (YAML::Node base = node["base"]; base.IsDefined() && !base.IsNull()) {
    std::vector<std::string> bases;
    if (base.IsScalar()) {
      bases.push_back(base.Scalar());
    } else if (base.IsSequence()) {
      for (const auto& b : base) bases.push_back(b.Scalar());
    } else {
      throw ConfigError(fmt::format("{}: base: expected a file name or a list of them, got {}",
                                    path.string(), describe_node(base)));
    }
    for (const auto& b : bases) {
      fs::path bp = fs::path(b).is_absolute() ? fs::path(b) : path.parent_path() / b;
      merged = merge(merged, load_with_bases(bp, stack));
    }
  }
  node.remove("base");
  stack.pop_back();
  return merge(merged, node);
}

void apply_override(YAML::Node& root, const std::string& text, const std::string& file) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw UsageError(fmt::format("--set '{}': expected key.path=value", text));
  }
  std::string path = text.substr(0, eq), value = text.substr(eq + 1);
  std::vector<std::string> keys;
  for (size_t start = 0;;) {
    size_t dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (keys.back().empty()) throw UsageError(fmt::format("--set '{}': empty key in path", text));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception&) {
    parsed = YAML::Node(value);
  }
  if (!parsed.IsDefined() || (parsed.IsNull() && value.empty())) parsed = YAML::Node("");
  // Walk down with fresh handles: assigning to a yaml-cpp handle would rebind it.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node parent = chain.back();
    YAML::Node child = parent[keys[i]];
    if (!child.IsDefined() || child.IsNull()) {
      parent[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child = parent[keys[i]];
    } else if (!child.IsMap()) {
      throw ConfigError(fmt::format("{}: --set {}: '{}' is not a section", file, text, keys[i]));
    }
    chain.push_back(child);
  }
  chain.back()[keys.back()] = parsed;
}

// The typed, validated Config of a merged YAML tree; `name` stands for the file in errors.
Config bind_config(const YAML::Node& root, const std::string& name) {
  Config config;
  config.source_file = name;
  YamlReader reader(root, "", name);
  visit_config(reader, config);
  reader.reject_unknown();
  validate_config(config);
  return config;
}

}  // namespace

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> stack;
  YAML::Node root = load_with_bases(path, stack);
  for (const auto& o : overrides) apply_override(root, o, path);
  return bind_config(root, path);
}

Config parse_config_text(const std::string& yaml, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", name, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  return bind_config(root, name);
}

std::string dump_config(const Config& config) {
  Config copy = config;
  YAML::Node root(YAML::NodeType::Map);
  YamlWriter writer(root);
  visit_config(writer, copy);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace sa
