// `socialagent stream --config FILE --audio-a A.wav --audio-b B.wav [--realtime] --out DIR`:
// both people's motion as their audio arrives (infer/live.h), one JSON line per frame on stdout
// as it is made; at the end of the input or on Ctrl-C, the BVH pair, signals.json, rounds.jsonl
// and stream.json (latency, real-time factor, rounds behind) in DIR.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/run_setup.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/dataset/preprocess.h"
#include "data/motion/bvh.h"
#include "infer/live.h"

namespace sa::app {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) { g_interrupted = true; }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - i) * (v[i + 1] - v[i]) : v[i];
}

// One frame of both people as a JSON line: the root position and each joint's local rotation
// (x, y, z, w) on the training skeleton, in the store's units.
std::string frame_line(const GeneratedDyad& d, int64_t f, double fps, double latency) {
  nlohmann::json j = {{"frame", f}, {"time_s", f / fps}, {"latency_s", latency}};
  for (int p = 0; p < 2; ++p) {
    const Motion& m = d.motion[p];
    const Eigen::Vector3d& r = m.root_positions[f];
    nlohmann::json rot = nlohmann::json::array();
    for (int k = 0; k < m.joints(); ++k) {
      const Eigen::Quaterniond& q = m.rot(static_cast<int>(f), k);
      rot.push_back({q.x(), q.y(), q.z(), q.w()});
    }
    nlohmann::json person = {{"root", {r.x(), r.y(), r.z()}}, {"rotations", rot}};
    if (m.translated_count() > 0) {
      nlohmann::json t = nlohmann::json::array();
      for (int k = 0; k < m.translated_count(); ++k) {
        const Eigen::Vector3d& v = m.translation(static_cast<int>(f), k);
        t.push_back({v.x(), v.y(), v.z()});
      }
      person["translations"] = t;
    }
    j[p ? "b" : "a"] = person;
  }
  return j.dump() + "\n";
}

}  // namespace

int cmd_stream(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.insert(
      specs.end(),
      {{"audio-a", true, false, "person A's speech (played at its own pace: --realtime)"},
       {"audio-b", true, false, "person B's speech"},
       {"channel-a", true, false, "the channel of --audio-a that is person A's"},
       {"channel-b", true, false, "the channel of --audio-b that is person B's"},
       {"realtime", false, false,
        "release the files' audio at real-time pace, as a live input would arrive"},
       {"seed", true, false, "the sampling seed (default runtime.seed)"},
       {"checkpoint", true, false, "default <run.dir>/checkpoints/last.pt"},
       {"out", true, false, "the folder for the BVH pair, signals and rounds at the end"}});
  Args args(words, specs, {}, "stream");
  if (args.help()) {
    std::fputs(("Generates both people's motion as their audio arrives: JSON lines on stdout,\n"
                "the whole conversation in --out at the end (or on Ctrl-C).\n" +
                args.usage())
                   .c_str(),
               stdout);
    return 0;
  }
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  const std::string out = args.require("out");
  const std::string checkpoint = trained_checkpoint(args, config);
  const uint64_t seed = seed_option(args, config, "stream");
  const AudioTrack ta = audio_track_option(args, "a", true),
                   tb = audio_track_option(args, "b", true);
  const Audio a = read_audio(ta), b = read_audio(tb);
  DyadGenerator generator = load_generator(checkpoint, config);
  const CheckpointMeta& meta = generator.meta();
  const double fps = meta.store.fps;
  const AudioFeatureOptions ao = audio_feature_options(generator.trained_config().audio, fps);

  LiveOptions lo;
  lo.hop_s = config.stream.hop_s;
  lo.max_hop_s = config.stream.max_hop_s;
  lo.margin_s = config.stream.margin_s;
  lo.realtime = args.has("realtime");
  lo.seed = seed;
  {  // the header line: what every frame line holds
    nlohmann::json h = {{"stream",
                         {{"fps", fps},
                          {"joints", generator.skeleton().names},
                          {"people", {"a", "b"}},
                          {"hop_s", lo.hop_s},
                          {"realtime", lo.realtime}}}};
    std::fputs((h.dump() + "\n").c_str(), stdout);
    std::fflush(stdout);
  }
  g_interrupted = false;
  const auto previous_int = std::signal(SIGINT, on_interrupt);
  const auto previous_term = std::signal(SIGTERM, on_interrupt);
  const auto sink = [&](int64_t first, int64_t count, const GeneratedDyad& d,
                        const std::vector<double>& arrived, double now) {
    std::string lines;
    for (int64_t k = 0; k < count; ++k)
      lines += frame_line(d, first + k, fps, lo.realtime ? now - arrived[k] : 0.0);
    std::fputs(lines.c_str(), stdout);
    std::fflush(stdout);
  };
  log::info("stream: {} and {} ({:.1f} s), hop {:.2f} s{}", ta.name(), tb.name(),
            std::max(a.duration(), b.duration()), lo.hop_s,
            lo.realtime ? ", at real-time pace" : "");
  LiveResult r =
      run_live(generator, a, b, ao, SignalSet{}, lo, sink, [] { return g_interrupted.load(); });
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);

  // What was sent, whole, as generate writes it.
  std::filesystem::create_directories(out);
  const FeatureRig rig = store_rig(meta.store);
  for (int p = 0; p < 2; ++p)
    write_bvh(fmt::format("{}/person_{}.bvh", out, p ? "b" : "a"),
              motion_to_bvh(unfold_motion(r.dyad.motion[p], rig),
                            parse_euler_order(meta.store.rotation_order)));
  std::string round_log;
  for (const auto& round : r.dyad.rounds) round_log += round.dump() + "\n";
  write_file_atomic(out + "/rounds.jsonl", round_log);
  nlohmann::json sj = signals_to_json(
      r.dyad.signals, Layout{config.infer.theta_deg, config.infer.phi_deg, config.infer.distance});
  sj["agent"] = {{"backend", "none"}};
  sj["checkpoint"] = checkpoint;
  sj["seed"] = seed;
  write_file_atomic(out + "/signals.json", sj.dump(2) + "\n");
  const int64_t frames = r.dyad.motion[0].frames;
  const double seconds = frames / fps;
  nlohmann::json stats = {
      {"frames", frames},         {"seconds", seconds},
      {"rounds", r.rounds},       {"late_rounds", r.late_rounds},
      {"hop_s", lo.hop_s},        {"final_hop_s", r.final_hop_s},
      {"compute_s", r.compute_s}, {"real_time_factor", seconds > 0 ? r.compute_s / seconds : 0.0},
      {"realtime", lo.realtime},  {"stopped", r.stopped}};
  if (lo.realtime)
    stats["latency_s"] = {{"p50", percentile(r.latency_s, 0.5)},
                          {"p95", percentile(r.latency_s, 0.95)},
                          {"max", percentile(r.latency_s, 1.0)}};
  write_file_atomic(out + "/stream.json", stats.dump(2) + "\n");
  log::info("stream: {} frames ({:.1f} s){} in {} rounds, real-time factor {:.2f}{}; wrote {}",
            frames, seconds, r.stopped ? ", stopped" : "", r.rounds,
            stats["real_time_factor"].get<double>(),
            lo.realtime ? fmt::format(", latency p50 {:.2f} s, p95 {:.2f} s",
                                      stats["latency_s"]["p50"].get<double>(),
                                      stats["latency_s"]["p95"].get<double>())
                        : "",
            out);
  return 0;
}

}  // namespace sa::app
