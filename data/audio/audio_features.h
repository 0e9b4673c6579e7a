// Audio features for one track, aligned to the motion frame rate, with an on-disk cache
// keyed by the file's hash and the settings.
#pragma once

#include <string>

#include "core/config.h"
#include "data/audio/audio_io.h"
#include "data/feature_matrix.h"

namespace sa {

struct AudioFeatureOptions {
  std::string kind = "mel";  // mel | wavlm; the store records it, the trainer refuses a mismatch
  std::string wavlm_dir;     // config.json + model.safetensors (kind wavlm)
  int wavlm_layer = -1;      // -1 = the last layer
  int sample_rate = 16000;
  double fps = 30.0;
  std::string cache_dir;  // "" = no cache
  bool turn = false;      // the turn-taking columns after the features (data/audio/turn_features.h)
  bool turn_bank = false;  // ... with the bank of the time since the last stretch
};

// The options of a config's audio section at `fps` (cache_dir left to the caller).
AudioFeatureOptions audio_feature_options(const AudioConfig& audio, double fps);

// [round(duration * fps), A] features of `path` (channel -1 = mixdown).
FeatureMatrix audio_features(const std::string& path, int channel, const AudioFeatureOptions& o);

// The same of samples in memory (no cache), e.g. the audio a live stream has received so far.
FeatureMatrix audio_features(const Audio& audio, const AudioFeatureOptions& o);

// The feature width A for these options.
int audio_feature_dim(const AudioFeatureOptions& o);

// A one-line description of the options that change the features ("mel", "wavlm:...").
std::string audio_feature_settings(const AudioFeatureOptions& o);

}  // namespace sa
