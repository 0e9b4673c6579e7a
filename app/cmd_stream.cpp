// `socialagent stream --config FILE (--audio-a A.wav --audio-b B.wav [--realtime] |
// --pcm-a PATH --pcm-b PATH [--rate HZ]) --out DIR [--serve PORT]`: both people's motion as
// their audio arrives (infer/live.h), one JSON line per frame on stdout as it is made (and, with
// --serve, as Server-Sent Events to a live page on 127.0.0.1); at the end of the input or on
// Ctrl-C, the BVH pair, signals.json, rounds.jsonl and stream.json (latency, real-time factor,
// rounds behind) in DIR.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "agent/live_director.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/live_server.h"
#include "app/run_setup.h"
#include "app/stream_recorder.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/dataset/preprocess.h"
#include "experiments/viewer_motion.h"
#include "infer/live.h"
#include "infer/postprocess.h"
#include "scene/conversation.h"

namespace sa::app {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) { g_interrupted = true; }

// A PCM input: "-" is standard input; else a file or named pipe, opened without blocking on a
// FIFO's writer (the reader waits for data, not for open()).
int open_pcm(const std::string& path, const std::string& flag) {
  if (path == "-") return STDIN_FILENO;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd < 0) throw InputError(fmt::format("--{} {}: cannot open", flag, path));
  return fd;
}

// The process's resident memory now (MB), from /proc/self/statm; 0 where there is none.
double resident_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long pages = 0, resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return n == 2 ? resident * (sysconf(_SC_PAGESIZE) / 1048576.0) : 0;
}

// What the viewer needs of a person's skeleton to draw the frame lines (viewer_motion's keys
// without its per-frame arrays).
nlohmann::json viewer_skeleton(const Skeleton& skeleton, double fps,
                               const Eigen::Vector3d& head_axis) {
  Motion m;
  m.skeleton = skeleton;
  m.fps = fps;
  nlohmann::json v = exp::viewer_motion(m, head_axis);
  for (const char* k : {"rotations", "root", "translations", "frames"}) v.erase(k);
  return v;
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
       {"pcm-a", true, false,
        "person A's live audio: 16-bit little-endian mono PCM from a named pipe, file or - "
        "(standard input)"},
       {"pcm-b", true, false, "person B's live audio, as --pcm-a"},
       {"rate", true, false, "the sample rate of --pcm-a and --pcm-b (default 16000)"},
       {"serve", true, false,
        "also send the frames as Server-Sent Events on 127.0.0.1:PORT (0: any free port), "
        "with a live page at /"},
       {"no-agent", false, false,
        "no director (by default the rules director, or agent.backend's LLM off the critical "
        "path, directs the rounds from who speaks when)"},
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
  const bool pcm = args.has("pcm-a") || args.has("pcm-b");
  if (pcm && (args.has("audio-a") || args.has("audio-b")))
    throw UsageError("stream: give --pcm-a/--pcm-b or --audio-a/--audio-b, not both");
  if (pcm && !(args.has("pcm-a") && args.has("pcm-b")))
    throw UsageError(fmt::format("stream: --{} is missing (a live stream takes both people's PCM)",
                                 args.has("pcm-a") ? "pcm-b" : "pcm-a"));
  if (pcm && args.get("pcm-a") == "-" && args.get("pcm-b") == "-")
    throw UsageError("stream: --pcm-a and --pcm-b cannot both be standard input (-)");
  if (!pcm && args.has("rate")) throw UsageError("stream: --rate is for --pcm-a/--pcm-b");
  const int rate = int_option(args, "rate", "stream", 8000, 192000, 16000);
  const std::string checkpoint = trained_checkpoint(args, config);
  const uint64_t seed = seed_option(args, config, "stream");
  AudioTrack ta, tb;
  Audio a, b;
  if (!pcm) {
    ta = audio_track_option(args, "a", true);
    tb = audio_track_option(args, "b", true);
    a = read_audio(ta);
    b = read_audio(tb);
  }
  const int pcm_fd[2] = {pcm ? open_pcm(args.get("pcm-a"), "pcm-a") : -1,
                         pcm ? open_pcm(args.get("pcm-b"), "pcm-b") : -1};
  DyadGenerator generator = load_generator(checkpoint, config);
  const CheckpointMeta& meta = generator.meta();
  const double fps = meta.store.fps;
  const AudioFeatureOptions ao = audio_feature_options(generator.trained_config().audio, fps);

  LiveOptions lo;
  lo.hop_s = config.stream.hop_s;
  lo.max_hop_s = config.stream.max_hop_s;
  lo.margin_s = config.stream.margin_s;
  lo.ddim_steps = config.stream.ddim_steps;
  lo.min_ddim_steps = config.stream.min_ddim_steps;
  lo.realtime = pcm || args.has("realtime");
  lo.seed = seed;
  const Eigen::Vector3d head_axis = generator.head_axis();  // the viewer's and signals.json's
  const nlohmann::json header = {
      {"stream",
       {{"fps", fps},
        {"joints", generator.skeleton().names},
        {"people", {"a", "b"}},
        {"hop_s", lo.hop_s},
        {"realtime", lo.realtime},
        {"skeleton", viewer_skeleton(generator.skeleton(), fps, head_axis)}}}};
  std::unique_ptr<LiveServer> server;
  if (args.has("serve")) {
    server = std::make_unique<LiveServer>(int_option(args, "serve", "stream", 0, 65535, 0),
                                          header.dump());
    log::info("stream: the live page is at http://127.0.0.1:{}/ (events at /events)",
              server->port());
  }
  std::fputs((header.dump() + "\n").c_str(), stdout);
  std::fflush(stdout);

  // The audio's producers start with the clock: files from their first sample, pipes as soon as
  // their writer sends.
  LiveAudio audio(pcm ? rate : ao.sample_rate);
  if (pcm) {
    audio.read_pcm(0, pcm_fd[0], args.get("pcm-a"));
    audio.read_pcm(1, pcm_fd[1], args.get("pcm-b"));
    log::info("stream: 16-bit PCM at {} Hz from {} and {}, hop {:.2f} s", rate, args.get("pcm-a"),
              args.get("pcm-b"), lo.hop_s);
  } else {
    log::info("stream: {} and {} ({:.1f} s), hop {:.2f} s{}", ta.name(), tb.name(),
              std::max(a.duration(), b.duration()), lo.hop_s,
              lo.realtime ? ", at real-time pace" : "");
    // The players hold the recordings at the features' rate; the read copies are let go of.
    audio.play(0, resample_audio(a, ao.sample_rate), lo.realtime);
    audio.play(1, resample_audio(b, ao.sample_rate), lo.realtime);
    a = Audio{};
    b = Audio{};
  }

  // The director hears what has arrived: voice activity of both tracks, fed at each round.
  std::unique_ptr<agent::LiveDirector> director;
  SignalSet given;
  if (!args.has("no-agent")) {
    director = std::make_unique<agent::LiveDirector>(
        agent::make_director(config), agent::resolved_backend(config.agent) != "rules");
    given.has_layout = true;
    given.layout = director->scene().layout;
    given.posture[0] = director->scene().posture[0];
    given.posture[1] = director->scene().posture[1];
  }
  agent::LiveVoiceActivity heard(audio.sample_rate());
  int64_t heard_until = 0;
  RoundDirector hook;
  if (director) {
    hook = [&](const RoundView& view, nlohmann::json& record) {
      const int64_t held = audio.held();
      for (int p = 0; p < 2; ++p) heard.feed(p, audio.segment(p, heard_until, held).samples);
      heard_until = held;
      return director->direct(view, heard.transcript(), record);
    };
  }

  StreamRecorder recorder(out, store_rig(meta.store), meta.store.rotation_order);
  g_interrupted = false;
  const auto previous_int = std::signal(SIGINT, on_interrupt);
  const auto previous_term = std::signal(SIGTERM, on_interrupt);
  // Memory after the first minute of motion, and how far it grows after that.
  double rss_minute = 0, rss_peak = 0;
  LiveSink sink;
  sink.frames = [&](int64_t first, int64_t count, const GeneratedDyad& d,
                    const std::vector<double>& arrived, double now) {
    const double rss = resident_mb();
    if (rss_minute == 0 && first + count >= 60 * fps) rss_minute = rss;
    if (rss_minute > 0) rss_peak = std::max(rss_peak, rss);
    std::string lines;
    for (int64_t k = 0; k < count; ++k) {
      const std::string line =
          frame_json(d, first + k, fps, lo.realtime ? now - arrived[k] : 0.0).dump();
      lines += line + "\n";
      if (server) server->publish(line);
    }
    std::fputs(lines.c_str(), stdout);
    std::fflush(stdout);
    recorder.add_frames(d, first, count);
  };
  sink.round = [&](nlohmann::json round) { recorder.add_round(round); };
  LiveResult r =
      run_live(generator, audio, ao, given, lo, sink, hook, [] { return g_interrupted.load(); });
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (const std::string e = audio.error(); !e.empty()) log::warn("stream: {}", e);

  // What was sent, whole, as generate writes it.
  const int64_t frames = recorder.finish();
  nlohmann::json sj = signals_to_json(
      r.dyad.signals, Layout{config.infer.theta_deg, config.infer.phi_deg, config.infer.distance});
  if (director) {
    sj["agent"] = {{"backend", agent::resolved_backend(config.agent)},
                   {"input", "voice activity of the audio received so far"},
                   {"requests", director->requests()},
                   {"applied", director->applied()},
                   {"summary", director->summary()}};
    sj["scene"] = {{"formation", director->scene().formation},
                   {"distance_class", director->scene().distance_class},
                   {"modules", director->scene().record}};
  } else {
    sj["agent"] = {{"backend", "none"}};
  }
  sj["checkpoint"] = checkpoint;
  sj["seed"] = seed;
  sj["head_axis"] = {head_axis.x(), head_axis.y(), head_axis.z()};
  // The window filters as generate's; the ground step is offline only (infer.ground).
  sj["postprocess"] = postprocess_steps(generator.infer());
  sj["postprocess"].back()["on"] = false;
  sj["postprocess"].back()["live"] = "not applied: offline only";
  write_conversation_signals(out, sj);
  const double seconds = frames / fps;
  nlohmann::json stats = {
      {"frames", frames},
      {"seconds", seconds},
      {"rounds", r.rounds},
      {"late_rounds", r.late_rounds},
      {"hop_s", lo.hop_s},
      {"final_hop_s", r.final_hop_s},
      {"ddim_steps", lo.ddim_steps > 0 ? lo.ddim_steps : generator.infer().ddim_steps},
      {"final_ddim_steps", r.final_ddim_steps},
      {"compute_s", r.compute_s},
      {"real_time_factor", seconds > 0 ? r.compute_s / seconds : 0.0},
      {"realtime", lo.realtime},
      {"stopped", r.stopped},
      {"input", pcm ? "pcm" : "files"}};
  stats["memory_mb"] = {
      {"after_first_minute", rss_minute}, {"peak_after_it", rss_peak}, {"end", resident_mb()}};
  if (lo.realtime)
    stats["latency_s"] = {{"p50", latency_quantile(r, 0.5)},
                          {"p95", latency_quantile(r, 0.95)},
                          {"max", latency_quantile(r, 1.0)}};
  write_file_atomic(out + "/stream.json", stats.dump(2) + "\n");
  if (server) server->finish(stats.dump());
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
