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
#include "data/motion/features.h"
#include "data/motion/motion_ops.h"
#include "infer/dyad_generator.h"
#include "infer/video.h"
#include "scene/conversation.h"
#include "scene/world.h"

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

// The conversation's direction: a replayed signals file, the test session's own placement, or
// the director's scene (and its hook for every round).
struct Direction {
  SignalSet signals;
  std::unique_ptr<agent::Director> director;
  agent::SceneDesign scene;
  Transcript transcript;

  RoundDirector hook() {
    if (!director) return {};
    return [this](const RoundView& view, nlohmann::json& record) {
      return director->direct_round(scene, view, transcript, record);
    };
  }
  nlohmann::json record(const GenerateRequest& req) const {
    if (!director) return {{"backend", !req.signals.empty() ? "replay " + req.signals : "none"}};
    return director->summary();
  }
};

Direction direct(const Config& config, const GenerateRequest& req) {
  Direction d;
  if (!req.signals.empty()) {
    d.signals = read_signals(req.signals);
    return d;
  }
  if (req.no_agent) {
    if (req.layout) d.signals.has_layout = true, d.signals.layout = *req.layout;
    return d;
  }
  d.transcript = agent::obtain_transcript(config.agent, req.transcript, req.audio_a, req.audio_b,
                                          run_dir(config) + "/llm_cache");
  d.director = agent::make_director(config);
  d.scene = d.director->design_scene(d.transcript);
  // No Scene Designer on a test session: the people stand as the capture's did, and the
  // Dynamic Controller directs them there (the paper's modules measured apart: a formation
  // the capture did not have moves FGD by itself, docs/evaluation.md).
  // Their formation and distance class too: the default vis-a-vis would have the Dynamic
  // Controller turn a side-by-side pair to face each other, round after round.
  if (req.layout && !config.agent.scene_designer) {
    d.scene.layout = *req.layout;
    d.scene.formation = agent::formation_name(agent::formation_of(d.scene.layout));
    d.scene.distance_class =
        agent::distance_class_name(agent::distance_class_of(d.scene.layout.distance_m));
  }
  d.signals.has_layout = true;
  d.signals.layout = d.scene.layout;
  d.signals.posture[0] = d.scene.posture[0];
  d.signals.posture[1] = d.scene.posture[1];
  return d;
}

// Both people's audio features at the model's rate, their lengths fitted as asked.
std::pair<FeatureMatrix, FeatureMatrix> conversation_features(const DyadGenerator& generator,
                                                              const GenerateRequest& req) {
  const AudioTrack &audio_a = req.audio_a, &audio_b = req.audio_b;
  AudioFeatureOptions ao =
      audio_feature_options(generator.config().audio, generator.meta().store.fps);
  FeatureMatrix fa = audio_features(audio_a.path, audio_a.channel, ao),
                fb = audio_features(audio_b.path, audio_b.channel, ao);
  fit_lengths(fa, fb, audio_a, audio_b, ao.fps, req);
  if (audio_a.path == audio_b.path && audio_a.channel == audio_b.channel)
    log::warn(
        "generate: both people are given the same audio, {} (a stereo file with one "
        "person per channel: --channel-a 0 --channel-b 1)",
        audio_a.name());
  return {std::move(fa), std::move(fb)};
}

// signals.json: the signals as applied, the layout, the director's record, the run's facts.
nlohmann::json conversation_signals(const Config& config, const GenerateRequest& req,
                                    const Direction& d, const GeneratedDyad& dyad,
                                    const std::string& checkpoint, const Eigen::Vector3d& axis) {
  Layout layout{config.infer.placement.theta_deg, config.infer.placement.phi_deg,
                config.infer.placement.distance};
  if (d.signals.has_layout) layout = d.signals.layout;
  nlohmann::json sj = signals_to_json(dyad.signals, layout);
  sj["rounds"] = dyad.rounds;
  sj["agent"] = d.record(req);
  if (d.director) {
    sj["scene"] = {{"context", d.scene.context.to_json()},
                   {"formation", d.scene.formation},
                   {"distance_class", d.scene.distance_class},
                   {"modules", d.scene.record}};
    sj["transcript_source"] = d.transcript.from_voice_activity ? "voice activity" : "words";
    agent::log_usage(sj["agent"]);
  }
  sj["audio"] = {{"a", {{"path", req.audio_a.path}, {"channel", req.audio_a.channel}}},
                 {"b", {{"path", req.audio_b.path}, {"channel", req.audio_b.channel}}}};
  sj["checkpoint"] = checkpoint;
  sj["seed"] = req.seed;
  sj["head_axis"] = {axis.x(), axis.y(), axis.z()};
  sj["postprocess"] = dyad.postprocess;
  return sj;
}

// The conversation's folder (scene/conversation.h), and beside it the retargeted people, the
// glTF scene and the video as asked.
void write_outputs(const Config& config, const DyadGenerator& generator, const GenerateRequest& req,
                   const RetargetJob* retarget, const GeneratedDyad& dyad, nlohmann::json signals) {
  const CheckpointMeta& meta = generator.meta();
  const std::string& out = req.out;
  std::filesystem::create_directories(out);
  // On the source's hierarchy: the joints above the features' root, every joint's channels.
  const FeatureRig rig = store_rig(meta.store);
  // The head's facing gaze steered: drawn by the video and the glTF, read by the report.
  const Eigen::Vector3d axis = generator.head_axis();
  const EulerOrder order = parse_euler_order(meta.store.rotation_order);
  std::vector<GltfPerson> people;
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
  conversation.signals = std::move(signals);
  for (const auto& r : dyad.rounds) conversation.rounds.push_back(r);
  write_conversation(out, conversation);
  if (config.infer.video)
    render_dyad_video(out + "/video.mp4", dyad.motion[0], dyad.motion[1],
                      VideoOptions{1280, 720, req.audio_a, req.audio_b, axis});
}

// One conversation: the director (or a replayed direction), the rounds, the outputs.
void generate_one(const Config& config, DyadGenerator& generator, const std::string& checkpoint,
                  const GenerateRequest& req, const RetargetJob* retarget) {
  Direction direction = direct(config, req);
  auto [fa, fb] = conversation_features(generator, req);
  log::info("generating {:.1f} s for two people from {}",
            double(std::max(fa.rows(), fb.rows())) / generator.meta().store.fps, checkpoint);
  GeneratedDyad dyad =
      generator.generate(fa, fb, direction.signals, req.seed, direction.hook(), req.states);
  write_outputs(
      config, generator, req, retarget, dyad,
      conversation_signals(config, req, direction, dyad, checkpoint, generator.head_axis()));
  log::info("wrote {}: {} frames ({:.1f} s) per person; network {:.1f} s, other {:.1f} s", req.out,
            dyad.motion[0].frames, dyad.motion[0].frames / dyad.motion[0].fps, dyad.network_s,
            dyad.other_s);
}

// A test session as generate reads it: its people's speech and transcript, their own motion
// states (they condition the model as the audio does, so a sitting or walking session is
// generated sitting or walking; infer.data_states=false: the director's postures instead) and,
// with infer.data_layout, where they stood (scene/world.h; the caller keeps it only without a
// director, or for one without its Scene Designer).
GenerateRequest session_request(const Config& config, const Manifest& manifest,
                                const SessionEntry& e, const FeatureRig& rig,
                                const Eigen::Vector3d& forward) {
  GenerateRequest req{e.people[0].track(), e.people[1].track(), e.transcript};
  Motion first[2];
  int placed = 0;
  const bool own_energy = config.infer.energy.mode == EnergyMode::kData;
  for (int p = 0; p < 2 && (config.infer.placement.data_states ||
                            config.infer.placement.data_layout || own_energy);
       ++p) {
    if (e.people[p].bvh.empty()) continue;
    PersonMotion person = load_person_motion(config, manifest, e, p, rig);
    if (config.infer.placement.data_states)
      for (MotionState st : person.states) req.states.person[p].push_back(static_cast<int>(st));
    if (own_energy) req.states.motion[p] = motion_to_features(person.motion);
    if (person.motion.frames == 0) continue;
    first[p] = std::move(person.motion);
    ++placed;
  }
  if (config.infer.placement.data_layout && placed == 2)
    req.layout = layout_as_they_stood(first[0], first[1], forward);
  return req;
}

std::vector<OptionSpec> generate_options() {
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
  return specs;
}

}  // namespace

int cmd_generate(const Words& words) {
  Args args(words, generate_options(), {}, "generate");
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
    GenerateRequest req = session_request(config, manifest, e, rig, generator.forward());
    req.signals = args.get("signals", "");
    req.out = out + "/" + e.id;
    req.no_agent = no_agent;
    req.seed = seed;
    req.glb = args.has("glb");
    if (!req.signals.empty() || !(no_agent || !config.agent.scene_designer)) req.layout.reset();
    if (req.layout)
      log::info(
          "generate: session {}: placed as its people stood (theta {:.0f}°, phi {:.0f}°, "
          "{:.2f} m; infer.data_layout)",
          e.id, req.layout->theta_deg, req.layout->phi_deg, req.layout->distance_m);
    generate_one(config, generator, checkpoint, req, job);
    ++n;
  }
  if (n == 0)
    throw InputError(
        fmt::format("{}: no two-person sessions in the '{}' split", config.data.store, split));
  return 0;
}

}  // namespace sa::app
