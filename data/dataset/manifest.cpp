#include "data/dataset/manifest.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "core/errors.h"
#include "core/fs_util.h"

namespace fs = std::filesystem;

namespace sa {

double Manifest::metres_per_unit() const {
  if (length_unit == "cm") return 0.01;
  if (length_unit == "m") return 1.0;
  if (length_unit == "inch") return 0.0254;
  throw InputError(fmt::format("{}: length_unit: expected cm|m|inch, got '{}'", path, length_unit));
}

namespace {

class ManifestReader {
 public:
  explicit ManifestReader(const std::string& path)
      : path_(path), dir_(fs::path(path).parent_path()) {}

  Manifest read() {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path_);
    } catch (const YAML::BadFile&) {
      throw InputError(fmt::format("{}: cannot open manifest", path_));
    } catch (const YAML::Exception& e) {
      throw InputError(
          fmt::format("{}:{}:{}: {}", path_, e.mark.line + 1, e.mark.column + 1, e.msg));
    }
    if (!root.IsMap()) fail("(top level)", "expected a mapping");
    only_keys(root, "", {"name", "length_unit", "sessions"});
    Manifest m;
    m.path = path_;
    m.name = text(root, "name", "", true);
    m.length_unit = text(root, "length_unit", "", true);
    if (m.length_unit != "cm" && m.length_unit != "m" && m.length_unit != "inch") {
      fail("length_unit", "expected cm|m|inch, got '" + m.length_unit + "'");
    }
    YAML::Node sessions = root["sessions"];
    if (!sessions || !sessions.IsSequence() || sessions.size() == 0) {
      fail("sessions", "expected a non-empty list of sessions");
    }
    std::set<std::string> ids;
    for (size_t i = 0; i < sessions.size(); ++i) {
      std::string key = fmt::format("sessions[{}]", i);
      m.sessions.push_back(read_session(sessions[i], key));
      if (!ids.insert(m.sessions.back().id).second) {
        fail(key + ".id", "duplicate session id '" + m.sessions.back().id + "'");
      }
    }
    return m;
  }

 private:
  SessionEntry read_session(const YAML::Node& n, const std::string& key) {
    if (!n.IsMap()) fail(key, "expected a mapping");
    only_keys(n, key, {"id", "people", "transcript", "events", "states", "split"});
    SessionEntry s;
    s.id = text(n, "id", key, true);
    s.split = text(n, "split", key, false);
    if (!s.split.empty() && s.split != "train" && s.split != "val" && s.split != "test")
      fail(key + ".split", "expected train, val or test, got '" + s.split + "'");
    s.transcript = file(n, "transcript", key, false);
    s.events = file(n, "events", key, false);
    s.states = file(n, "states", key, false);
    YAML::Node people = n["people"];
    if (!people || !people.IsSequence() || people.size() < 1 || people.size() > 2) {
      fail(key + ".people", "expected a list of one or two people");
    }
    bool any_motion = false;
    for (size_t p = 0; p < people.size(); ++p) {
      std::string pk = fmt::format("{}.people[{}]", key, p);
      const YAML::Node& pn = people[p];
      if (!pn.IsMap()) fail(pk, "expected a mapping");
      only_keys(pn, pk, {"bvh", "audio", "audio_channel", "states"});
      PersonEntry e;
      e.bvh = file(pn, "bvh", pk, false);
      e.audio = file(pn, "audio", pk, true);
      e.states = file(pn, "states", pk, false);
      if (pn["audio_channel"]) {
        try {
          e.audio_channel = pn["audio_channel"].as<int>();
        } catch (const YAML::Exception&) {
          fail(pk + ".audio_channel",
               "expected an integer, got '" + pn["audio_channel"].Scalar() + "'");
        }
        if (e.audio_channel < 0) fail(pk + ".audio_channel", "must be >= 0");
      }
      any_motion = any_motion || !e.bvh.empty();
      s.people.push_back(e);
    }
    if (!any_motion) fail(key + ".people", "no person has a bvh");
    return s;
  }

  std::string text(const YAML::Node& n, const char* name, const std::string& key, bool required) {
    std::string path = key.empty() ? name : key + "." + name;
    YAML::Node v = n[name];
    if (!v || v.IsNull()) {
      if (required) fail(path, "is required");
      return "";
    }
    if (!v.IsScalar()) fail(path, "expected a string");
    return v.Scalar();
  }

  std::string file(const YAML::Node& n, const char* name, const std::string& key, bool required) {
    std::string rel = text(n, name, key, required);
    if (rel.empty()) return rel;
    fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : dir_ / rel;
    if (!fs::is_regular_file(p)) fail(key + "." + name, "no such file '" + rel + "'");
    return p.lexically_normal().string();
  }

  void only_keys(const YAML::Node& n, const std::string& key, std::set<std::string> allowed) {
    for (const auto& kv : n) {
      std::string k = kv.first.Scalar();
      if (!allowed.count(k)) fail(key.empty() ? k : key + "." + k, "unknown key");
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) {
    throw InputError(fmt::format("{}: {}: {}", path_, key, what));
  }

  std::string path_;
  fs::path dir_;
};

std::string relative_to(const std::string& file, const fs::path& dir) {
  if (file.empty()) return file;
  return fs::proximate(fs::absolute(file), fs::absolute(dir)).string();
}

}  // namespace

Manifest read_manifest(const std::string& path) { return ManifestReader(path).read(); }

void write_manifest(const std::string& path, const Manifest& m) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name;
  out << YAML::Key << "length_unit" << YAML::Value << m.length_unit;
  out << YAML::Key << "sessions" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : m.sessions) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id;
    out << YAML::Key << "people" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : s.people) {
      out << YAML::Flow << YAML::BeginMap;
      if (!p.bvh.empty()) out << YAML::Key << "bvh" << YAML::Value << relative_to(p.bvh, dir);
      out << YAML::Key << "audio" << YAML::Value << relative_to(p.audio, dir);
      if (p.audio_channel >= 0)
        out << YAML::Key << "audio_channel" << YAML::Value << p.audio_channel;
      if (!p.states.empty())
        out << YAML::Key << "states" << YAML::Value << relative_to(p.states, dir);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    if (!s.transcript.empty()) {
      out << YAML::Key << "transcript" << YAML::Value << relative_to(s.transcript, dir);
    }
    if (!s.events.empty())
      out << YAML::Key << "events" << YAML::Value << relative_to(s.events, dir);
    if (!s.states.empty())
      out << YAML::Key << "states" << YAML::Value << relative_to(s.states, dir);
    if (!s.split.empty()) out << YAML::Key << "split" << YAML::Value << s.split;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  write_file_atomic(path, std::string(out.c_str()) + "\n");
}

}  // namespace sa
