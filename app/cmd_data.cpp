// `socialagent dataset manifest ...` and `socialagent preprocess --config FILE`.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/run_setup.h"
#include "core/errors.h"
#include "core/log.h"
#include "data/dataset/adapters.h"
#include "data/dataset/preprocess.h"
#include "data/dataset/synthetic.h"

namespace sa::app {
namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int dataset_manifest(const Words& words) {
  AdapterOptions o;
  Args args(
      words,
      {{"layout", true, false, "photoreal | interact | genea | beat2 | seamless"},
       {"out", true, false, "the manifest to write"},
       {"length-unit", true, false, "cm | m | inch (default cm)"},
       {"audio-pattern", true, false,
        "audio path pattern (photoreal: " + o.photoreal_audio + ", interact: " + o.interact_audio +
            ")"},
       {"bvh-pattern", true, false,
        "BVH path pattern (photoreal: " + o.photoreal_bvh + ", interact: " + o.interact_bvh + ")"},
       {"states-pattern", true, false,
        "interact: motion-state CSV pattern (" + o.interact_states + ")"},
       {"people", true, false, "interact: the person names of a sequence (A,B)"},
       {"speakers", true, false, "photoreal: only these speakers, e.g. PXB"},
       {"transcript-pattern", true, false, "genea: TSV transcript pattern (" + o.genea_tsv + ")"},
       {"roles", true, false, "genea: the two role folders (main-agent,interloctr)"},
       {"keep-splits", false, false, "genea: keep the release's trn/val/tst as train/val/test"},
       {"motion-pattern", true, false,
        "beat2, seamless: the .npz pattern (beat2: " + o.beat2_motion +
            "; seamless, a file name at any depth: " + o.seamless_motion + ")"},
       {"transcripts", true, false,
        "genea, beat2, seamless: the folder for the word-level transcripts (default: beside "
        "--out, <name>_transcripts/)"}},
      {"ROOT"}, "dataset manifest");
  if (args.print_help("Scans a dataset folder and writes a manifest.\n")) return 0;
  o.layout = args.require("layout");
  o.root = args.positionals()[0];
  o.length_unit = args.get("length-unit", "cm");
  if (o.length_unit != "cm" && o.length_unit != "m" && o.length_unit != "inch") {
    throw UsageError("dataset manifest: --length-unit: expected cm|m|inch, got '" + o.length_unit +
                     "'");
  }
  if (o.layout == "photoreal") {
    o.photoreal_audio = args.get("audio-pattern", o.photoreal_audio);
    o.photoreal_bvh = args.get("bvh-pattern", o.photoreal_bvh);
  } else if (o.layout == "genea") {
    o.genea_audio = args.get("audio-pattern", o.genea_audio);
    o.genea_bvh = args.get("bvh-pattern", o.genea_bvh);
    o.genea_tsv = args.get("transcript-pattern", o.genea_tsv);
    if (args.has("roles")) o.genea_roles = split_list(args.get("roles"));
    if (o.genea_roles.size() != 2)
      throw UsageError("dataset manifest: --roles: expected two role folders, got '" +
                       args.get("roles") + "'");
    o.keep_splits = args.has("keep-splits");
    const std::filesystem::path out = args.require("out");
    o.transcript_dir = args.get(
        "transcripts", (out.parent_path() / (out.stem().string() + "_transcripts")).string());
  } else if (o.layout == "beat2" || o.layout == "seamless") {
    const bool b = o.layout == "beat2";
    std::string& motion = b ? o.beat2_motion : o.seamless_motion;
    std::string& audio = b ? o.beat2_audio : o.seamless_audio;
    motion = args.get("motion-pattern", motion);
    audio = args.get("audio-pattern", audio);
    if (b) o.beat2_textgrid = args.get("transcript-pattern", o.beat2_textgrid);
    if (!b) o.seamless_transcript = args.get("transcript-pattern", o.seamless_transcript);
  } else {
    o.interact_audio = args.get("audio-pattern", o.interact_audio);
    o.interact_bvh = args.get("bvh-pattern", o.interact_bvh);
  }
  if (o.layout == "beat2" || o.layout == "seamless") {
    const std::filesystem::path out = args.require("out");
    o.transcript_dir = args.get(
        "transcripts", (out.parent_path() / (out.stem().string() + "_transcripts")).string());
  }
  o.interact_states = args.get("states-pattern", o.interact_states);
  if (args.has("people")) o.interact_people = split_list(args.get("people"));
  if (args.has("speakers")) o.speakers = split_list(args.get("speakers"));
  Manifest m = build_manifest(o);
  std::string out = args.require("out");
  write_manifest(out, m);
  log::info("wrote {}: {} sessions ({} layout)", out, m.sessions.size(), o.layout);
  return 0;
}

}  // namespace

int dataset_synthetic(const Words& words) {
  Args args(words,
            {{"out", true, false, "the corpus folder (manifest.yaml, BVH, WAV, states, words)"},
             {"sessions", true, false, "number of conversations (default 4)"},
             {"seconds", true, false, "seconds per conversation (default 60)"},
             {"seed", true, false, "the random seed (default 0)"},
             {"listener-cue", true, false,
              "what the listener nods at: word (affirming and backchannel words, some line ends; "
              "default) or pause (the speaker's phrase ends, no backchannel words)"},
             {"nod-delay-s", true, false, "pause: a nod this long after the phrase (default 0.25)"},
             {"nod-probability", true, false, "pause: the share of phrase ends nodded at (1)"},
             {"nod-deg", true, false, "a nod's pitch at its middle, degrees (default 10)"},
             {"nod-hz", true, false, "a nod's oscillation (default 2)"},
             {"nod-seconds", true, false, "a nod's length (default 1)"},
             {"gaze-latency-s", true, false,
              "the listener turns to the speaker this long after a line starts (default 0.3)"},
             {"gaze-jitter-s", true, false, "... plus up to this much, uniform (default 0.4)"},
             {"mirror-sessions", true, false,
              "whose listeners repeat the speaker's strokes: some (half, unmarked; default), all "
              "or none"},
             {"mirror-lag-s", true, false,
              "the repeat's lag in every session (default 0: one a session, drawn from 1-3 s)"}},
            {}, "dataset synthetic");
  if (args.print_help(
          "Writes a synthetic two-person corpus (procedural motion, espeak-ng speech).\n"))
    return 0;
  auto number = [&](const char* key, double fallback, double lo) {
    if (!args.has(key)) return fallback;
    char* end = nullptr;
    // A named copy: `end` points into it (into a destroyed temporary before: ASan found it).
    const std::string text = args.get(key);
    double v = std::strtod(text.c_str(), &end);
    if (*end != '\0' || !(v >= lo))
      throw UsageError(fmt::format("dataset synthetic: --{}: expected a number >= {}, got '{}'",
                                   key, lo, args.get(key)));
    return v;
  };
  SyntheticOptions o;
  o.sessions = static_cast<int>(number("sessions", o.sessions, 1));
  o.seconds = number("seconds", o.seconds, 6);
  o.seed = static_cast<uint64_t>(number("seed", 0, 0));
  if (args.has("listener-cue")) {
    o.listener_cue = args.get("listener-cue");
    if (o.listener_cue != "word" && o.listener_cue != "pause")
      throw UsageError(fmt::format(
          "dataset synthetic: --listener-cue: expected word or pause, got '{}'", o.listener_cue));
  }
  o.nod_delay_s = number("nod-delay-s", o.nod_delay_s, 0);
  o.nod_probability = number("nod-probability", o.nod_probability, 0);
  if (o.nod_probability > 1)
    throw UsageError(fmt::format("dataset synthetic: --nod-probability: expected at most 1, got {}",
                                 o.nod_probability));
  o.nod_deg = number("nod-deg", o.nod_deg, 0);
  o.nod_hz = number("nod-hz", o.nod_hz, 0.25);
  o.nod_seconds = number("nod-seconds", o.nod_seconds, 0.2);
  o.gaze_latency_s = number("gaze-latency-s", o.gaze_latency_s, 0);
  o.gaze_jitter_s = number("gaze-jitter-s", o.gaze_jitter_s, 0);
  if (args.has("mirror-sessions")) {
    o.mirror_sessions = args.get("mirror-sessions");
    if (o.mirror_sessions != "some" && o.mirror_sessions != "all" && o.mirror_sessions != "none")
      throw UsageError(
          fmt::format("dataset synthetic: --mirror-sessions: expected some, all or none, got '{}'",
                      o.mirror_sessions));
  }
  o.mirror_lag_s = number("mirror-lag-s", o.mirror_lag_s, 0);
  std::string manifest = write_synthetic_corpus(args.require("out"), o);
  log::info("wrote {}: {} sessions of {:.0f} s", manifest, o.sessions, o.seconds);
  return 0;
}

int cmd_dataset(const Words& words) {
  if (words.empty() || words[0] == "--help" || words[0] == "-h") {
    std::fputs(
        "usage: socialagent dataset manifest --layout photoreal|interact|genea|beat2|seamless ROOT "
        "--out M.yaml\n"
        "       socialagent dataset synthetic --out DIR [--sessions N] [--seconds S] [--seed N]\n"
        "                 [--listener-cue word|pause] [--nod-delay-s S] [--nod-deg D] ...\n",
        stdout);
    return words.empty() ? 2 : 0;
  }
  if (words[0] == "manifest") return dataset_manifest(Words(words.begin() + 1, words.end()));
  if (words[0] == "synthetic") return dataset_synthetic(Words(words.begin() + 1, words.end()));
  throw UsageError("dataset: unknown action '" + words[0] + "' (manifest | synthetic)");
}

int cmd_preprocess(const Words& words) {
  Args args(words, config_options(), {}, "preprocess");
  if (args.print_help("Builds the HDF5 clip store (data.store) from a manifest (data.manifest).\n"))
    return 0;
  RunSetup run = start_run(args, join_command("preprocess", words));
  if (run.config.data.manifest.empty()) {
    throw ConfigError(run.config.source_file + ": data.manifest: is required");
  }
  PreprocessSummary s = preprocess(run.config);
  std::string splits;
  for (const auto& [k, v] : s.clips_per_split) splits += fmt::format(" {} {}", k, v);
  log::info("wrote {}: {} clips ({}), D={} A={}, {} sessions", run.config.data.store, s.clips,
            splits.substr(splits.empty() ? 0 : 1), s.motion_dim, s.audio_dim, s.sessions);
  return 0;
}

}  // namespace sa::app
