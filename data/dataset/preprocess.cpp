#include "data/dataset/preprocess.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "core/progress.h"
#include "data/audio/audio_features.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/motion_file.h"
#include "data/motion/features.h"
#include "data/motion/mirror.h"
#include "data/motion/motion_ops.h"
#include "data/motion/motion_state.h"

namespace fs = std::filesystem;

namespace sa {

std::map<std::string, std::string> assign_splits(const Manifest& m, double val_fraction,
                                                 double test_fraction, int64_t seed,
                                                 const std::map<std::string, std::string>& strata) {
  std::vector<std::string> ids;
  for (const auto& s : m.sessions) ids.push_back(s.id);
  std::sort(ids.begin(), ids.end());
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  if (strata.empty()) {
    std::shuffle(ids.begin(), ids.end(), rng);
  } else {
    std::map<std::string, std::vector<std::string>> groups;  // stratum -> sessions
    for (const auto& id : ids) {
      auto it = strata.find(id);
      groups[it == strata.end() ? std::string() : it->second].push_back(id);
    }
    for (auto& [name, g] : groups) std::shuffle(g.begin(), g.end(), rng);
    std::vector<std::string> order;
    std::map<std::string, size_t> next;
    for (bool dealt = true; dealt;) {
      dealt = false;
      for (auto& [name, g] : groups) {
        if (g.size() - next[name] > 1) order.push_back(g[next[name]++]), dealt = true;
      }
    }
    for (auto& [name, g] : groups) order.push_back(g[next[name]]);  // the last of each
    ids = order;
  }
  const int n = static_cast<int>(ids.size());
  auto count = [n](double fraction) {
    int c = static_cast<int>(std::lround(n * fraction));
    if (fraction > 0 && n >= 3) c = std::max(c, 1);
    return c;
  };
  int n_test = count(test_fraction), n_val = count(val_fraction);
  if (n_test + n_val >= n) n_test = n_val = 0;  // too few sessions to hold any out
  std::map<std::string, std::string> split;
  for (int i = 0; i < n; ++i)
    split[ids[i]] = i < n_test ? "test" : i < n_test + n_val ? "val" : "train";
  return split;
}

std::map<std::string, std::string> manifest_splits(const Manifest& m) {
  std::map<std::string, std::string> out;
  for (const auto& s : m.sessions) {
    if (!s.split.empty()) out[s.id] = s.split;
  }
  if (!out.empty() && out.size() != m.sessions.size()) {
    for (const auto& s : m.sessions) {
      if (s.split.empty())
        throw InputError(fmt::format("{}: session {} has no split, but {} sessions name theirs",
                                     m.path, s.id, out.size()));
    }
  }
  if (!out.empty()) log::info("preprocess: the manifest's own splits");
  return out;
}

Motion load_source_motion(const Config& cfg, const Manifest& manifest, const PersonEntry& person,
                          double* source_fps, std::vector<bool>* valid) {
  MotionFile file = read_motion_file(person.bvh);
  Motion& raw = file.motion;
  if (!file.in_metres) scale_motion(raw, manifest.metres_per_unit());
  if (source_fps) *source_fps = raw.fps;
  Motion out = std::abs(raw.fps - cfg.data.fps) < 1e-9 ? raw : resample(raw, cfg.data.fps);
  if (valid) {
    // Each frame at data.fps is valid when the source frames around it are.
    valid->assign(out.frames, true);
    for (int f = 0; f < out.frames; ++f) {
      const double at = f * raw.fps / cfg.data.fps;
      const int lo = std::clamp(static_cast<int>(std::floor(at)), 0, raw.frames - 1);
      const int hi = std::clamp(static_cast<int>(std::ceil(at)), 0, raw.frames - 1);
      (*valid)[f] = file.valid[lo] && file.valid[hi];
    }
  }
  return out;
}

void check_same_skeleton(const Skeleton& s, const std::string& file, const Skeleton& ref,
                         const std::string& ref_file, bool channels) {
  if (s.names.size() != ref.names.size()) {
    throw InputError(fmt::format("{}: {} joints, but {} has {}", file, s.names.size(), ref_file,
                                 ref.names.size()));
  }
  for (int j = 0; j < s.size(); ++j) {
    if (s.names[j] != ref.names[j] || s.parents[j] != ref.parents[j]) {
      throw InputError(fmt::format("{}: joint {} is '{}', but {} has '{}' there", file, j,
                                   s.names[j], ref_file, ref.names[j]));
    }
    if (channels && j > 0 && s.has_position_channels(j) != ref.has_position_channels(j)) {
      throw InputError(fmt::format("{}: joint '{}' {} position channels, but in {} it {}", file,
                                   s.names[j], s.has_position_channels(j) ? "has" : "has no",
                                   ref_file, ref.has_position_channels(j) ? "has" : "has none"));
    }
  }
}

PersonMotion load_person_motion(const Config& cfg, const Manifest& manifest,
                                const SessionEntry& session, size_t i, const FeatureRig& rig) {
  const PersonEntry& person = session.people.at(i);
  PersonMotion t;
  double source_fps = 0;
  Motion source = load_source_motion(cfg, manifest, person, &source_fps, &t.valid);
  check_same_skeleton(source.skeleton, person.bvh, rig.source, "the store's skeleton");
  t.motion = fold_motion(source, rig);
  const std::string& states = !person.states.empty() ? person.states : session.states;
  t.states = !states.empty() ? read_states_csv(states, source_fps, t.motion.frames, cfg.data.fps)
                             : derive_states(t.motion, {cfg.data.walk_speed, cfg.data.sit_height});
  t.states_file = states;
  t.source_fps = source_fps;
  return t;
}

namespace {

// One person's motion at the store's rate, with states and both audio streams.
struct PersonTrack {
  Motion motion;
  std::vector<MotionState> states;
  FeatureMatrix audio_self, audio_partner;
  int frames = 0;           // usable frames (motion and audio both present)
  std::vector<bool> valid;  // per frame: the motion file marks it valid
  // Per frame, the partner's root on the floor in this person's heading frame (x forward along
  // the heading, z as the canonical frame has it); empty without a partner with motion.
  std::vector<Eigen::Vector2f> partner;
};

class Preprocessor {
 public:
  explicit Preprocessor(const Config& c) : cfg_(c), manifest_(read_manifest(c.data.manifest)) {
    audio_opts_ = audio_feature_options(c.audio, c.data.fps);
    if (c.audio.features == "wavlm" && c.audio.wavlm_dir.empty()) {
      throw ConfigError(c.source_file +
                        ": audio.wavlm_dir: is required when audio.features is wavlm");
    }
    audio_opts_.cache_dir = c.audio.cache_dir.empty()
                                ? (fs::path(c.data.store).parent_path() / "audio_cache").string()
                                : c.audio.cache_dir;
    if (fs::path(c.data.store).parent_path().empty() && c.audio.cache_dir.empty()) {
      audio_opts_.cache_dir = "audio_cache";
    }
  }

  PreprocessSummary run() {
    if (cfg_.data.store.empty()) throw ConfigError(cfg_.source_file + ": data.store: is required");
    survey_rig();
    std::map<std::string, std::string> strata;  // each session's dominant state
    for (const auto& session : manifest_.sessions) {
      std::map<MotionState, int> frames;
      for (size_t i = 0; i < session.people.size(); ++i) {
        if (session.people[i].bvh.empty()) continue;
        for (MotionState st : load_motion(session, i).states) ++frames[st];
      }
      auto best = std::max_element(frames.begin(), frames.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      });
      if (best != frames.end()) strata[session.id] = motion_state_name(best->first);
    }
    auto splits = manifest_splits(manifest_);
    if (splits.empty())
      splits = assign_splits(manifest_, cfg_.data.val_fraction, cfg_.data.test_fraction,
                             cfg_.runtime.seed, strata);
    for (const char* name : {"test", "val"}) {
      std::string list;
      for (const auto& [id, sp] : splits)
        if (sp == name) list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", id, strata[id]);
      if (!list.empty()) log::info("preprocess: {} sessions: {}", name, list);
    }
    PreprocessSummary summary;
    summary.sessions = static_cast<int>(manifest_.sessions.size());
    int people = 0;
    for (const auto& s : manifest_.sessions) {
      for (const auto& p : s.people) people += !p.bvh.empty();
    }
    write_atomic_with(cfg_.data.store, [&](const std::string& tmp) {
      std::unique_ptr<ClipStoreWriter> writer;
      Progress progress("preprocess", people, "people");
      for (const auto& session : manifest_.sessions) {
        std::vector<FeatureMatrix> audio;
        for (const auto& p : session.people) {
          audio.push_back(audio_features(p.audio, p.audio_channel, audio_opts_));
        }
        for (size_t i = 0; i < session.people.size(); ++i) {
          const PersonEntry& person = session.people[i];
          if (person.bvh.empty()) continue;
          PersonTrack track = load_track(session, i, audio);
          if (!writer) writer = std::make_unique<ClipStoreWriter>(tmp, make_meta(track));
          if (session.people.size() == 2 && !session.people[1 - i].bvh.empty())
            track.partner = partner_track(track.motion, load_motion(session, 1 - i).motion);
          const std::string& split = splits.at(session.id);
          bool mirror = cfg_.data.mirror && split == "train";
          for (int variant = 0; variant < (mirror ? 2 : 1); ++variant) {
            if (variant == 1) track.motion = mirror_motion(track.motion, *mirror_plan_);
            ClipBatch batch =
                make_clips(track, session.id, static_cast<int>(i), variant == 1, split);
            if (batch.invalid && variant == 0) {
              const int bad =
                  static_cast<int>(std::count(track.valid.begin(), track.valid.end(), false));
              log::info("preprocess: {}: {} of {} frames marked not valid: {} of {} clips left out",
                        person.bvh, bad, track.valid.size(), batch.invalid,
                        batch.invalid + batch.count);
            }
            summary.clips_per_split[split] += batch.count;
            writer->append(batch);
          }
          progress.advance(1, session.id);
        }
      }
      if (!writer) throw InputError(manifest_.path + ": no person with motion");
      summary.clips = writer->finish();
      summary.motion_dim = meta_.motion_dim;
      summary.audio_dim = meta_.audio_dim;
      writer.reset();
      if (summary.clips == 0) {
        throw InputError(fmt::format("{}: no clip of {} frames fits any sequence", manifest_.path,
                                     cfg_.data.clip_frames));
      }
    });
    return summary;
  }

 private:
  // The first pass: every person's skeleton is the first one's, and what moves over the data
  // picks the features' rig (data.root_joint, translated joints).
  void survey_rig() {
    RigSurvey survey;
    Skeleton first;
    std::string first_file;
    std::map<long, int> rates;  // the files' own frame rates (milli-fps) and how many have each
    int files = 0;
    for (const auto& session : manifest_.sessions) {
      for (const auto& person : session.people) {
        if (person.bvh.empty()) continue;
        double fps = 0;
        Motion m = load_source_motion(cfg_, manifest_, person, &fps);
        ++rates[std::lround(fps * 1000)], ++files;
        if (first_file.empty())
          first = m.skeleton, first_file = person.bvh;
        else
          check_same_skeleton(m.skeleton, person.bvh, first, first_file);
        survey.add(m);
      }
    }
    if (first_file.empty()) throw InputError(manifest_.path + ": no person with motion");
    for (const auto& [milli, n] : rates) {
      if (std::abs(milli / 1000.0 - cfg_.data.fps) > 1e-3)
        log::info("preprocess: {} of {} BVH files at {:g} fps, resampled to data.fps {}", n, files,
                  milli / 1000.0, cfg_.data.fps);
    }
    std::string why;
    rig_ = make_feature_rig(first, survey, cfg_.data.root_joint,
                            cfg_.source_file + ": data.root_joint", &why);
    rotation_order_ = read_motion_file(first_file).rotation_order;
    std::string moving, jitter;
    for (int k : rig_.skeleton.translated) moving += " " + rig_.skeleton.names[k];
    for (size_t i = 1; i < rig_.joints.size(); ++i) {
      const int j = rig_.joints[i];
      if (survey.mean_translation(j))
        jitter += fmt::format(" {} ({:.2f} mm)", rig_.source.names[j],
                              1000 * survey.translation_range_m[j]);
    }
    log::info("preprocess: features' root {}: {}{}{}{}", rig_.source.names[rig_.root], why,
              rig_.folds() ? " (the joints above it folded into it)" : "",
              moving.empty() ? "" : "; translations as features:" + moving,
              jitter.empty() ? ""
                             : fmt::format("; translations within {:.0f} mm held at their mean:{}",
                                           1000 * RigSurvey::kTranslatesM, jitter));
  }

  // `check_states`: warn when a states file does not fit its motion (once per person: the
  // store's own pass, not the stratification's or the partner's).
  PersonTrack load_motion(const SessionEntry& session, size_t i, bool check_states = false) const {
    PersonTrack t;
    PersonMotion pm = load_person_motion(cfg_, manifest_, session, i, rig_);
    const StatesAgreement a = check_states && !pm.states_file.empty()
                                  ? states_agreement(pm.motion, pm.states)
                                  : StatesAgreement{};
    if (a.suspect)
      log::warn(
          "{}: the root moves {:.2f} m/s on its {} 'stand' frames and {:.2f} m/s on its {} "
          "'walk' frames: are its frames at {}'s rate ({:g} fps)?",
          pm.states_file, a.stand_speed, a.stand_frames, a.walk_speed, a.walk_frames,
          session.people[i].bvh, pm.source_fps);
    t.motion = std::move(pm.motion);
    t.states = std::move(pm.states);
    t.valid = std::move(pm.valid);
    return t;
  }

  PersonTrack load_track(const SessionEntry& session, size_t i,
                         const std::vector<FeatureMatrix>& audio) {
    const PersonEntry& person = session.people[i];
    PersonTrack t = load_motion(session, i, true);
    t.audio_self = audio[i];
    const int A = static_cast<int>(audio[i].cols());
    if (session.people.size() == 2) {
      t.audio_partner = audio[1 - i];
    } else {
      log::warn("session {}: one person only; the partner audio is silence", session.id);
      t.audio_partner = FeatureMatrix::Zero(audio[i].rows(), A);
    }
    // A track's usable length is the shortest of its motion and both audio streams: refuse
    // lengths further apart than data.max_length_mismatch_s (a cut or wrong file), log the trim.
    const double fps = cfg_.data.fps, tolerance = cfg_.data.max_length_mismatch_s;
    const double motion_s = t.motion.frames / fps;
    auto check = [&](const char* whose, const std::string& wav, const FeatureMatrix& a) {
      const double audio_s = a.rows() / fps;
      if (std::abs(audio_s - motion_s) > tolerance) {
        throw InputError(
            fmt::format("{}: the motion lasts {:.2f} s but {} audio {} lasts {:.2f} s, more than "
                        "data.max_length_mismatch_s ({} s) apart",
                        person.bvh, motion_s, whose, wav, audio_s, tolerance));
      }
    };
    check("its", person.audio, t.audio_self);
    if (session.people.size() == 2)
      check("the partner's", session.people[1 - i].audio, t.audio_partner);
    t.frames = std::min<int>({t.motion.frames, static_cast<int>(t.audio_self.rows()),
                              static_cast<int>(t.audio_partner.rows())});
    const int longest = std::max<int>({t.motion.frames, static_cast<int>(t.audio_self.rows()),
                                       static_cast<int>(t.audio_partner.rows())});
    if (longest > t.frames) {
      log::info(
          "{}: motion {:.2f} s, audio {:.2f} s, partner audio {:.2f} s: trimmed to {:.2f} s "
          "({} frames cut from the longest)",
          person.bvh, motion_s, t.audio_self.rows() / fps, t.audio_partner.rows() / fps,
          t.frames / fps, longest - t.frames);
    }
    return t;
  }

  StoreMeta make_meta(const PersonTrack& t) {
    const Skeleton& s = t.motion.skeleton;
    meta_.fps = cfg_.data.fps;
    meta_.clip_frames = cfg_.data.clip_frames;
    set_rig(meta_, rig_);
    meta_.rotation_order = rotation_order_;
    meta_.audio_dim = static_cast<int>(t.audio_self.cols());
    meta_.audio_features = audio_feature_settings(audio_opts_);
    auto pairs = find_mirror_pairs(s, cfg_.data.mirror_pairs);
    forward_ = skeleton_forward(s, pairs);
    if (cfg_.data.mirror) mirror_plan_ = plan_mirror(s, cfg_.data.mirror_pairs);
    return meta_;
  }

  // Where the partner stands, frame by frame, in the frame a clip starting there is put in
  // (own root at the origin, heading along +X): unmirrored; a mirrored clip negates z.
  std::vector<Eigen::Vector2f> partner_track(const Motion& own, const Motion& partner) const {
    std::vector<Eigen::Vector2f> out;
    const int frames = std::min(own.frames, partner.frames);
    for (int f = 0; f < frames; ++f) {
      const Eigen::Vector3d d = quat_from_yaw(-heading(own, f, forward_)) *
                                (partner.root_positions[f] - own.root_positions[f]);
      out.emplace_back(static_cast<float>(d.x()), static_cast<float>(d.z()));
    }
    return out;
  }

  ClipBatch make_clips(const PersonTrack& t, const std::string& session, int person, bool mirrored,
                       const std::string& split) const {
    const int K = cfg_.data.clip_frames, D = meta_.motion_dim, A = meta_.audio_dim;
    ClipBatch b;
    for (int start = 0; start + K <= t.frames; start += cfg_.data.stride_frames) {
      // A clip with a frame the file marks invalid (Seamless' is_valid) is left out, counted.
      if (std::find(t.valid.begin() + start, t.valid.begin() + start + K, false) !=
          t.valid.begin() + start + K) {
        ++b.invalid;
        continue;
      }
      Motion clip = slice_motion(t.motion, start, K);
      double yaw = -heading(clip, 0, forward_);
      Eigen::Vector3d p = quat_from_yaw(yaw) * clip.root_positions[0];
      Eigen::Vector3d shift(-p.x(), 0.0, -p.z());
      transform_motion(clip, yaw, shift);
      std::optional<Eigen::Vector3d> prev;
      if (start > 0) prev = quat_from_yaw(yaw) * t.motion.root_positions[start - 1] + shift;
      FeatureMatrix f = motion_to_features(clip, prev);
      b.motion.insert(b.motion.end(), f.data(), f.data() + static_cast<size_t>(K) * D);
      b.audio_self.insert(b.audio_self.end(), t.audio_self.row(start).data(),
                          t.audio_self.row(start).data() + static_cast<size_t>(K) * A);
      b.audio_partner.insert(b.audio_partner.end(), t.audio_partner.row(start).data(),
                             t.audio_partner.row(start).data() + static_cast<size_t>(K) * A);
      for (int k = 0; k < K; ++k) b.state.push_back(static_cast<uint8_t>(t.states[start + k]));
      b.session.push_back(session);
      b.person.push_back(person);
      b.mirrored.push_back(mirrored ? 1 : 0);
      b.start_frame.push_back(start);
      b.split.push_back(split);
      if (start < static_cast<int>(t.partner.size())) {
        b.partner_xz.push_back(t.partner[start].x());
        b.partner_xz.push_back(mirrored ? -t.partner[start].y() : t.partner[start].y());
      } else {
        b.partner_xz.insert(b.partner_xz.end(), 2, std::nanf(""));
      }
      ++b.count;
    }
    return b;
  }

  const Config& cfg_;
  Manifest manifest_;
  AudioFeatureOptions audio_opts_;
  StoreMeta meta_;
  FeatureRig rig_;
  std::string rotation_order_ = "ZXY";
  Eigen::Vector3d forward_ = Eigen::Vector3d::UnitZ();
  std::optional<MirrorPlan> mirror_plan_;
};

}  // namespace

PreprocessSummary preprocess(const Config& config) { return Preprocessor(config).run(); }

}  // namespace sa
