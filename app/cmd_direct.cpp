// `socialagent direct --config FILE --transcript WORDS.json --out SIGNALS.json`: the director
// over a whole conversation without generating motion.
#include <fmt/format.h>

#include <cstdio>

#include "agent/director.h"
#include "app/cli_args.h"
#include "app/commands.h"
#include "app/run_setup.h"
#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio/audio_io.h"

namespace sa::app {

int cmd_direct(const Words& words) {
  std::vector<OptionSpec> specs = config_options();
  specs.insert(
      specs.end(),
      {{"transcript", true, false, "word-level transcript JSON"},
       {"audio-a", true, false, "person A's speech (length; voice activity without words)"},
       {"audio-b", true, false, "person B's speech"},
       {"channel-a", true, false, "the channel of --audio-a that is person A's"},
       {"channel-b", true, false, "the channel of --audio-b that is person B's"},
       {"duration", true, false, "seconds to direct (default: transcript or audio length)"},
       {"out", true, false, "the signals file to write"}});
  Args args(words, specs, {}, "direct");
  if (args.print_help(
          "Runs the Scene Designer and the Dynamic Controller over a conversation and writes\n"
          "the direction as a signals file for 'generate --signals'.\n"))
    return 0;
  Config config = config_from_args(args);
  apply_runtime(config.runtime);
  const std::string out = args.require("out");
  const AudioTrack audio_a = audio_track_option(args, "a", false),
                   audio_b = audio_track_option(args, "b", false);
  Transcript transcript = agent::obtain_transcript(
      config.agent, args.get("transcript", ""), audio_a, audio_b, run_dir(config) + "/llm_cache");
  double duration = transcript.duration();
  for (const AudioTrack& a : {audio_a, audio_b}) {
    if (!a.empty()) duration = std::max(duration, read_audio(a).duration());
  }
  if (args.has("duration")) duration = seconds_option(args, "duration", "direct");
  if (!(duration > 0)) throw InputError("direct: the conversation is empty (no words, no audio)");
  auto director = agent::make_director(config);
  agent::RoundPlan plan{double(config.data.clip_frames) / config.data.fps,
                        double(config.infer.ddim.hop) / config.data.fps};
  nlohmann::json j = agent::direct_conversation(*director, transcript, duration, plan);
  write_file_atomic(out, j.dump(2) + "\n");
  log::info("wrote {}: {} round(s), {} signal(s) ({} director)", out, j["rounds"].size(),
            j["signals"].size(), director->name());
  agent::log_usage(j["agent"]);
  return 0;
}

}  // namespace sa::app
