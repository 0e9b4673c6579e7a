// Live streaming's cost per setting (infer/live.h, `socialagent stream`): two tracks played at
// real-time pace through a trained model, once per hop and DDIM-step setting, and per setting
// the frames' latency (written minus its audio's arrival) p50/p95/max, the real-time factor
// (compute per second of motion), the rounds that fell behind, the process's CPU share (user +
// system time over wall time and cores) and the seconds a round takes. Nothing else should run.
// Run: build/bench/stream_bench --config CFG [--audio-a A.wav --audio-b B.wav] [--seconds S]
//        [HOP:STEPS ...]   (default 1.0:20 0.7:12 0.7:8 0.5:8; 30 s of audio each)
// The default audio is the corpus's first two-person session (data.manifest).
#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/config.h"
#include "core/errors.h"
#include "core/log.h"
#include "core/runtime.h"
#include "data/dataset/manifest.h"
#include "infer/live.h"

namespace sa {
namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int usage() {
  std::fputs(
      "usage: stream_bench --config CFG [--audio-a A.wav --audio-b B.wav] [--seconds S] "
      "[HOP:STEPS ...]\n",
      stderr);
  return 2;
}

int run(int argc, char** argv) {
  std::string config_path, audio_a, audio_b;
  double seconds = 30;
  std::vector<std::pair<double, int>> settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--config")
      config_path = value();
    else if (a == "--audio-a")
      audio_a = value();
    else if (a == "--audio-b")
      audio_b = value();
    else if (a == "--seconds")
      seconds = std::atof(value().c_str());
    else if (a.find(':') != std::string::npos)
      settings.emplace_back(std::atof(a.c_str()), std::atoi(a.c_str() + a.find(':') + 1));
    else
      return usage();
  }
  if (config_path.empty() || !(seconds > 0)) return usage();
  if (settings.empty()) settings = {{1.0, 20}, {0.7, 12}, {0.7, 8}, {0.5, 8}};
  const Config config = load_config(config_path);
  apply_runtime(config.runtime);
  AudioTrack track[2] = {{audio_a, -1}, {audio_b, -1}};
  if (audio_a.empty() != audio_b.empty()) return usage();
  if (audio_a.empty()) {  // the corpus's first two-person session
    const Manifest m = read_manifest(config.data.manifest);
    for (const auto& s : m.sessions)
      if (track[0].empty() && s.people.size() == 2)
        track[0] = s.people[0].track(), track[1] = s.people[1].track();
    if (track[0].empty()) throw InputError(config.data.manifest + ": no two-person session");
  }
  const std::string checkpoint = config.infer.checkpoint.empty()
                                     ? run_dir(config) + "/checkpoints/last.pt"
                                     : config.infer.checkpoint;
  DyadGenerator generator = load_generator(checkpoint, config);
  const double fps = generator.meta().store.fps;
  const AudioFeatureOptions ao = audio_feature_options(generator.config().audio, fps);
  Audio tracks[2] = {resample_audio(read_audio(track[0]), ao.sample_rate),
                     resample_audio(read_audio(track[1]), ao.sample_rate)};
  for (Audio& t : tracks)
    t.samples.resize(std::min(t.samples.size(), static_cast<size_t>(seconds * ao.sample_rate)));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("%s and %s, %.0f s each setting at real-time pace, %u cores\n\n",
              track[0].name().c_str(), track[1].name().c_str(), tracks[0].duration(), cores);
  std::printf(
      "| hop | DDIM steps | rounds | behind | real-time factor | latency p50 | p95 | max "
      "| CPU share | s / round |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | "
      "--- |\n");
  for (const auto& [hop, steps] : settings) {
    LiveOptions lo;
    lo.hop_s = hop;
    lo.max_hop_s = config.stream.max_hop_s;
    lo.margin_s = config.stream.margin_s;
    lo.ddim_steps = steps;
    lo.min_ddim_steps = config.stream.min_ddim_steps;
    lo.seed = 1;
    LiveAudio audio(ao.sample_rate);
    const double cpu0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    audio.play(0, tracks[0], true);
    audio.play(1, tracks[1], true);
    const LiveResult r = run_live(generator, audio, ao, SignalSet{}, lo, LiveSink{});
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpu_seconds() - cpu0, motion = r.frames / fps;
    std::printf(
        "| %.2f s | %d%s | %d | %d | %.2f | %.2f s | %.2f s | %.2f s | %.0f%% | %.3f |\n", hop,
        steps, r.final_ddim_steps != steps ? fmt::format(" -> {}", r.final_ddim_steps).c_str() : "",
        r.rounds, r.late_rounds, motion > 0 ? r.compute_s / motion : 0.0, latency_quantile(r, 0.5),
        latency_quantile(r, 0.95), latency_quantile(r, 1.0), 100 * cpu / wall / cores,
        r.rounds ? r.compute_s / r.rounds : 0.0);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace sa

int main(int argc, char** argv) {
  try {
    return sa::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
