// `socialagent stream --config FILE (--audio-a A.wav --audio-b B.wav [--realtime] |
// --pcm-a PATH --pcm-b PATH [--rate HZ]) --out DIR [--serve PORT [--mic a|b]...]`: both
// people's motion as their audio arrives (infer/live.h), one JSON line per frame on stdout as it
// is made (and, with --serve, as Server-Sent Events to a live page on 127.0.0.1, each round's
// signals too); with --mic, that person's audio comes from the live page's microphone
// (app/live_mic.h) and the other's from its file or a second page. At the end of the input, on
// Ctrl-C or when a microphone's page closes, the BVH pair, signals.json, rounds.jsonl and
// stream.json (latency, real-time factor, rounds behind, what the microphones sent and what was
// dropped) in DIR.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "agent/live_director.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/live_mic.h"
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

// The runtime while streaming: stream.threads LibTorch threads (0: runtime.threads).
RuntimeConfig stream_runtime(const Config& config) {
  RuntimeConfig r = config.runtime;
  if (config.stream.threads > 0) r.threads = config.stream.threads;
  return r;
}

// What the command line asks for, checked.
struct StreamRequest {
  std::string out, checkpoint;
  uint64_t seed = 0;
  bool pcm = false;
  int rate = 16000;
  std::string pcm_path[2];
  AudioTrack track[2];
  bool mic[2] = {false, false};  // this person's audio comes from the live page
  bool any_mic() const { return mic[0] || mic[1]; }
  std::vector<int> mics() const {
    std::vector<int> m;
    for (int p = 0; p < 2; ++p)
      if (mic[p]) m.push_back(p);
    return m;
  }
};

StreamRequest parse_stream_request(const Args& args, const Config& config) {
  StreamRequest q;
  q.out = args.require("out");
  for (const std::string& m : args.all("mic")) {
    const int p = person_index(m);
    if (p < 0) throw UsageError(fmt::format("stream: --mic {}: expected a or b", m));
    if (q.mic[p]) throw UsageError(fmt::format("stream: --mic {} is given twice", m));
    if (args.has(std::string("audio-") + m))
      throw UsageError(fmt::format("stream: person {} has --mic and --audio-{}; give one", m, m));
    q.mic[p] = true;
  }
  if (q.any_mic() && !args.has("serve"))
    throw UsageError("stream: --mic takes its audio from the live page: give --serve PORT too");
  q.pcm = args.has("pcm-a") || args.has("pcm-b");
  if (q.pcm && q.any_mic())
    throw UsageError("stream: --mic goes with --audio-a/--audio-b or a second --mic, not --pcm");
  if (q.pcm && (args.has("audio-a") || args.has("audio-b")))
    throw UsageError("stream: give --pcm-a/--pcm-b or --audio-a/--audio-b, not both");
  if (q.pcm && !(args.has("pcm-a") && args.has("pcm-b")))
    throw UsageError(fmt::format("stream: --{} is missing (a live stream takes both people's PCM)",
                                 args.has("pcm-a") ? "pcm-b" : "pcm-a"));
  if (q.pcm && args.get("pcm-a") == "-" && args.get("pcm-b") == "-")
    throw UsageError("stream: --pcm-a and --pcm-b cannot both be standard input (-)");
  if (!q.pcm && args.has("rate")) throw UsageError("stream: --rate is for --pcm-a/--pcm-b");
  q.rate = int_option(args, "rate", "stream", 8000, 192000, 16000);
  q.checkpoint = trained_checkpoint(args, config);
  q.seed = seed_option(args, config, "stream");
  if (q.pcm) {
    q.pcm_path[0] = args.get("pcm-a");
    q.pcm_path[1] = args.get("pcm-b");
  } else {
    for (int p = 0; p < 2; ++p) {
      const char* who = p ? "b" : "a";
      if (q.mic[p]) continue;
      if (!args.has(std::string("audio-") + who))
        throw UsageError(fmt::format("stream: person {} needs --audio-{} (a file){}", who, who,
                                     args.has("serve") ? fmt::format(" or --mic {}", who) : ""));
      q.track[p] = audio_track_option(args, who, true);
    }
  }
  return q;
}

// The stream's options from the config (stream.*) and the command line.
LiveOptions live_options(const StreamConfig& c, bool realtime, uint64_t seed) {
  LiveOptions lo;
  lo.hop_s = c.hop_s;
  lo.max_hop_s = c.max_hop_s;
  lo.margin_s = c.margin_s;
  lo.ddim_steps = c.ddim_steps;
  lo.min_ddim_steps = c.min_ddim_steps;
  lo.realtime = realtime;
  lo.seed = seed;
  return lo;
}

// The audio's producers start with the clock: files from their first sample (at the
// features' rate; the read copies are let go of), pipes as soon as their writer sends.
void start_audio(LiveAudio& audio, const StreamRequest& q, const LiveOptions& lo, int sample_rate) {
  if (q.pcm) {
    for (int p = 0; p < 2; ++p)
      audio.read_pcm(p, open_pcm(q.pcm_path[p], p ? "pcm-b" : "pcm-a"), q.pcm_path[p]);
    log::info("stream: 16-bit PCM at {} Hz from {} and {}, hop {:.2f} s", q.rate, q.pcm_path[0],
              q.pcm_path[1], lo.hop_s);
    return;
  }
  for (int p = 0; p < 2; ++p) {
    if (q.mic[p]) {
      log::info("stream: person {} from the live page's microphone", p ? 'B' : 'A');
      continue;
    }
    Audio a = read_audio(q.track[p]);
    log::info("stream: person {} from {} ({:.1f} s){}", p ? 'B' : 'A', q.track[p].name(),
              a.duration(), lo.realtime ? ", at real-time pace" : "");
    audio.play(p, resample_audio(a, sample_rate), lo.realtime);
  }
  log::info("stream: hop {:.2f} s", lo.hop_s);
}

// The director while streaming: it hears what has arrived (voice activity of both tracks, fed
// at each round) and places the people before the first.
struct StreamDirection {
  std::unique_ptr<agent::LiveDirector> director;
  SignalSet given;
  std::unique_ptr<agent::LiveVoiceActivity> heard;
  int64_t heard_until = 0;

  StreamDirection(const Config& config, bool on, int sample_rate) {
    heard = std::make_unique<agent::LiveVoiceActivity>(sample_rate);
    if (!on) return;
    director = std::make_unique<agent::LiveDirector>(
        agent::make_director(config), agent::resolved_backend(config.agent) != "rules");
    given.has_layout = true;
    given.layout = director->scene().layout;
    given.posture[0] = director->scene().posture[0];
    given.posture[1] = director->scene().posture[1];
  }
  RoundDirector hook(const LiveAudio& audio) {
    if (!director) return {};
    return [this, &audio](const RoundView& view, nlohmann::json& record) {
      const int64_t held = audio.held();
      for (int p = 0; p < 2; ++p) heard->feed(p, audio.segment(p, heard_until, held).samples);
      heard_until = held;
      return director->direct(view, heard->transcript(), record);
    };
  }
  nlohmann::json agent_record(const AgentConfig& agent) const {
    if (!director) return {{"backend", "none"}};
    return {{"backend", agent::resolved_backend(agent)},
            {"input", "voice activity of the audio received so far"},
            {"requests", director->requests()},
            {"applied", director->applied()},
            {"summary", director->summary()}};
  }
};

// Each new frame as a JSON line on stdout (and to the live page), into the recorder, and the
// memory held after the first minute of motion and how far it grows after that.
struct FrameOutput {
  StreamRecorder& recorder;
  LiveServer* server;
  double fps;
  bool realtime;
  double rss_minute = 0, rss_peak = 0;

  void operator()(int64_t first, int64_t count, const GeneratedDyad& d,
                  const std::vector<double>& arrived, double now) {
    const double rss = resident_mb();
    if (rss_minute == 0 && first + count >= 60 * fps) rss_minute = rss;
    if (rss_minute > 0) rss_peak = std::max(rss_peak, rss);
    std::string lines;
    for (int64_t k = 0; k < count; ++k) {
      const std::string line =
          frame_json(d, first + k, fps, realtime ? now - arrived[k] : 0.0).dump();
      lines += line + "\n";
      if (server) server->publish(line);
    }
    std::fputs(lines.c_str(), stdout);
    std::fflush(stdout);
    recorder.add_frames(d, first, count);
  }
};

// What the live page shows of a round: its new frames and the director's signals.
nlohmann::json round_event(const nlohmann::json& round) {
  return {{"round", round.value("round", 0)},
          {"new_frames", round.value("new_frames", nlohmann::json::array())},
          {"signals", round.value("signals", nlohmann::json::array())}};
}

// signals.json as generate writes it, for the stream's run.
nlohmann::json stream_signals(const LiveResult& r, const Config& config, const StreamRequest& q,
                              const StreamDirection& direction, const DyadGenerator& generator) {
  nlohmann::json sj = signals_to_json(
      r.dyad.signals, Layout{config.infer.placement.theta_deg, config.infer.placement.phi_deg,
                             config.infer.placement.distance});
  sj["agent"] = direction.agent_record(config.agent);
  if (direction.director)
    sj["scene"] = {{"formation", direction.director->scene().formation},
                   {"distance_class", direction.director->scene().distance_class},
                   {"modules", direction.director->scene().record}};
  sj["checkpoint"] = q.checkpoint;
  sj["seed"] = q.seed;
  const Eigen::Vector3d axis = generator.head_axis();
  sj["head_axis"] = {axis.x(), axis.y(), axis.z()};
  // The window filters as generate's; the foot lock and the ground step are offline only
  // (infer.foot_lock, infer.ground).
  sj["postprocess"] = postprocess_steps(generator.infer());
  for (const char* name : kOfflineSteps) {
    nlohmann::json& step = postprocess_step(sj["postprocess"], name);
    step["on"] = false;
    step["live"] = "not applied: offline only";
  }
  return sj;
}

// stream.json: frames, rounds, pacing, real-time factor, memory and latency.
nlohmann::json stream_stats(const LiveResult& r, int64_t frames, double fps, const LiveOptions& lo,
                            int ddim_steps, const StreamRequest& q, const FrameOutput& output) {
  const double seconds = frames / fps;
  nlohmann::json stats = {{"frames", frames},
                          {"seconds", seconds},
                          {"rounds", r.rounds},
                          {"late_rounds", r.late_rounds},
                          {"hop_s", lo.hop_s},
                          {"final_hop_s", r.final_hop_s},
                          {"ddim_steps", ddim_steps},
                          {"final_ddim_steps", r.final_ddim_steps},
                          {"compute_s", r.compute_s},
                          {"real_time_factor", seconds > 0 ? r.compute_s / seconds : 0.0},
                          {"realtime", lo.realtime},
                          {"stopped", r.stopped},
                          {"input", q.pcm         ? "pcm"
                                    : q.any_mic() ? "microphone"
                                                  : "files"}};
  stats["memory_mb"] = {{"after_first_minute", output.rss_minute},
                        {"peak_after_it", output.rss_peak},
                        {"end", resident_mb()}};
  if (lo.realtime)
    stats["latency_s"] = {{"p50", latency_quantile(r, 0.5)},
                          {"p95", latency_quantile(r, 0.95)},
                          {"max", latency_quantile(r, 1.0)}};
  return stats;
}

std::vector<OptionSpec> stream_options() {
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
       {"host", true, false,
        "the address --serve listens on (default 127.0.0.1; another is warned about)"},
       {"mic", true, true,
        "a person (a or b) whose audio comes from the live page's microphone (with --serve; "
        "the page asks for it; the other person from --audio-X or a second --mic)"},
       {"allow-origin", true, true,
        "an origin (http://host:port) whose pages may read /events besides the live page's own"},
       {"no-agent", false, false,
        "no director (by default the rules director, or agent.backend's LLM off the critical "
        "path, directs the rounds from who speaks when)"},
       {"seed", true, false, "the sampling seed (default runtime.seed)"},
       {"checkpoint", true, false, "default <run.dir>/checkpoints/last.pt"},
       {"out", true, false, "the folder for the BVH pair, signals and rounds at the end"}});
  return specs;
}

// The stream's header line: what a reader needs to draw the frame lines.
nlohmann::json stream_header(const DyadGenerator& generator, const LiveOptions& lo) {
  const double fps = generator.meta().store.fps;
  return {{"stream",
           {{"fps", fps},
            {"joints", generator.skeleton().names},
            {"people", {"a", "b"}},
            {"hop_s", lo.hop_s},
            {"realtime", lo.realtime},
            {"skeleton", viewer_skeleton(generator.skeleton(), fps, generator.head_axis())}}}};
}

// The pages' microphones for --mic (none without), told to the page in the header.
std::unique_ptr<MicInputs> make_mic(const StreamRequest& q, int sample_rate,
                                    nlohmann::json& header) {
  if (q.mics().empty()) return nullptr;
  MicOptions mo;
  mo.sample_rate = sample_rate;
  nlohmann::json people = nlohmann::json::array();
  for (int p : q.mics()) people.push_back(p ? "b" : "a");
  header["stream"]["mic"] = {
      {"people", people}, {"rate", mo.sample_rate}, {"max_message_bytes", mo.max_message_bytes}};
  return std::make_unique<MicInputs>(q.mics(), mo);
}

void log_summary(const nlohmann::json& stats, const LiveResult& r, const std::string& out) {
  const bool realtime = stats["realtime"].get<bool>();
  log::info("stream: {} frames ({:.1f} s){} in {} rounds, real-time factor {:.2f}{}; wrote {}",
            stats["frames"].get<int64_t>(), stats["seconds"].get<double>(),
            r.stopped ? ", stopped" : "", r.rounds, stats["real_time_factor"].get<double>(),
            realtime ? fmt::format(", latency p50 {:.2f} s, p95 {:.2f} s",
                                   stats["latency_s"]["p50"].get<double>(),
                                   stats["latency_s"]["p95"].get<double>())
                     : "",
            out);
}

// Until every --mic person's page has claimed its microphone and sends (or Ctrl-C).
void wait_for_pages(const MicInputs& mic, int port) {
  std::string who;
  for (int p : mic.people())
    who += fmt::format("{}http://127.0.0.1:{}/?mic={}", who.empty() ? "" : " and ", port,
                       p ? 'b' : 'a');
  log::info("stream: waiting for the microphone: open {} (the conversation starts when {} sending)",
            who, mic.people().size() > 1 ? "both pages are" : "the page is");
  while (!mic.all_sending()) {
    if (g_interrupted) throw InputError("stream: interrupted before the microphone's page came");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  log::info("stream: the microphone is there; the conversation starts");
}

// --serve's server, or none without it.
std::unique_ptr<LiveServer> start_server(const Args& args, const std::string& header,
                                         MicInputs* mic) {
  if (!args.has("serve")) {
    if (args.has("host") || args.has("allow-origin"))
      throw UsageError("stream: --host and --allow-origin are for --serve");
    return nullptr;
  }
  LiveServerOptions o;
  if (args.has("host")) o.host = args.get("host");
  o.allow_origins = args.all("allow-origin");
  o.mic = mic;
  auto server =
      std::make_unique<LiveServer>(int_option(args, "serve", "stream", 0, 65535, 0), header, o);
  log::info("stream: the live page is at http://{}:{}/ (events at /events)", o.host,
            server->port());
  return server;
}

}  // namespace

int cmd_stream(const Words& words) {
  Args args(words, stream_options(), {}, "stream");
  if (args.print_help("Generates both people's motion as their audio arrives: JSON lines on "
                      "stdout,\nthe whole conversation in --out at the end (or on Ctrl-C).\n"))
    return 0;
  Config config = config_from_args(args);
  apply_runtime(stream_runtime(config));
  const StreamRequest q = parse_stream_request(args, config);
  DyadGenerator generator = load_generator(q.checkpoint, config);
  const CheckpointMeta& meta = generator.meta();
  const double fps = meta.store.fps;
  const AudioFeatureOptions ao = audio_feature_options(generator.config().audio, fps);
  const LiveOptions lo =
      live_options(config.stream, q.pcm || q.any_mic() || args.has("realtime"), q.seed);
  nlohmann::json header = stream_header(generator, lo);
  std::unique_ptr<MicInputs> mic = make_mic(q, ao.sample_rate, header);
  std::unique_ptr<LiveServer> server = start_server(args, header.dump(), mic.get());
  std::fputs((header.dump() + "\n").c_str(), stdout);
  std::fflush(stdout);
  g_interrupted = false;
  const auto previous_int = std::signal(SIGINT, on_interrupt);
  const auto previous_term = std::signal(SIGTERM, on_interrupt);
  if (mic) wait_for_pages(*mic, server->port());

  LiveAudio audio(q.pcm ? q.rate : ao.sample_rate);
  if (mic) mic->start(&audio, q.out);
  // The pages' requests push into `audio` from the server's threads: they stop before it goes,
  // on every way out of here (a round that throws too).
  struct Detach {
    MicInputs* mic;
    ~Detach() {
      if (mic) mic->detach();
    }
  } detach{mic.get()};
  start_audio(audio, q, lo, ao.sample_rate);
  StreamDirection direction(config, !args.has("no-agent"), audio.sample_rate());
  StreamRecorder recorder(q.out, store_rig(meta.store), meta.store.rotation_order);
  FrameOutput output{recorder, server.get(), fps, lo.realtime};
  LiveSink sink;
  sink.frames = std::ref(output);
  sink.round = [&](nlohmann::json round) {
    if (server) server->publish("round", round_event(round).dump());
    recorder.add_round(round);
  };
  std::string over;  // why a microphone's input ended
  LiveResult r =
      run_live(generator, audio, ao, direction.given, lo, sink, direction.hook(audio), [&] {
        if (g_interrupted) return true;
        if (mic && over.empty()) over = mic->over();
        return !over.empty();
      });
  if (mic) {
    mic->detach();
    for (const std::string& path : mic->save_recordings())
      log::info("stream: wrote {} (what the stream heard)", path);
  }
  if (!over.empty()) log::info("stream: {}; the input ends here", over);
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (const std::string e = audio.error(); !e.empty()) log::warn("stream: {}", e);

  // What was sent, whole, as generate writes it.
  const int64_t frames = recorder.finish();
  write_conversation_signals(q.out, stream_signals(r, config, q, direction, generator));
  nlohmann::json stats =
      stream_stats(r, frames, fps, lo,
                   lo.ddim_steps > 0 ? lo.ddim_steps : generator.infer().ddim.steps, q, output);
  if (mic) {
    stats["mic"] = mic->stats();
    stats["mic_ended"] = over;
  }
  write_file_atomic(q.out + "/stream.json", stats.dump(2) + "\n");
  if (server) server->finish(stats.dump());
  log_summary(stats, r, q.out);
  return 0;
}

}  // namespace sa::app
