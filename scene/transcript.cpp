#include "scene/transcript.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/json_file.h"

namespace sa {
namespace {

std::vector<std::string> tokens(const std::string& phrase) {
  std::vector<std::string> out;
  std::string current;
  for (char c : phrase + " ") {
    if (std::isspace(static_cast<unsigned char>(c))) {
      std::string n = normalise_word(current);
      if (!n.empty()) out.push_back(n);
      current.clear();
    } else {
      current += c;
    }
  }
  return out;
}

std::vector<std::pair<double, double>> speech_segments(const Audio& audio) {
  const int hop = std::max(1, audio.sample_rate / 50);  // 20 ms
  std::vector<double> db;
  for (size_t i = 0; i + hop <= audio.samples.size(); i += hop) {
    double e = 0;
    for (int k = 0; k < hop; ++k) e += audio.samples[i + k] * audio.samples[i + k];
    db.push_back(10 * std::log10(e / hop + 1e-12));
  }
  return speech_segments_from_levels(db, double(hop) / audio.sample_rate);
}

}  // namespace

std::vector<std::pair<double, double>> speech_segments_from_levels(const std::vector<double>& db,
                                                                   double dt) {
  std::vector<std::pair<double, double>> segs;
  if (db.empty()) return segs;
  std::vector<double> sorted = db;
  auto at = sorted.begin() + static_cast<ptrdiff_t>(sorted.size() * 95 / 100);
  std::nth_element(sorted.begin(), at, sorted.end());
  const double loud = *at;
  const double threshold = std::max(loud - 30.0, -70.0);
  for (size_t i = 0; i < db.size(); ++i) {
    if (db[i] < threshold) continue;
    double t0 = i * dt, t1 = (i + 1) * dt;
    if (!segs.empty() && t0 - segs.back().second < 0.3)
      segs.back().second = t1;
    else
      segs.push_back({t0, t1});
  }
  segs.erase(std::remove_if(segs.begin(), segs.end(),
                            [](const auto& s) { return s.second - s.first < 0.2; }),
             segs.end());
  return segs;
}

void Transcript::sort() {
  std::stable_sort(words.begin(), words.end(),
                   [](const Word& a, const Word& b) { return a.start < b.start; });
}

double Transcript::duration() const {
  double d = 0;
  for (const Word& w : words) d = std::max(d, w.end);
  return d;
}

std::vector<Word> Transcript::between(double t0, double t1) const {
  std::vector<Word> out;
  for (const Word& w : words) {
    if (w.start >= t0 && w.start < t1) out.push_back(w);
  }
  return out;
}

std::pair<double, double> Transcript::talk_time(double t0, double t1) const {
  double s[2] = {0, 0};
  for (const Word& w : words)
    s[w.speaker] += std::max(0.0, std::min(w.end, t1) - std::max(w.start, t0));
  return {s[0], s[1]};
}

std::string normalise_word(const std::string& word) {
  std::string out;
  for (char c : word) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '\'' || u >= 0x80) out += static_cast<char>(std::tolower(u));
  }
  return out;
}

Transcript read_transcript(const std::string& path) {
  nlohmann::json j = read_json_file(path);
  if (j.is_object() && j.contains("words")) j = j["words"];
  if (!j.is_array()) throw InputError(fmt::format("{}: expected a list of words", path));
  Transcript t;
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& o = j[i];
    auto bad = [&](const std::string& key, const std::string& why) {
      return InputError(fmt::format("{}: [{}].{}: {}", path, i, key, why));
    };
    if (!o.is_object()) throw bad("", "expected an object");
    Word w;
    std::string speaker =
        o.contains("speaker") && o["speaker"].is_string() ? o["speaker"].get<std::string>() : "";
    if (speaker != "a" && speaker != "b")
      throw bad("speaker", fmt::format("expected a|b, got '{}'", speaker));
    w.speaker = speaker == "b";
    if (!o.contains("word") || !o["word"].is_string()) throw bad("word", "expected a string");
    w.word = o["word"].get<std::string>();
    for (const char* key : {"start", "end"}) {
      if (!o.contains(key) || !o[key].is_number()) throw bad(key, "expected a number (seconds)");
    }
    w.start = o["start"].get<double>();
    w.end = o["end"].get<double>();
    if (w.start < 0 || w.end < w.start)
      throw bad("end", fmt::format("needs 0 <= start <= end, got {} .. {}", w.start, w.end));
    t.words.push_back(w);
  }
  t.sort();
  return t;
}

void write_transcript(const std::string& path, const Transcript& t) {
  nlohmann::json j = nlohmann::json::array();
  for (const Word& w : t.words) {
    j.push_back(
        {{"speaker", w.speaker ? "b" : "a"}, {"word", w.word}, {"start", w.start}, {"end", w.end}});
  }
  write_file_atomic(path, j.dump(1) + "\n");
}

std::string transcript_text(const Transcript& t, double t0, double t1) {
  std::string out;
  std::vector<Word> words = t.between(t0, t1);
  for (size_t i = 0; i < words.size();) {
    size_t k = i;
    std::string text;
    while (k < words.size() && words[k].speaker == words[i].speaker) {
      if (!text.empty()) text += ' ';
      text += words[k].word;
      ++k;
    }
    const char who = words[i].speaker ? 'B' : 'A';
    if (t.from_voice_activity)
      out += fmt::format("{} speaks ({:.1f}-{:.1f} s)\n", who, words[i].start, words[k - 1].end);
    else
      out += fmt::format("{}: \"{}\" ({:.1f}-{:.1f} s)\n", who, text, words[i].start,
                         words[k - 1].end);
    i = k;
  }
  return out.empty() ? "(nobody speaks)\n" : out;
}

std::optional<double> find_trigger(const Transcript& t, const std::string& phrase, double from_s,
                                   double until_s) {
  std::vector<std::string> want = tokens(phrase);
  if (want.empty()) return std::nullopt;
  std::vector<Word> words = t.between(from_s, until_s);
  for (size_t n : {want.size(), size_t{1}}) {
    for (size_t i = 0; i + n <= words.size(); ++i) {
      bool match = true;
      for (size_t k = 0; k < n && match; ++k) match = normalise_word(words[i + k].word) == want[k];
      if (match) return words[i].start;
    }
  }
  return std::nullopt;
}

Transcript voice_activity_transcript(const Audio& audio_a, const Audio& audio_b) {
  Transcript t;
  t.from_voice_activity = true;
  const Audio* tracks[2] = {&audio_a, &audio_b};
  for (int p = 0; p < 2; ++p) {
    for (const auto& [s, e] : speech_segments(*tracks[p])) t.words.push_back({p, "<speech>", s, e});
  }
  t.sort();
  return t;
}

}  // namespace sa
