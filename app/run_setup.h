// What every config-driven command does first: load the config named by --config with its
// --set overrides, apply the runtime section, and prepare the run directory.
#pragma once

#include <string>

#include "app/cli_args.h"
#include "app/commands.h"
#include "core/config.h"
#include "core/runtime.h"
#include "data/audio/audio_io.h"

namespace sa::app {

struct RunSetup {
  Config config;
  RuntimeInfo runtime;
  std::string run_dir;
};

// Loads --config (required) with every --set override.
Config config_from_args(const Args& args);

// config_from_args, apply_runtime, then prepare_run_dir (config.yaml + provenance.json) and
// a log file in the run directory.
RunSetup start_run(const Args& args, const std::string& command_line);

// --audio-<who> with --channel-<who> (who: "a" or "b"); a channel without its file, or one
// that is not a non-negative integer, is a UsageError. `required`: --audio-<who> must be given.
AudioTrack audio_track_option(const Args& args, const std::string& who, bool required);

// --<name> as seconds > 0; a UsageError naming `command`, the option and the text otherwise.
double seconds_option(const Args& args, const std::string& name, const std::string& command);

// --checkpoint, else infer.checkpoint, else <run.dir>/checkpoints/last.pt; an InputError saying
// to train first when the file is not there.
std::string trained_checkpoint(const Args& args, const Config& config);

// --seed as a non-negative integer (else runtime.seed); a UsageError naming `command` otherwise.
uint64_t seed_option(const Args& args, const Config& config, const std::string& command);

// The command line as one string, for provenance.
std::string join_command(const std::string& command, const Words& words);

}  // namespace sa::app
