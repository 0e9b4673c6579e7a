// Typed, validated configuration. YAML files under configs/ (with `base:` inheritance and
// `--set a.b=v` overrides) become a Config through load_config(); nothing below the loader
// sees YAML. Defaults are the paper's values where the paper gives one.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config_visitor.h"

namespace sa {

struct RunConfig {
  std::string name = "default";
  std::string dir;  // default: runs/<name>
};

struct RuntimeConfig {
  int threads = 0;              // LibTorch intra-op threads; 0 = all cores
  std::string device = "auto";  // auto | cpu | cuda
  int64_t seed = 0;             // seeds every RNG of the project
  std::string log_level = "info";
};

// Motion data (paper appendix "Data Process": 5 s clips at 30 fps).
struct DataConfig {
  std::string manifest;
  std::string store;
  int fps = 30;
  int clip_frames = 150;
  int stride_frames = 30;
  bool mirror = true;
  double val_fraction = 0.1;   // sessions held out for validation
  double test_fraction = 0.1;  // sessions held out for testing
  // Extra left/right joint pairs for mirroring that the name rules do not find.
  std::map<std::string, std::string> mirror_pairs;
  // Motion state thresholds when a dataset has no annotations (data/motion_state.h).
  double walk_speed = 0.25;  // m/s of horizontal root speed above which a frame is `walk`
  double sit_height = 0.65;  // fraction of the standing hip height below which it is `sit`
};

// Audio features (paper appendix "Data Process"); `mel` is the fallback without WavLM weights.
struct AudioConfig {
  std::string features = "mel";  // mel | wavlm
  std::string wavlm_dir;         // Hugging Face folder: config.json + model.safetensors
  int wavlm_layer = -1;          // -1 = the last layer
  std::string cache_dir;         // default: <store dir>/audio_cache
  int sample_rate = 16000;
};

// Training (paper "Settings": lr 1e-4).
struct TrainConfig {
  int batch_size = 32;
  int64_t steps = 1000;
  int epochs = 0;  // when > 0, overrides steps
  double lr = 1e-4;
  int64_t checkpoint_every = 500;
};

struct Config {
  RunConfig run;
  RuntimeConfig runtime;
  DataConfig data;
  AudioConfig audio;
  TrainConfig train;

  std::string source_file;  // the top config file it was loaded from
};

// Describes every field of `config` to `v` (the schema, in one place).
void visit_config(FieldVisitor& v, Config& config);

// Loads `path` with its bases and applies `overrides` ("a.b.c=value"); throws ConfigError or
// InputError naming the file, key path and value.
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

// The resolved config as YAML that load_config reads back to the same Config.
std::string dump_config(const Config& config);

// The directory of the run: run.dir, or runs/<run.name> when empty.
std::string run_dir(const Config& config);

}  // namespace sa
