// `socialagent stream` (infer/live.h) through the CLI on the generation suite's model: two 20-s
// tracks at real-time pace (a 0.5-s hop); the JSON lines read as they come, with their arrival
// times; then the same audio streamed at the default hop against `generate`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "data/audio/audio_features.h"
#include "data/audio/turn_features.h"
#include "data/motion/bvh.h"
#include "infer/live.h"
#include "tests/agent/http_test_server.h"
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

// The live page's address (http://127.0.0.1:PORT/) from a stream's log, once `ready` is logged
// too (30 s at most; empty if not by then).
std::string logged_url(const std::string& log, const std::string& ready) {
  for (int i = 0; i < 300; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string text = std::filesystem::exists(log) ? test::read_text(log) : "";
    const size_t at = text.find("http://127.0.0.1:");
    if (at != std::string::npos && text.find(ready) != std::string::npos)
      return text.substr(at, text.find('/', at + 17) - at + 1);
  }
  return "";
}

// The turn-taking columns a stream computes for person 0's track `a` (16 kHz), round by round as
// run_live does: the audio arriving at real-time pace, a 0.7-s hop, K = 150, a second's margin,
// the audio before the window, its margin and two seconds let go of; the rows each round adds,
// frames [0, frames). `with_level`: the speech threshold from the track's loud level so far
// (round_features, as run_live takes them); else the kept audio's own.
FeatureMatrix streamed_turn_columns(const Audio& a, const AudioFeatureOptions& o, bool with_level) {
  const double per_frame = 16000 / o.fps;
  const int64_t frames = std::llround(a.duration() * o.fps), K = 150, margin = 30, hop = 21;
  const int width = turn_feature_dim(o.turn_bank), at = audio_feature_dim(o) - width;
  LiveAudio audio(16000, 1e6);
  audio.end(1);
  LiveLevels levels(16000, o.fps);
  FeatureMatrix out = FeatureMatrix::Zero(frames, width);
  int64_t pushed = 0;
  for (int64_t sent = 0; sent < frames;) {
    const int64_t need = std::min(frames, sent + hop), start = std::max<int64_t>(0, need - K);
    const int64_t heard = std::min<int64_t>(a.samples.size(), std::llround(need * per_frame));
    audio.push(0, a.samples.data() + pushed, heard - pushed);
    pushed = heard;
    if (need == frames) audio.end(0);
    const LiveFeatures f = with_level ? round_features(audio, levels, start - margin, need, o).a
                                      : live_features(audio, 0, start - margin, need, o);
    out.middleRows(sent, need - sent) = f.rows.block(sent - f.first, at, need - sent, width);
    sent = need;
    audio.release_before(
        std::max<int64_t>(0, static_cast<int64_t>((sent - K - margin - 2 * o.fps) * per_frame)));
  }
  return out;
}

// The fixture model's config for streaming: 20 DDIM steps, walking (the fixture's clips all
// walk), one thread, hop `hop_s`; written to DIR/stream.yaml, whose path it returns.
std::string stream_config(const test::TempDir& dir, const Config& c, double hop_s) {
  Config s = c;
  s.infer.ddim.steps = 20;
  s.infer.placement.state = "walk";
  s.stream.hop_s = hop_s;
  s.runtime.threads = 1;
  const std::string cfg = dir / "stream.yaml";
  test::write_text(cfg, dump_config(s));
  return cfg;
}

TEST(Stream, FramesArriveWhileTheAudioPlaysAndTheBvhIsWhatWasSent) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string a = dir / "a.wav", b = dir / "b.wav";
  write_long_track(data + "/s00_a.wav", a, 20);
  write_long_track(data + "/s00_b.wav", b, 20);
  // Answering fast at a 0.5-s hop; the smoothness check below streams at 1 s.
  const std::string cfg = stream_config(dir, c, 0.5);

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
  nlohmann::json forward;  // the header's skeleton's head facing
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
      forward = j["stream"]["skeleton"]["forward"];
      continue;
    }
    frames.push_back(j);
    at.push_back(now - header);
  }
  ASSERT_EQ(pclose(pipe), 0) << test::read_text(dir / "stream.log");
  ASSERT_GE(header, 0);
  // The live viewer draws each head along the axis the generator steers, signals.json's.
  const auto axis =
      nlohmann::json::parse(test::read_text(dir / "live/signals.json")).at("head_axis");
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(forward.at(k).get<double>(), axis.at(k).get<double>(), 1e-12) << forward;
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
  // About as smooth as the same audio generated offline (after the first second), streamed at a
  // 1-s hop as fast as it goes, both without a director: within 1.5x on this 600-step fixture
  // model, whose own jerk is 40x real (1.18x-1.36x measured; at 8 DDIM steps it is 5x: the
  // fixture takes infer.ddim_steps, 20); the quickstart's model streams within 1.15x at
  // small.yaml's 8 steps and a 0.7-s hop (docs/generation.md "Live").
  auto r = test::run_shell(test::cli() + " stream --config " + cfg + " --audio-a " + a +
                           " --audio-b " + b + " --set stream.hop_s=1 --no-agent --seed 3 --out " +
                           (dir / "fast") + " > " + (dir / "fast.jsonl"));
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
// The turn-taking columns live and offline on a conversation a microphone would give: speech,
// a 12-s pause with room noise at -50 dBFS (over the activity's absolute floor, -55), speech.
TEST(Stream, TurnColumnsLiveAgreeWithOfflineThroughALongPause) {
  test::TempDir dir;
  std::string speech = test::shared_fixture("speech_jfk_16k.wav");
  if (!std::filesystem::exists(speech))
    speech = std::filesystem::path(test::fixture_model(dir / "model").data.manifest)
                 .parent_path()
                 .string() +
             "/s00_a.wav";
  const Audio said = resample_audio(read_audio(speech), 16000);
  Audio a;
  a.sample_rate = 16000;
  a.samples = said.samples;
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, std::pow(10.0f, -50.0f / 20));
  for (int i = 0; i < 12 * 16000; ++i) a.samples.push_back(noise(rng));
  a.samples.insert(a.samples.end(), said.samples.begin(), said.samples.end());
  AudioFeatureOptions o;
  o.turn = true;
  o.turn_bank = true;
  const FeatureMatrix offline = turn_features(a, o.fps, o.turn_bank);
  // Per column, the share of frames within 1e-4 of offline; and the pause's frames taken for
  // speech (offline: none).
  const int64_t pause0 = std::llround(said.duration() * o.fps) + 15, pause1 = pause0 + 12 * 30 - 30;
  auto compare = [&](const FeatureMatrix& live, const char* how) {
    EXPECT_EQ(live.rows(), offline.rows());
    std::vector<double> same(live.cols(), 0);
    for (int c = 0; c < live.cols(); ++c)
      for (int64_t f = 0; f < live.rows(); ++f)
        same[c] += (std::abs(live(f, c) - offline(f, c)) < 1e-4f) / double(live.rows());
    int64_t pause_speaking = 0;
    for (int64_t f = pause0; f < pause1; ++f) pause_speaking += live(f, 0) > 0.5f;
    std::printf(
        "%s: as offline on %.3f (speaking), %.3f (stretch), %.3f (since) of %ld frames, "
        "bank %.3f-%.3f; the pause's frames taken for speech %ld of %ld\n",
        how, same[0], same[1], same[2], static_cast<long>(live.rows()),
        *std::min_element(same.begin() + 3, same.end()),
        *std::max_element(same.begin() + 3, same.end()), static_cast<long>(pause_speaking),
        static_cast<long>(pause1 - pause0));
    return std::make_pair(same, pause_speaking);
  };
  for (int64_t f = pause0; f < pause1; ++f) ASSERT_EQ(offline(f, 0), 0.0f) << f;
  // The kept audio's own level: through the pause the noise is its loud level, and reads as
  // speech (found so: 129 of 330 frames).
  const auto [kept, kept_pause] = compare(streamed_turn_columns(a, o, false), "kept audio's level");
  EXPECT_GT(kept_pause, 50);
  // The track's level so far, as run_live gives it: the pause is silence. What still differs is
  // causal: the first frames, before a loud one was heard, and words at the threshold, where
  // the level so far and the whole track's (the future's too) part (found so: speaking 0.956,
  // the stretch 0.861, the time since 0.884, against 0.807, 0.610, 0.734).
  const auto [so_far, so_far_pause] = compare(streamed_turn_columns(a, o, true), "level so far");
  EXPECT_EQ(so_far_pause, 0);
  EXPECT_GT(so_far[0], 0.93);
  EXPECT_GT(so_far[1], 0.8);
  EXPECT_GT(so_far[2], 0.8);
}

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
  LiveAudio audio(16000);
  audio.push(0, a.samples.data(), a.samples.size());
  audio.end(0);
  audio.end(1);
  // What a stream has let go of stays gone; the features need only a second before the window.
  audio.release_before((from - 60) * 16000 / 30);
  const LiveFeatures live = live_features(audio, 0, from - 30, frames, o);
  EXPECT_LE(live.first, from - 30);
  EXPECT_GE(live.first, from - 60);
  ASSERT_EQ(live.rows.rows(), frames - live.first);
  float worst = 0;
  for (int64_t r = from; r < frames; ++r)
    worst = std::max(worst, (live.rows.row(r - live.first) - whole.row(r)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-4);
  EXPECT_THROW(live_features(audio, 0, 0, frames, o), std::logic_error);
}

// Live input as a user pipes it: 16-bit PCM written to two named pipes at real-time pace (the
// writers connect after the stream has started), the stream ending when both writers close.
TEST(Stream, PcmFromNamedPipesAtTheirOwnPace) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string cfg = stream_config(dir, c, 0.5);
  const std::string fa = dir / "a.pcm", fb = dir / "b.pcm";
  ASSERT_EQ(::mkfifo(fa.c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo(fb.c_str(), 0600), 0);
  // One line, exit 2, for half a live input.
  auto bad = test::run_shell(test::cli() + " stream --config " + cfg + " --pcm-a " + fa +
                             " --out " + (dir / "bad"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--pcm-b is missing"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad/person_a.bvh"));

  FILE* pipe =
      popen((test::cli() + " stream --config " + cfg + " --pcm-a " + fa + " --pcm-b " + fb +
             " --rate 16000 --seed 3 --out " + (dir / "live") + " 2>" + (dir / "stream.log"))
                .c_str(),
            "r");
  ASSERT_NE(pipe, nullptr);
  // The writers: 6 s of each track in 50-ms writes at their pace.
  std::vector<std::thread> writers;
  for (const auto& [wav, fifo] : {std::pair{data + "/s00_a.wav", fa}, {data + "/s00_b.wav", fb}}) {
    writers.emplace_back([wav = wav, fifo = fifo] {
      const Audio a = resample_audio(read_audio(wav), 16000);
      std::vector<int16_t> pcm(static_cast<size_t>(6 * 16000));
      for (size_t i = 0; i < pcm.size(); ++i)
        pcm[i] = static_cast<int16_t>(std::lround(32767 * a.samples[i % a.samples.size()]));
      const int fd = ::open(fifo.c_str(), O_WRONLY);  // waits for the stream to open it
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t i = 0; i < pcm.size(); i += 800) {
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(i / 16));
        const size_t n = std::min<size_t>(800, pcm.size() - i);
        if (::write(fd, pcm.data() + i, n * 2) != static_cast<ssize_t>(n * 2)) break;
      }
      ::close(fd);
    });
  }
  int lines = 0;
  char buf[1 << 16];
  while (fgets(buf, sizeof buf, pipe)) lines += std::strchr(buf, '\n') != nullptr;
  for (auto& w : writers) w.join();
  ASSERT_EQ(pclose(pipe), 0) << test::read_text(dir / "stream.log");
  const auto stats = nlohmann::json::parse(test::read_text(dir / "live/stream.json"));
  std::printf("pcm stream: %s\n", stats.dump().c_str());
  EXPECT_EQ(stats["frames"], 180);  // 6 s at 30 fps
  EXPECT_EQ(lines, 181);            // the header and every frame
  EXPECT_EQ(stats["input"], "pcm");
  EXPECT_LT(stats["latency_s"]["p95"].get<double>(), 1.5);
  for (const char* p : {"a", "b"})
    EXPECT_EQ(bvh_to_motion(read_bvh(dir / (std::string("live/person_") + p + ".bvh"))).frames,
              180);
  // Nothing of the spool is left beside the results.
  for (const auto& e : std::filesystem::directory_iterator(dir / "live"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

// The live page a watcher opens: `--serve 0` while two 12-s files play at real-time pace, the
// page in headless Chromium (tests/experiments/live_browser.mjs) receiving and drawing frames.
TEST(Stream, LivePageReceivesFramesFromServe) {
  SA_SKIP_WITHOUT_BROWSER("the live page's test");
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string a = dir / "a.wav", b = dir / "b.wav";
  write_long_track(data + "/s00_a.wav", a, 12);
  write_long_track(data + "/s00_b.wav", b, 12);
  const std::string cfg = stream_config(dir, c, 0.5);
  const std::string log = dir / "stream.log";
  auto r =
      test::run_shell(test::cli() + " stream --config " + cfg + " --audio-a " + a + " --audio-b " +
                      b + " --realtime --serve 0 --seed 3 --out " + (dir / "live") + " > " +
                      (dir / "lines.jsonl") + " 2> " + log + " & echo $! > " + (dir / "pid"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string url = logged_url(log, "the live page is at");
  ASSERT_FALSE(url.empty()) << test::read_text(log);
  r = test::run_shell("node " + std::string(SA_SOURCE_DIR) +
                      "/tests/experiments/live_browser.mjs " + url + " " + (dir / "live.png"));
  std::printf("%s\n", r.output.c_str());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_GT(j["frames_later"].get<int>(), j["frames_then"].get<int>());
  EXPECT_GT(j["pixels"]["a"].get<int>(), 200);
  EXPECT_GT(j["pixels"]["b"].get<int>(), 200);
  // The stream ends by itself with its files.
  for (int i = 0; i < 400 && !std::filesystem::exists(dir / "live/stream.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(std::filesystem::exists(dir / "live/stream.json")) << test::read_text(log);
  test::run_shell("kill $(cat " + (dir / "pid") + ") 2>/dev/null; sleep 0.2");
  EXPECT_EQ(nlohmann::json::parse(test::read_text(dir / "live/stream.json"))["frames"], 360);
}

// The best correlation of `heard`'s first 3 s of loudness (20-ms RMS) with `spoken`'s, looped,
// at any offset: whether a microphone's recording is that speech (the page's gain control
// scales it, which a correlation ignores); -1 for silence.
double envelope_match(const Audio& heard, const Audio& spoken_at_any_rate) {
  const Audio spoken = resample_audio(spoken_at_any_rate, heard.sample_rate);
  auto envelope = [](const Audio& a) {
    const int hop = a.sample_rate / 50;
    std::vector<double> e;
    for (size_t i = 0; i + hop <= a.samples.size(); i += hop) {
      double sum = 0;
      for (int k = 0; k < hop; ++k) sum += double(a.samples[i + k]) * a.samples[i + k];
      e.push_back(std::sqrt(sum / hop));
    }
    return e;
  };
  const std::vector<double> h = envelope(heard);
  std::vector<double> sp = envelope(spoken);
  sp.insert(sp.end(), sp.begin(), sp.end());
  const size_t n = std::min<size_t>(150, h.size());
  double best = -1;
  for (size_t lag = 0; lag + n <= sp.size(); ++lag) {
    double mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < n; ++i) mx += h[i] / n, my += sp[lag + i] / n;
    for (size_t i = 0; i < n; ++i) {
      sxy += (h[i] - mx) * (sp[lag + i] - my);
      sxx += (h[i] - mx) * (h[i] - mx);
      syy += (sp[lag + i] - my) * (sp[lag + i] - my);
    }
    if (sxx > 0 && syy > 0) best = std::max(best, sxy / std::sqrt(sxx * syy));
  }
  return best;
}

// A stream whose `people` ("a", or "a,b" for a page each) speak through the live page: the CLI
// with --mic for each (the other person from a 30-s file) on the generation suite's model, and
// headless Chromium whose fake microphone plays `speech`
// (tests/experiments/live_mic_browser.mjs), the pages watched for `seconds` and closed; then
// the stream's own end. The browser's JSON line, its exit code and stream.json.
struct MicRun {
  int browser_exit = -1;
  nlohmann::json browser, stats;
};
MicRun run_mic_stream(const test::TempDir& dir, const std::string& speech,
                      const std::string& people, int seconds) {
  MicRun run;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  std::string inputs;
  for (const char* p : {"a", "b"}) {
    if (people.find(p) != std::string::npos) {
      inputs += std::string(" --mic ") + p;
    } else {
      write_long_track(data + "/s00_" + p + ".wav", dir / (std::string(p) + ".wav"), 30);
      inputs += std::string(" --audio-") + p + " " + (dir / (std::string(p) + ".wav"));
    }
  }
  const std::string log = dir / "stream.log";
  auto r = test::run_shell(test::cli() + " stream --config " + stream_config(dir, c, 0.5) + inputs +
                           " --serve 0 --seed 3 --out " + (dir / "live") + " > " +
                           (dir / "lines.jsonl") + " 2> " + log + " & echo $! > " + (dir / "pid"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string url = logged_url(log, "waiting for the microphone");
  EXPECT_FALSE(url.empty()) << test::read_text(log);
  if (url.empty()) return run;
  r = test::run_shell("node " + std::string(SA_SOURCE_DIR) +
                      "/tests/experiments/live_mic_browser.mjs " + url + " " + speech + " " +
                      std::to_string(seconds) + " " + (dir / "mic.png") + " " + people);
  std::printf("%s\n", r.output.c_str());
  run.browser_exit = r.exit_code;
  const size_t brace = r.output.find('{');
  if (brace != std::string::npos) run.browser = nlohmann::json::parse(r.output.substr(brace));
  // The pages closed: the stream ends by itself (a page's end, or its silence after 3 s) and
  // writes its files; the 30-s partner track is far from over.
  for (int i = 0; i < 200 && !std::filesystem::exists(dir / "live/stream.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  test::run_shell("kill $(cat " + (dir / "pid") + ") 2>/dev/null; sleep 0.2");
  EXPECT_TRUE(std::filesystem::exists(dir / "live/stream.json")) << test::read_text(log);
  if (std::filesystem::exists(dir / "live/stream.json"))
    run.stats = nlohmann::json::parse(test::read_text(dir / "live/stream.json"));
  std::printf("stream.json: %s\n", run.stats.dump().c_str());
  return run;
}

// The speech the fake microphone plays: ../shared/fixtures' 11-s recording where present, else
// the fixture corpus's track.
std::string mic_speech(const test::TempDir& dir) {
  const std::string real = test::shared_fixture("speech_jfk_16k.wav");
  if (std::filesystem::exists(real)) return real;
  const Config c = test::fixture_model(dir / "model");
  return std::filesystem::path(c.data.manifest).parent_path().string() + "/s00_a.wav";
}

// Speaking into the live page: `--serve 0 --mic a --audio-b B.wav`, a click on "Speak as person
// A": its audio reaches the stream (what the stream saved is the speech), frames come back and
// both people are drawn; closing the page ends the input and the run writes its files, with
// what the microphone sent.
TEST(Stream, SpeakingIntoTheLivePageDrivesAPersonAndClosingItWritesTheRun) {
  SA_SKIP_WITHOUT_BROWSER("the live microphone's test");
  test::TempDir dir;
  const std::string speech = mic_speech(dir);
  const MicRun run = run_mic_stream(dir, speech, "a", 6);
  EXPECT_EQ(run.browser_exit, 0) << run.browser.dump();
  ASSERT_TRUE(run.browser.is_object());
  EXPECT_GT(run.browser["frames_later"].get<int>(), run.browser["frames_then"].get<int>());
  EXPECT_GT(run.browser["pixels"]["a"].get<int>(), 200);
  EXPECT_GT(run.browser["pixels"]["b"].get<int>(), 200);
  ASSERT_TRUE(run.stats.is_object());
  const nlohmann::json& stats = run.stats;
  EXPECT_EQ(stats["input"], "microphone");
  EXPECT_EQ(stats["mic_ended"], "person a's page closed its microphone");
  EXPECT_GT(stats["mic"]["a"]["kept_s"].get<double>(), 3.0);
  EXPECT_EQ(stats["mic"]["a"]["dropped_ahead_of_real_time_s"].get<double>(), 0.0);
  EXPECT_LT(stats["seconds"].get<double>(), 20.0);
  for (const char* p : {"a", "b"})
    EXPECT_EQ(bvh_to_motion(read_bvh(dir / (std::string("live/person_") + p + ".bvh"))).frames,
              stats["frames"].get<int>());
  EXPECT_TRUE(std::filesystem::exists(dir / "live/signals.json"));
  // What the stream heard is the speech, saved beside the run, as long as what it kept.
  EXPECT_GT(stats["mic"]["a"]["level_dbfs"].get<double>(), -40.0);
  const Audio heard = read_audio(dir / "live/mic_a.wav");
  EXPECT_NEAR(heard.duration(), stats["mic"]["a"]["kept_s"].get<double>(), 1e-3);
  const double match = envelope_match(heard, read_audio(speech));
  std::printf("the heard audio's envelope against the speech's: correlation %.3f\n", match);
  EXPECT_GT(match, 0.8);
  EXPECT_FALSE(std::filesystem::exists(dir / "live/mic_b.wav"));
}

// Both people's microphones through the live page: each track is the speech, both as long as the
// run (they start together: a page's audio before the last one's is not kept), and closing the
// pages ends it.
void expect_both_heard(const MicRun& run, const test::TempDir& dir, const std::string& speech) {
  EXPECT_EQ(run.browser_exit, 0) << run.browser.dump();
  ASSERT_TRUE(run.stats.is_object());
  EXPECT_EQ(run.stats["input"], "microphone");
  for (const char* p : {"a", "b"}) {
    SCOPED_TRACE(p);
    EXPECT_GT(run.stats["mic"][p]["kept_s"].get<double>(), 2.0);
    const Audio heard = read_audio(dir / (std::string("live/mic_") + p + ".wav"));
    EXPECT_GT(envelope_match(heard, read_audio(speech)), 0.8);
    EXPECT_EQ(bvh_to_motion(read_bvh(dir / (std::string("live/person_") + p + ".bvh"))).frames,
              run.stats["frames"].get<int>());
  }
  EXPECT_NEAR(run.stats["mic"]["a"]["kept_s"].get<double>(),
              run.stats["mic"]["b"]["kept_s"].get<double>(), 0.5);
}

// Both people through the live page, a tab each (`--mic a --mic b`).
TEST(Stream, TwoPagesSpeakForBothPeople) {
  SA_SKIP_WITHOUT_BROWSER("the two microphones' test");
  test::TempDir dir;
  const std::string speech = mic_speech(dir);
  expect_both_heard(run_mic_stream(dir, speech, "a,b", 4), dir, speech);
}

// Both people from one page, each through its own input (Chromium's fake device lists three).
TEST(Stream, OnePageSpeaksForBothPeopleThroughTwoInputs) {
  SA_SKIP_WITHOUT_BROWSER("the page's two inputs' test");
  test::TempDir dir;
  const std::string speech = mic_speech(dir);
  const MicRun run = run_mic_stream(dir, speech, "a+b", 4);
  expect_both_heard(run, dir, speech);
  ASSERT_EQ(run.browser["mics"].size(), 2u);
  EXPECT_EQ(run.browser["mics"][0]["person"], "a");
  EXPECT_EQ(run.browser["mics"][1]["person"], "b");
}

// An LLM director while streaming, through the CLI against an OpenAI-compatible server on
// 127.0.0.1 that takes 0.4 s a request (a dynamic round asks four modules: 1.6 s an answer,
// three 0.5-s rounds): the rounds never wait for it (latency as without it), its answers apply
// rounds after they were asked, and its look at the partner starts at the applying round's
// first new frame, not in frames already sent.
TEST(Stream, LlmDirectorAnswersOffTheCriticalPath) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string a = dir / "a.wav", b = dir / "b.wav";
  write_long_track(data + "/s00_a.wav", a, 20);
  write_long_track(data + "/s00_b.wav", b, 20);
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
    "gesture_sync": {"reasoning":"","synchrony":"none","initiator":"none","responder":"none",
      "trigger":""},
    "gaze_predictor": {"reasoning":"","a":{"action":"none","duration":"short","trigger":""},
      "b":{"action":"look_at_partner","duration":"medium","trigger":"<speech>"}},
    "decision_integrator": {"reasoning":"","a":{"spatial":true,"gesture":true,"gaze":true},
      "b":{"spatial":true,"gesture":true,"gaze":true}}})");
  std::mutex mu;
  std::map<std::string, int> asked;
  test::HttpTestServer server([&](const test::HttpRequest& req) {
    const std::string module =
        nlohmann::json::parse(req.body)["response_format"]["json_schema"]["name"];
    {
      std::lock_guard<std::mutex> lock(mu);
      ++asked[module];
    }
    nlohmann::json j = {
        {"choices",
         {{{"index", 0},
           {"message", {{"role", "assistant"}, {"content", replies.at(module).dump()}}},
           {"finish_reason", "stop"}}}},
        {"usage", {{"prompt_tokens", 40}, {"completion_tokens", 12}}}};
    test::HttpReply r{200, j.dump()};
    const bool scene = module == "dialogue_analyzer" || module == "spatial_planner";
    r.delay_s = scene ? 0.0 : 0.4;
    return r;
  });
  Config s = c;
  s.infer.ddim.steps = 20;
  s.infer.placement.state = "walk";
  s.stream.hop_s = 0.5;
  s.runtime.threads = 1;
  s.agent.backend = "openai";
  s.agent.base_url = server.url() + "/v1";
  s.agent.cache = false;
  const std::string cfg = dir / "llm.yaml";
  test::write_text(cfg, dump_config(s));
  auto r = test::run_shell(test::cli() + " stream --config " + cfg + " --audio-a " + a +
                           " --audio-b " + b + " --realtime --seed 3 --out " + (dir / "live") +
                           " > " + (dir / "live.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = nlohmann::json::parse(test::read_text(dir / "live/stream.json"));
  std::printf("llm stream: %s\n", stats.dump().c_str());
  EXPECT_EQ(stats["frames"], 600);
  EXPECT_EQ(stats["late_rounds"], 0);
  EXPECT_LT(stats["latency_s"]["p95"].get<double>(), 1.5);
  EXPECT_EQ(asked["dialogue_analyzer"], 1);
  EXPECT_GE(asked["gaze_predictor"], 5);
  const auto sj = nlohmann::json::parse(test::read_text(dir / "live/signals.json"));
  EXPECT_EQ(sj["agent"]["backend"], "openai");
  EXPECT_GE(sj["agent"]["applied"].get<int>(), 4);
  EXPECT_LE(sj["agent"]["applied"].get<int>(), sj["agent"]["requests"].get<int>());
  // Each answer applied at least two rounds after its request; b's look starts at that
  // round's first new frame.
  std::vector<double> applied_at;
  std::vector<int> gaps;
  std::istringstream rounds(test::read_text(dir / "live/rounds.jsonl"));
  for (std::string line; std::getline(rounds, line);) {
    const auto j = nlohmann::json::parse(line);
    if (!j["agent"].contains("applied_in_round")) continue;
    EXPECT_EQ(j["agent"]["applied_in_round"], j["round"]);
    EXPECT_GE(j["round"].get<int>() - j["agent"]["asked_in_round"].get<int>(), 2) << line;
    EXPECT_GT(j["agent"]["signals_delayed_s"].get<double>(), 0.5) << line;
    applied_at.push_back(j["new_frames"][0].get<double>() / 30.0);
    gaps.push_back(j["round"].get<int>() - j["agent"]["asked_in_round"].get<int>());
  }
  std::printf("llm director: %d requests, %zu answers applied, rounds from request to use:",
              sj["agent"]["requests"].get<int>(), applied_at.size());
  for (int g : gaps) std::printf(" %d", g);
  std::printf("\n");
  EXPECT_EQ(applied_at.size(), sj["agent"]["applied"].get<size_t>());
  int looks = 0;
  for (const auto& g : sj["signals"]) {
    if (g["type"] != "gaze") continue;
    EXPECT_EQ(g["person"], "b");
    const double start = g["start_s"].get<double>();
    EXPECT_TRUE(std::any_of(applied_at.begin(), applied_at.end(), [&](double t) {
      return std::abs(t - start) < 1e-6;
    })) << g.dump();
    ++looks;
  }
  EXPECT_EQ(looks, static_cast<int>(applied_at.size()));
}

// A long conversation holds what a minute's does: three minutes streamed as fast as it goes,
// the process's resident memory after the first minute and at its peak after that (stream.json
// "memory_mb"), every frame and round in the files (frames and rounds go to disk as they come,
// the audio no later round reads is let go of).
TEST(Stream, MemoryStaysFlatAfterTheFirstMinute) {
  test::TempDir dir;
  const Config c = test::fixture_model(dir / "model");
  const std::string data = std::filesystem::path(c.data.manifest).parent_path().string();
  const std::string a = dir / "a.wav", b = dir / "b.wav";
  write_long_track(data + "/s00_a.wav", a, 180);
  write_long_track(data + "/s00_b.wav", b, 180);
  const std::string cfg = stream_config(dir, c, 0.7);
  auto r =
      test::run_shell(test::cli() + " stream --config " + cfg + " --audio-a " + a + " --audio-b " +
                      b + " --seed 3 --out " + (dir / "long") + " > " + (dir / "long.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = nlohmann::json::parse(test::read_text(dir / "long/stream.json"));
  std::printf("3-min stream: %s\n", stats.dump().c_str());
  EXPECT_EQ(stats["frames"], 5400);
  const double minute = stats["memory_mb"]["after_first_minute"].get<double>();
  const double peak = stats["memory_mb"]["peak_after_it"].get<double>();
  EXPECT_GT(minute, 0);
  EXPECT_LT(peak, 1.1 * minute) << minute << " MB after a minute, " << peak << " MB later";
  EXPECT_EQ(bvh_to_motion(read_bvh(dir / "long/person_b.bvh")).frames, 5400);
  const std::string rounds = test::read_text(dir / "long/rounds.jsonl");
  EXPECT_EQ(std::count(rounds.begin(), rounds.end(), '\n'), stats["rounds"].get<int>());
}

}  // namespace
}  // namespace sa
