// Live streaming's cost per setting (infer/live.h, `socialagent stream`): two tracks played at
// real-time pace through a trained model, once per hop and DDIM-step setting, and per setting
// the frames' latency (written minus its audio's arrival) p50/p95/max, the real-time factor
// (compute per second of motion), the rounds that fell behind, the process's CPU share (user +
// system time over wall time and cores) and the seconds a round takes. Nothing else should run
// but what --load starts: N CPU-bound busy loops at nice 19 beside each row (a user's machine is
// never idle), one row per setting and load.
// Run: build/bench/stream_bench --config CFG [--audio-a A.wav --audio-b B.wav] [--seconds S]
//        [--load N ...] [HOP:STEPS ...]   (default 1.0:20 0.7:12 0.7:8 0.5:8; 30 s of audio
//        each; load 0)
// The default audio is the corpus's first two-person session (data.manifest).
#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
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

// N busy loops at nice 19, each its own process, for as long as this lives.
class BusyLoops {
 public:
  explicit BusyLoops(int n) {
    for (int i = 0; i < n; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        setpriority(PRIO_PROCESS, 0, 19);
        volatile uint64_t x = 0;
        for (;;) x = x + 1;
      }
      if (pid < 0) throw InputError("stream_bench --load: fork failed");
      pids_.push_back(pid);
    }
  }
  ~BusyLoops() {
    for (pid_t p : pids_) kill(p, SIGKILL);
    for (pid_t p : pids_) waitpid(p, nullptr, 0);
  }
  BusyLoops(const BusyLoops&) = delete;
  BusyLoops& operator=(const BusyLoops&) = delete;

 private:
  std::vector<pid_t> pids_;
};

int usage() {
  std::fputs(
      "usage: stream_bench --config CFG [--audio-a A.wav --audio-b B.wav] [--seconds S] "
      "[--load N ...] [HOP:STEPS ...]\n",
      stderr);
  return 2;
}

// One row: the tracks streamed at real-time pace with `hop` and `steps`, beside `load` busy
// loops.
void bench_row(DyadGenerator& generator, const Audio (&tracks)[2], const AudioFeatureOptions& ao,
               const StreamConfig& stream, double hop, int steps, int load) {
  const double fps = generator.meta().store.fps;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  LiveOptions lo;
  lo.hop_s = hop;
  lo.max_hop_s = stream.max_hop_s;
  lo.margin_s = stream.margin_s;
  lo.ddim_steps = steps;
  lo.min_ddim_steps = stream.min_ddim_steps;
  lo.seed = 1;
  BusyLoops busy(load);
  LiveAudio audio(ao.sample_rate);
  const double cpu0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  audio.play(0, tracks[0], true);
  audio.play(1, tracks[1], true);
  const LiveResult r = run_live(generator, audio, ao, SignalSet{}, lo, LiveSink{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - cpu0, motion = r.frames / fps;
  std::printf(
      "| %s | %.2f s | %d%s | %d | %d | %.2f | %.2f s | %.2f s | %.2f s | %.0f%% | %.3f |\n",
      load ? fmt::format("{} busy loop{} (nice 19)", load, load > 1 ? "s" : "").c_str() : "nothing",
      hop, steps,
      r.final_ddim_steps != steps ? fmt::format(" -> {}", r.final_ddim_steps).c_str() : "",
      r.rounds, r.late_rounds, motion > 0 ? r.compute_s / motion : 0.0, latency_quantile(r, 0.5),
      latency_quantile(r, 0.95), latency_quantile(r, 1.0), 100 * cpu / wall / cores,
      r.rounds ? r.compute_s / r.rounds : 0.0);
  std::fflush(stdout);
}

int run(int argc, char** argv) {
  std::string config_path, audio_a, audio_b;
  double seconds = 30;
  std::vector<std::pair<double, int>> settings;
  std::vector<int> loads;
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
    else if (a == "--load")
      loads.push_back(std::max(0, std::atoi(value().c_str())));
    else if (a.find(':') != std::string::npos)
      settings.emplace_back(std::atof(a.c_str()), std::atoi(a.c_str() + a.find(':') + 1));
    else
      return usage();
  }
  if (config_path.empty() || !(seconds > 0)) return usage();
  if (settings.empty()) settings = {{1.0, 20}, {0.7, 12}, {0.7, 8}, {0.5, 8}};
  if (loads.empty()) loads = {0};
  const Config config = load_config(config_path);
  RuntimeConfig runtime = config.runtime;  // as `socialagent stream` runs: stream.threads
  if (config.stream.threads > 0) runtime.threads = config.stream.threads;
  const RuntimeInfo info = apply_runtime(runtime);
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
  std::printf(
      "%s and %s, %.0f s each setting at real-time pace, %u cores, %d LibTorch thread%s\n\n",
      track[0].name().c_str(), track[1].name().c_str(), tracks[0].duration(), cores, info.threads,
      info.threads == 1 ? "" : "s");
  std::printf(
      "| beside | hop | DDIM steps | rounds | behind | real-time factor | latency p50 | p95 | max "
      "| CPU share | s / round |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | "
      "--- |\n");
  for (const int load : loads)
    for (const auto& [hop, steps] : settings)
      bench_row(generator, tracks, ao, config.stream, hop, steps, load);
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
