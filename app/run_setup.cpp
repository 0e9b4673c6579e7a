#include "app/run_setup.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/errors.h"
#include "core/log.h"

namespace sa::app {

Config config_from_args(const Args& args) {
  return load_config(args.require("config"), args.all("set"));
}

RunSetup start_run(const Args& args, const std::string& command_line) {
  RunSetup setup;
  setup.config = config_from_args(args);
  setup.runtime = apply_runtime(setup.config.runtime);
  setup.run_dir = prepare_run_dir(setup.config, command_line);
  log::set_file(setup.run_dir + "/log.txt");
  log::info("run directory {}", setup.run_dir);
  return setup;
}

std::string join_command(const std::string& command, const Words& words) {
  std::string line = "socialagent " + command;
  for (const auto& w : words) line += " " + w;
  return line;
}

AudioTrack audio_track_option(const Args& args, const std::string& who, bool required) {
  const std::string file = "audio-" + who, channel = "channel-" + who;
  AudioTrack t;
  t.path = required ? args.require(file) : args.get(file, "");
  if (!args.has(channel)) return t;
  if (t.path.empty()) throw UsageError(fmt::format("--{}: given without --{}", channel, file));
  const std::string text = args.get(channel);
  char* end = nullptr;
  const long c = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || c < 0 || c > 255)
    throw UsageError(
        fmt::format("--{}: expected a channel number (0 = the first), got '{}'", channel, text));
  t.channel = static_cast<int>(c);
  return t;
}

std::string trained_checkpoint(const Args& args, const Config& config) {
  std::string checkpoint = args.get("checkpoint", config.infer.checkpoint);
  if (checkpoint.empty()) checkpoint = run_dir(config) + "/checkpoints/last.pt";
  if (!std::filesystem::is_regular_file(checkpoint))
    throw InputError(
        fmt::format("{}: no trained checkpoint; run 'socialagent train --config {}' first",
                    checkpoint, config.source_file));
  return checkpoint;
}

uint64_t seed_option(const Args& args, const Config& config, const std::string& command) {
  if (!args.has("seed")) return static_cast<uint64_t>(config.runtime.seed);
  const std::string text = args.get("seed");  // strtoull's `end` points into it
  char* end = nullptr;
  const uint64_t seed = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-')
    throw UsageError(
        fmt::format("{}: --seed: expected a non-negative integer, got '{}'", command, text));
  return seed;
}

double seconds_option(const Args& args, const std::string& name, const std::string& command) {
  const std::string text = args.get(name);  // strtod's `end` points into it
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v))
    throw UsageError(fmt::format("{}: --{}: expected seconds > 0, got '{}'", command, name, text));
  return v;
}

}  // namespace sa::app
