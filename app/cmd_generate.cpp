// `socialagent generate --config FILE --audio-a A.wav --audio-b B.wav --out DIR ...`
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include "agent/director.h"
#include "agent/mapping.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/retarget_file.h"
#include "app/run_setup.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_features.h"
#include "data/dataset/clip_store.h"
#include "data/dataset/manifest.h"
#include "data/dataset/preprocess.h"
#include "data/export/gltf_export.h"
#include "data/motion/motion_ops.h"
#include "infer/dyad_generator.h"
#include "infer/video.h"
#include "scene/conversation.h"

namespace sa::app {

namespace {

struct GenerateRequest {
  AudioTrack audio_a, audio_b;  // each person's own speech (a channel of a shared file)
  std::string transcript, signals, out;
  bool no_agent = false;
  uint64_t seed = 0;
  double duration_s = 0;  // > 0: generate this long (--duration)
  bool trim = false;      // cut both tracks to the shorter one (--trim)
  StateTracks states;     // a test session's own states (--split), else empty
  // A test session's own placement (--split, infer.data_layout): without a director, or for a
  // director without its Scene Designer (agent.scene_designer=false).
  std::optional<Layout> layout;
  bool glb = false;  // --glb: both people as conversation.glb too
};

// --retarget TARGET.bvh: the target read and planned once, for every person and session.
struct RetargetJob {
  RetargetTarget target;
  RetargetPlan plan;
};

// The tracks' lengths as asked: --duration cuts both to that length, --trim both to the
// shorter; else the shorter person is given silence after their track ends, said in a warning.
void fit_lengths(FeatureMatrix& fa, FeatureMatrix& fb, const AudioTrack& audio_a,
                 const AudioTrack& audio_b, double fps, const GenerateRequest& req) {
  const int64_t longer = std::max(fa.rows(), fb.rows()), shorter = std::min(fa.rows(), fb.rows());
  int64_t keep = longer;
  if (req.duration_s > 0) {
    keep = static_cast<int64_t>(std::llround(req.duration_s * fps));
    if (keep > longer)
      throw UsageError(fmt::format(
          "generate: --duration {:.2f} s is longer than both tracks ({} {:.2f} s, {} {:.2f} s)",
          req.duration_s, audio_a.name(), fa.rows() / fps, audio_b.name(), fb.rows() / fps));
    if (keep < 1) throw UsageError("generate: --duration: expected seconds > 0");
  } else if (req.trim) {
    keep = shorter;
  }
  if (keep < longer)
    log::info("generate: the first {:.2f} s of the tracks ({} {:.2f} s, {} {:.2f} s)", keep / fps,
              audio_a.name(), fa.rows() / fps, audio_b.name(), fb.rows() / fps);
  if (fa.rows() > keep) fa.conservativeResize(keep, Eigen::NoChange);
  if (fb.rows() > keep) fb.conservativeResize(keep, Eigen::NoChange);
  if (fa.rows() == fb.rows()) return;
  const bool a_shorter = fa.rows() < fb.rows();
  const double short_s = std::min(fa.rows(), fb.rows()) / fps,
               long_s = std::max(fa.rows(), fb.rows()) / fps;
  log::warn(
      "generate: {} lasts {:.2f} s and {} {:.2f} s: person {} is given silence from {:.2f} s, for "
      "the last {:.2f} s (--trim: both cut to {:.2f} s; --duration S)",
      (a_shorter ? audio_a : audio_b).name(), short_s, (a_shorter ? audio_b : audio_a).name(),
      long_s, a_shorter ? "A" : "B", short_s, long_s - short_s, short_s);
}

// One conversation: the director (or a replayed direction), the rounds, the outputs.
void generate_one(const Config& config, DyadGenerator& generator, const std::string& checkpoint,
                  const GenerateRequest& req, const RetargetJob* retarget) {
  const CheckpointMeta& meta = generator.meta();
  const AudioTrack &audio_a = req.audio_a, &audio_b = req.audio_b;
  const std::string& out = req.out;
  const uint64_t seed = req.seed;
  SignalSet signals;
  std::unique_ptr<agent::Director> director;
  agent::SceneDesign scene;
  Transcript transcript;
  if (!req.signals.empty()) {
    signals = read_signals(req.signals);
  } else if (req.no_agent && req.layout) {
    signals.has_layout = true;
    signals.layout = *req.layout;
  } else if (!req.no_agent) {
    transcript = agent::obtain_transcript(config.agent, req.transcript, audio_a, audio_b,
                                          run_dir(config) + "/llm_cache");
    director = agent::make_director(config);
    scene = director->design_scene(transcript);
    // No Scene Designer on a test session: the people stand as the capture's did, and the
    // Dynamic Controller directs them there (the paper's modules measured apart: a formation
    // the capture did not have moves FGD by itself, docs/evaluation.md).
    // Their formation and distance class too: the default vis-a-vis would have the Dynamic
    // Controller turn a side-by-side pair to face each other, round after round.
    if (req.layout && !config.agent.scene_designer) {
      scene.layout = *req.layout;
      scene.formation = agent::formation_name(agent::formation_of(scene.layout));
      scene.distance_class =
          agent::distance_class_name(agent::distance_class_of(scene.layout.distance_m));
    }
    signals.has_layout = true;
    signals.layout = scene.layout;
    signals.posture[0] = scene.posture[0];
    signals.posture[1] = scene.posture[1];
  }
  RoundDirector hook;
  if (director) {
    hook = [&](const RoundView& view, nlohmann::json& record) {
      return director->direct_round(scene, view, transcript, record);
    };
  }
  AudioFeatureOptions ao = audio_feature_options(generator.trained_config().audio, meta.store.fps);
  FeatureMatrix fa = audio_features(audio_a.path, audio_a.channel, ao),
                fb = audio_features(audio_b.path, audio_b.channel, ao);
  fit_lengths(fa, fb, audio_a, audio_b, ao.fps, req);
  if (audio_a.path == audio_b.path && audio_a.channel == audio_b.channel)
    log::warn(
        "generate: both people are given the same audio, {} (a stereo file with one "
        "person per channel: --channel-a 0 --channel-b 1)",
        audio_a.name());
  log::info("generating {:.1f} s for two people from {}", std::max(fa.rows(), fb.rows()) / ao.fps,
            checkpoint);
  GeneratedDyad dyad = generator.generate(fa, fb, signals, seed, hook, req.states);
  std::filesystem::create_directories(out);
  // On the source's hierarchy: the joints above the features' root, every joint's channels.
  const FeatureRig rig = store_rig(meta.store);
  std::vector<GltfPerson> people;
  // The head's facing gaze steered: drawn by the video and the glTF, read by the report.
  const Eigen::Vector3d axis = generator.head_axis();
  const EulerOrder order = parse_euler_order(meta.store.rotation_order);
  Conversation conversation;
  for (int p = 0; p < 2; ++p) {
    const Motion motion = unfold_motion(dyad.motion[p], rig);
    if (req.glb) people.push_back({p ? "person_b" : "person_a", motion, axis});
    conversation.person[p] = motion_to_bvh(motion, order);
    // The network's own frames, decoded but not filtered (infer/postprocess.h): evaluate's
    // `raw` row beside this system's.
    if (dyad.raw[p].frames > 0)
      conversation.raw[p] = motion_to_bvh(unfold_motion(dyad.raw[p], rig), order);
    if (retarget)
      write_bvh(fmt::format("{}/person_{}.{}.bvh", out, p ? "b" : "a",
                            std::filesystem::path(retarget->target.path).stem().string()),
                motion_to_bvh(sa::retarget(motion, retarget->target.skeleton, retarget->plan),
                              retarget->target.order));
  }
  if (req.glb) write_glb(out + "/conversation.glb", people);  // the store's motion is in metres
  Layout layout{config.infer.theta_deg, config.infer.phi_deg, config.infer.distance};
  if (signals.has_layout) layout = signals.layout;
  nlohmann::json sj = signals_to_json(dyad.signals, layout);
  sj["rounds"] = dyad.rounds;
  if (director) {
    sj["scene"] = {{"context", scene.context.to_json()},
                   {"formation", scene.formation},
                   {"distance_class", scene.distance_class},
                   {"modules", scene.record}};
    sj["agent"] = director->summary();
    sj["transcript_source"] = transcript.from_voice_activity ? "voice activity" : "words";
    agent::log_usage(sj["agent"]);
  } else {
    sj["agent"] = {{"backend", !req.signals.empty() ? "replay " + req.signals : "none"}};
  }
  sj["audio"] = {{"a", {{"path", audio_a.path}, {"channel", audio_a.channel}}},
                 {"b", {{"path", audio_b.path}, {"channel", audio_b.channel}}}};
  sj["checkpoint"] = checkpoint;
  sj["seed"] = seed;
  sj["head_axis"] = {axis.x(), axis.y(), axis.z()};
  sj["postprocess"] = dyad.postprocess;
  conversation.signals = std::move(sj);
  for (const auto& r : dyad.rounds) conversation.rounds.push_back(r);
  write_conversation(out, conversation);
  if (config.infer.video) {
    render_dyad_video(out + "/video.mp4", dyad.motion[0], dyad.motion[1],
                      VideoOptions{1280, 720, audio_a, audio_b, axis});
  }
  double seconds = dyad.motion[0].frames / dyad.motion[0].fps;
  log::info("wrote {}: {} frames ({:.1f} s) per person; network {:.1f} s, other {:.1f} s", out,
            dyad.motion[0].frames, seconds, dyad.network_s, dyad.other_s);
}

}  // namespace

int cmd_generate(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.insert(specs.end(),
               {{"audio-a", true, false, "person A's speech"},
                {"audio-b", true, false, "person B's speech"},
                {"channel-a", true, false,
                 "the channel of --audio-a that is person A's (default: the mean of all)"},
                {"channel-b", true, false, "the channel of --audio-b that is person B's"},
                {"transcript", true, false, "word-level transcript JSON (for the director)"},
                {"signals", true, false, "replay a signals file instead of calling the director"},
                {"no-agent", false, false, "generate without the director's signals"},
                {"glb", false, false, "also write both people as conversation.glb (glTF 2.0)"},
                {"retarget", true, false,
                 "also write each person on this BVH's skeleton (person_a.<name>.bvh)"},
                {"seed", true, false, "the sampling seed (default runtime.seed)"},
                {"duration", true, false,
                 "seconds to generate (the tracks' first S seconds; default: the longer track)"},
                {"trim", false, false, "cut both tracks to the shorter one's length"},
                {"checkpoint", true, false, "default <run.dir>/checkpoints/last.pt"},
                {"split", true, false,
                 "instead of --audio-a/--audio-b: every two-person session of this split of "
                 "data.store (audio and transcripts from data.manifest), into OUT/<session>"},
                {"out", true, false, "the output folder"}});
  Args args(words, specs, {}, "generate");
  if (args.print_help("Generates both people's motion for a two-track conversation.\n")) return 0;
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  const std::string out = args.require("out");
  const std::string checkpoint = trained_checkpoint(args, config);
  const uint64_t seed = seed_option(args, config, "generate");
  const bool no_agent = args.has("no-agent") || !config.agent.enabled;
  const double duration_s = args.has("duration") ? seconds_option(args, "duration", "generate") : 0;
  if (args.has("trim") && args.has("duration"))
    throw UsageError("generate: --trim and --duration: give one");
  DyadGenerator generator = load_generator(checkpoint, config);
  const CheckpointMeta& meta = generator.meta();
  std::optional<RetargetJob> retarget;
  if (args.has("retarget")) {  // a target without a humanoid fails here, before any generation
    RetargetTarget t = read_retarget_target(args.get("retarget"));
    RetargetPlan plan = plan_retarget(store_rig(meta.store).source, checkpoint, t.skeleton, t.path);
    retarget = RetargetJob{std::move(t), std::move(plan)};
  }
  const RetargetJob* job = retarget ? &*retarget : nullptr;
  if (!args.has("split")) {
    GenerateRequest req{audio_track_option(args, "a", true),
                        audio_track_option(args, "b", true),
                        args.get("transcript", ""),
                        args.get("signals", ""),
                        out,
                        no_agent,
                        seed,
                        duration_s,
                        args.has("trim")};
    req.glb = args.has("glb");
    generate_one(config, generator, checkpoint, req, job);
    return 0;
  }
  const std::string split = args.get("split");
  ClipStore store(config.data.store);
  check_checkpoint_fits_store(meta, checkpoint, store.meta(), config.data.store);
  Manifest manifest = read_manifest(config.data.manifest);
  const FeatureRig rig = store_rig(meta.store);
  int n = 0;
  for (const SessionEntry* ep : split_sessions(manifest, store, split)) {
    const SessionEntry& e = *ep;
    if (e.people.size() != 2) continue;
    log::info("generate: session {} ({} split)", e.id, split);
    GenerateRequest req{e.people[0].track(),
                        e.people[1].track(),
                        e.transcript,
                        args.get("signals", ""),
                        out + "/" + e.id,
                        no_agent,
                        seed};
    req.glb = args.has("glb");
    // The session's own motion states condition the model, as its audio does, so a sitting
    // or walking test session is generated sitting or walking (--set infer.data_states=false:
    // the director's postures instead).
    const bool with_layout = (no_agent || !config.agent.scene_designer) && req.signals.empty() &&
                             config.infer.data_layout;
    TopView first[2];
    int placed = 0;
    for (int p = 0; p < 2 && (config.infer.data_states || with_layout); ++p) {
      if (e.people[p].bvh.empty()) continue;
      const PersonMotion person = load_person_motion(config, manifest, e, p, rig);
      if (config.infer.data_states)
        for (MotionState st : person.states) req.states.person[p].push_back(static_cast<int>(st));
      if (person.motion.frames == 0) continue;
      const Eigen::Vector3d& root = person.motion.root_positions[0];
      first[p] = {root.x(), -root.z(), heading(person.motion, 0, generator.forward())};
      ++placed;
    }
    // Without a director, or a director without its Scene Designer, the two stand as the
    // session's people stood (infer.data_layout).
    if (with_layout && placed == 2) {
      const RelativePlacement r = relative_placement(first[0], first[1]);
      req.layout = Layout{r.theta * 180 / M_PI, r.phi * 180 / M_PI, r.distance};
      log::info(
          "generate: session {}: placed as its people stood (theta {:.0f}°, phi {:.0f}°, "
          "{:.2f} m; infer.data_layout)",
          e.id, req.layout->theta_deg, req.layout->phi_deg, req.layout->distance_m);
    }
    generate_one(config, generator, checkpoint, req, job);
    ++n;
  }
  if (n == 0)
    throw InputError(
        fmt::format("{}: no two-person sessions in the '{}' split", config.data.store, split));
  return 0;
}

}  // namespace sa::app
