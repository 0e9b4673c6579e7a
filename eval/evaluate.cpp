#include "eval/evaluate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <set>

#include "agent/transcript.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/audio/audio_io.h"
#include "data/audio/mel_features.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/manifest.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "eval/breakdown.h"
#include "eval/constraint_errors.h"
#include "eval/fgd.h"
#include "eval/frechet.h"
#include "eval/interaction.h"
#include "eval/intervals.h"
#include "eval/metrics.h"
#include "eval/metrics_markdown.h"

namespace sa::eval {
namespace {

namespace fs = std::filesystem;

const char* kMetrics[] = {"fgd",   "beat_align", "fdd",   "dmss",
                          "div_k", "foot_skate", "accel", "jerk"};
// The metrics that are means of per-clip values (the others are distances between sets).
const char* kClipMeans[] = {"beat_align", "foot_skate", "dmss", "div_k", "accel", "jerk"};

struct Session {
  std::string id;
  Motion motion[2];
  std::vector<double> onsets[2];      // seconds, each person's own track
  std::vector<uint8_t> talking[2];    // per frame, from the transcript (else voice activity)
  std::vector<double> nod_events[2];  // the corpus's (the manifest's `events`), else empty
};

// The session's speech and corpus events for the interaction metrics (eval/interaction.h).
void read_speech(Session& s, const SessionEntry& e, double fps) {
  const agent::Transcript t = e.transcript.empty() ? agent::voice_activity_transcript(
                                                         e.people[0].track(), e.people[1].track())
                                                   : agent::read_transcript(e.transcript);
  std::vector<TimedSpan> words;
  for (const agent::Word& w : t.words) words.push_back({w.speaker, w.start, w.end});
  const int frames = std::max(s.motion[0].frames, s.motion[1].frames);
  for (int p = 0; p < 2; ++p) {
    s.talking[p] = talking_frames(words, p, frames, fps, InteractionOptions().speech_gap_s);
    if (!e.events.empty()) s.nod_events[p] = read_nod_events(e.events, p);
  }
}

// The interaction metrics' input: motion `a` and `b` with session `s`'s speech and events.
InteractionInput interaction_input(const Session& s, const Motion& a, const Motion& b) {
  InteractionInput in;
  in.id = s.id;
  in.motion[0] = &a, in.motion[1] = &b;
  for (int p = 0; p < 2; ++p) in.talking[p] = s.talking[p], in.nod_events[p] = s.nod_events[p];
  return in;
}

struct Clip {
  std::string id;  // session:start
  double beat_align = 0, foot_skate = 0, dmss = 0, accel = 0, jerk = 0;
  Eigen::VectorXd kinetic[2];
  Eigen::MatrixXd speeds[2];                      // [frames - 1, J] every joint's speed, m/s
  Eigen::MatrixXd accel_norms[2], jerk_norms[2];  // eval/breakdown.h
  int64_t start = 0;                              // the clip's first frame in its session
  GaussianStats latents, distances;
};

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

// The clips of one session's (or one generated pair's) motion.
std::vector<Clip> clips_of(const std::string& id, const Motion m[2],
                           const std::vector<double> onsets[2], const Config& config,
                           const JointSets& js, const FgdExtractor& fgd,
                           const Eigen::Vector3d& forward) {
  const EvalConfig& ec = config.eval;
  const double fps = m[0].fps;
  const int K = ec.clip_frames;
  const int frames = std::min(m[0].frames, m[1].frames);
  BeatAlignOptions bo;
  bo.sigma_s = ec.beat_sigma_s;
  FootSkateOptions fo{ec.contact_height_m, ec.contact_speed_mps};
  std::vector<int> all_joints(m[0].joints());
  for (int j = 0; j < m[0].joints(); ++j) all_joints[j] = j;
  std::vector<Clip> out;
  for (int s = 0; s + K <= frames; s += K) {
    Clip c;
    c.id = fmt::format("{}:{}", id, s);
    c.start = s;
    Positions p[2];
    for (int q = 0; q < 2; ++q) {
      Motion w = slice_motion(m[q], s, K);
      p[q] = positions_of(w);
      std::vector<double> on;
      for (double t : onsets[q])
        if (t >= s / fps && t < (s + K) / fps) on.push_back(t - s / fps);
      c.beat_align += 0.5 * beat_align(motion_beats(p[q], js.upper, fps, bo), on, bo);
      c.foot_skate += 0.5 * foot_skate(p[q], js.foot, fps, fo);
      c.kinetic[q] = kinetic_features(p[q], fps);
      c.accel += 0.5 * mean_acceleration(p[q], fps);
      c.jerk += 0.5 * mean_jerk(p[q], fps);
      c.speeds[q] = joint_speeds(p[q], all_joints) * fps;
      c.accel_norms[q] = difference_norms(p[q], fps, 2);
      c.jerk_norms[q] = difference_norms(p[q], fps, 3);
      c.latents.add(fgd.encode(w, forward));
    }
    c.dmss = dmss(joint_speeds(p[0], js.upper), joint_speeds(p[1], js.upper),
                  DmssOptions{ec.dmss_window, ec.dmss_max_lag});
    c.distances.add(distance_matrices(p[0], p[1], js.key()));
    out.push_back(std::move(c));
  }
  return out;
}

struct Reference {
  GaussianStats latents, distances;
  Eigen::VectorXd kinetic_mean, kinetic_std;
};

// A 95% interval for a distance between distributions, `value` on all N clips. A bootstrap
// (resampling with replacement) repeats clips, which shrinks the fitted covariance's rank and
// inflates the distance: its percentiles can miss the estimate altogether. Instead: `draws`
// half-samples of floor(N / 2) clips without replacement; the spread of their distances about
// their own mean, scaled by sqrt(m (N - 1) / (N (N - m))) (the variance of an m-of-N sample
// mean without replacement against the N-sample's), is the estimate's; centred on the
// estimate, the lower end clamped at 0 (a distance). Null below 4 clips.
nlohmann::json half_sample_interval(double value, int N, int draws, std::mt19937_64& rng,
                                    const std::function<double(const std::vector<int>&)>& fd) {
  if (N < 4 || draws <= 0) return nullptr;
  const int m = N / 2;
  std::vector<int> all(N);
  for (int i = 0; i < N; ++i) all[i] = i;
  std::vector<double> v;
  for (int b = 0; b < draws; ++b) {
    std::shuffle(all.begin(), all.end(), rng);
    v.push_back(fd(std::vector<int>(all.begin(), all.begin() + m)));
  }
  double mean = 0;
  for (double x : v) mean += x / v.size();
  const double scale = std::sqrt(double(m) * (N - 1) / (double(N) * (N - m)));
  auto q = percentile_interval(v);
  return {std::max(0.0, value + scale * (q[0].get<double>() - mean)),
          value + scale * (q[1].get<double>() - mean)};
}

// Every metric of one system: value, per-clip values, 95% intervals.
nlohmann::json score(const std::vector<Clip>& clips, const Reference& ref, const Config& config,
                     const Skeleton& skeleton, const JointGroups& groups) {
  const int N = static_cast<int>(clips.size());
  std::map<std::string, std::vector<double>> per;
  Eigen::MatrixXd kin(2 * N, ref.kinetic_mean.size());
  GaussianStats lat, dist;
  for (int i = 0; i < N; ++i) {
    per["beat_align"].push_back(clips[i].beat_align);
    per["foot_skate"].push_back(clips[i].foot_skate);
    per["dmss"].push_back(clips[i].dmss);
    per["accel"].push_back(clips[i].accel);
    per["jerk"].push_back(clips[i].jerk);
    kin.row(2 * i) = clips[i].kinetic[0].transpose();
    kin.row(2 * i + 1) = clips[i].kinetic[1].transpose();
    lat.add(clips[i].latents);
    dist.add(clips[i].distances);
  }
  std::vector<double> dk = div_k(kin, ref.kinetic_mean, ref.kinetic_std);
  for (int i = 0; i < N; ++i) per["div_k"].push_back(0.5 * (dk[2 * i] + dk[2 * i + 1]));
  const double fgd = frechet_distance(ref.latents, lat),
               fdd = frechet_distance(ref.distances, dist);
  // Per clip for the distribution metrics: the change when the clip is left out,
  // FD(all) - FD(all but the clip) (positive: the clip pulls the set away from the real one).
  for (int i = 0; i < N && N > 1; ++i) {
    GaussianStats l = lat, d = dist;
    l.add(clips[i].latents, -1.0), d.add(clips[i].distances, -1.0);
    per["fgd"].push_back(fgd - frechet_distance(ref.latents, l));
    per["fdd"].push_back(fdd - frechet_distance(ref.distances, d));
  }
  // The clip means: a bootstrap over clips (fixed seed: reports reproduce).
  std::mt19937_64 rng(static_cast<uint64_t>(config.eval.seed));
  std::uniform_int_distribution<int> pick(0, std::max(0, N - 1));
  std::map<std::string, std::vector<double>> boot;
  for (int b = 0; b < config.eval.bootstrap && N > 0; ++b) {
    std::vector<int> idx(N);
    for (int& k : idx) k = pick(rng);
    for (const char* m : kClipMeans) {
      double s = 0;
      for (int k : idx) s += per[m][k];
      boot[m].push_back(s / N);
    }
  }
  nlohmann::json j;
  j["clips"] = N;
  for (const char* m : kMetrics) {
    double value = 0;
    if (std::string(m) == "fgd")
      value = fgd;
    else if (std::string(m) == "fdd")
      value = fdd;
    else {
      for (double v : per[m]) value += v;
      value = N ? value / N : 0.0;
    }
    j[m] = {{"value", value}, {"ci95", percentile_interval(boot[m])}, {"per_clip", per[m]}};
  }
  // The distances: half-samples without replacement (eval/README.md "Clips, intervals"), of the
  // latents (FGD) and of the distance matrices (FDD).
  auto distance_interval = [&](double value, GaussianStats Clip::*set, const GaussianStats& real) {
    return half_sample_interval(value, N, config.eval.bootstrap, rng,
                                [&](const std::vector<int>& idx) {
                                  GaussianStats g;
                                  for (int k : idx) g.add(clips[k].*set);
                                  return frechet_distance(real, g);
                                });
  };
  j["fgd"]["ci95"] = distance_interval(fgd, &Clip::latents, ref.latents);
  j["fdd"]["ci95"] = distance_interval(fdd, &Clip::distances, ref.distances);
  // What FGD is made of: the squared distance of the means, and the generated latents' spread
  // (covariance trace) against the real ones' (1: as spread; above: more varied or noisier).
  if (N > 1) {
    j["fgd"]["mean_term"] = (ref.latents.mean() - lat.mean()).squaredNorm();
    j["fgd"]["spread_ratio"] = lat.covariance().trace() / ref.latents.covariance().trace();
  }
  // Each joint's median speed over every frame of every clip (both people): a rigid whole-body
  // shimmer moves all joints alike, limb noise only the limbs.
  nlohmann::json medians = nlohmann::json::object();
  for (int jt = 0; jt < skeleton.size() && N > 0; ++jt) {
    std::vector<double> v;
    for (const Clip& c : clips)
      for (const auto& s : c.speeds)
        v.insert(v.end(), s.col(jt).data(), s.col(jt).data() + s.rows());
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    medians[skeleton.names[jt]] = v[v.size() / 2];
  }
  j["joint_speed_median"] = medians;
  std::vector<KinematicsSample> samples;
  for (const Clip& c : clips)
    for (int q = 0; q < 2; ++q) samples.push_back({&c.accel_norms[q], &c.jerk_norms[q], c.start});
  j["kinematics"] = kinematics_breakdown(samples, groups, skeleton, config.infer.hop);
  std::vector<std::string> ids;
  for (const Clip& c : clips) ids.push_back(c.id);
  j["clip_ids"] = ids;
  return j;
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

Report evaluate(const Config& config, const std::vector<std::string>& generated_dirs,
                const std::vector<std::string>& length_units) {
  if (!length_units.empty() && length_units.size() != 1 &&
      length_units.size() != generated_dirs.size()) {
    throw UsageError(fmt::format(
        "evaluate: {} --length-unit for {} --generated folders (give one, or one per folder)",
        length_units.size(), generated_dirs.size()));
  }
  for (const auto& u : length_units) {
    if (u != "auto") metres_per_length_unit(u);  // names a unit
  }
  const EvalConfig& ec = config.eval;
  if (config.data.manifest.empty())
    throw ConfigError(config.source_file + ": data.manifest: required for evaluate");
  Manifest manifest = read_manifest(config.data.manifest);
  ClipStore store(config.data.store);
  std::set<std::string> test;
  for (int64_t c = 0; c < store.size(); ++c)
    if (store.splits()[c] == "test") test.insert(store.sessions()[c]);
  if (test.empty())
    throw InputError(
        fmt::format("{}: the store has no test split (data.test_fraction)", config.data.store));
  const FeatureRig rig = store_rig(store.meta());
  Skeleton skeleton = rig.skeleton;
  const Eigen::Vector3d forward =
      skeleton_forward(skeleton, find_mirror_pairs(skeleton, config.data.mirror_pairs));
  const JointSets js = joint_sets(skeleton, config.data.mirror_pairs);
  const JointGroups groups = joint_groups(skeleton, js);
  const FgdExtractor fgd(fgd_extractor_path(config));
  const double fps = config.data.fps;
  BeatAlignOptions bo;
  bo.sigma_s = ec.beat_sigma_s;
  std::vector<const SessionEntry*> entries;
  for (const SessionEntry& e : manifest.sessions) {
    if (!test.count(e.id)) continue;
    if (e.people.size() != 2 || e.people[0].bvh.empty() || e.people[1].bvh.empty()) {
      log::warn("evaluate: test session {} has no motion for both people; skipped", e.id);
      continue;
    }
    entries.push_back(&e);
  }
  // Every generated file is there before any work starts.
  for (const std::string& dir : generated_dirs) {
    for (const SessionEntry* e : entries) {
      for (const char* p : {"a", "b"}) {
        std::string path = fmt::format("{}/{}/person_{}.bvh", dir, e->id, p);
        if (!fs::is_regular_file(path))
          throw InputError(
              fmt::format("{}: missing (the test split holds session {})", path, e->id));
      }
    }
  }
  std::vector<Session> sessions;
  for (const SessionEntry* ep : entries) {
    const SessionEntry& e = *ep;
    Session s;
    s.id = e.id;
    for (int p = 0; p < 2; ++p) {
      s.motion[p] = load_person_motion(config, manifest, e, p, rig).motion;
      s.onsets[p] = onsets_of(e.people[p].track(), bo);
    }
    read_speech(s, e, fps);
    sessions.push_back(std::move(s));
  }
  Progress progress("evaluate", static_cast<int64_t>(sessions.size() * (1 + generated_dirs.size())),
                    "sessions");
  std::vector<Clip> real;
  for (const Session& s : sessions) {
    auto c = clips_of(s.id, s.motion, s.onsets, config, js, fgd, forward);
    real.insert(real.end(), std::make_move_iterator(c.begin()), std::make_move_iterator(c.end()));
    progress.advance(1, "real " + s.id);
  }
  if (real.empty())
    throw InputError("evaluate: the test sessions hold no full clip of eval.clip_frames frames");
  Reference ref;
  Eigen::MatrixXd kin(2 * real.size(), real[0].kinetic[0].size());
  for (size_t i = 0; i < real.size(); ++i) {
    ref.latents.add(real[i].latents), ref.distances.add(real[i].distances);
    kin.row(2 * i) = real[i].kinetic[0].transpose(),
                kin.row(2 * i + 1) = real[i].kinetic[1].transpose();
  }
  ref.kinetic_mean = kin.colwise().mean().transpose();
  ref.kinetic_std =
      ((kin.rowwise() - ref.kinetic_mean.transpose()).colwise().squaredNorm() / kin.rows())
          .cwiseSqrt()
          .transpose();
  Report report;
  nlohmann::json& j = report.metrics;
  j["systems"] = nlohmann::json::array();
  nlohmann::json r = score(real, ref, config, skeleton, groups);
  // The real row's FGD and FDD are 0 by definition (the set against itself) and get no
  // interval; what two real samples score instead is the split-half noise floor: the clips
  // of even index against those of odd index.
  {
    GaussianStats lat[2], dist[2];
    for (size_t i = 0; i < real.size(); ++i)
      lat[i % 2].add(real[i].latents), dist[i % 2].add(real[i].distances);
    const bool two = real.size() >= 4;
    r["fgd"]["ci95"] = r["fdd"]["ci95"] = nullptr;
    r["fgd"]["split_half"] = two ? nlohmann::json(frechet_distance(lat[0], lat[1])) : nullptr;
    r["fdd"]["split_half"] = two ? nlohmann::json(frechet_distance(dist[0], dist[1])) : nullptr;
  }
  {
    std::vector<InteractionClip> own, unrelated;
    for (size_t i = 0; i < sessions.size(); ++i) {
      const Session& si = sessions[i];
      auto c = interaction_clips(interaction_input(si, si.motion[0], si.motion[1]), js, forward,
                                 ec.clip_frames);
      own.insert(own.end(), c.begin(), c.end());
      if (sessions.size() < 2) continue;
      // A of this session with B of the next, B standing where this session's B stood, each with
      // their own speech; no events (nobody responded to anybody).
      const Session& sj = sessions[(i + 1) % sessions.size()];
      Motion b = sj.motion[1];
      place_like(b, si.motion[1], forward);
      InteractionInput pair = interaction_input(si, si.motion[0], b);
      pair.talking[1] = sj.talking[1];
      pair.nod_events[0].clear(), pair.nod_events[1].clear();
      c = interaction_clips(pair, js, forward, ec.clip_frames);
      unrelated.insert(unrelated.end(), c.begin(), c.end());
    }
    r["interaction"] = interaction_score(own, ec.bootstrap, static_cast<uint64_t>(ec.seed));
    if (!unrelated.empty())
      r["interaction_unrelated"] =
          interaction_score(unrelated, ec.bootstrap, static_cast<uint64_t>(ec.seed));
  }
  r["name"] = "real";
  r["dir"] = config.data.manifest;
  j["systems"].push_back(r);
  // The director's targets per session: each folder's own, else the first folder's that has
  // some (the undirected generator scored against the directed run's targets).
  std::vector<std::vector<SessionTargets>> targets(generated_dirs.size());
  int targets_from = -1;
  for (size_t d = 0; d < generated_dirs.size(); ++d) {
    bool any = false;
    for (const Session& s : sessions) {
      targets[d].push_back(read_session_targets(generated_dirs[d] + "/" + s.id, fps));
      any = any || !targets[d].back().empty();
    }
    if (any && targets_from < 0) targets_from = static_cast<int>(d);
  }
  for (size_t d = 0; d < generated_dirs.size(); ++d) {
    const std::string& dir = generated_dirs[d];
    bool own = false;
    for (const auto& t : targets[d]) own = own || !t.empty();
    const int from = own ? static_cast<int>(d) : targets_from;
    ConstraintErrors errors;
    const std::string unit =
        length_units.empty() ? "auto" : length_units[length_units.size() == 1 ? 0 : d];
    std::vector<Clip> clips;
    std::vector<InteractionClip> interaction;
    for (const Session& s : sessions) {
      Motion g[2];
      for (int p = 0; p < 2; ++p) {
        std::string path = fmt::format("{}/{}/person_{}.bvh", dir, s.id, p ? "b" : "a");
        Motion m = bvh_to_motion(read_bvh(path));
        check_same_skeleton(m.skeleton, path, rig.source, config.data.store, false);
        double scale = 1.0;
        if (unit == "auto") {
          auto [name, metres] = infer_length_unit(m.skeleton, rig.source);
          scale = metres;
          if (p == 0 && &s == &sessions.front())
            log::info("evaluate: {}: lengths read in {} (its bones against the store's)", dir,
                      name);
        } else {
          scale = metres_per_length_unit(unit);
        }
        if (scale != 1.0) scale_motion(m, scale);
        if (std::abs(m.fps - fps) > 1e-9) m = resample(m, fps);
        g[p] = fold_motion(m, rig);
      }
      if (from >= 0)
        add_constraint_errors(errors, g, targets[from][&s - sessions.data()], js.head, forward);
      auto c = clips_of(s.id, g, s.onsets, config, js, fgd, forward);
      clips.insert(clips.end(), std::make_move_iterator(c.begin()),
                   std::make_move_iterator(c.end()));
      auto ic = interaction_clips(interaction_input(s, g[0], g[1]), js, forward, ec.clip_frames);
      interaction.insert(interaction.end(), ic.begin(), ic.end());
      progress.advance(1, fs::path(dir).filename().string() + " " + s.id);
    }
    nlohmann::json sj = score(clips, ref, config, skeleton, groups);
    add_breakdown_ratios(sj["kinematics"], r["kinematics"]);
    sj["interaction"] =
        interaction_score(interaction, ec.bootstrap, static_cast<uint64_t>(ec.seed));
    if (from >= 0) {
      sj["constraints"] = errors.to_json();
      sj["constraints"]["targets_from"] = generated_dirs[from];
    }
    for (const char* k : {"accel", "jerk"}) {
      const double real_value = r[k]["value"].get<double>();
      sj[k]["ratio_to_real"] = real_value > 0
                                   ? nlohmann::json(sj[k]["value"].get<double>() / real_value)
                                   : nlohmann::json();
    }
    sj["name"] = fs::path(dir).lexically_normal().filename().string();
    if (sj["name"] == "") sj["name"] = dir;
    sj["dir"] = dir;
    j["systems"].push_back(sj);
  }
  std::vector<std::string> ids;
  for (const Session& s : sessions) ids.push_back(s.id);
  j["sessions"] = ids;
  const auto& fi = fgd.info();
  j["parameters"] = {{"fps", fps},
                     {"clip_frames", ec.clip_frames},
                     {"fgd_extractor", fgd_extractor_path(config)},
                     {"fgd_window", fi.window},
                     {"fgd_hop", fi.hop},
                     {"fgd_latent", fi.latent},
                     {"fgd_reconstruction_mse", fi.reconstruction_mse},
                     {"beat_sigma_s", ec.beat_sigma_s},
                     {"beat_smooth_s", bo.smooth_s},
                     {"beat_min_separation_s", bo.min_separation_s},
                     {"dmss_window", ec.dmss_window},
                     {"dmss_max_lag", ec.dmss_max_lag},
                     {"fdd_joints",
                      [&] {
                        std::vector<std::string> n;
                        for (int k : js.key()) n.push_back(skeleton.names[k]);
                        return n;
                      }()},
                     {"upper_body_joints", static_cast<int>(js.upper.size())},
                     {"contact_height_m", ec.contact_height_m},
                     {"contact_speed_mps", ec.contact_speed_mps},
                     {"bootstrap", ec.bootstrap},
                     {"seed", ec.seed}};
  report.markdown = metrics_markdown(j);
  return report;
}

void write_report(const std::string& out_dir, const Report& report) {
  write_file_atomic(out_dir + "/metrics.json", report.metrics.dump(1) + "\n");
  write_file_atomic(out_dir + "/metrics.md", report.markdown);
}

}  // namespace sa::eval
