#include "eval/evaluate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/audio/audio_io.h"
#include "data/audio/mel_features.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/manifest.h"
#include "data/dataset/motion_file.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "data/motion/head_axis.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "eval/breakdown.h"
#include "eval/clip_scores.h"
#include "eval/constraint_errors.h"
#include "eval/fgd.h"
#include "eval/frechet.h"
#include "eval/genea.h"
#include "eval/gesture_peaks.h"
#include "eval/interaction.h"
#include "eval/intervals.h"
#include "eval/metric_names.h"
#include "eval/metrics.h"
#include "eval/metrics_markdown.h"
#include "scene/conversation.h"
#include "scene/transcript.h"

namespace sa::eval {
namespace {

namespace fs = std::filesystem;

struct Session {
  std::string id;
  bool has[2] = {};  // which people have motion (Photoreal: the recorded person only)
  Motion motion[2];
  std::vector<double> onsets[2];         // seconds, each person's own track
  std::vector<uint8_t> talking[2];       // per frame, from the transcript (else voice activity)
  std::vector<double> nod_events[2];     // the corpus's (the manifest's `events`), else empty
  std::vector<double> mirror_events[2];  // the same
};

// The session's speech and corpus events for the interaction metrics (eval/interaction.h).
void read_speech(Session& s, const SessionEntry& e, double fps) {
  const Transcript t = e.transcript.empty()
                           ? voice_activity_transcript(read_audio(e.people[0].track()),
                                                       read_audio(e.people[1].track()))
                           : read_transcript(e.transcript);
  std::vector<TimedSpan> words;
  for (const Word& w : t.words) words.push_back({w.speaker, w.start, w.end});
  const int frames = std::max(s.motion[0].frames, s.motion[1].frames);
  for (int p = 0; p < 2; ++p) {
    s.talking[p] = talking_frames(words, p, frames, fps, InteractionOptions().speech_gap_s);
    if (e.events.empty()) continue;
    s.nod_events[p] = read_nod_events(e.events, p);
    s.mirror_events[p] = read_mirror_events(e.events, p);
  }
}

// The interaction metrics' input: motion `a` and `b` with session `s`'s speech and events.
InteractionInput interaction_input(const Session& s, const Motion& a, const Motion& b) {
  InteractionInput in;
  in.id = s.id;
  in.motion[0] = &a, in.motion[1] = &b;
  for (int p = 0; p < 2; ++p) {
    in.talking[p] = s.talking[p];
    in.nod_events[p] = s.nod_events[p], in.mirror_events[p] = s.mirror_events[p];
  }
  return in;
}

double total_bone_length(const Skeleton& s) {
  double sum = 0;
  for (int j = 1; j < s.size(); ++j) sum += s.offsets[j].norm();
  return sum;
}

std::vector<double> onsets_of(const AudioTrack& track, const BeatAlignOptions& o) {
  Audio a = resample_audio(read_audio(track), 16000);
  FeatureMatrix f = mel_features_at_hop(a);
  std::vector<double> strength(f.rows());
  for (int64_t r = 0; r < f.rows(); ++r) strength[r] = f(r, f.cols() - 1);
  return audio_onsets(strength, 100.0, o);
}

}  // namespace

double metres_per_length_unit(const std::string& unit) {
  static const std::map<std::string, double> units = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"inch", 0.0254}, {"dm", 0.1}, {"ft", 0.3048}};
  auto it = units.find(unit);
  if (it == units.end())
    throw InputError("evaluate: --length-unit: '" + unit + "' is none of m, cm, mm, inch, dm, ft");
  return it->second;
}

std::pair<std::string, double> infer_length_unit(const Skeleton& skeleton,
                                                 const Skeleton& reference) {
  const double file = total_bone_length(skeleton), ref = total_bone_length(reference);
  std::pair<std::string, double> best{"m", 1.0};
  double best_error = 1e300;
  for (const char* u : {"m", "cm", "mm", "inch", "dm", "ft"}) {
    const double scale = metres_per_length_unit(u);
    const double error = file > 0 && ref > 0 ? std::abs(std::log(file * scale / ref)) : 0.0;
    if (error < best_error) best_error = error, best = {u, scale};
  }
  return best;
}

namespace {

// What every step of evaluate shares: the test split's skeleton, joint sets, the FGD extractor.
struct Scoring {
  Scoring(const Config& c, const ClipStore& store)
      : config(c),
        rig(store_rig(store.meta())),
        skeleton(rig.skeleton),
        forward(skeleton_forward(skeleton, find_mirror_pairs(skeleton, c.data.mirror_pairs))),
        js(joint_sets(skeleton, c.data.mirror_pairs)),
        head_axis(neutral_head_axis(skeleton, js.head, store.motion_mean(), forward)),
        groups(joint_groups(skeleton, js)),
        fgd(fgd_extractor_path(c)),
        fps(c.data.fps),
        clip{c, js, fgd, forward} {
    beats.sigma_s = c.eval.beat_sigma_s;
  }
  const Config& config;
  const FeatureRig rig;
  const Skeleton skeleton;
  const Eigen::Vector3d forward;
  const JointSets js;
  // The head's facing in its own frame on the train split's mean pose, as the director steers
  // it (data/motion/head_axis.h): the gaze angle, gaze at the partner and nods read it.
  const Eigen::Vector3d head_axis;
  const JointGroups groups;
  const FgdExtractor fgd;
  const double fps;
  BeatAlignOptions beats;
  const ClipContext clip;
};

void check_length_units(const std::vector<std::string>& dirs,
                        const std::vector<std::string>& units) {
  if (!units.empty() && units.size() != 1 && units.size() != dirs.size()) {
    throw UsageError(fmt::format(
        "evaluate: {} --length-unit for {} --generated folders (give one, or one per folder)",
        units.size(), dirs.size()));
  }
  for (const auto& u : units) {
    if (u != "auto") metres_per_length_unit(u);  // names a unit
  }
}

// The test sessions that can be scored (two people's audio, someone's motion), logged.
std::vector<const SessionEntry*> scored_sessions(const std::vector<const SessionEntry*>& test) {
  std::vector<const SessionEntry*> entries;
  for (const SessionEntry* e : test) {
    if (e->people.size() != 2 || (e->people[0].bvh.empty() && e->people[1].bvh.empty())) {
      log::warn("evaluate: test session {} has {}; skipped", e->id,
                e->people.size() != 2 ? "one person's audio only" : "no motion");
      continue;
    }
    entries.push_back(e);
  }
  int one_person = 0;
  for (const SessionEntry* e : entries)
    one_person += e->people[0].bvh.empty() || e->people[1].bvh.empty();
  if (one_person > 0)
    log::info(
        "evaluate: {} of {} test sessions have one person's motion: FGD, BeatAlign, Div_k, foot "
        "skating, acceleration and jerk on that person; FDD, DMSS and the interaction metrics "
        "on the sessions with both ({})",
        one_person, entries.size(), one_person == int(entries.size()) ? "none: n/a" : "the rest");
  return entries;
}

// `sub`: "raw" for generate's unfiltered output beside the system's own (infer/postprocess.h).
std::string generated_bvh(const std::string& dir, const std::string& session, int person,
                          const std::string& sub = "") {
  return conversation_bvh_path(dir + "/" + session, person, sub == "raw");
}

// Whether `dir` holds generate's raw/ output for every scored session.
bool has_raw_output(const std::string& dir, const std::vector<const SessionEntry*>& entries) {
  for (const SessionEntry* e : entries)
    if (!has_raw_conversation(dir + "/" + e->id)) return false;
  return true;
}

// The head's facing a generated session's gaze was steered with (its signals.json), else the
// one evaluate reads on the mean pose (an output of another tool, or older than the field);
// a difference over 1 degree is logged once per folder.
Eigen::Vector3d session_head_axis(const Scoring& sc, const std::string& dir,
                                  const std::string& session, bool log_it) {
  const std::string folder = dir + "/" + session;
  const std::optional<Eigen::Vector3d> steered =
      steered_head_axis(read_conversation_signals(folder), conversation_signals_path(folder));
  if (!steered) return sc.head_axis;
  const Eigen::Vector3d a = steered->normalized();
  const double deg =
      std::acos(std::clamp(a.dot(sc.head_axis.normalized()), -1.0, 1.0)) * 180 / M_PI;
  if (log_it && deg > 1.0)
    log::info(
        "evaluate: {}: gaze and nods read with the head's facing its signals.json steered, "
        "{:.1f} degrees from the mean pose's",
        dir, deg);
  return a;
}

// Every generated file is there before any work starts.
void check_generated_files(const std::vector<std::string>& dirs,
                           const std::vector<const SessionEntry*>& entries) {
  for (const std::string& dir : dirs) {
    for (const SessionEntry* e : entries) {
      for (int q = 0; q < 2; ++q) {
        if (e->people[q].bvh.empty()) continue;  // no real motion to score it against
        const std::string path = generated_bvh(dir, e->id, q);
        if (!fs::is_regular_file(path))
          throw InputError(
              fmt::format("{}: missing (the test split holds session {})", path, e->id));
      }
    }
  }
}

std::vector<Session> load_sessions(const Scoring& sc, const Manifest& manifest,
                                   const std::vector<const SessionEntry*>& entries) {
  std::vector<Session> sessions;
  for (const SessionEntry* ep : entries) {
    const SessionEntry& e = *ep;
    Session s;
    s.id = e.id;
    for (int p = 0; p < 2; ++p) {
      s.has[p] = !e.people[p].bvh.empty();
      if (s.has[p]) s.motion[p] = load_person_motion(sc.config, manifest, e, p, sc.rig).motion;
      s.onsets[p] = onsets_of(e.people[p].track(), sc.beats);
    }
    read_speech(s, e, sc.fps);
    sessions.push_back(std::move(s));
  }
  return sessions;
}

// The real row: the test split's own scores; its FGD and FDD are 0 by definition (the set
// against itself) and get no interval; what two real samples score instead is the split-half
// noise floor (the clips of even index against those of odd index). The interaction metrics
// also for unrelated pairs: A of each session with B of the next, B standing where this
// session's B stood, each with their own speech and no events (nobody responded to anybody).
nlohmann::json real_row(const Scoring& sc, const std::vector<Session>& sessions,
                        const std::vector<Clip>& real, const Reference& ref) {
  const EvalConfig& ec = sc.config.eval;
  nlohmann::json r = score(real, ref, sc.config, sc.skeleton, sc.groups);
  GaussianStats lat[2], dist[2];
  for (size_t i = 0; i < real.size(); ++i)
    lat[i % 2].add(real[i].latents), dist[i % 2].add(real[i].distances);
  const bool two = real.size() >= 4;
  r["fgd"]["ci95"] = r["fdd"]["ci95"] = nullptr;
  r["fgd"]["split_half"] = two ? nlohmann::json(frechet_distance(lat[0], lat[1])) : nullptr;
  r["fdd"]["split_half"] = two && dist[0].n > 1 && dist[1].n > 1
                               ? nlohmann::json(frechet_distance(dist[0], dist[1]))
                               : nullptr;
  std::vector<InteractionClip> own, unrelated;
  std::vector<const Session*> pairs;  // the sessions with both people's motion
  for (const Session& s : sessions)
    if (s.has[0] && s.has[1]) pairs.push_back(&s);
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Session& si = *pairs[i];
    auto c = interaction_clips(interaction_input(si, si.motion[0], si.motion[1]), sc.js,
                               sc.head_axis, ec.clip_frames);
    own.insert(own.end(), c.begin(), c.end());
    if (pairs.size() < 2) continue;
    const Session& sj = *pairs[(i + 1) % pairs.size()];
    Motion b = sj.motion[1];
    place_like(b, si.motion[1], sc.forward);
    InteractionInput pair = interaction_input(si, si.motion[0], b);
    pair.talking[1] = sj.talking[1];
    for (int p = 0; p < 2; ++p) pair.nod_events[p].clear(), pair.mirror_events[p].clear();
    c = interaction_clips(pair, sc.js, sc.head_axis, ec.clip_frames);
    unrelated.insert(unrelated.end(), c.begin(), c.end());
  }
  r["interaction"] = pairs.empty()
                         ? interaction_not_applicable()
                         : interaction_score(own, ec.bootstrap, static_cast<uint64_t>(ec.seed));
  if (!unrelated.empty())
    r["interaction_unrelated"] =
        interaction_score(unrelated, ec.bootstrap, static_cast<uint64_t>(ec.seed));
  GesturePeaks peaks;
  for (const Session& s : sessions)
    for (int p = 0; p < 2; ++p)
      if (s.has[p]) peaks.add(s.motion[p], sc.js);
  r["gesture_peaks"] = peaks.summary(0);
  r["name"] = "real";
  r["dir"] = sc.config.data.manifest;
  return r;
}

// The director's targets per folder and session, and the first folder that has any (-1: none).
struct Targets {
  std::vector<std::vector<SessionTargets>> of;  // [folder][session]
  int first = -1;
  bool own(size_t d) const {
    for (const auto& t : of[d])
      if (!t.empty()) return true;
    return false;
  }
};

Targets read_targets(const std::vector<std::string>& dirs, const std::vector<Session>& sessions,
                     double fps) {
  Targets t;
  t.of.resize(dirs.size());
  for (size_t d = 0; d < dirs.size(); ++d) {
    for (const Session& s : sessions)
      t.of[d].push_back(read_session_targets(dirs[d] + "/" + s.id, fps));
    if (t.first < 0 && t.own(d)) t.first = static_cast<int>(d);
  }
  return t;
}

// A generated person's file in metres (`unit`, or read from its bones against the store's) at
// its own rate, as read (GENEA's figures start from it); the unit read is logged as `dir`'s
// when `log_dir` is given.
Motion read_generated_file(const Scoring& sc, const std::string& path, const std::string& unit,
                           const std::string* log_dir) {
  Motion m = bvh_to_motion(read_bvh(path));
  check_same_skeleton(m.skeleton, path, sc.rig.source, sc.config.data.store, false);
  double scale = 1.0;
  if (unit == "auto") {
    auto [name, metres] = infer_length_unit(m.skeleton, sc.rig.source);
    scale = metres;
    if (log_dir)
      log::info("evaluate: {}: lengths read in {} (its bones against the store's)", *log_dir, name);
  } else {
    scale = metres_per_length_unit(unit);
  }
  if (scale != 1.0) scale_motion(m, scale);
  return m;
}

// A generated person's motion as the store holds it: read_generated_file's, at the store's
// frame rate, folded to the features' rig.
Motion stored_form(const Scoring& sc, Motion m) {
  if (std::abs(m.fps - sc.fps) > 1e-9) m = resample(m, sc.fps);
  return fold_motion(m, sc.rig);
}

// One sampling of a system: a folder of generate outputs, the unit its files are read in and
// the director's targets its constraint errors are scored against (null: none), from folder
// `targets_from`.
struct Sampling {
  std::string dir;
  std::string unit;
  const std::vector<SessionTargets>* targets = nullptr;
  std::string targets_from;
};

// Each motion metric's ratio to the real row's, where it has one (null where the real one is 0).
void add_ratios_to_real(nlohmann::json& sj, const nlohmann::json& real) {
  for (const MetricName& m : kMotionMetrics) {
    if (!m.vs_real) continue;
    const char* k = m.key;
    const double real_value = real[k]["value"].get<double>();
    sj[k]["ratio_to_real"] = real_value > 0
                                 ? nlohmann::json(sj[k]["value"].get<double>() / real_value)
                                 : nlohmann::json();
  }
}

// What one sampling's clips score alone, beside the system's row over every sampling: FGD, the
// ratios to real, the hands' speed percentiles (metrics.md "Samplings").
nlohmann::json sampling_summary(const Scoring& sc, const std::vector<Clip>& clips,
                                const Reference& ref, const nlohmann::json& real) {
  nlohmann::json one = score(clips, ref, sc.config, sc.skeleton, sc.groups);
  add_breakdown_ratios(one["kinematics"], real["kinematics"]);
  add_ratios_to_real(one, real);
  nlohmann::json j = {{"clips", clips.size()}, {"fgd", one["fgd"]["value"]}};
  for (const char* k : {"speed", "accel", "jerk"})
    j[std::string(k) + "_ratio_to_real"] = one[k]["ratio_to_real"];
  const nlohmann::json& hands = one["kinematics"]["by_group"]["hands"];
  for (const char* k : {"speed_p90_ratio_to_real", "speed_p95_ratio_to_real"})
    j["hands_" + std::string(k)] = hands.contains(k) ? hands[k] : nlohmann::json();
  return j;
}

// One system's row: the clips of every sampling (one folder, or several with --pool) scored
// together against the real ones, the constraint errors against the director's targets (each
// sampling's own, else the first directed folder's), the ratios to real.
nlohmann::json system_row(const Scoring& sc, const std::vector<Sampling>& samplings,
                          const std::string& sub, const std::vector<Session>& sessions,
                          const Reference& ref, const nlohmann::json& real, Progress& progress,
                          std::vector<GeneaSequence>* genea) {
  const EvalConfig& ec = sc.config.eval;
  ConstraintErrors errors;
  std::vector<Clip> clips;
  std::vector<size_t> sampling_end;  // where each sampling's clips end in `clips`
  std::vector<InteractionClip> interaction;
  GesturePeaks peaks;
  bool any_pair = false;
  for (const Sampling& sampling : samplings) {
    const std::string& dir = sampling.dir;
    for (const Session& s : sessions) {
      Motion g[2];
      for (int p = 0; p < 2; ++p) {
        const bool first = &s == &sessions.front() && (p == 0 || !s.has[0]);
        if (!s.has[p]) continue;
        g[p] = read_generated_file(sc, generated_bvh(dir, s.id, p, sub), sampling.unit,
                                   first && sub.empty() ? &dir : nullptr);
        if (genea) genea->push_back(genea_sequence(g[p], sc.config.eval.genea_literal));
        g[p] = stored_form(sc, std::move(g[p]));
        peaks.add(g[p], sc.js);
      }
      const bool pair = s.has[0] && s.has[1];
      const Eigen::Vector3d axis =
          session_head_axis(sc, dir, s.id, &s == &sessions.front() && sub.empty());
      if (sampling.targets && pair)
        add_constraint_errors(errors, g, (*sampling.targets)[&s - sessions.data()], sc.js.head,
                              sc.forward, axis);
      auto c = clips_of(s.id, g, s.has, s.onsets, sc.clip);
      clips.insert(clips.end(), std::make_move_iterator(c.begin()),
                   std::make_move_iterator(c.end()));
      if (pair) {
        InteractionInput in = interaction_input(s, g[0], g[1]);
        // Pooled, each sampling's session is named apart ("s06@1"): its imitation lag is its own.
        if (samplings.size() > 1) in.id += fmt::format("@{}", &sampling - samplings.data());
        auto ic = interaction_clips(in, sc.js, axis, ec.clip_frames);
        interaction.insert(interaction.end(), ic.begin(), ic.end());
        any_pair = true;
      }
      progress.advance(
          1, fs::path(dir).filename().string() + (sub.empty() ? " " : " " + sub + " ") + s.id);
    }
    sampling_end.push_back(clips.size());
  }
  nlohmann::json sj = score(clips, ref, sc.config, sc.skeleton, sc.groups);
  add_breakdown_ratios(sj["kinematics"], real["kinematics"]);
  sj["gesture_peaks"] = peaks.summary(real["gesture_peaks"]["amplitude_p50"].get<double>());
  add_peak_ratios(sj["gesture_peaks"], real["gesture_peaks"]);
  sj["interaction"] =
      any_pair ? interaction_score(interaction, ec.bootstrap, static_cast<uint64_t>(ec.seed))
               : interaction_not_applicable();
  if (samplings.front().targets) {
    sj["constraints"] = errors.to_json();
    sj["constraints"]["targets_from"] = samplings.front().targets_from;
  }
  add_ratios_to_real(sj, real);
  const std::string& dir = samplings.front().dir;
  std::string name = fs::path(dir).lexically_normal().filename().string();
  if (name.empty()) name = dir;
  sj["name"] = sub.empty() ? name : name + " " + sub;
  sj["dir"] = dir;
  if (!sub.empty()) sj["output"] = sub;
  if (samplings.size() > 1) {
    sj["samplings"] = nlohmann::json::array();
    for (size_t i = 0; i < samplings.size(); ++i) {
      const std::vector<Clip> own(clips.begin() + (i ? sampling_end[i - 1] : 0),
                                  clips.begin() + sampling_end[i]);
      sj["samplings"].push_back(sampling_summary(sc, own, ref, real));
      sj["samplings"].back()["dir"] = samplings[i].dir;
    }
  }
  return sj;
}

// The systems among `dirs`, each as its folders' indices: one folder each, or with `pool` the
// folders of one name (runs/seed0/generator, runs/seed1/generator) as one system's samplings,
// in the order the names first appear.
std::vector<std::vector<size_t>> system_folders(const std::vector<std::string>& dirs, bool pool) {
  std::vector<std::vector<size_t>> systems;
  std::map<std::string, size_t> by_name;
  for (size_t d = 0; d < dirs.size(); ++d) {
    const std::string name = fs::path(dirs[d]).lexically_normal().filename().string();
    auto [at, added] = by_name.emplace(name, systems.size());
    if (!pool || added || name.empty()) {
      systems.push_back({d});
    } else {
      systems[at->second].push_back(d);
    }
  }
  return systems;
}

// Two folders of one name (runs/x/generated, runs/y/generated) get their paths as names, their
// raw rows too.
void distinct_names(nlohmann::json& systems) {
  auto folder = [](const nlohmann::json& s) {
    return fs::path(s["dir"].get<std::string>()).lexically_normal();
  };
  std::map<std::string, std::set<std::string>> dirs;  // a folder's name: the paths that have it
  for (const auto& s : systems)
    if (s.contains("dir")) dirs[folder(s).filename().string()].insert(folder(s).string());
  for (auto& s : systems) {
    if (!s.contains("dir") || dirs[folder(s).filename().string()].size() < 2) continue;
    const std::string path = folder(s).string();
    s["name"] = s.contains("output") ? path + " " + s["output"].get<std::string>() : path;
  }
}

nlohmann::json parameters_of(const Scoring& sc) {
  const EvalConfig& ec = sc.config.eval;
  const auto& fi = sc.fgd.info();
  std::vector<std::string> fdd_joints;
  for (int k : sc.js.key()) fdd_joints.push_back(sc.skeleton.names[k]);
  return {{"fps", sc.fps},
          {"clip_frames", ec.clip_frames},
          {"fgd_extractor", fgd_extractor_path(sc.config)},
          {"fgd_window", fi.window},
          {"fgd_hop", fi.hop},
          {"fgd_latent", fi.latent},
          {"fgd_reconstruction_mse", fi.reconstruction_mse},
          {"beat_sigma_s", ec.beat_sigma_s},
          {"beat_smooth_s", sc.beats.smooth_s},
          {"beat_min_separation_s", sc.beats.min_separation_s},
          {"dmss_window", ec.dmss_window},
          {"dmss_max_lag", ec.dmss_max_lag},
          {"fdd_joints", fdd_joints},
          {"upper_body_joints", static_cast<int>(sc.js.upper.size())},
          {"head_axis", {sc.head_axis.x(), sc.head_axis.y(), sc.head_axis.z()}},
          {"contact_height_m", ec.contact_height_m},
          {"contact_speed_mps", ec.contact_speed_mps},
          {"bootstrap", ec.bootstrap},
          {"seed", ec.seed}};
}

// The real motion as GENEA reads it: each test file whole, in metres, at its own rate.
std::vector<GeneaSequence> real_genea_sequences(const Manifest& manifest,
                                                const std::vector<const SessionEntry*>& entries,
                                                bool literal) {
  std::vector<GeneaSequence> out;
  for (const SessionEntry* e : entries) {
    for (const PersonEntry& p : e->people) {
      if (p.bvh.empty()) continue;
      MotionFile file = read_motion_file(p.bvh);
      if (!file.in_metres) scale_motion(file.motion, manifest.metres_per_unit());
      out.push_back(genea_sequence(file.motion, literal));
    }
  }
  return out;
}

// A histogram's counts past its first bin (the moving values).
std::vector<double> without_first_bin(const std::vector<double>& counts) {
  return counts.empty() ? counts : std::vector<double>(counts.begin() + 1, counts.end());
}

// metrics.json's "genea": each system's figures (eval/genea.h), the Hellinger distances of its
// histograms to the real row's (the first).
nlohmann::json genea_section(const Scoring& sc, const nlohmann::json& systems,
                             const std::vector<std::vector<GeneaSequence>>& sequences) {
  GeneaOptions o;
  o.bin_width = sc.config.eval.genea_bin_width;
  o.bin_max = sc.config.eval.genea_bin_max;
  o.literal = sc.config.eval.genea_literal;
  const std::vector<int> hips = genea_fixed_hips(sc.rig.source);
  nlohmann::json left_out = nlohmann::json::array();
  if (o.literal) {
    left_out = fmt::format(
        "columns before {} of the flattened positions ([:, {}:], GENEA's "
        "scripts to the letter)",
        kGeneaLiteralFirstColumn, kGeneaLiteralFirstColumn);
  } else {
    for (int j : hips) left_out.push_back(sc.rig.source.names[j]);
  }
  nlohmann::json out = {{"parameters",
                         {{"fps", 30},
                          {"unit", "cm"},
                          {"bin_width", o.bin_width},
                          {"bin_max", o.bin_max},
                          {"literal", o.literal},
                          {"histograms_leave_out", left_out}}},
                        {"systems", nlohmann::json::array()}};
  nlohmann::json real;
  for (size_t d = 0; d < sequences.size(); ++d) {
    nlohmann::json f = genea_figures(sequences[d], hips, o);
    if (d == 0) {
      real = f;
      // What two real samples score: the files of even index against those of odd index.
      std::vector<GeneaSequence> half[2];
      for (size_t i = 0; i < sequences[0].size(); ++i) half[i % 2].push_back(sequences[0][i]);
      for (int order : {1, 2}) {
        const std::string h = order == 1 ? "velocity" : "acceleration";
        if (half[1].empty()) {
          f["split_half_hellinger_" + h] = f["split_half_hellinger_moving_" + h] = nullptr;
          continue;
        }
        const auto even = genea_histogram(half[0], order, hips, o);
        const auto odd = genea_histogram(half[1], order, hips, o);
        f["split_half_hellinger_" + h] = hellinger_distance(even, odd);
        f["split_half_hellinger_moving_" + h] =
            hellinger_distance(without_first_bin(even), without_first_bin(odd));
      }
    }
    for (const char* h : {"velocity", "acceleration"}) {
      const std::string key = std::string(h) + "_histogram";
      const auto mine = f[key].get<std::vector<double>>();
      const auto theirs = real[key].get<std::vector<double>>();
      // No value within the bins (all past the last edge): no distribution to compare.
      auto none = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double c) { return c == 0; });
      };
      f[std::string("hellinger_") + h] = none(mine) || none(theirs)
                                             ? nlohmann::json()
                                             : nlohmann::json(hellinger_distance(mine, theirs));
      // Where the distance comes from: the share of joint-frames in the first bin (a joint at
      // rest: a synthetic corpus holds joints exactly still, which sampled motion never does),
      // and the distance of the rest, the moving joints'.
      const double total = std::accumulate(mine.begin(), mine.end(), 0.0);
      f[std::string("first_bin_share_") + h] =
          total > 0 ? nlohmann::json(mine.front() / total) : nlohmann::json();
      const auto mine_moving = without_first_bin(mine), theirs_moving = without_first_bin(theirs);
      f[std::string("hellinger_moving_") + h] =
          none(mine_moving) || none(theirs_moving)
              ? nlohmann::json()
              : nlohmann::json(hellinger_distance(mine_moving, theirs_moving));
    }
    f["name"] = systems[d]["name"];
    out["systems"].push_back(f);
  }
  return out;
}

}  // namespace

Report evaluate(const Config& config, const std::vector<std::string>& generated_dirs,
                const std::vector<std::string>& length_units, bool genea, bool pool) {
  check_length_units(generated_dirs, length_units);
  if (config.data.manifest.empty())
    throw ConfigError(config.source_file + ": data.manifest: required for evaluate");
  Manifest manifest = read_manifest(config.data.manifest);
  ClipStore store(config.data.store);
  const std::vector<const SessionEntry*> test = split_sessions(manifest, store, config.eval.split);
  if (test.empty())
    throw InputError(fmt::format(
        "{}: the store has no {} split (data.{}_fraction), or its sessions are not in {}",
        config.data.store, config.eval.split, config.eval.split, config.data.manifest));
  const Scoring sc(config, store);
  const std::vector<const SessionEntry*> entries = scored_sessions(test);
  check_generated_files(generated_dirs, entries);
  const std::vector<Session> sessions = load_sessions(sc, manifest, entries);

  // Each system's own output, then the raw output (generate's raw/: the same sampling without
  // the output filters) of each system whose every folder has it, as `NAME raw`.
  const std::vector<std::vector<size_t>> systems = system_folders(generated_dirs, pool);
  struct Source {
    size_t system;
    std::string sub;
  };
  std::vector<Source> sources;
  for (size_t i = 0; i < systems.size(); ++i) sources.push_back({i, ""});
  for (size_t i = 0; i < systems.size(); ++i)
    if (std::all_of(systems[i].begin(), systems[i].end(),
                    [&](size_t d) { return has_raw_output(generated_dirs[d], entries); }))
      sources.push_back({i, "raw"});
  size_t scored = 0;  // the folders read, raw ones included
  for (const Source& source : sources) scored += systems[source.system].size();
  Progress progress("evaluate", static_cast<int64_t>(sessions.size() * (1 + scored)), "sessions");
  std::vector<Clip> real;
  for (const Session& s : sessions) {
    auto c = clips_of(s.id, s.motion, s.has, s.onsets, sc.clip);
    real.insert(real.end(), std::make_move_iterator(c.begin()), std::make_move_iterator(c.end()));
    progress.advance(1, "real " + s.id);
  }
  if (real.empty())
    throw InputError("evaluate: the test sessions hold no full clip of eval.clip_frames frames");
  const Reference ref = reference_of(real);
  Report report;
  nlohmann::json& j = report.metrics;
  j["systems"] = nlohmann::json::array();
  const nlohmann::json r = real_row(sc, sessions, real, ref);
  j["systems"].push_back(r);
  // The undirected generator is scored against the first directed folder's targets.
  const Targets targets = read_targets(generated_dirs, sessions, sc.fps);
  // GENEA's Hellinger distances are in the main table; `genea` adds GENEA's whole section.
  std::vector<std::vector<GeneaSequence>> genea_sequences(sources.size() + 1);
  genea_sequences[0] = real_genea_sequences(manifest, entries, config.eval.genea_literal);
  for (size_t i = 0; i < sources.size(); ++i) {
    std::vector<Sampling> samplings;
    for (size_t d : systems[sources[i].system]) {
      const int from = targets.own(d) ? static_cast<int>(d) : targets.first;
      const std::string unit =
          length_units.empty() ? "auto" : length_units[length_units.size() == 1 ? 0 : d];
      samplings.push_back({generated_dirs[d], unit, from >= 0 ? &targets.of[from] : nullptr,
                           from >= 0 ? generated_dirs[from] : ""});
    }
    j["systems"].push_back(system_row(sc, samplings, sources[i].sub, sessions, ref, r, progress,
                                      &genea_sequences[i + 1]));
  }
  distinct_names(j["systems"]);
  j["genea"] = genea_section(sc, j["systems"], genea_sequences);
  j["genea"]["section"] = genea;
  std::vector<std::string> ids;
  for (const Session& s : sessions) ids.push_back(s.id);
  j["sessions"] = ids;
  j["parameters"] = parameters_of(sc);
  report.markdown = metrics_markdown(j);
  return report;
}

void write_report(const std::string& out_dir, const Report& report) {
  write_file_atomic(out_dir + "/metrics.json", report.metrics.dump(1) + "\n");
  write_file_atomic(out_dir + "/metrics.md", report.markdown);
}

}  // namespace sa::eval
