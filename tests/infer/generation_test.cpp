// Generation on a small model trained once for the suite: seamless round joins, gaze and
// root guidance against unguided runs, every control scope, determinism, world placement.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/errors.h"
#include "data/audio/audio_features.h"
#include "data/audio/audio_io.h"
#include "data/audio/mel_features.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "infer/dyad_generator.h"
#include "scene/world.h"
#include "tests/agent/http_test_server.h"
#include "tests/infer/fixture_model.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

// A checkpoint is refused when this build computes other audio features for its settings: of
// another number, or of the same number and another meaning (the bank before it ran on through
// speech); a checkpoint without the features' name is judged by their number.
TEST(TrainedAudio, AFeatureSetOfAnotherWidthOrMeaningIsRefused) {
  AudioFeatureOptions o;
  o.turn = true;
  o.turn_bank = true;
  const int width = audio_feature_dim(o);
  EXPECT_NO_THROW(check_trained_audio("m.pt", width, audio_feature_settings(o), o));
  EXPECT_NO_THROW(check_trained_audio("m.pt", width, "", o));
  auto message = [&](int w, const std::string& trained) {
    try {
      check_trained_audio("m.pt", w, trained, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string same_width = message(width, "mel+turn+bank");
  EXPECT_NE(same_width.find("m.pt"), std::string::npos) << same_width;
  EXPECT_NE(same_width.find("'mel+turn+bank'"), std::string::npos) << same_width;
  EXPECT_NE(same_width.find("'mel+turn+end-bank'"), std::string::npos) << same_width;
  const std::string narrow = message(width - 10, "mel+turn");
  EXPECT_NE(narrow.find("trained on " + std::to_string(width - 10) + " audio features"),
            std::string::npos)
      << narrow;
}

class Generation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    at::set_num_threads(1);  // one thread: the suite's model and samples repeat exactly
    dir_ = new test::TempDir();
    Config c = test::fixture_model(*dir_ / "model");
    config_ = new Config(c);
    config_->infer.ddim.steps = 20;
    config_->infer.placement.state = "walk";  // the fixture's clips all walk
    AudioFeatureOptions o;
    data_ = new std::string(std::filesystem::path(c.data.manifest).parent_path().string());
    audio_a_ = new FeatureMatrix(audio_features(*data_ + "/s00_a.wav", -1, o));
    audio_b_ = new FeatureMatrix(audio_features(*data_ + "/s00_b.wav", -1, o));
  }
  static void TearDownTestSuite() {
    delete audio_a_, delete audio_b_, delete config_, delete data_, delete dir_;
  }

  GeneratedDyad run(const SignalSet& signals, uint64_t seed = 5, double tau = 0.8) {
    Config c = *config_;
    c.infer.guidance.tau = tau;
    DyadGenerator g = load_generator(c.run.dir + "/checkpoints/last.pt", c);
    return g.generate(*audio_a_, *audio_b_, signals, seed);
  }

  static test::TempDir* dir_;
  static std::string* data_;  // the fixture dataset's folder
  static Config* config_;
  static FeatureMatrix *audio_a_, *audio_b_;
};
test::TempDir* Generation::dir_ = nullptr;
std::string* Generation::data_ = nullptr;
Config* Generation::config_ = nullptr;
FeatureMatrix* Generation::audio_a_ = nullptr;
FeatureMatrix* Generation::audio_b_ = nullptr;

// Mean angle (degrees) on the floor between A's head direction (`axis` in the head's frame: the
// fixture faces +Z at rest) and the direction to B's head, frames [f0, f1).
double gaze_error_deg(const GeneratedDyad& d, int f0, int f1,
                      const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  int head = d.motion[0].skeleton.find("Head");
  auto pa = world_positions(d.motion[0]), pb = world_positions(d.motion[1]);
  auto ra = world_rotations(d.motion[0]);
  const int J = d.motion[0].joints();
  double total = 0;
  for (int f = f0; f < f1; ++f) {
    // On the floor: a gaze sets the head's heading, its pitch stays the model's.
    Eigen::Vector3d dir = ra[f * J + head] * axis;
    Eigen::Vector3d to_b = pb[f * J + head] - pa[f * J + head];
    dir.y() = 0, to_b.y() = 0;
    total += std::acos(std::clamp(dir.normalized().dot(to_b.normalized()), -1.0, 1.0)) * 180 / M_PI;
  }
  return total / (f1 - f0);
}

// Mean joint speed (m/frame) from frame f - 1 to f.
double joint_speed(const std::vector<Eigen::Vector3d>& w, int J, int f) {
  double s = 0;
  for (int j = 0; j < J; ++j) s += (w[f * J + j] - w[(f - 1) * J + j]).norm();
  return s / J;
}

// Rounds join without seams: the speed into each round's first new frame (and the two after
// it) stays within the 99th percentile of the speeds inside the windows.
TEST_F(Generation, RoundsJoinWithoutSeams) {
  GeneratedDyad d = run(SignalSet{});
  const int K = 150, hop = 75;
  for (int p = 0; p < 2; ++p) {
    auto w = world_positions(d.motion[p]);
    const int J = d.motion[p].joints(), F = d.motion[p].frames;
    std::vector<double> within, joins;
    for (int f = 1; f < F; ++f) {
      const int into = f - K;  // frames since the first join
      const bool near_join = into >= 0 && into % hop < 3;
      (near_join ? joins : within).push_back(joint_speed(w, J, f));
    }
    ASSERT_FALSE(joins.empty());
    std::sort(within.begin(), within.end());
    const double p99 = within[within.size() * 99 / 100];
    const double worst = *std::max_element(joins.begin(), joins.end());
    std::printf("person %d: within-window p99 %.4f m/frame, median %.4f; join frames max %.4f\n", p,
                p99, within[within.size() / 2], worst);
    EXPECT_LE(worst, p99) << "person " << p;
  }
}

TEST_F(Generation, GazeGuidanceTurnsTheHeadTowardThePartner) {
  SignalSet gaze;
  gaze.signals.push_back({SignalType::kGaze, 0, 1.0, 3.0});
  // Measured along the facing the guidance steers (infer.head_axis data: the fixture's mean
  // pose), as `evaluate` and a viewer would read the head the data looks along.
  const Eigen::Vector3d axis =
      load_generator(config_->run.dir + "/checkpoints/last.pt", *config_).head_axis();
  std::printf("head axis %.1f deg from the rest forward\n",
              std::acos(std::clamp(axis.normalized().z(), -1.0, 1.0)) * 180 / M_PI);
  double guided = 0, free = 0, guided_rest = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const GeneratedDyad g = run(gaze, seed);
    guided += gaze_error_deg(g, 30, 120, axis) / 3,
        free += gaze_error_deg(run({}, seed), 30, 120, axis) / 3;
    guided_rest += gaze_error_deg(g, 30, 120) / 3;
  }
  std::printf("guided, measured along the rest forward: %.1f deg\n", guided_rest);
  std::printf("gaze error over the interval (3 seeds): unguided %.1f deg, guided %.1f deg\n", free,
              guided);
  // This machine, the 600-step x0 fixture model, root_decode drift, on the floor (a gaze sets
  // the heading, to within infer.gaze_tolerance_deg, 10): 135.3 deg unguided, 27.2 guided
  // (28.4 along the rest forward). Before, in 3D with the pitch set too and no tolerance: 123.4
  // deg unguided, 19.0 deg guided by projection along the head axis, 4.0 deg above the rest
  // forward (21.4 along
  // the rest forward; with infer.head_axis rest, 18.9; the 3D angle over the whole interval,
  // the body's 0.8 s turn-in included, about 1 deg after it; before the gaze aimed from the
  // turned heads and the decoded root, drift 33.4 and blend 27.9; 12.7 deg with the gradient
  // guidance).
  EXPECT_LT(guided, 0.25 * free);
}

TEST_F(Generation, RootGuidanceReachesTheMoveTarget) {
  SignalSet move;
  Signal s{SignalType::kMove, 0, 1.0, 0.0};
  s.forward_m = 0.6;
  move.signals.push_back(s);
  // The target: 0.6 m along A's initial facing (+X) from the origin, at frame 149.
  auto error = [](const GeneratedDyad& d) {
    Eigen::Vector3d p = d.motion[0].root_positions[149];
    return std::hypot(p.x() - 0.6, p.z());
  };
  double guided = 0, free = 0;
  for (uint64_t seed : {1, 2, 3})
    guided += error(run(move, seed)) / 3, free += error(run({}, seed)) / 3;
  std::printf("root end error (3 seeds): unguided %.3f m, guided %.3f m\n", free, guided);
  // This machine, the 600-step x0 fixture model, root_decode drift: 1.224 m unguided, 0.138 m
  // guided by projection (blend: 1.081 and 0.114; 0.536 m with the gradient guidance, which
  // this would not let pass): the guided end within a third of the 0.6 m move of its target.
  EXPECT_LT(guided, 0.2);
  EXPECT_LT(guided, 0.3 * free);
  EXPECT_EQ(run(move).rounds[0]["state"][0], "walk");
}

// The output filters are a stage after sampling (infer/postprocess.h): the raw motion is the
// network's frames of each round decoded alone. With every filter off the two are the same bit
// for bit; with
// the join alone they agree on the first round (nothing to join) and part after it; the
// upper-body low-pass lowers the upper body's jerk. Each round's record lists what was done.
TEST_F(Generation, RawOutputIsTheNetworksFramesBeforeTheFilters) {
  auto generate = [&](double join, double smooth, bool ground, bool head = true) {
    Config c = *config_;
    c.infer.post.join_frames = static_cast<int>(join);
    c.infer.post.output_smooth_s = smooth;
    c.infer.post.output_smooth_head = head;
    c.infer.post.still_smooth_s = 0;
    c.infer.post.ground = ground;
    DyadGenerator g = load_generator(c.run.dir + "/checkpoints/last.pt", c);
    return g.generate(*audio_a_, *audio_b_, SignalSet{}, 5);
  };
  auto same = [](const Motion& a, const Motion& b, int f0, int f1) {
    const int J = a.joints();
    for (int f = f0; f < f1; ++f) {
      if (!a.root_positions[f].isApprox(b.root_positions[f], 0)) return false;
      for (int j = 0; j < J; ++j)
        if (!a.rot(f, j).coeffs().isApprox(b.rot(f, j).coeffs(), 0)) return false;
    }
    return true;
  };
  const GeneratedDyad off = generate(0, 0, false);
  for (int p = 0; p < 2; ++p) {
    ASSERT_EQ(off.raw[p].frames, off.motion[p].frames);
    EXPECT_TRUE(same(off.raw[p], off.motion[p], 0, off.motion[p].frames)) << p;
  }
  ASSERT_GE(off.rounds.size(), 2u);
  ASSERT_EQ(off.rounds[1]["postprocess"].size(), 1u);  // the root decode alone
  EXPECT_EQ(off.rounds[1]["postprocess"][0]["step"], "root_decode");

  const GeneratedDyad joined = generate(15, 0, false);
  const int K = 150;
  EXPECT_TRUE(same(joined.raw[0], joined.motion[0], 0, K));
  EXPECT_FALSE(same(joined.raw[0], joined.motion[0], K, K + 15));
  // The rounds after the first are sampled from the motion as filtered (their known frames):
  // the first round's raw frames are the unfiltered run's, the later ones are not.
  EXPECT_TRUE(same(joined.raw[0], off.motion[0], 0, K));
  EXPECT_FALSE(same(joined.raw[0], off.motion[0], K, joined.raw[0].frames));
  EXPECT_EQ(joined.rounds[0]["postprocess"].size(), 1u);  // round 0: nothing known to join
  EXPECT_EQ(joined.rounds[1]["postprocess"][0]["step"], "join");
  EXPECT_EQ(joined.rounds[1]["postprocess"][0]["frames"], 15);

  const GeneratedDyad smoothed = generate(15, 0.1, true);
  auto upper_jerk = [](const Motion& m) {
    const auto w = world_positions(m);
    const int J = m.joints(), head = m.skeleton.find("Head");
    double s = 0;
    for (int f = 3; f < m.frames; ++f)
      s += (w[f * J + head] - 3 * w[(f - 1) * J + head] + 3 * w[(f - 2) * J + head] -
            w[(f - 3) * J + head])
               .norm();
    return s / (m.frames - 3);
  };
  EXPECT_LT(upper_jerk(smoothed.motion[0]), 0.8 * upper_jerk(smoothed.raw[0]));
  const auto& steps = smoothed.postprocess;
  std::vector<std::string> names;
  for (const auto& s : steps) names.push_back(s["step"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"clamp_x0", "seam", "root_decode", "join", "output_smooth",
                                      "still_smooth", "foot_lock", "ground"}));
  EXPECT_EQ(steps[1]["frames"], 0);  // infer.seam_frames: off by default
  EXPECT_EQ(steps[1]["where"], "sampler");
  EXPECT_EQ(steps[4]["sigma_s"], 0.1);
  EXPECT_FALSE(steps[6]["on"].get<bool>());  // infer.foot_lock: off by default
  EXPECT_FALSE(steps[6].contains("a"));
  EXPECT_TRUE(steps[7]["on"].get<bool>());
  EXPECT_TRUE(steps[7].contains("a"));
  // infer.output_smooth_head false: the low-pass leaves the head and the neck as sampled (their
  // nods), the rest of the upper body low-passed as before.
  const GeneratedDyad nods = generate(0, 0.1, false, false);
  const Skeleton& sk = nods.motion[0].skeleton;
  const int head = sk.find("Head"), arm = sk.find("LeftArm");
  ASSERT_GE(head, 0);
  ASSERT_GE(arm, 0);
  double head_diff = 0, arm_diff = 0;
  for (int f = 0; f < nods.motion[0].frames; ++f) {
    head_diff =
        std::max(head_diff, nods.motion[0].rot(f, head).angularDistance(nods.raw[0].rot(f, head)));
    arm_diff =
        std::max(arm_diff, nods.motion[0].rot(f, arm).angularDistance(nods.raw[0].rot(f, arm)));
  }
  EXPECT_EQ(head_diff, 0.0);
  EXPECT_GT(arm_diff, 1e-4);
  EXPECT_EQ(nods.rounds[1]["postprocess"][0]["head"], false);
}

TEST_F(Generation, CoversTheAudioAndPlacesBothPeople) {
  GeneratedDyad d = run({});
  EXPECT_EQ(d.motion[0].frames, aligned_frames(8.0, 30));
  EXPECT_EQ(d.motion[1].frames, d.motion[0].frames);
  EXPECT_EQ(d.rounds.size(), 3u);  // 240 frames: windows at 0, 75, 150
  EXPECT_EQ(d.rounds[1]["new_frames"], nlohmann::json::array({150, 225}));
  EXPECT_EQ(d.rounds[2]["new_frames"], nlohmann::json::array({225, 240}));
}

TEST_F(Generation, SameSeedSameOutputBitForBit) {
  GeneratedDyad a = run({}, 7), b = run({}, 7), c = run({}, 8);
  ASSERT_EQ(a.motion[0].root_positions.size(), b.motion[0].root_positions.size());
  bool same = true, differs = false;
  for (size_t i = 0; i < a.motion[0].rotations.size(); ++i) {
    same = same && a.motion[0].rotations[i].coeffs() == b.motion[0].rotations[i].coeffs();
    differs = differs || a.motion[0].rotations[i].coeffs() != c.motion[0].rotations[i].coeffs();
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
}

// τ, the share of the denoising steps that are guided, changes what comes out: each scope
// gives different motion, every one with guidance meets the gaze, and none (τ = 0) does not.
TEST_F(Generation, EveryControlScopeRuns) {
  SignalSet gaze;
  gaze.signals.push_back({SignalType::kGaze, 0, 1.0, 3.0});
  std::vector<GeneratedDyad> runs;
  for (double tau : {1.0, 0.8, 0.5, 0.0}) {
    runs.push_back(run(gaze, 5, tau));
    const GeneratedDyad& d = runs.back();
    EXPECT_EQ(d.motion[0].frames, 240) << tau;
    ASSERT_EQ(d.rounds[0]["constraints"].size(), 1u) << tau;
    EXPECT_EQ(d.rounds[0]["constraints"][0]["head_frames"], nlohmann::json::array({30, 120}))
        << tau;
    std::printf("tau %.1f: A's gaze error on the gaze frames %.1f deg\n", tau,
                gaze_error_deg(d, 30, 120));
  }
  for (size_t i = 0; i < runs.size(); ++i)
    for (size_t k = i + 1; k < runs.size(); ++k) {
      double most = 0;
      for (size_t r = 0; r < runs[i].motion[0].rotations.size(); ++r)
        most = std::max(most, (runs[i].motion[0].rotations[r].coeffs() -
                               runs[k].motion[0].rotations[r].coeffs())
                                  .cwiseAbs()
                                  .maxCoeff());
      EXPECT_GT(most, 1e-3) << "scopes " << i << " and " << k << " gave the same motion";
    }
  for (size_t i = 0; i + 1 < runs.size(); ++i)
    EXPECT_LT(gaze_error_deg(runs[i], 30, 120), 0.5 * gaze_error_deg(runs.back(), 30, 120)) << i;
}

TEST_F(Generation, CliWritesBvhSignalsRoundsAndVideo) {
  std::string cfg = *dir_ / "gen.yaml";
  Config c = *config_;
  test::write_text(cfg, dump_config(c));
  test::write_text(*dir_ / "sig.json",
                   R"({"layout": {"theta_deg": 30, "phi_deg": 10, "distance_m": 1.5},
                       "signals": [{"type": "gaze", "person": "b", "start_s": 0.5, "duration_s": 1.5},
                                   {"type": "move", "person": "a", "start_s": 5.5, "forward_m": 0.3, "turn_deg": 15}]})");
  std::string out = *dir_ / "gen";
  auto r = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " +
                           (*data_ + "/s00_a.wav") + " --audio-b " + (*data_ + "/s00_b.wav") +
                           " --signals " + (*dir_ / "sig.json") + " --seed 3 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"person_a.bvh", "person_b.bvh", "signals.json", "rounds.jsonl", "video.mp4"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  Bvh a = read_bvh(out + "/person_a.bvh");
  EXPECT_EQ(a.frames, 240);
  EXPECT_EQ(a.joints.size(), 11u);
  // The output's signals file replays: the same layout and signals come back.
  SignalSet back = read_signals(out + "/signals.json");
  EXPECT_TRUE(back.has_layout);
  EXPECT_DOUBLE_EQ(back.layout.distance_m, 1.5);
  ASSERT_EQ(back.signals.size(), 2u);
  EXPECT_EQ(back.signals[1].type, SignalType::kMove);
  auto j = nlohmann::json::parse(test::read_text(out + "/signals.json"));
  EXPECT_EQ(j["rounds"][1]["state"][0], "walk");  // the move starts in round 1's new frames
  auto probe = test::run_shell("ffprobe -v error -show_entries stream=codec_type -of csv=p=0 " +
                               out + "/video.mp4");
  EXPECT_NE(probe.output.find("video"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("audio"), std::string::npos) << probe.output;
  // `constraints` reads the output back: B's 1.5 s gaze is 45 frames, A's move has its world
  // target in rounds.jsonl and ends near it (projection guidance: within 0.1 m).
  // Tracks of unequal length: the shorter person's silence is said, with how long it lasts.
  Audio shorter = read_audio(*data_ + "/s00_b.wav");
  shorter.samples.resize(static_cast<size_t>(3 * shorter.sample_rate));
  write_wav(*dir_ / "short_b.wav", shorter);
  auto un = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " +
                            (*data_ + "/s00_a.wav") + " --audio-b " + (*dir_ / "short_b.wav") +
                            " --no-agent --set infer.video=false --out " + (*dir_ / "uneven"));
  ASSERT_EQ(un.exit_code, 0) << un.output;
  EXPECT_NE(un.output.find("person B is given silence from 3.00 s, for the last 5.00 s"),
            std::string::npos)
      << un.output;
  EXPECT_NE(un.output.find("short_b.wav lasts 3.00 s"), std::string::npos) << un.output;
  EXPECT_EQ(read_bvh(*dir_ / "uneven/person_a.bvh").frames, 240);
  // --trim cuts both to the shorter track, --duration to the seconds asked; longer than both
  // tracks is refused.
  const std::string uneven = test::cli() + " generate --config " + cfg + " --audio-a " +
                             (*data_ + "/s00_a.wav") + " --audio-b " + (*dir_ / "short_b.wav") +
                             " --no-agent --set infer.video=false";
  auto tr = test::run_shell(uneven + " --trim --out " + (*dir_ / "trimmed"));
  ASSERT_EQ(tr.exit_code, 0) << tr.output;
  EXPECT_EQ(tr.output.find("given silence"), std::string::npos) << tr.output;
  EXPECT_EQ(read_bvh(*dir_ / "trimmed/person_a.bvh").frames, 90);
  EXPECT_EQ(read_bvh(*dir_ / "trimmed/person_b.bvh").frames, 90);
  auto du = test::run_shell(uneven + " --duration 2.5 --out " + (*dir_ / "cut"));
  ASSERT_EQ(du.exit_code, 0) << du.output;
  EXPECT_EQ(read_bvh(*dir_ / "cut/person_b.bvh").frames, 75);
  auto lo = test::run_shell(uneven + " --duration 20 --out " + (*dir_ / "long"));
  EXPECT_EQ(lo.exit_code, 2) << lo.output;
  EXPECT_NE(lo.output.find("--duration 20.00 s is longer than both tracks"), std::string::npos)
      << lo.output;
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "long"));
  auto ce = test::run_shell(test::cli() + " constraints --generated " + out);
  ASSERT_EQ(ce.exit_code, 0) << ce.output;
  auto e = nlohmann::json::parse(ce.output.substr(ce.output.find('{')))[out];
  EXPECT_EQ(e["gaze"]["frames"], 45);
  EXPECT_TRUE(e["gaze"]["angle_deg_a"].is_null());
  // B's gaze lands: the median frame at the edge of infer.gaze_tolerance_deg (10) from A's head,
  // within the model's own motion (14.3 on this machine; with no tolerance, drift 2.9, blend
  // 6.4); the mean counts the turn-in from where B faced at 0.5 s, 133 deg away with drift (the
  // mean 33.9), 80 with blend (18.3).
  EXPECT_LT(e["gaze"]["angle_deg_median"].get<double>(), 10.0 + 6.0);
  EXPECT_LT(e["gaze"]["angle_deg_b"].get<double>(), 45.0);
  EXPECT_EQ(e["root"]["moves"], 1);
  EXPECT_LT(e["root"]["position_error_m"].get<double>(), 0.1);
}

// One stereo file holding both people (Photoreal's layout): `--channel-a 0 --channel-b 1`
// generates exactly what the two people's own mono files do, and not what the mix does.
TEST_F(Generation, StereoChannelsGiveEachPersonTheirOwnSpeech) {
  std::string cfg = *dir_ / "stereo.yaml";
  Config c = *config_;
  c.infer.video = false;
  test::write_text(cfg, dump_config(c));
  const Audio a = read_audio(*data_ + "/s00_a.wav"), b = read_audio(*data_ + "/s00_b.wav");
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const std::string stereo = *dir_ / "both.wav";
  write_wav_channels(stereo, {a.samples, b.samples}, a.sample_rate);
  auto gen = [&](const std::string& audio, const std::string& out) {
    auto r = test::run_shell(test::cli() + " generate --config " + cfg + audio +
                             " --no-agent --seed 4 --out " + (*dir_ / out));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return r.output;
  };
  gen(" --audio-a " + *data_ + "/s00_a.wav --audio-b " + *data_ + "/s00_b.wav", "st_mono");
  gen(" --audio-a " + stereo + " --channel-a 0 --audio-b " + stereo + " --channel-b 1",
      "st_channels");
  const std::string mixed = gen(" --audio-a " + stereo + " --audio-b " + stereo, "st_mixed");
  EXPECT_NE(mixed.find("both people are given the same audio"), std::string::npos) << mixed;
  for (const char* p : {"a", "b"}) {
    const std::string f = std::string("/person_") + p + ".bvh";
    const Bvh mono = read_bvh(*dir_ / ("st_mono" + f)), ch = read_bvh(*dir_ / ("st_channels" + f)),
              mix = read_bvh(*dir_ / ("st_mixed" + f));
    ASSERT_EQ(mono.values.size(), ch.values.size()) << p;
    ASSERT_EQ(mix.values.size(), ch.values.size()) << p;
    double same = 0, apart = 0;
    for (size_t i = 0; i < ch.values.size(); ++i)
      same = std::max(same, std::abs(ch.values[i] - mono.values[i])),
      apart = std::max(apart, std::abs(ch.values[i] - mix.values[i]));
    EXPECT_LT(same, 1e-4) << p;   // the channel is the person's own track
    EXPECT_GT(apart, 0.05) << p;  // the mix is not
  }
  auto sj = nlohmann::json::parse(test::read_text(*dir_ / "st_channels/signals.json"));
  EXPECT_EQ(sj["audio"]["b"]["channel"], 1);
  // A channel the file does not have names the file and the channel.
  auto bad = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " + stereo +
                             " --channel-a 2 --audio-b " + stereo + " --no-agent --out " +
                             (*dir_ / "st_bad"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("audio channel 2 asked for, but the file has 2 channel(s)"),
            std::string::npos)
      << bad.output;
  auto noint =
      test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " + stereo +
                      " --channel-a left --audio-b " + stereo + " --out " + (*dir_ / "st_bad"));
  EXPECT_EQ(noint.exit_code, 2) << noint.output;
  EXPECT_NE(noint.output.find("--channel-a: expected a channel number (0 = the first), got 'left'"),
            std::string::npos)
      << noint.output;
}

// The director end to end: `direct` writes a direction, `generate` runs the rules director
// round by round, and the direction replays through `generate --signals`.
TEST_F(Generation, DirectorDrivesGenerationAndItsDirectionReplays) {
  std::string cfg = *dir_ / "gen_agent.yaml";
  Config c = *config_;
  c.infer.video = false;
  test::write_text(cfg, dump_config(c));
  test::write_text(*dir_ / "words.json", R"([
    {"speaker":"a","word":"Hey","start":0.3,"end":0.6},{"speaker":"a","word":"buddy","start":0.6,"end":1.0},
    {"speaker":"a","word":"I","start":1.1,"end":1.2},{"speaker":"a","word":"really","start":1.2,"end":1.6},
    {"speaker":"a","word":"love","start":1.6,"end":2.0},{"speaker":"a","word":"this","start":2.0,"end":2.4},
    {"speaker":"b","word":"Yeah","start":5.2,"end":5.6},{"speaker":"b","word":"it's","start":5.6,"end":5.9},
    {"speaker":"b","word":"great","start":5.9,"end":6.4},{"speaker":"b","word":"fun","start":6.5,"end":7.0}])");
  const std::string audio =
      " --audio-a " + (*data_ + "/s00_a.wav") + " --audio-b " + (*data_ + "/s00_b.wav");
  std::string out = *dir_ / "gen_agent";
  auto r = test::run_shell(test::cli() + " generate --config " + cfg + audio + " --transcript " +
                           (*dir_ / "words.json") + " --seed 3 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(test::read_text(out + "/signals.json"));
  EXPECT_EQ(j["agent"]["backend"], "rules");
  EXPECT_EQ(j["scene"]["context"]["closeness"], "friendly");
  EXPECT_DOUBLE_EQ(j["layout"]["theta_deg"].get<double>(), 45.0);  // L-shaped
  ASSERT_EQ(j["rounds"].size(), 3u);
  EXPECT_EQ(j["rounds"][0]["agent"]["speaker"], "a");
  EXPECT_EQ(j["rounds"][1]["agent"]["speaker"], "b");
  // Round 0 (the planned layout): B, listening, looks at A from "Hey". Round 1: A nods at B's
  // "Yeah" (whether A can also look depends on where this small walking model has gone).
  bool b_gaze = false, a_nod = false;
  for (const auto& k : j["rounds"][0]["constraints"])
    b_gaze |= k["person"] == "b" && k["kind"] == "gaze";
  for (const auto& k : j["rounds"][1]["constraints"])
    a_nod |= k["person"] == "a" && k["kind"] == "nod";
  EXPECT_TRUE(b_gaze) << j["rounds"][0].dump();
  EXPECT_TRUE(a_nod) << j["rounds"][1].dump();
  // `direct` plans the same direction without generating; it replays into `generate`.
  r = test::run_shell(test::cli() + " direct --config " + cfg + " --transcript " +
                      (*dir_ / "words.json") + " --duration 8 --out " + (*dir_ / "direction.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  SignalSet planned = read_signals(*dir_ / "direction.json");
  EXPECT_FALSE(planned.signals.empty());
  r = test::run_shell(test::cli() + " generate --config " + cfg + audio + " --signals " +
                      (*dir_ / "direction.json") + " --seed 3 --out " + (*dir_ / "replayed"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  SignalSet replayed = read_signals(*dir_ / "replayed/signals.json");
  EXPECT_EQ(replayed.signals.size(), planned.signals.size());
}

// The openai backend through the CLI against an OpenAI-compatible server on 127.0.0.1 that
// answers each module with a schema-valid reply and null token counts (as llama.cpp's server
// does): `direct` and `generate` both exit 0 with the backend's signals and usage.
TEST_F(Generation, OpenAiBackendThroughTheCliExitsZero) {
  const nlohmann::json replies = nlohmann::json::parse(R"({
    "dialogue_analyzer": {"scenario":"a chat","relationship":"friends","closeness":"friendly",
      "power":"equal","formality":"informal","emotion":{"a":"calm","b":"calm"},
      "character":{"a":"warm","b":"warm"}},
    "spatial_planner": {"reasoning":"","formation":"vis_a_vis","b_from_a":"front",
      "a_from_b":"front","b_clock":[12,0],"a_clock":[12,0],"distance_class":"social",
      "distance_cm":120,"posture_a":"stand","posture_b":"stand"},
    "spatial_predictor": {"reasoning":"","formation":"vis_a_vis",
      "a":{"adjust":false,"partner_direction":"front","partner_clock":[12,0],"move":[0,0]},
      "b":{"adjust":false,"partner_direction":"front","partner_clock":[12,0],"move":[0,0]}},
    "gesture_sync": {"reasoning":"","synchrony":"meshing","initiator":"a","responder":"b",
      "trigger":"Yeah"},
    "gaze_predictor": {"reasoning":"","a":{"action":"none","duration":"short","trigger":""},
      "b":{"action":"look_at_partner","duration":"medium","trigger":"Hey"}},
    "decision_integrator": {"reasoning":"","a":{"spatial":true,"gesture":true,"gaze":true},
      "b":{"spatial":true,"gesture":true,"gaze":true}}})");
  test::HttpTestServer server([&replies](const test::HttpRequest& req) {
    auto body = nlohmann::json::parse(req.body);
    const std::string module = body["response_format"]["json_schema"]["name"];
    nlohmann::json j = {
        {"choices",
         {{{"index", 0},
           {"message", {{"role", "assistant"}, {"content", replies.at(module).dump()}}},
           {"finish_reason", "stop"}}}},
        {"usage", {{"prompt_tokens", nullptr}, {"completion_tokens", 12}}}};
    return test::HttpReply{200, j.dump()};
  });
  std::string cfg = *dir_ / "gen_openai.yaml";
  Config c = *config_;
  c.infer.video = false;
  c.agent.backend = "openai";
  c.agent.base_url = server.url() + "/v1";
  c.agent.cache = false;
  test::write_text(cfg, dump_config(c));
  test::write_text(*dir_ / "words_openai.json", R"([
    {"speaker":"a","word":"Hey","start":0.3,"end":0.6},{"speaker":"a","word":"there","start":0.6,"end":1.0},
    {"speaker":"b","word":"Yeah","start":5.2,"end":5.6},{"speaker":"b","word":"sure","start":5.6,"end":5.9}])");
  auto r = test::run_shell(test::cli() + " direct --config " + cfg + " --transcript " +
                           (*dir_ / "words_openai.json") + " --duration 8 --out " +
                           (*dir_ / "openai_direction.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(test::read_text(*dir_ / "openai_direction.json"));
  EXPECT_EQ(j["agent"]["backend"], "openai");
  EXPECT_GE(j["agent"]["usage"]["gaze_predictor"]["completion_tokens"].get<int>(), 12);
  EXPECT_FALSE(j["signals"].empty());
  r = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " +
                      (*data_ + "/s00_a.wav") + " --audio-b " + (*data_ + "/s00_b.wav") +
                      " --transcript " + (*dir_ / "words_openai.json") + " --seed 3 --out " +
                      (*dir_ / "gen_openai"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(test::read_text(*dir_ / "gen_openai/signals.json"));
  EXPECT_EQ(j["agent"]["backend"], "openai");
  EXPECT_GT(server.requests().size(), 10u);
}

// The report a reader opens: generated with video, then loaded in headless Chromium
// (tests/experiments/report_browser.mjs): no console error, the 3D viewer drawing both people,
// the video with audio and video tracks, no overlapping word labels, the viewer's joints where
// three.js's own BVHLoader puts them (under 1 mm, 1 mrad) and each nose along BVHLoader's head
// facing; the run's conversation.glb opened with the viewer's "open a .glb" and a report made
// with `--glb`, both standing there too. SA_REPORT_DIR=DIR keeps the run (report.html,
// report_glb.html, gen_report/, viewer.png) there.
TEST_F(Generation, ReportOpensInHeadlessChromiumWithBothPeopleDrawn) {
  SA_SKIP_WITHOUT_BROWSER("the browser test");
  const char* keep = std::getenv("SA_REPORT_DIR");
  const std::string dir = keep ? std::string(keep) : (*dir_ / "report");
  std::filesystem::create_directories(dir);
  std::string cfg = dir + "/gen_report.yaml";
  Config c = *config_;
  c.infer.video = true;
  test::write_text(cfg, dump_config(c));
  std::string words = dir + "/words_report.json";
  std::string w = "[";
  for (int i = 0; i < 40; ++i)  // dense speech: 40 words in 8 s, some long
    w += fmt::format("{}{{\"speaker\":\"{}\",\"word\":\"{}\",\"start\":{},\"end\":{}}}",
                     i ? "," : "", i % 7 < 4 ? "a" : "b", i % 5 ? "word" : "conversationally",
                     0.2 * i, 0.2 * i + 0.18);
  test::write_text(words, w + "]");
  std::string out = dir + "/gen_report";
  auto r = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " +
                           (*data_ + "/s00_a.wav") + " --audio-b " + (*data_ + "/s00_b.wav") +
                           " --transcript " + words + " --seed 3 --glb --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_shell(test::cli() + " report --generated " + out + " --transcript " + words +
                      " --out " + dir + "/report.html");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {
    // The viewer draws each head along the axis the generator steered (signals.json), as the
    // video does, not along the rest forward.
    const auto signals = nlohmann::json::parse(test::read_text(out + "/signals.json"));
    ASSERT_TRUE(signals.contains("head_axis")) << signals.dump();
    const std::string page = test::read_text(dir + "/report.html");
    const std::string tag = "<script type='application/json' id='motion-a'>";
    const size_t at = page.find(tag);
    ASSERT_NE(at, std::string::npos);
    const size_t from = at + tag.size();
    const auto inline_a =
        nlohmann::json::parse(page.substr(from, page.find("</script>", from) - from));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(inline_a["forward"][i].get<double>(), signals["head_axis"][i].get<double>(),
                  1e-12);
    // The fixture model's axis is raised from the rest forward (level): the test can tell them
    // apart (1 degree is 17 mrad; the noses are checked within 1 mrad).
    EXPECT_GT(std::asin(signals["head_axis"][1].get<double>()), M_PI / 180) << signals["head_axis"];
  }
  const std::string browser =
      "node " + std::string(SA_SOURCE_DIR) + "/tests/experiments/report_browser.mjs ";
  r = test::run_shell(browser + dir + "/report.html " + dir + "/viewer.png " + out + " " + out +
                      "/conversation.glb");
  std::printf("%s\n", r.output.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output.substr(r.output.find("{\"load_s\"")));
  EXPECT_TRUE(j["ready"].get<bool>());
  EXPECT_EQ(j["people"], 2);
  EXPECT_GT(j["media"]["audio_bytes"].get<double>(), 0);
  EXPECT_LT(j["labels"]["shown"].get<int>(), j["labels"]["words"].get<int>());  // thinned
  EXPECT_EQ(j["labels"]["overlaps"], 0);
  EXPECT_LT(j["pose_error_m"].get<double>(), 1e-3);
  EXPECT_LT(j["rotation_error_rad"].get<double>(), 1e-3);
  EXPECT_LT(j["nose_error_rad"].get<double>(), 1e-3);
  EXPECT_EQ(j["source"], "inline");
  EXPECT_EQ(j["opened"]["source"], "file:conversation.glb");
  EXPECT_EQ(j["opened"]["people"], 2);
  EXPECT_LT(j["opened"]["m"].get<double>(), 1e-3);
  // The same .glb inlined by `report --glb`: the viewer's people come from it.
  r = test::run_shell(test::cli() + " report --generated " + out + " --glb " + out +
                      "/conversation.glb --out " + dir + "/report_glb.html");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_shell(browser + dir + "/report_glb.html " + dir + "/viewer_glb.png " + out);
  std::printf("%s\n", r.output.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output.substr(r.output.find("{\"load_s\"")));
  EXPECT_EQ(j["source"], "glb:conversation.glb");
  EXPECT_EQ(j["people"], 2);
  EXPECT_LT(j["pose_error_m"].get<double>(), 1e-3);
  EXPECT_LT(j["nose_error_rad"].get<double>(), 1e-3);
  // A --glb that is not there: one line, exit 2, no page.
  r = test::run_shell(test::cli() + " report --generated " + out + " --glb " + dir +
                      "/missing.glb --out " + dir + "/report_missing.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("missing.glb"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/report_missing.html"));
  // A signals.json whose head_axis is not a direction: one line naming the file and the key.
  std::filesystem::copy(out, dir + "/bad_axis", std::filesystem::copy_options::recursive);
  auto bad = nlohmann::json::parse(test::read_text(dir + "/bad_axis/signals.json"));
  bad["head_axis"] = {0, "up", 1};
  test::write_text(dir + "/bad_axis/signals.json", bad.dump());
  r = test::run_shell(test::cli() + " report --generated " + dir + "/bad_axis --out " + dir +
                      "/report_bad.html");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("signals.json: head_axis must be [x, y, z]"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/report_bad.html"));
}

TEST(GenerateCli, WithoutACheckpointSaysSoInOneLine) {
  test::TempDir dir;
  test::write_text(dir / "c.yaml", "run: {dir: " + (dir / "run") + "}\n");
  auto r = test::run_shell(test::cli() + " generate --config " + (dir / "c.yaml") +
                           " --audio-a a.wav --audio-b b.wav --out " + (dir / "o"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::count_lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("no trained checkpoint"), std::string::npos) << r.output;
}

TEST(World, PartnerPlacementEquation) {
  TopView a{0, 0, 0};
  TopView b = place_partner(a, 0, 0, 1.2);  // vis-a-vis: in front, facing back
  EXPECT_NEAR(b.u, 1.2, 1e-12);
  EXPECT_NEAR(b.v, 0, 1e-12);
  EXPECT_NEAR(b.alpha, M_PI, 1e-12);
  TopView c = place_partner({1, 2, M_PI / 2}, M_PI / 2, M_PI / 2, 2.0);  // to A's left, L-shape
  EXPECT_NEAR(c.u, 1 + 2 * std::cos(M_PI), 1e-12);
  EXPECT_NEAR(c.v, 2 + 2 * std::sin(M_PI), 1e-12);
  EXPECT_NEAR(c.alpha, M_PI / 2 + M_PI / 2 + M_PI - M_PI / 2, 1e-12);
  // relative_placement undoes it, angles wrapped to (-180°, 180°].
  RelativePlacement r = relative_placement({1, 2, M_PI / 2}, c);
  EXPECT_NEAR(r.theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(r.phi, M_PI / 2, 1e-12);
  EXPECT_NEAR(r.distance, 2.0, 1e-12);
  r = relative_placement(a, b);
  EXPECT_NEAR(r.theta, 0, 1e-12);
  EXPECT_NEAR(r.phi, 0, 1e-12);
  r = relative_placement({0, 0, 0}, {0, -1.5, 0});  // on A's right, facing the same way
  EXPECT_NEAR(r.theta, -M_PI / 2, 1e-12);
  EXPECT_NEAR(r.phi, M_PI / 2, 1e-12);
  EXPECT_NEAR(r.distance, 1.5, 1e-12);
  Placement p = placement_of({1, 2, M_PI / 2});
  Eigen::Vector3d facing = p.to_world(Eigen::Vector3d(1, 0, 0)) - p.shift;  // canonical +X
  EXPECT_NEAR(facing.x(), 0, 1e-12);
  EXPECT_NEAR(-facing.z(), 1, 1e-12);  // top-view (u, v) = (x, -z): alpha = 90 deg faces +v
  EXPECT_LT((p.to_canonical(p.to_world(Eigen::Vector3d(0.3, 1, -2))) - Eigen::Vector3d(0.3, 1, -2))
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace sa
