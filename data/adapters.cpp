#include "data/adapters.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

#include "core/errors.h"
#include "core/log.h"

namespace fs = std::filesystem;

namespace sa {

std::vector<PatternMatch> match_pattern(
    const std::string& root, const std::string& pattern,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& choices) {
  std::string re;
  for (size_t i = 0; i < pattern.size(); ++i) {
    char c = pattern[i];
    if (c == '{') {
      size_t end = pattern.find('}', i);
      if (end == std::string::npos) throw InputError("pattern '" + pattern + "': unclosed '{'");
      std::string name = pattern.substr(i + 1, end - i - 1);
      std::string group = "([^/]+?)";
      for (const auto& [n, values] : choices) {
        if (n != name || values.empty()) continue;
        group = "(";
        for (size_t v = 0; v < values.size(); ++v) {
          group += (v ? "|" : "") +
                   std::regex_replace(values[v], std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
        }
        group += ")";
      }
      re += group;
      i = end;
    } else if (std::string(".^$|()[]*+?\\").find(c) != std::string::npos) {
      re += '\\';
      re += c;
    } else {
      re += c;
    }
  }
  std::regex rx(re);
  std::vector<PatternMatch> out;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::string rel = fs::relative(entry.path(), root).generic_string();
    std::smatch m;
    if (!std::regex_match(rel, m, rx)) continue;
    PatternMatch pm{entry.path().string(), {}};
    for (size_t g = 1; g < m.size(); ++g) pm.values.push_back(m[g]);
    out.push_back(std::move(pm));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return out;
}

namespace {

// Fills a pattern's placeholders.
std::string fill(std::string pattern, const std::map<std::string, std::string>& values) {
  for (const auto& [k, v] : values) {
    std::string key = "{" + k + "}";
    for (size_t at; (at = pattern.find(key)) != std::string::npos;)
      pattern.replace(at, key.size(), v);
  }
  return pattern;
}

// The placeholder names in the order they appear.
std::vector<std::string> placeholders(const std::string& pattern) {
  std::vector<std::string> names;
  for (size_t i = pattern.find('{'); i != std::string::npos; i = pattern.find('{', i + 1)) {
    names.push_back(pattern.substr(i + 1, pattern.find('}', i) - i - 1));
  }
  return names;
}

std::map<std::string, std::string> values_of(const std::string& pattern, const PatternMatch& m) {
  std::map<std::string, std::string> v;
  auto names = placeholders(pattern);
  for (size_t i = 0; i < names.size() && i < m.values.size(); ++i) v[names[i]] = m.values[i];
  return v;
}

Manifest photoreal(const AdapterOptions& o) {
  Manifest m;
  m.name = "photoreal";
  for (const auto& a : match_pattern(o.root, o.photoreal_audio, {{"speaker", o.speakers}})) {
    auto v = values_of(o.photoreal_audio, a);
    fs::path bvh = fs::path(o.root) / fill(o.photoreal_bvh, v);
    if (!fs::is_regular_file(bvh)) {
      log::warn("photoreal: {} has no body BVH at {}; skipped", a.path, bvh.string());
      continue;
    }
    SessionEntry s;
    s.id = v["speaker"] + "_" + v["scene"];
    s.people.push_back({bvh.string(), a.path, 0, ""});
    s.people.push_back({"", a.path, 1, ""});
    m.sessions.push_back(std::move(s));
  }
  return m;
}

Manifest interact(const AdapterOptions& o) {
  Manifest m;
  m.name = "interact";
  std::map<std::string, std::map<std::string, std::string>> bvh;  // seq -> person -> path
  for (const auto& b : match_pattern(o.root, o.interact_bvh, {{"person", o.interact_people}})) {
    auto v = values_of(o.interact_bvh, b);
    bvh[v["seq"]][v["person"]] = b.path;
  }
  for (const auto& [seq, people] : bvh) {
    SessionEntry s;
    s.id = seq;
    for (const auto& person : o.interact_people) {
      std::map<std::string, std::string> v{{"seq", seq}, {"person", person}};
      fs::path audio = fs::path(o.root) / fill(o.interact_audio, v);
      fs::path states = fs::path(o.root) / fill(o.interact_states, v);
      auto it = people.find(person);
      if (!fs::is_regular_file(audio)) {
        log::warn("interact: sequence {} person {} has no audio at {}", seq, person,
                  audio.string());
        continue;
      }
      s.people.push_back({it == people.end() ? "" : it->second, audio.string(), -1,
                          fs::is_regular_file(states) ? states.string() : ""});
    }
    if (s.people.size() != o.interact_people.size()) {
      log::warn("interact: sequence {} is incomplete; skipped", seq);
      continue;
    }
    m.sessions.push_back(std::move(s));
  }
  return m;
}

}  // namespace

Manifest build_manifest(const AdapterOptions& o) {
  if (!fs::is_directory(o.root))
    throw InputError(fmt::format("{}: no such dataset folder", o.root));
  Manifest m;
  if (o.layout == "photoreal") {
    m = photoreal(o);
  } else if (o.layout == "interact") {
    m = interact(o);
  } else {
    throw InputError(fmt::format("--layout: expected photoreal|interact, got '{}'", o.layout));
  }
  m.length_unit = o.length_unit;
  if (m.sessions.empty()) {
    throw InputError(fmt::format("{}: no {} sessions match the file patterns", o.root, o.layout));
  }
  return m;
}

}  // namespace sa
