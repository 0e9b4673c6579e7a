// `socialagent stream` (infer/live.h) through the CLI on the generation suite's model: two 20-s
// tracks at real-time pace (a 0.5-s hop); the JSON lines read as they come, with their arrival
// times; then the same audio streamed at the default hop against `generate`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "data/audio/audio_features.h"
#include "data/motion/bvh.h"
#include "infer/live.h"
#include "tests/infer/fixture_model.h"
#include "tests/test_utils.h"

namespace sa {
namespace {

// The fixture's 8-s track repeated to `seconds`.
void write_long_track(const std::string& from, const std::string& to, double seconds) {
  const Audio a = read_audio(from);
  Audio out;
  out.sample_rate = a.sample_rate;
  while (out.samples.size() < seconds * a.sample_rate)
    out.samples.insert(out.samples.end(), a.samples.begin(), a.samples.end());
  out.samples.resize(static_cast<size_t>(seconds * a.sample_rate));
  write_wav(to, out);
}

// Mean joint jerk (m/s³) through forward kinematics, frames [from, frames).
double mean_jerk(const Motion& m, int from) {
  const std::vector<Eigen::Vector3d> p = world_positions(m);
  const int J = m.joints();
  double sum = 0;
  int n = 0;
  for (int f = std::max(from, 3); f < m.frames; ++f)
    for (int j = 0; j < J; ++j, ++n)
      sum += (p[f * J + j] - 3 * p[(f - 1) * J + j] + 3 * p[(f - 2) * J + j] - p[(f - 3) * J + j])
                 .norm();
  return n ? sum / n * m.fps * m.fps * m.fps : 0;
}

TEST(Stream, FramesArriveWhileTheAudioPlaysAndTheBvhIsWhatWasSent) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string a = dir / "a.wav", b = dir / "b.wav";
  write_long_track(data + "/s00_a.wav", a, 20);
  write_long_track(data + "/s00_b.wav", b, 20);
  Config s = c;
  s.infer.ddim_steps = 20;
  s.infer.state = "walk";  // the fixture's clips all walk
  s.stream.hop_s = 0.5;    // answering fast; the smoothness check below streams at 1 s
  s.runtime.threads = 1;
  const std::string cfg = dir / "stream.yaml";
  test::write_text(cfg, dump_config(s));

  const auto t0 = std::chrono::steady_clock::now();
  FILE* pipe =
      popen((test::cli() + " stream --config " + cfg + " --audio-a " + a + " --audio-b " + b +
             " --realtime --seed 3 --out " + (dir / "live") + " 2>" + (dir / "stream.log"))
                .c_str(),
            "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<nlohmann::json> frames;
  std::vector<double> at;  // seconds after the header line
  double header = -1;
  char buf[1 << 16];
  std::string line;
  while (fgets(buf, sizeof buf, pipe)) {
    line += buf;
    if (line.empty() || line.back() != '\n') continue;
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto j = nlohmann::json::parse(line);
    line.clear();
    if (j.contains("stream")) {
      header = now;
      EXPECT_EQ(j["stream"]["fps"], 30.0);
      continue;
    }
    frames.push_back(j);
    at.push_back(now - header);
  }
  ASSERT_EQ(pclose(pipe), 0) << test::read_text(dir / "stream.log");
  ASSERT_GE(header, 0);
  ASSERT_EQ(frames.size(), 600u);
  // Every frame once, in order, none sent again.
  for (size_t f = 0; f < frames.size(); ++f) ASSERT_EQ(frames[f]["frame"], f);
  // The first frame within 1.5 s of the audio's start; frame f's line by f/30 + 1.5 s, while the
  // audio still plays (the last frames at its end).
  EXPECT_LT(at[0], 1.5);
  double worst = 0;
  for (size_t f = 0; f < frames.size(); ++f) worst = std::max(worst, at[f] - (f + 1) / 30.0);
  EXPECT_LT(worst, 1.5);
  EXPECT_LT(at[300], 20.0 - 5);  // 10 s in: sent well before the audio ends
  const auto stats = nlohmann::json::parse(test::read_text(dir / "live/stream.json"));
  std::printf("stream: first frame %.2f s, worst frame lag %.2f s; %s\n", at[0], worst,
              stats.dump().c_str());
  EXPECT_EQ(stats["frames"], 600);
  EXPECT_LT(stats["latency_s"]["p95"].get<double>(), 1.5);
  // The BVH written at the end is the frames sent.
  for (int p = 0; p < 2; ++p) {
    const Motion m =
        bvh_to_motion(read_bvh(dir / (std::string("live/person_") + "ab"[p] + ".bvh")));
    ASSERT_EQ(m.frames, 600);
    double rot = 0, root = 0;
    for (int f = 0; f < m.frames; ++f) {
      const auto& person = frames[f][p ? "b" : "a"];
      for (int k = 0; k < 3; ++k)
        root = std::max(root, std::abs(m.root_positions[f][k] - person["root"][k].get<double>()));
      for (int j = 0; j < m.joints(); ++j) {
        const auto& q = person["rotations"][j];
        const Eigen::Quaterniond sent(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                                      q[2].get<double>());
        rot = std::max(rot, sent.angularDistance(m.rot(f, j)));
      }
    }
    EXPECT_LT(root, 1e-5) << p;
    EXPECT_LT(rot, 1e-5) << p;
  }
  // About as smooth as the same audio generated offline (after the first second), streamed at
  // the default 1-s hop as fast as it goes: within 1.5x on this 600-step fixture model, whose own
  // jerk is 40x real (1.18x and 1.33x measured); the quickstart's model streams within 1.1x
  // (docs/generation.md "Live").
  auto r = test::run_shell(test::cli() + " stream --config " + cfg + " --audio-a " + a +
                           " --audio-b " + b + " --set stream.hop_s=1 --seed 3 --out " +
                           (dir / "fast") + " > /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_shell(test::cli() + " generate --config " + cfg + " --audio-a " + a +
                      " --audio-b " + b + " --no-agent --seed 3 --out " + (dir / "offline"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* p : {"a", "b"}) {
    const double live =
        mean_jerk(bvh_to_motion(read_bvh(dir / (std::string("fast/person_") + p + ".bvh"))), 30);
    const double offline =
        mean_jerk(bvh_to_motion(read_bvh(dir / (std::string("offline/person_") + p + ".bvh"))), 30);
    std::printf("person %s: jerk live %.2f, offline %.2f m/s^3 (%.2fx)\n", p, live, offline,
                live / offline);
    EXPECT_LT(live, 1.5 * offline) << p;
  }
}

// The live features of a window are those of the whole prefix of the audio (the rows the model
// sees), though computed from a second before it only.
TEST(Stream, WindowFeaturesEqualThePrefixs) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const Audio a = resample_audio(read_audio(data + "/s00_a.wav"), 16000);
  AudioFeatureOptions o;
  const int64_t frames = 200, from = 100;
  Audio prefix = a;
  prefix.samples.resize(frames * 16000 / 30 + 1);
  const FeatureMatrix whole = audio_features(prefix, o);
  const FeatureMatrix live = live_features(a, from - 30, frames, o);
  ASSERT_EQ(live.rows(), frames);
  float worst = 0;
  for (int64_t r = from; r < frames; ++r)
    worst = std::max(worst, (live.row(r) - whole.row(r)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace sa
