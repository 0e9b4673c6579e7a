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
#include "data/motion/bvh.h"

namespace sa {
namespace {

constexpr int kFps = 30;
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

// Smooth 0 -> 1 -> 0 bump over [t0, t0 + len] (raised cosine), evaluated at t.
double bump(double t, double t0, double len) {
  if (t < t0 || t > t0 + len) return 0.0;
  return 0.5 - 0.5 * std::cos(2 * M_PI * (t - t0) / len);
}

Eigen::Quaterniond rxyz(double x_deg, double y_deg, double z_deg) {
  const double k = M_PI / 180;
  return Eigen::AngleAxisd(y_deg * k, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(x_deg * k, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(z_deg * k, Eigen::Vector3d::UnitZ());
}

struct PersonPlan {
  std::vector<double> strokes;                     // gesture stroke starts (s)
  std::vector<double> nods;                        // nod starts
  std::vector<double> beats;                       // head beats
  std::vector<std::pair<double, double>> glances;  // (start, yaw degrees)
  double step_at = -1;                             // a step toward the partner and back
  bool sit = false;
  double pace_phase = -1;  // >= 0: pacing toward the partner and back all session (walk)
};

Motion person_motion(const Skeleton& s, const PersonPlan& plan, double seconds,
                     double facing_yaw_deg, const Eigen::Vector3d& origin, uint64_t seed,
                     std::vector<int>& states) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 2 * M_PI);
  const double ph1 = u(rng), ph2 = u(rng), ph3 = u(rng);
  Motion m;
  m.skeleton = s;
  m.fps = kFps;
  m.frames = static_cast<int>(std::lround(seconds * kFps));
  const int J = s.size();
  auto idx = [&](const char* n) { return s.find(n); };
  const int spine = idx("Spine"), spine1 = idx("Spine1"), neck = idx("Neck"), head = idx("Head");
  const int arm[2] = {idx("LeftArm"), idx("RightArm")},
            fore[2] = {idx("LeftForeArm"), idx("RightForeArm")};
  const int upleg[2] = {idx("LeftUpLeg"), idx("RightUpLeg")},
            leg[2] = {idx("LeftLeg"), idx("RightLeg")};
  const Eigen::Vector3d forward(std::sin(facing_yaw_deg * M_PI / 180), 0,
                                std::cos(facing_yaw_deg * M_PI / 180));
  states.assign(m.frames, plan.sit ? 2 : 0);
  for (int f = 0; f < m.frames; ++f) {
    const double t = double(f) / kFps;
    std::vector<Eigen::Quaterniond> r(J, Eigen::Quaterniond::Identity());
    // Idle: breathing and sway in the spine, a slow head drift.
    double breathe = 1.5 * std::sin(2 * M_PI * 0.25 * t + ph1);
    double sway = 2.0 * std::sin(2 * M_PI * 0.13 * t + ph2);
    r[spine] = rxyz(breathe, 0, sway);
    r[spine1] = rxyz(0.5 * breathe, 1.5 * std::sin(2 * M_PI * 0.09 * t + ph3), 0);
    double head_pitch = 0, head_yaw = 3 * std::sin(2 * M_PI * 0.07 * t + ph1);
    for (double n : plan.nods)
      head_pitch += 10 * std::sin(2 * M_PI * 2.0 * std::max(0.0, t - n)) * bump(t, n, 1.0);
    for (double b : plan.beats) head_pitch += 4 * bump(t, b, 0.3);
    for (auto [g, yaw] : plan.glances) head_yaw += yaw * bump(t, g, 1.2);
    r[neck] = rxyz(0.4 * head_pitch, 0.4 * head_yaw, 0);
    r[head] = rxyz(0.6 * head_pitch, 0.6 * head_yaw, 0);
    // Arms: a slight bend at rest, gesture strokes alternating hands.
    double raise[2] = {0, 0};
    for (size_t k = 0; k < plan.strokes.size(); ++k) raise[k % 2] += bump(t, plan.strokes[k], 0.9);
    for (int h = 0; h < 2; ++h) {
      double a = std::min(1.0, raise[h]);
      r[arm[h]] = rxyz(-5 - 40 * a, 0, (h ? -1 : 1) * (4 + 6 * a));
      r[fore[h]] = rxyz(-15 - 55 * a, 0, 0);
    }
    Eigen::Vector3d root = origin + Eigen::Vector3d(0, s.offsets[0].y(), 0);
    if (plan.sit) {
      root.y() -= 0.45;
      for (int h = 0; h < 2; ++h) r[upleg[h]] = rxyz(-90, 0, 0), r[leg[h]] = rxyz(90, 0, 0);
    } else if (plan.pace_phase >= 0) {
      // A 3 s cycle: 0.3 m toward the partner over 1 s, a 0.5 s pause, back over 1 s, a pause.
      const double c = std::fmod(t + plan.pace_phase, 3.0);
      auto ease = [](double x) { return x * x * (3 - 2 * x); };
      double along = c < 1 ? ease(c) : c < 1.5 ? 1.0 : c < 2.5 ? 1 - ease(c - 1.5) : 0.0;
      root += 0.3 * along * forward;
      const bool moving = c < 1 || (c >= 1.5 && c < 2.5);
      if (moving) {
        double ph = 2 * M_PI * (c < 1 ? c : c - 1.5);
        for (int h = 0; h < 2; ++h) {
          double sgn = h ? -1 : 1;
          r[upleg[h]] = rxyz(-20 * sgn * std::sin(ph), 0, 0);
          r[leg[h]] = rxyz(15 * std::max(0.0, sgn * std::sin(ph)), 0, 0);
        }
        states[f] = 1;
      }
    } else if (plan.step_at >= 0) {
      // 0.25 m toward the partner over 1 s, back 3 s later; legs swing while moving.
      double out = std::clamp(t - plan.step_at, 0.0, 1.0),
             back = std::clamp(t - plan.step_at - 3.0, 0.0, 1.0);
      double ease = [](double x) { return x * x * (3 - 2 * x); }(out) -
                    [](double x) { return x * x * (3 - 2 * x); }(back);
      root += 0.25 * ease * forward;
      bool moving = (t > plan.step_at && t < plan.step_at + 1) ||
                    (t > plan.step_at + 3 && t < plan.step_at + 4);
      if (moving) {
        double ph = 2 * M_PI * 1.0 * (t - plan.step_at);
        for (int h = 0; h < 2; ++h) {
          double sgn = h ? -1 : 1;
          r[upleg[h]] = rxyz(-20 * sgn * std::sin(ph), 0, 0);
          r[leg[h]] = rxyz(15 * std::max(0.0, sgn * std::sin(ph)), 0, 0);
        }
        states[f] = 1;
      }
    }
    r[0] = rxyz(0, facing_yaw_deg, 0);
    m.root_positions.push_back(root);
    for (int j = 0; j < J; ++j) m.rotations.push_back(r[j].normalized());
  }
  return m;
}

void write_states(const std::string& path, const std::vector<int>& states) {
  const char* names[] = {"stand", "walk", "sit"};
  std::string csv = "frame,state\n";
  for (size_t f = 0; f < states.size(); ++f)
    if (f == 0 || states[f] != states[f - 1]) csv += fmt::format("{},{}\n", f, names[states[f]]);
  write_file_atomic(path, csv);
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
    std::uniform_real_distribution<double> u(0, 1);
    const auto& script = scripts()[si % scripts().size()];
    const size_t total = static_cast<size_t>(o.seconds * kRate);
    std::vector<float> track[2] = {std::vector<float>(total, 0.0f),
                                   std::vector<float>(total, 0.0f)};
    std::vector<TimedWord> words;
    double t = 0.6;
    for (size_t li = 0; t < o.seconds - 1.0; ++li) {
      const Line& line = script[li % script.size()];
      const int p = line.speaker;
      std::vector<std::string> ws = split_words(line.text);
      const double line_start = t;
      for (const std::string& w : ws) {
        const std::vector<float>& audio = voices[p].say(w);
        const size_t at = static_cast<size_t>(t * kRate);
        if (at + audio.size() >= total) break;
        std::copy(audio.begin(), audio.end(), track[p].begin() + at);
        words.push_back({p, w, t, t + double(audio.size()) / kRate, false});
        t += double(audio.size()) / kRate + 0.05;
      }
      // The listener's backchannel in the middle of a long line.
      if (ws.size() >= 7 && u(rng) < 0.6) {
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
    // Behaviour plans from the words.
    PersonPlan plan[2];
    double last_stroke[2] = {-9, -9};
    for (const TimedWord& w : words) {
      const int p = w.speaker;
      if (w.backchannel) {
        plan[p].nods.push_back(w.start);
        continue;
      }
      if (w.word.size() >= 5 && w.start - last_stroke[p] > 0.8) {
        plan[p].strokes.push_back(std::max(0.0, w.start - 0.3));
        last_stroke[p] = w.start;
      } else {
        plan[p].beats.push_back(w.start);
      }
      if (affirming(w.word)) plan[1 - p].nods.push_back(w.start + 0.2);
    }
    for (size_t i = 1; i < words.size(); ++i) {  // a glance away at some line starts
      if (words[i].speaker != words[i - 1].speaker && !words[i].backchannel && u(rng) < 0.35)
        plan[words[i].speaker].glances.push_back({words[i].start, u(rng) < 0.5 ? 20.0 : -20.0});
    }
    const bool sit = si % 4 == 3, pace = si % 4 == 1;
    for (int p = 0; p < 2; ++p) {
      plan[p].sit = sit;
      if (pace) plan[p].pace_phase = 3 * u(rng);
      if (!sit && !pace && u(rng) < 0.5 && o.seconds > 12)
        plan[p].step_at = 3 + u(rng) * (o.seconds - 9);
    }
    // A at the origin facing +Z, B in front facing back.
    const std::string id = fmt::format("s{:02}", si);
    SessionEntry entry;
    entry.id = id;
    for (int p = 0; p < 2; ++p) {
      std::vector<int> states;
      Motion m = person_motion(skeleton, plan[p], o.seconds, p ? 180.0 : 0.0,
                               p ? Eigen::Vector3d(0, 0, o.distance) : Eigen::Vector3d::Zero(),
                               o.seed * 7919 + si * 2 + p, states);
      const char* who = p ? "b" : "a";
      const std::string base = fmt::format("{}/{}_{}", dir, id, who);
      write_bvh(base + ".bvh", motion_to_bvh(m, parse_euler_order("ZXY")));
      Audio a;
      a.sample_rate = kRate;
      a.samples = track[p];
      write_wav(base + ".wav", a);
      write_states(base + "_states.csv", states);
      PersonEntry pe;
      pe.bvh = base + ".bvh";
      pe.audio = base + ".wav";
      pe.states = base + "_states.csv";
      entry.people.push_back(pe);
    }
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
