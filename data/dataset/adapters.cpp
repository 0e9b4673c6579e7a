#include "data/dataset/adapters.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_io.h"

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

// Every file at any depth under `root` whose name (not its folders) matches `pattern`.
std::vector<PatternMatch> match_names(const std::string& root, const std::string& pattern) {
  std::vector<PatternMatch> out;
  std::map<std::string, bool> folders;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) folders[entry.path().parent_path().string()] = true;
  for (const auto& [folder, unused] : folders)
    for (auto& m : match_pattern(folder, pattern))
      if (fs::path(m.path).parent_path() == fs::path(folder)) out.push_back(std::move(m));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.path < b.path; });
  return out;
}

// Writes a session's words (start, end, word, speaker) as its transcript JSON.
std::string write_transcript(const std::string& dir, const std::string& id, nlohmann::json words) {
  std::stable_sort(words.begin(), words.end(), [](const auto& a, const auto& b) {
    return a["start"].template get<double>() < b["start"].template get<double>();
  });
  const std::string path = (fs::path(dir) / (id + ".json")).string();
  fs::create_directories(dir);
  write_file_atomic(path, words.dump(1) + "\n");
  return path;
}

Manifest beat2(const AdapterOptions& o) {
  Manifest m;
  m.name = "beat2";
  if (o.transcript_dir.empty()) throw InputError("beat2: no folder for the transcripts given");
  for (const auto& a : match_pattern(o.root, o.beat2_motion)) {
    auto v = values_of(o.beat2_motion, a);
    const fs::path audio = fs::path(o.root) / fill(o.beat2_audio, v);
    const fs::path grid = fs::path(o.root) / fill(o.beat2_textgrid, v);
    if (!fs::is_regular_file(audio)) {
      log::warn("beat2: take {} has no speech at {}; skipped", v["take"], audio.string());
      continue;
    }
    SessionEntry s;
    s.id = v["take"];
    s.people.push_back({a.path, audio.string(), -1, ""});
    // A take has one speaker: its partner is a WAV of silence as long as the take's speech,
    // written beside the transcripts, so the take runs as a session of one recorded person
    // (Photoreal's kind: the one-person scoring in evaluate, silence as the partner's voice).
    {
      const Audio speech = read_audio(audio.string());
      Audio silence;
      silence.sample_rate = speech.sample_rate;
      silence.samples.assign(speech.samples.size(), 0.0f);
      fs::create_directories(o.transcript_dir);
      const std::string quiet =
          (fs::path(o.transcript_dir) / (s.id + "_partner_silence.wav")).string();
      write_wav(quiet, silence);
      s.people.push_back({"", quiet, -1, ""});
    }
    if (fs::is_regular_file(grid)) {
      nlohmann::json words = nlohmann::json::array();
      for (const TextGridWord& w : read_textgrid_words(grid.string()))
        words.push_back({{"start", w.start}, {"end", w.end}, {"word", w.word}, {"speaker", "a"}});
      s.transcript = write_transcript(o.transcript_dir, s.id, std::move(words));
    } else {
      log::warn("beat2: take {} has no TextGrid at {}: no transcript", s.id, grid.string());
    }
    m.sessions.push_back(std::move(s));
  }
  return m;
}

// A Seamless transcript's words: a list of {start, end, word} (or `text`), or an object whose
// "words" is one; anything else is left out with a warning.
nlohmann::json seamless_words(const std::string& path, const char* speaker) {
  nlohmann::json out = nlohmann::json::array();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path));
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not JSON ({})", path, e.what()));
  }
  const nlohmann::json& list = j.is_object() && j.contains("words") ? j["words"] : j;
  if (!list.is_array()) {
    log::warn("seamless: {}: no list of words; no transcript from it", path);
    return out;
  }
  for (const auto& w : list) {
    if (!w.is_object() || !w.contains("start") || !w.contains("end")) continue;
    const std::string text = w.contains("word")   ? w["word"].get<std::string>()
                             : w.contains("text") ? w["text"].get<std::string>()
                                                  : "";
    if (text.empty()) continue;
    out.push_back({{"start", w["start"].get<double>()},
                   {"end", w["end"].get<double>()},
                   {"word", text},
                   {"speaker", speaker}});
  }
  return out;
}

Manifest seamless(const AdapterOptions& o) {
  Manifest m;
  m.name = "seamless_interaction";
  if (o.transcript_dir.empty()) throw InputError("seamless: no folder for the transcripts given");
  // interaction -> participant -> (npz, folder)
  std::map<std::string, std::map<std::string, PatternMatch>> found;
  for (auto& a : match_names(o.root, o.seamless_motion)) {
    auto v = values_of(o.seamless_motion, a);
    found[v["interaction"]][v["participant"]] = a;
  }
  for (const auto& [interaction, people] : found) {
    if (people.size() != 2) {
      log::warn("seamless: interaction {} has {} participant file(s), not 2; skipped", interaction,
                people.size());
      continue;
    }
    SessionEntry s;
    s.id = interaction;
    nlohmann::json words = nlohmann::json::array();
    bool complete = true;
    for (const auto& [participant, match] : people) {
      auto v = values_of(o.seamless_motion, match);
      const fs::path folder = fs::path(match.path).parent_path();
      const fs::path audio = folder / fill(o.seamless_audio, v);
      const fs::path text = folder / fill(o.seamless_transcript, v);
      if (!fs::is_regular_file(audio)) {
        log::warn("seamless: {} has no speech at {}; interaction {} skipped", match.path,
                  audio.string(), interaction);
        complete = false;
        break;
      }
      s.people.push_back({match.path, audio.string(), -1, ""});
      if (fs::is_regular_file(text))
        for (auto& w : seamless_words(text.string(), s.people.size() == 1 ? "a" : "b"))
          words.push_back(std::move(w));
    }
    if (!complete) continue;
    if (!words.empty()) s.transcript = write_transcript(o.transcript_dir, s.id, std::move(words));
    m.sessions.push_back(std::move(s));
  }
  return m;
}

Manifest genea(const AdapterOptions& o) {
  Manifest m;
  m.name = "genea2023";
  if (o.transcript_dir.empty()) throw InputError("genea: no folder for the transcripts given");
  std::map<std::pair<std::string, std::string>, bool> conversations;  // (split, id)
  for (const auto& a : match_pattern(o.root, o.genea_audio, {{"role", o.genea_roles}})) {
    auto v = values_of(o.genea_audio, a);
    conversations[{v["split"], v["id"]}] = true;
  }
  const std::map<std::string, std::string> split_names = {
      {"trn", "train"}, {"val", "val"}, {"tst", "test"}};
  for (const auto& [key, unused] : conversations) {
    const auto& [split, id] = key;
    SessionEntry s;
    s.id = split + "_" + id;
    nlohmann::json words = nlohmann::json::array();
    bool complete = true;
    for (size_t r = 0; r < o.genea_roles.size(); ++r) {
      std::map<std::string, std::string> v{
          {"split", split}, {"id", id}, {"role", o.genea_roles[r]}};
      fs::path audio = fs::path(o.root) / fill(o.genea_audio, v);
      fs::path bvh = fs::path(o.root) / fill(o.genea_bvh, v);
      fs::path tsv = fs::path(o.root) / fill(o.genea_tsv, v);
      if (!fs::is_regular_file(audio)) {
        log::warn("genea: conversation {} has no {} audio at {}; skipped", s.id, o.genea_roles[r],
                  audio.string());
        complete = false;
        break;
      }
      s.people.push_back({fs::is_regular_file(bvh) ? bvh.string() : "", audio.string(), -1, ""});
      if (fs::is_regular_file(tsv)) {
        for (const TsvWord& w : read_tsv_words(tsv.string())) {
          words.push_back(
              {{"start", w.start}, {"end", w.end}, {"word", w.word}, {"speaker", r ? "b" : "a"}});
        }
      }
    }
    if (!complete) continue;
    if (s.people[0].bvh.empty() && s.people[1].bvh.empty()) {
      log::warn("genea: conversation {} has no BVH for either person; skipped", s.id);
      continue;
    }
    if (!words.empty()) {
      std::stable_sort(words.begin(), words.end(), [](const auto& a, const auto& b) {
        return a["start"].template get<double>() < b["start"].template get<double>();
      });
      s.transcript = (fs::path(o.transcript_dir) / (s.id + ".json")).string();
      write_file_atomic(s.transcript, words.dump(1) + "\n");
    }
    if (o.keep_splits) {
      auto it = split_names.find(split);
      if (it == split_names.end())
        throw InputError(
            fmt::format("genea: --keep-splits: split folder '{}' is none of trn, "
                        "val, tst",
                        split));
      s.split = it->second;
    }
    m.sessions.push_back(std::move(s));
  }
  return m;
}

}  // namespace

std::vector<TsvWord> read_tsv_words(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open transcript");
  std::vector<TsvWord> out;
  int line_no = 0;
  auto number = [](const std::string& text, double& value) {
    char* end = nullptr;
    value = std::strtod(text.c_str(), &end);
    return !text.empty() && *end == '\0' && std::isfinite(value) && value >= 0;
  };
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const size_t a = line.find('\t');
    const size_t b = a == std::string::npos ? a : line.find('\t', a + 1);
    TsvWord w;
    if (b == std::string::npos || !number(line.substr(0, a), w.start) ||
        !number(line.substr(a + 1, b - a - 1), w.end) || w.end < w.start || b + 1 >= line.size()) {
      throw InputError(fmt::format("{}:{}: expected start<TAB>end<TAB>word in seconds, got '{}'",
                                   path, line_no, line.substr(0, 80)));
    }
    w.word = line.substr(b + 1);
    out.push_back(std::move(w));
  }
  return out;
}

std::vector<TextGridWord> read_textgrid_words(const std::string& path, const std::string& tier) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open TextGrid");
  // Both text formats list, per tier, its class, its name, then per interval xmin, xmax and
  // text: the long format as `key = value` lines, the short one as bare values in that order.
  std::vector<std::string> values;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t eq = line.find('=');
    std::string v = eq == std::string::npos ? line : line.substr(eq + 1);
    const size_t a = v.find_first_not_of(" \t");
    if (a == std::string::npos) continue;
    v = v.substr(a, v.find_last_not_of(" \t") - a + 1);
    const std::string key = eq == std::string::npos ? "" : line.substr(0, eq);
    if (key.find("intervals: size") != std::string::npos || key.find("size") != std::string::npos ||
        key.find("File type") != std::string::npos || key.find("Object class") != std::string::npos)
      continue;
    if (eq == std::string::npos &&
        (v.rfind("item", 0) == 0 || v.rfind("intervals", 0) == 0 || v.rfind("points", 0) == 0 ||
         v.find("<exists>") != std::string::npos))
      continue;
    values.push_back(v);
  }
  auto unquote = [](const std::string& v) {
    return v.size() >= 2 && v.front() == '"' && v.back() == '"' ? v.substr(1, v.size() - 2) : v;
  };
  auto number = [&](const std::string& v) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(d))
      throw InputError(fmt::format("{}: '{}' where a time in seconds was due", path, v));
    return d;
  };
  std::vector<std::string> tiers;
  for (size_t i = 0; i + 1 < values.size(); ++i) {
    if (unquote(values[i]) != "IntervalTier" && unquote(values[i]) != "TextTier") continue;
    const std::string name = unquote(values[i + 1]);
    tiers.push_back(name);
    if (unquote(values[i]) != "IntervalTier" || name != tier) continue;
    // xmin, xmax of the tier, then (after a count, left out above in the long format) triples.
    size_t k = i + 4;
    std::vector<TextGridWord> out;
    auto quoted = [&](size_t at) { return at < values.size() && values[at].front() == '"'; };
    if (!quoted(k + 2) && quoted(k + 3)) ++k;  // the short format's interval count
    for (; k + 2 < values.size(); k += 3) {
      if (unquote(values[k]) == "IntervalTier" || unquote(values[k]) == "TextTier") break;
      TextGridWord w{number(values[k]), number(values[k + 1]), unquote(values[k + 2])};
      if (w.word.find_first_not_of(" ") != std::string::npos) out.push_back(std::move(w));
    }
    return out;
  }
  std::string names;
  for (const auto& t : tiers) names += (names.empty() ? "" : ", ") + t;
  throw InputError(fmt::format("{}: no IntervalTier named '{}' (tiers: {})", path, tier,
                               names.empty() ? "none" : names));
}

Manifest build_manifest(const AdapterOptions& o) {
  if (!fs::is_directory(o.root))
    throw InputError(fmt::format("{}: no such dataset folder", o.root));
  Manifest m;
  if (o.layout == "photoreal") {
    m = photoreal(o);
  } else if (o.layout == "interact") {
    m = interact(o);
  } else if (o.layout == "genea") {
    m = genea(o);
  } else if (o.layout == "beat2") {
    m = beat2(o);
  } else if (o.layout == "seamless") {
    m = seamless(o);
  } else {
    throw InputError(fmt::format(
        "--layout: expected photoreal|interact|genea|beat2|seamless, got '{}'", o.layout));
  }
  m.length_unit = o.layout == "beat2" || o.layout == "seamless" ? "m" : o.length_unit;
  if (m.sessions.empty()) {
    throw InputError(fmt::format("{}: no {} sessions match the file patterns", o.root, o.layout));
  }
  return m;
}

}  // namespace sa
