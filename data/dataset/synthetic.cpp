#include "data/dataset/synthetic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/progress.h"
#include "data/audio/audio_io.h"
#include "data/dataset/manifest.h"
#include "data/dataset/synthetic_motion.h"
#include "data/motion/bvh.h"

namespace sa {
namespace {

using synthetic::person_motion;
using synthetic::PersonPlan;
using synthetic::Stroke;

using synthetic::kFps;
constexpr int kRate = 16000;

// Dialogue scripts (our own lines): speaker 0 = A, 1 = B.
struct Line {
  int speaker;
  const char* text;
};
const std::vector<std::vector<Line>>& scripts() {
  static const std::vector<std::vector<Line>> s = {
      {{0, "hey there I finally tried that little coffee place downtown"},
       {1, "oh really what did you think of it"},
       {0, "honestly it was wonderful the pastries were amazing"},
       {1, "I knew you would love it we should go together this weekend"},
       {0, "yes absolutely and we can bring the whole gang"},
       {1, "great idea I will message everyone tonight"}},
      {{0, "thank you for coming in today please have a seat"},
       {1, "thank you I am glad to be here"},
       {0, "tell me about your last project and your role in it"},
       {1, "I led a small team that rebuilt our scheduling system"},
       {0, "that sounds important what was the hardest part"},
       {1, "keeping everyone aligned while the requirements kept changing"}},
      {{0, "look at this map the trail goes all the way over the ridge"},
       {1, "wow that is really far do you think we can make it"},
       {0, "sure if we start early and keep a steady pace"},
       {1, "okay but I am bringing extra water this time"},
       {0, "right good plan it gets hot up there"},
       {1, "exactly last time was terrible"}},
      {{0, "I am sorry about yesterday I should have called you"},
       {1, "it is okay I understand you were busy"},
       {0, "still I promise it will not happen again"},
       {1, "thanks that means a lot to me"},
       {0, "let me make it up to you with dinner"},
       {1, "I would like that very much"}},
  };
  return s;
}

const char* kBackchannels[] = {"mhm", "yeah", "right", "okay"};
const char* kAffirming[] = {"yes",   "yeah", "really",     "right",      "exactly", "love",
                            "great", "sure", "absolutely", "wonderful",  "amazing", "thanks",
                            "sorry", "okay", "glad",       "understand", "promise", "wow"};

bool affirming(const std::string& w) {
  return std::find(std::begin(kAffirming), std::end(kAffirming), w) != std::end(kAffirming);
}

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> out;
  std::string w;
  for (char c : text + " ") {
    if (c == ' ') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  return out;
}

// One word spoken by espeak-ng, leading and trailing silence trimmed (cached per voice).
class Voice {
 public:
  Voice(std::string voice, int wpm, std::string tmp)
      : voice_(std::move(voice)), wpm_(wpm), tmp_(std::move(tmp)) {}
  const std::vector<float>& say(const std::string& word) {
    auto it = cache_.find(word);
    if (it != cache_.end()) return it->second;
    const std::string wav = fmt::format("{}/{}_{}.wav", tmp_, voice_, word);
    std::string cmd =
        fmt::format("espeak-ng -v {} -s {} -w '{}' '{}' 2>/dev/null", voice_, wpm_, wav, word);
    if (std::system(cmd.c_str()) != 0)
      throw InputError(
          fmt::format("synthetic corpus: espeak-ng failed for '{}' (is espeak-ng installed? "
                      "scripts/setup.sh installs it)",
                      word));
    Audio a = resample_audio(read_audio(wav), kRate);
    std::filesystem::remove(wav);
    size_t lo = 0, hi = a.samples.size();
    while (lo < hi && std::abs(a.samples[lo]) < 0.01f) ++lo;
    while (hi > lo && std::abs(a.samples[hi - 1]) < 0.01f) --hi;
    return cache_[word] = std::vector<float>(a.samples.begin() + lo, a.samples.begin() + hi);
  }

 private:
  std::string voice_;
  int wpm_;
  std::string tmp_;
  std::map<std::string, std::vector<float>> cache_;
};

struct TimedWord {
  int speaker;
  std::string word;
  double start, end;
  bool backchannel;
};

struct LineSpan {
  int speaker;
  double start, end;
};

// Where the two people stand: a formation per session (by index, so that every motion state
// meets every formation and the quickstart's stratified test split holds all three), A at the
// origin facing +Z.
struct Layout {
  std::string formation;
  Eigen::Vector3d at[2];
  double yaw_deg[2];
  double bearing_deg[2];  // the partner's direction from each body's forward (+: to the left)
  bool mirroring = false;
};

Layout layout_of(int session, double distance) {
  // Per session of twelve: standing s0 s2 s4 s6 s8 s10, walking s1 s5 s9, sitting s3 s7 s11.
  static const char kFormation[] = "FFSLLSSSFLLF";  // F face to face, L L-shaped, S side by side
  static const bool kMirror[] = {false, true,  false, true,  true,  false,
                                 true,  false, true,  false, false, true};
  Layout l;
  const char f = kFormation[session % 12];
  l.mirroring = kMirror[session % 12];
  l.at[0] = Eigen::Vector3d::Zero();
  l.yaw_deg[0] = 0;
  if (f == 'F') {
    l.formation = "face_to_face";
    l.at[1] = Eigen::Vector3d(0, 0, distance);
    l.yaw_deg[1] = 180;
  } else if (f == 'L') {
    l.formation = "l_shaped";  // B ahead on A's left, facing across A's front
    l.at[1] = Eigen::Vector3d(distance / std::sqrt(2.0), 0, distance / std::sqrt(2.0));
    l.yaw_deg[1] = -90;
  } else {
    l.formation = "side_by_side";  // B on A's left, both facing +Z
    l.at[1] = Eigen::Vector3d(distance, 0, 0);
    l.yaw_deg[1] = 0;
  }
  for (int p = 0; p < 2; ++p) {
    const Eigen::Vector3d d = l.at[1 - p] - l.at[p];
    l.bearing_deg[p] = std::remainder(std::atan2(d.x(), d.z()) * 180 / M_PI - l.yaw_deg[p], 360.0);
  }
  return l;
}

// Both people's behaviour from the words and the layout, and the interaction events that
// result (the corpus's ground truth, eval/README.md "Interaction"): the listener turns toward
// the speaker 0.3-0.7 s after each line starts (gaze), nods at their own backchannels, at the
// speaker's affirming words and at some line ends (nod), and in mirroring sessions repeats the
// speaker's strokes with the other hand 1-3 s later (mirror); the speaker glances away at some
// line starts (turn).
// The session's events as they are planned (sNN_events.json).
struct EventLog {
  nlohmann::json list = nlohmann::json::array();
  nlohmann::json& add(const char* type, int p, double start, double end) {
    list.push_back({{"type", type}, {"person", p ? "b" : "a"}, {"start", start}, {"end", end}});
    return list.back();
  }
};

// Mirroring sessions: the listener repeats the speaker's strokes with the other hand `lag`
// seconds later (one lag a session), only while listening.
void plan_mirrors(const std::vector<TimedWord>& words, double seconds, double lag,
                  PersonPlan plan[2], EventLog& events) {
  for (int p = 0; p < 2; ++p) {
    for (const Stroke& k : std::vector<Stroke>(plan[p].strokes)) {
      if (k.amplitude < 1.0) continue;  // a mirror of a mirror
      const double at = k.start + lag;
      bool speaking = false;  // the partner mirrors only while listening
      for (const TimedWord& w : words)
        speaking =
            speaking || (w.speaker == 1 - p && !w.backchannel && w.end > at && w.start < at + 0.9);
      if (speaking || at + 0.9 > seconds) continue;
      plan[1 - p].strokes.push_back({at, 1 - k.hand, 0.6});
      auto& e = events.add("mirror", 1 - p, at, at + 0.9);
      e["lag_s"] = lag;
      e["of"] = k.start;
    }
  }
}

// The session's record beside its events: the formation, the listener's rules, the people's
// places.
nlohmann::json session_record(const Layout& layout, const SyntheticOptions& o,
                              nlohmann::json events) {
  nlohmann::json people = nlohmann::json::object();
  for (int p = 0; p < 2; ++p)
    people[p ? "b" : "a"] = {{"x", layout.at[p].x()},
                             {"z", layout.at[p].z()},
                             {"yaw_deg", layout.yaw_deg[p]},
                             {"partner_bearing_deg", layout.bearing_deg[p]}};
  return {{"formation", layout.formation},
          {"mirroring", layout.mirroring},
          {"listener",
           {{"cue", o.listener_cue},
            {"nod_delay_s", o.nod_delay_s},
            {"nod_probability", o.nod_probability},
            {"nod_deg", o.nod_deg},
            {"nod_hz", o.nod_hz},
            {"nod_seconds", o.nod_seconds},
            {"gaze_latency_s", o.gaze_latency_s},
            {"gaze_jitter_s", o.gaze_jitter_s},
            {"mirror_sessions", o.mirror_sessions},
            {"mirror_lag_s", o.mirror_lag_s}}},
          {"people", people},
          {"events", std::move(events)}};
}

nlohmann::json plan_session(int session, const std::vector<TimedWord>& words,
                            const std::vector<LineSpan>& lines,
                            const std::vector<LineSpan>& phrases, const Layout& layout,
                            const SyntheticOptions& o, std::mt19937_64& rng, PersonPlan plan[2]) {
  const double seconds = o.seconds;
  const bool by_pause = o.listener_cue == "pause";
  std::uniform_real_distribution<double> u(0, 1);
  EventLog events;
  auto nod = [&](int p, double at, const char* cue) {
    for (double n : plan[p].nods)
      if (std::abs(n - at) < o.nod_seconds) return;  // one nod at a time
    plan[p].nods.push_back(at);
    events.add("nod", p, at, at + o.nod_seconds)["cue"] = cue;
  };
  int stroke_count[2] = {0, 0};
  double last_stroke[2] = {-9, -9};
  for (const TimedWord& w : words) {
    const int p = w.speaker;
    if (w.backchannel) {
      nod(p, w.start, "backchannel");
      continue;
    }
    if (w.word.size() >= 5 && w.start - last_stroke[p] > 0.8) {
      plan[p].strokes.push_back({std::max(0.0, w.start - 0.3), stroke_count[p]++ % 2, 1.0});
      last_stroke[p] = w.start;
    } else {
      plan[p].beats.push_back(w.start);
    }
    if (!by_pause && affirming(w.word)) nod(1 - p, w.start + 0.2, "affirming");
  }
  for (const LineSpan& ph : phrases)
    if (by_pause && u(rng) < o.nod_probability)
      nod(1 - ph.speaker, ph.end + o.nod_delay_s, "pause");
  for (size_t i = 0; i < lines.size(); ++i) {
    const LineSpan& l = lines[i];
    const int listener = 1 - l.speaker;
    const double from = l.start + o.gaze_latency_s + o.gaze_jitter_s * u(rng);
    plan[listener].attending.push_back({from, l.end + 0.3});
    events.add("gaze", listener, from, l.end + 0.3);
    if (!by_pause && u(rng) < 0.5) nod(listener, l.end + 0.1, "phrase_end");
    if (i > 0 && lines[i - 1].speaker != l.speaker && u(rng) < 0.35) {  // a glance away
      const double yaw = u(rng) < 0.5 ? 20.0 : -20.0;
      plan[l.speaker].glances.push_back({l.start, yaw});
      events.add("turn", l.speaker, l.start, l.start + 1.2)["yaw_deg"] = yaw;
    }
  }
  if (layout.mirroring) {
    const double drawn = 1.0 + 2.0 * u(rng);  // drawn either way: the other draws stay the same
    plan_mirrors(words, seconds, o.mirror_lag_s > 0 ? o.mirror_lag_s : drawn, plan, events);
  }
  const bool sit = session % 4 == 3, pace = session % 4 == 1;
  for (int p = 0; p < 2; ++p) {
    plan[p].nod_deg = o.nod_deg, plan[p].nod_hz = o.nod_hz, plan[p].nod_seconds = o.nod_seconds;
    plan[p].sit = sit;
    plan[p].partner_bearing_deg = layout.bearing_deg[p];
    if (pace) plan[p].pace_phase = 3 * u(rng);
    if (!sit && !pace && u(rng) < 0.5 && seconds > 12) plan[p].step_at = 3 + u(rng) * (seconds - 9);
  }
  std::sort(events.list.begin(), events.list.end(),
            [](const nlohmann::json& a, const nlohmann::json& b) {
              return a["start"].get<double>() < b["start"].get<double>();
            });
  return session_record(layout, o, std::move(events.list));
}

void write_states(const std::string& path, const std::vector<int>& states) {
  const char* names[] = {"stand", "walk", "sit"};
  std::string csv = "frame,state\n";
  for (size_t f = 0; f < states.size(); ++f)
    if (f == 0 || states[f] != states[f - 1]) csv += fmt::format("{},{}\n", f, names[states[f]]);
  write_file_atomic(path, csv);
}

// A session's speech: the script's lines spoken word by word in turn until the session is
// full, each person's own track, the word timings, the lines and the phrases (a pause corpus's
// long line pauses once, after its middle word); in a word corpus the listener says a
// backchannel in the middle of a long line.
struct SpokenSession {
  std::vector<float> track[2];
  std::vector<TimedWord> words;  // by start
  std::vector<LineSpan> lines, phrases;
};

SpokenSession speak_session(const std::vector<Line>& script, Voice voices[2],
                            const SyntheticOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  SpokenSession sp;
  std::vector<float>(&track)[2] = sp.track;
  std::vector<TimedWord>& words = sp.words;
  std::vector<LineSpan>&lines = sp.lines, &phrases = sp.phrases;
  const size_t total = static_cast<size_t>(o.seconds * kRate);
  track[0].assign(total, 0.0f);
  track[1].assign(total, 0.0f);
  const bool by_pause = o.listener_cue == "pause";
  double t = 0.6;
  for (size_t li = 0; t < o.seconds - 1.0; ++li) {
    const Line& line = script[li % script.size()];
    const int p = line.speaker;
    std::vector<std::string> ws = split_words(line.text);
    const double line_start = t;
    // A pause corpus's long line pauses once, after its middle word: two phrases.
    const size_t split = by_pause && ws.size() >= 6 ? ws.size() / 2 : ws.size();
    double phrase_start = t;
    for (size_t wi = 0; wi < ws.size(); ++wi) {
      const std::string& w = ws[wi];
      const std::vector<float>& audio = voices[p].say(w);
      const size_t at = static_cast<size_t>(t * kRate);
      if (at + audio.size() >= total) break;
      std::copy(audio.begin(), audio.end(), track[p].begin() + at);
      words.push_back({p, w, t, t + double(audio.size()) / kRate, false});
      t += double(audio.size()) / kRate + 0.05;
      if (wi + 1 == split && split < ws.size()) {
        phrases.push_back({p, phrase_start, t - 0.05});
        t += 0.35 + 0.2 * u(rng);  // the pause
        phrase_start = t;
      }
    }
    if (t > line_start) lines.push_back({p, line_start, t - 0.05});
    if (t > phrase_start) phrases.push_back({p, phrase_start, t - 0.05});
    // The listener's backchannel in the middle of a long line.
    if (!by_pause && ws.size() >= 7 && u(rng) < 0.6) {
      const char* bc = kBackchannels[static_cast<int>(u(rng) * 4) % 4];
      const std::vector<float>& audio = voices[1 - p].say(bc);
      double bt = 0.5 * (line_start + t);
      size_t at = static_cast<size_t>(bt * kRate);
      if (at + audio.size() < total) {
        std::copy(audio.begin(), audio.end(), track[1 - p].begin() + at);
        words.push_back({1 - p, bc, bt, bt + double(audio.size()) / kRate, true});
      }
    }
    t += 0.45 + 0.3 * u(rng);  // the turn gap
  }
  std::sort(words.begin(), words.end(),
            [](const auto& a, const auto& b) { return a.start < b.start; });
  return sp;
}

// One person's files (BVH, WAV, states) and their manifest entry.
PersonEntry write_person(const std::string& base, const Skeleton& skeleton, const PersonPlan& plan,
                         const SyntheticOptions& o, const Layout& layout, int session, int p,
                         const std::vector<float>& track) {
  std::vector<int> states;
  Motion m = person_motion(skeleton, plan, o.seconds, layout.yaw_deg[p], layout.at[p],
                           o.seed * 7919 + session * 2 + p, states);
  write_bvh(base + ".bvh", motion_to_bvh(m, parse_euler_order("ZXY")));
  Audio a;
  a.sample_rate = kRate;
  a.samples = track;
  write_wav(base + ".wav", a);
  write_states(base + "_states.csv", states);
  PersonEntry pe;
  pe.bvh = base + ".bvh";
  pe.audio = base + ".wav";
  pe.states = base + "_states.csv";
  return pe;
}

}  // namespace

Skeleton synthetic_skeleton() {
  Skeleton s;
  auto add = [&](const std::string& name, int parent, double x, double y, double z) {
    s.names.push_back(name);
    s.parents.push_back(parent);
    s.offsets.emplace_back(x, y, z);
    s.end_sites.emplace_back();
    return s.size() - 1;
  };
  int hips = add("Hips", -1, 0, 0.95, 0);
  int spine = add("Spine", hips, 0, 0.10, 0);
  int spine1 = add("Spine1", spine, 0, 0.15, 0);
  int neck = add("Neck", spine1, 0, 0.22, 0);
  int head = add("Head", neck, 0, 0.10, 0);
  s.end_sites[head] = Eigen::Vector3d(0, 0.15, 0.02);
  for (int side = 0; side < 2; ++side) {
    const double x = side ? -1 : 1;
    const std::string p = side ? "Right" : "Left";
    int sh = add(p + "Shoulder", spine1, 0.04 * x, 0.18, 0);
    int arm = add(p + "Arm", sh, 0.14 * x, 0, 0);
    int fore = add(p + "ForeArm", arm, 0, -0.28, 0);
    int hand = add(p + "Hand", fore, 0, -0.26, 0);
    s.end_sites[hand] = Eigen::Vector3d(0, -0.08, 0);
  }
  for (int side = 0; side < 2; ++side) {
    const double x = side ? -1 : 1;
    const std::string p = side ? "Right" : "Left";
    int up = add(p + "UpLeg", hips, 0.09 * x, -0.05, 0);
    int leg = add(p + "Leg", up, 0, -0.42, 0);
    int foot = add(p + "Foot", leg, 0, -0.42, 0);
    int toe = add(p + "ToeBase", foot, 0, -0.05, 0.12);
    s.end_sites[toe] = Eigen::Vector3d(0, 0, 0.05);
  }
  return s;
}

std::string write_synthetic_corpus(const std::string& dir, const SyntheticOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string tmp = dir + "/.espeak";
  fs::create_directories(tmp);
  Voice voices[2] = {Voice(o.voice_a, o.words_per_minute, tmp),
                     Voice(o.voice_b, o.words_per_minute, tmp)};
  const Skeleton skeleton = synthetic_skeleton();
  Manifest manifest;
  manifest.name = "synthetic";
  manifest.length_unit = "m";
  Progress progress("synthetic corpus", o.sessions, "sessions");
  for (int si = 0; si < o.sessions; ++si) {
    std::mt19937_64 rng(o.seed * 1000003 + si);
    const auto& script = scripts()[si % scripts().size()];
    SpokenSession sp = speak_session(script, voices, o, rng);
    const std::vector<TimedWord>& words = sp.words;
    Layout layout = layout_of(si, o.distance);
    if (o.mirror_sessions != "some") layout.mirroring = o.mirror_sessions == "all";
    PersonPlan plan[2];
    nlohmann::json events = plan_session(si, words, sp.lines, sp.phrases, layout, o, rng, plan);
    const std::string id = fmt::format("s{:02}", si);
    SessionEntry entry;
    entry.id = id;
    for (int p = 0; p < 2; ++p)
      entry.people.push_back(write_person(fmt::format("{}/{}_{}", dir, id, p ? "b" : "a"), skeleton,
                                          plan[p], o, layout, si, p, sp.track[p]));
    entry.events = fmt::format("{}/{}_events.json", dir, id);
    write_file_atomic(entry.events, events.dump(1) + "\n");
    nlohmann::json wj = nlohmann::json::array();
    for (const TimedWord& w : words)
      wj.push_back({{"speaker", w.speaker ? "b" : "a"},
                    {"word", w.word},
                    {"start", w.start},
                    {"end", w.end}});
    entry.transcript = fmt::format("{}/{}_words.json", dir, id);
    write_file_atomic(entry.transcript, wj.dump(1) + "\n");
    manifest.sessions.push_back(entry);
    progress.advance(1, fmt::format("{}: {} words", id, words.size()));
  }
  fs::remove_all(tmp);
  const std::string path = dir + "/manifest.yaml";
  write_manifest(path, manifest);
  return path;
}

}  // namespace sa
