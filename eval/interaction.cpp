#include "eval/interaction.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "core/errors.h"
#include "data/motion/motion_ops.h"
#include "eval/intervals.h"

namespace sa::eval {
namespace {

Eigen::Vector3d joint_at(const std::vector<Eigen::Vector3d>& w, int joints, int f, int j) {
  return w[static_cast<size_t>(f) * joints + j];
}

// Per frame, the mean speed (m/s) of the upper-body joints relative to the root: gestures and
// posture without the walking.
Eigen::VectorXd upper_body_speed(const std::vector<Eigen::Vector3d>& w, int joints, int frames,
                                 const JointSets& js, double fps) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(std::max(0, frames - 1));
  if (js.upper.empty()) return x;
  for (int f = 0; f + 1 < frames; ++f) {
    double s = 0;
    for (int j : js.upper) {
      const Eigen::Vector3d a = joint_at(w, joints, f, j) - joint_at(w, joints, f, js.root);
      const Eigen::Vector3d b = joint_at(w, joints, f + 1, j) - joint_at(w, joints, f + 1, js.root);
      s += (b - a).norm();
    }
    x[f] = s * fps / js.upper.size();
  }
  return x;
}

// Per frame, the faster hand's speed (m/s) relative to the root.
std::vector<double> hand_speed(const std::vector<Eigen::Vector3d>& w, int joints, int frames,
                               const JointSets& js, double fps) {
  std::vector<double> x(static_cast<size_t>(std::max(0, frames - 1)), 0.0);
  for (int f = 0; f + 1 < frames; ++f) {
    for (int j : js.hand) {
      const Eigen::Vector3d a = joint_at(w, joints, f, j) - joint_at(w, joints, f, js.root);
      const Eigen::Vector3d b = joint_at(w, joints, f + 1, j) - joint_at(w, joints, f + 1, js.root);
      x[f] = std::max(x[f], (b - a).norm() * fps);
    }
  }
  return x;
}

}  // namespace

std::vector<double> detect_strokes(const std::vector<double>& speed, double fps,
                                   const InteractionOptions& o) {
  const int n = static_cast<int>(speed.size());
  const int apart = static_cast<int>(std::lround(o.stroke_apart_s * fps));
  std::vector<int> peaks;
  for (int f = 0; f < n; ++f)
    if (speed[f] >= o.stroke_min_speed_mps && (f == 0 || speed[f] >= speed[f - 1]) &&
        (f + 1 == n || speed[f] > speed[f + 1]))
      peaks.push_back(f);
  // The fastest first; a peak within `apart` frames of a faster one kept is part of its stroke.
  std::stable_sort(peaks.begin(), peaks.end(), [&](int a, int b) { return speed[a] > speed[b]; });
  std::vector<int> kept;
  for (int f : peaks) {
    bool near = false;
    for (int k : kept) near = near || std::abs(f - k) <= apart;
    if (!near) kept.push_back(f);
  }
  std::sort(kept.begin(), kept.end());
  std::vector<double> out;
  for (int f : kept) out.push_back(f / fps);
  return out;
}

double horizontal_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::abs(std::remainder(std::atan2(-a.z(), a.x()) - std::atan2(-b.z(), b.x()), 2 * M_PI));
}

std::vector<uint8_t> talking_frames(const std::vector<TimedSpan>& words, int speaker, int frames,
                                    double fps, double gap_s) {
  std::vector<uint8_t> out(std::max(0, frames), 0);
  double run_start = -1, run_end = -1;
  auto mark = [&](double from, double to) {
    const int a = std::max(0, static_cast<int>(std::floor(from * fps)));
    const int b = std::min(frames, static_cast<int>(std::ceil(to * fps)));
    for (int f = a; f < b; ++f) out[f] = 1;
  };
  std::vector<TimedSpan> own;
  for (const TimedSpan& w : words)
    if (w.speaker == speaker) own.push_back(w);
  std::sort(own.begin(), own.end(), [](auto& x, auto& y) { return x.start < y.start; });
  for (const TimedSpan& w : own) {
    if (run_end >= 0 && w.start - run_end < gap_s) {
      run_end = std::max(run_end, w.end);
      continue;
    }
    if (run_end >= 0) mark(run_start, run_end);
    run_start = w.start, run_end = w.end;
  }
  if (run_end >= 0) mark(run_start, run_end);
  return out;
}

std::vector<double> detect_nods(const std::vector<double>& pitch_deg, double fps,
                                const InteractionOptions& o) {
  const int n = static_cast<int>(pitch_deg.size());
  // A 0.1 s moving average against frame-to-frame noise.
  const int r = std::max(0, static_cast<int>(std::lround(0.05 * fps)));
  std::vector<double> h(n);
  for (int f = 0; f < n; ++f) {
    double s = 0;
    int c = 0;
    for (int k = std::max(0, f - r); k <= std::min(n - 1, f + r); ++k) s += pitch_deg[k], ++c;
    h[f] = s / c;
  }
  const int half_max = static_cast<int>(std::lround(fps / (2 * o.nod_min_hz)));
  const int half_min = std::max(1, static_cast<int>(std::lround(fps / (2 * o.nod_max_hz))));
  std::vector<double> out;
  double last_dip = -1e9;
  for (int f = 1; f + 1 < n; ++f) {
    if (!(h[f] >= h[f - 1] && h[f] > h[f + 1])) continue;  // the head at its lowest
    // The highest points (smallest pitch) within half a slow cycle on either side.
    int before = f, after = f;
    for (int k = std::max(0, f - half_max); k < f; ++k)
      if (h[k] < h[before]) before = k;
    for (int k = f + 1; k <= std::min(n - 1, f + half_max); ++k)
      if (h[k] < h[after]) after = k;
    if (h[f] - h[before] < o.nod_min_deg || h[f] - h[after] < o.nod_min_deg) continue;
    if (f - before < half_min || after - f < half_min) continue;
    // Each side's turning point within half a slow cycle: a low at the window's edge is a
    // slope that goes on (slower than nod_min_hz).
    if (f - before >= half_max || after - f >= half_max) continue;
    const double t = f / fps;
    if (t - last_dip >= 1.0 / o.nod_min_hz) out.push_back(before / fps);
    last_dip = t;
  }
  return out;
}

Recall nod_event_recall(const std::vector<double>& nods, const std::vector<double>& events,
                        double lo, double hi, double match_s, double shift) {
  Recall r;
  const double span = hi - lo;
  std::vector<double> moved;
  for (double t : nods) {
    if (t < lo || t >= hi) continue;
    moved.push_back(shift == 0 ? t : lo + std::fmod(t - lo + shift, span));
  }
  for (double e : events) {
    if (e < lo || e >= hi) continue;
    ++r.events;
    bool hit = false;
    for (double t : moved) hit = hit || std::abs(t - e) <= match_s;
    r.matched += hit;
  }
  return r;
}

std::vector<double> phrase_ends(const std::vector<uint8_t>& talking, double fps, double min_s) {
  std::vector<double> out;
  int run = 0;
  for (size_t f = 0; f <= talking.size(); ++f) {
    if (f < talking.size() && talking[f]) {
      ++run;
      continue;
    }
    if (run > 0 && run >= min_s * fps) out.push_back(f / fps);
    run = 0;
  }
  return out;
}

double correlation(const Eigen::VectorXd& a, int64_t from_a, const Eigen::VectorXd& b,
                   int64_t from_b, int64_t n) {
  if (n < 2 || from_a < 0 || from_b < 0 || from_a + n > a.size() || from_b + n > b.size())
    return 0.0;
  const Eigen::ArrayXd x = a.segment(from_a, n).array() - a.segment(from_a, n).mean();
  const Eigen::ArrayXd y = b.segment(from_b, n).array() - b.segment(from_b, n).mean();
  const double d = std::sqrt((x * x).sum() * (y * y).sum());
  return d > 1e-12 ? (x * y).sum() / d : 0.0;
}

namespace {

// One person's per-frame curves: the head's horizontal angle to the partner's head and its
// pitch (degrees), the nods found in the pitch (seconds), the upper body's speed, the strokes
// found in the hands' speed (seconds).
struct HeadCurves {
  std::vector<double> angle, pitch, nods, strokes;
  Eigen::VectorXd speed;
};

void head_curves(const InteractionInput& in, const JointSets& js,
                 const Eigen::Vector3d& forward_local, int frames, const InteractionOptions& o,
                 HeadCurves out[2]) {
  const double fps = in.motion[0]->fps;
  std::vector<Eigen::Vector3d> pos[2];
  std::vector<Eigen::Quaterniond> rot[2];
  int J[2];
  for (int p = 0; p < 2; ++p) {
    pos[p] = world_positions(*in.motion[p]);
    rot[p] = world_rotations(*in.motion[p]);
    J[p] = in.motion[p]->joints();
  }
  for (int p = 0; p < 2; ++p) {
    HeadCurves& c = out[p];
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d facing = rot[p][size_t(f) * J[p] + js.head] * forward_local;
      const Eigen::Vector3d to =
          joint_at(pos[1 - p], J[1 - p], f, js.head) - joint_at(pos[p], J[p], f, js.head);
      c.angle.push_back(horizontal_angle(facing, to) * 180 / M_PI);
      c.pitch.push_back(-std::asin(std::clamp(facing.normalized().y(), -1.0, 1.0)) * 180 / M_PI);
    }
    c.nods = detect_nods(c.pitch, fps, o);
    c.speed = upper_body_speed(pos[p], J[p], frames, js, fps);
    c.strokes = detect_strokes(hand_speed(pos[p], J[p], frames, js, fps), fps, o);
  }
}

// A clip's K - 1 speeds from frame s, B's shifted by `lag`, when B's lie in the session.
bool lag_fits(const Eigen::VectorXd& speed, int s, int lag, int K) {
  return s + lag >= 0 && s + lag + K - 1 <= speed.size();
}

// Imitation: the session's lag, the one at which the clips' correlations are highest on
// average (either person leading); false when no clip has room for any lag.
bool best_imitation_lag(const HeadCurves c[2], int frames, int K, double fps,
                        const InteractionOptions& o, int& best_lag) {
  const int lag_lo = static_cast<int>(std::lround(o.imitation_min_lag_s * fps)),
            lag_hi = static_cast<int>(std::lround(o.imitation_max_lag_s * fps));
  best_lag = 0;
  double best = -2;
  for (int sign : {1, -1}) {
    for (int l = lag_lo; l <= lag_hi; ++l) {
      const int lag = sign * l;
      double sum = 0;
      int count = 0;
      for (int s = 0; s + K <= frames; s += K) {
        if (!lag_fits(c[0].speed, s, lag, K)) continue;
        sum += correlation(c[0].speed, s, c[1].speed, s + lag, K - 1);
        ++count;
      }
      if (count && sum / count > best) best = sum / count, best_lag = lag;
    }
  }
  return best > -2;
}

struct Talking {
  const InteractionInput& in;
  bool operator()(int p, int f) const {
    return f >= 0 && f < static_cast<int>(in.talking[p].size()) && in.talking[p][f];
  }
};

// Gaze on the clip's listening frames (the partner talks, this one does not).
void score_gaze(InteractionClip& c, const HeadCurves h[2], const Talking& talking, int s, int K,
                const InteractionOptions& o) {
  int64_t listening = 0, hits = 0;
  double angle_sum = 0;
  for (int p = 0; p < 2; ++p) {
    for (int f = s; f < s + K; ++f) {
      if (!talking(1 - p, f) || talking(p, f)) continue;
      ++listening;
      hits += h[p].angle[f] <= o.gaze_within_deg;
      angle_sum += h[p].angle[f];
    }
  }
  if (listening) c.gaze = double(hits) / listening, c.gaze_angle = angle_sum / listening;
}

// Whether p listens at frame f: p does not talk, the partner talks within the last
// listen_hold_s or in the next nod_listen_after_s.
bool listening(const Talking& talking, int p, int f, double fps, const InteractionOptions& o) {
  if (talking(p, f)) return false;
  const int a = f - static_cast<int>(std::lround(o.listen_hold_s * fps)),
            b = f + static_cast<int>(std::lround(o.nod_listen_after_s * fps));
  for (int g = a; g <= b; ++g)
    if (talking(1 - p, g)) return true;
  return false;
}

// A recall and what the same nods shifted round the clip would match.
struct RecallWithChance {
  double recall = NAN, chance = NAN;
};

// `found`: each person's nods or strokes (seconds), an event matched by one within match_s.
RecallWithChance recall_with_chance(const std::vector<double>* const found[2],
                                    const std::vector<double> events[2], double lo, double hi,
                                    double match_s, const InteractionOptions& o) {
  Recall r;
  for (int p = 0; p < 2; ++p) {
    const Recall q = nod_event_recall(*found[p], events[p], lo, hi, match_s);
    r.events += q.events, r.matched += q.matched;
  }
  RecallWithChance out;
  if (r.events == 0) return out;
  out.recall = double(r.matched) / r.events;
  const double margin = 2 * match_s, span = hi - lo - 2 * margin;
  if (span < 0 || o.chance_shifts < 1) return out;
  double sum = 0;
  for (int i = 0; i < o.chance_shifts; ++i) {
    const double shift =
        margin + (o.chance_shifts > 1 ? span * i / (o.chance_shifts - 1) : span / 2);
    int matched = 0;
    for (int p = 0; p < 2; ++p)
      matched += nod_event_recall(*found[p], events[p], lo, hi, match_s, shift).matched;
    sum += double(matched) / r.events;
  }
  out.chance = sum / o.chance_shifts;
  return out;
}

// The clip's nods per listening minute.
void score_listening_nods(InteractionClip& c, const HeadCurves h[2], const Talking& talking, int s,
                          int K, double fps, const InteractionOptions& o) {
  int64_t frames = 0, nods = 0;
  for (int p = 0; p < 2; ++p) {
    for (int f = s; f < s + K; ++f) frames += listening(talking, p, f, fps, o);
    for (double t : h[p].nods) {
      const int f = static_cast<int>(std::lround(t * fps));
      nods += f >= s && f < s + K && listening(talking, p, f, fps, o);
    }
  }
  if (frames >= fps) c.listening_nod_rate = nods / (frames / fps / 60.0);
}

// The clip's nods: their rate, the share made while the partner talks, the corpus's events hit.
void score_nods(InteractionClip& c, const HeadCurves h[2], const Talking& talking,
                const std::vector<double> nod_events[2], int s, int K, double fps,
                const InteractionOptions& o) {
  int n_nods = 0, while_listening = 0;
  for (int p = 0; p < 2; ++p) {
    for (double t : h[p].nods) {
      if (t < s / fps || t >= (s + K) / fps) continue;
      ++n_nods;
      bool partner = false;
      const int a = static_cast<int>(std::floor((t - o.nod_listen_before_s) * fps)),
                b = static_cast<int>(std::ceil((t + o.nod_listen_after_s) * fps));
      for (int f = a; f <= b && !partner; ++f) partner = talking(1 - p, f);
      while_listening += partner;
    }
  }
  c.nod_rate = n_nods / 2.0 / (K / fps / 60.0);
  if (n_nods) c.nods_listening = double(while_listening) / n_nods;
  const double lo = s / fps, hi = (s + K) / fps;
  const std::vector<double>* const nods[2] = {&h[0].nods, &h[1].nods};
  const RecallWithChance events = recall_with_chance(nods, nod_events, lo, hi, o.nod_match_s, o);
  c.nod_recall = events.recall, c.nod_recall_chance = events.chance;
  // The partner's phrase ends, each as an event a match window after it.
  std::vector<double> after_phrase[2];
  for (int p = 0; p < 2; ++p)
    for (double e : phrase_ends(talking.in.talking[1 - p], fps, o.phrase_min_s))
      after_phrase[p].push_back(e + o.nod_match_s);
  const RecallWithChance phrases = recall_with_chance(nods, after_phrase, lo, hi, o.nod_match_s, o);
  c.phrase_recall = phrases.recall, c.phrase_recall_chance = phrases.chance;
  score_listening_nods(c, h, talking, s, K, fps, o);
}

}  // namespace

std::vector<InteractionClip> interaction_clips(const InteractionInput& in, const JointSets& js,
                                               const Eigen::Vector3d& forward_local,
                                               int clip_frames, const InteractionOptions& o) {
  const double fps = in.motion[0]->fps;
  const int frames = std::min(in.motion[0]->frames, in.motion[1]->frames);
  const int K = clip_frames;
  HeadCurves h[2];
  head_curves(in, js, forward_local, frames, o, h);
  int lag = 0;
  const bool has_lag = best_imitation_lag(h, frames, K, fps, o, lag);
  const Talking talking{in};
  std::vector<InteractionClip> out;
  for (int s = 0; s + K <= frames; s += K) {
    InteractionClip c;
    c.id = in.id + ":" + std::to_string(s);
    score_gaze(c, h, talking, s, K, o);
    score_nods(c, h, talking, in.nod_events, s, K, fps, o);
    const std::vector<double>* const strokes[2] = {&h[0].strokes, &h[1].strokes};
    const RecallWithChance mirrors =
        recall_with_chance(strokes, in.mirror_events, s / fps, (s + K) / fps, o.mirror_match_s, o);
    c.mirror_recall = mirrors.recall, c.mirror_recall_chance = mirrors.chance;
    if (has_lag && lag_fits(h[0].speed, s, lag, K)) {
      c.imitation = correlation(h[0].speed, s, h[1].speed, s + lag, K - 1);
      c.imitation_lag_s = lag / fps;
    }
    out.push_back(c);
  }
  return out;
}

nlohmann::json interaction_score(const std::vector<InteractionClip>& clips, int draws,
                                 uint64_t seed) {
  nlohmann::json j;
  auto add = [&](const char* name, double InteractionClip::*field) {
    std::vector<double> v;
    nlohmann::json per = nlohmann::json::array();
    for (const InteractionClip& c : clips) {
      const double x = c.*field;
      per.push_back(std::isnan(x) ? nlohmann::json() : nlohmann::json(x));
      if (!std::isnan(x)) v.push_back(x);
    }
    nlohmann::json e = {{"clips", v.size()}, {"per_clip", per}};
    if (v.empty()) {
      e["value"] = nullptr;
      e["ci95"] = nullptr;
      j[name] = e;
      return;
    }
    double mean = 0;
    for (double x : v) mean += x / v.size();
    e["value"] = mean;
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, v.size() - 1);
    std::vector<double> boot;
    for (int b = 0; b < draws; ++b) {
      double s = 0;
      for (size_t k = 0; k < v.size(); ++k) s += v[pick(rng)];
      boot.push_back(s / v.size());
    }
    e["ci95"] = v.size() < 2 ? nlohmann::json() : percentile_interval(boot);
    j[name] = e;
  };
  add("gaze_at_partner", &InteractionClip::gaze);
  add("gaze_angle_deg", &InteractionClip::gaze_angle);
  add("nod_rate_per_min", &InteractionClip::nod_rate);
  add("nods_while_listening", &InteractionClip::nods_listening);
  add("nod_recall", &InteractionClip::nod_recall);
  add("nod_recall_chance", &InteractionClip::nod_recall_chance);
  add("listening_nod_rate_per_min", &InteractionClip::listening_nod_rate);
  add("phrase_end_recall", &InteractionClip::phrase_recall);
  add("phrase_end_recall_chance", &InteractionClip::phrase_recall_chance);
  add("imitation", &InteractionClip::imitation);
  add("mirror_recall", &InteractionClip::mirror_recall);
  add("mirror_recall_chance", &InteractionClip::mirror_recall_chance);
  nlohmann::json lags = nlohmann::json::object();  // each session's
  for (const InteractionClip& c : clips)
    if (!std::isnan(c.imitation_lag_s)) lags[c.id.substr(0, c.id.rfind(':'))] = c.imitation_lag_s;
  j["imitation_lag_s"] = lags;
  return j;
}

namespace {

// The (start, end) of `person`'s events of `type` in a corpus events file (an event without an
// end ends where it starts).
std::vector<std::pair<double, double>> read_events(const std::string& path, const char* type,
                                                   int person) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::vector<std::pair<double, double>> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const char* who = person ? "b" : "a";
    for (const auto& e : j.at("events")) {
      if (e.at("type") != type || e.at("person") != who) continue;
      const double start = e.at("start").get<double>();
      out.emplace_back(start, e.contains("end") ? e.at("end").get<double>() : start);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return out;
}

}  // namespace

std::vector<double> read_nod_events(const std::string& path, int person) {
  std::vector<double> out;
  for (const auto& [start, end] : read_events(path, "nod", person)) out.push_back(start);
  return out;
}

std::vector<double> read_mirror_events(const std::string& path, int person) {
  std::vector<double> out;
  for (const auto& [start, end] : read_events(path, "mirror", person))
    out.push_back(0.5 * (start + end));
  return out;
}

void place_like(Motion& m, const Motion& ref, const Eigen::Vector3d& forward_local) {
  canonicalize(m, 0, forward_local);
  const Eigen::Vector3d& at = ref.root_positions[0];
  transform_motion(m, heading(ref, 0, forward_local), Eigen::Vector3d(at.x(), 0, at.z()));
}

nlohmann::json interaction_not_applicable() {
  const char* why = "needs both people's motion; no session of this system has it";
  nlohmann::json j = interaction_score({}, 0, 0);
  for (auto& [k, v] : j.items())
    if (v.is_object() && v.contains("value")) v["not_applicable"] = why;
  j["not_applicable"] = why;
  return j;
}

std::string interaction_markdown(const nlohmann::json& metrics) {
  auto cell = [](const nlohmann::json& m, const char* f) {
    if (m.contains("not_applicable")) return std::string("n/a");
    if (!m.contains("value") || !m["value"].is_number()) return std::string("–");
    std::string c = fmt::format(fmt::runtime(f), m["value"].get<double>());
    if (m["ci95"].is_array())
      c += fmt::format(fmt::runtime(std::string(" [") + f + ", " + f + "]"),
                       m["ci95"][0].get<double>(), m["ci95"][1].get<double>());
    return c;
  };
  std::string md =
      "## Interaction\n\nOn each person's listening frames (the partner talks, they do not), "
      "the share whose head faces within 20° of the partner's head, and the mean angle; nods "
      "(head-pitch dips at 1-3 Hz) per minute, per listening minute (the partner talks or did "
      "within 1 s, they do not), the share made while the partner talks; nod recall, the share "
      "of the corpus's nod events nodded at within 0.6 s, and phrase-end recall, the share of "
      "the partner's phrase ends (0.6 s of talk or more) nodded after within 1.2 s, each with "
      "(in brackets after it) what the same nods moved to other times of the clip match, the "
      "chance a nod rate alone gives; imitation, the two people's upper-body speeds correlated "
      "at the session's lag of 1-3 s; mirror recall, the share of the corpus's mirror events "
      "(a listener repeats the partner's stroke) with a stroke of the hands (a speed peak of "
      "0.5 m/s or more against the root) within 0.6 s of the event's middle, with its chance "
      "as the nods'. "
      "`real (unrelated pairs)`: each session's A with "
      "the next session's B, put where this session's B stood, and their own speech: what the "
      "metrics score without interaction.\n\n| system | gaze at partner ↑ | gaze angle ° | nods / "
      "min | nods / listening min | nods while listening ↑ | nod recall ↑ (chance) | "
      "phrase-end recall ↑ (chance) | imitation ↑ | mirror recall ↑ (chance) |\n| --- | --- | "
      "--- | --- | --- | --- | --- | --- | --- | --- |\n";
  auto with_chance = [&](const nlohmann::json& m, const nlohmann::json& chance) {
    std::string c = cell(m, "{:.2f}");
    if (chance.contains("value") && chance["value"].is_number())
      c += fmt::format(" ({:.2f})", chance["value"].get<double>());
    return c;
  };
  auto row = [&](const std::string& name, const nlohmann::json& i) {
    md += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", name,
        cell(i["gaze_at_partner"], "{:.2f}"), cell(i["gaze_angle_deg"], "{:.1f}"),
        cell(i["nod_rate_per_min"], "{:.1f}"), cell(i["listening_nod_rate_per_min"], "{:.1f}"),
        cell(i["nods_while_listening"], "{:.2f}"),
        with_chance(i["nod_recall"], i["nod_recall_chance"]),
        with_chance(i["phrase_end_recall"], i["phrase_end_recall_chance"]),
        cell(i["imitation"], "{:.2f}"), with_chance(i["mirror_recall"], i["mirror_recall_chance"]));
  };
  bool any = false;
  for (const auto& s : metrics["systems"]) {
    if (!s.contains("interaction")) continue;
    any = true;
    row(s["name"].get<std::string>(), s["interaction"]);
    if (s.contains("interaction_unrelated"))
      row(s["name"].get<std::string>() + " (unrelated pairs)", s["interaction_unrelated"]);
  }
  return any ? md + "\n" : std::string();
}

}  // namespace sa::eval
