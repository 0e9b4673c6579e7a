// WavLM audio features for the clip store: the hidden states of one layer at WavLM's 50 Hz,
// computed in overlapping chunks so memory stays flat on long files, then linearly
// resampled to exactly round(duration * fps) motion frames.
#pragma once

#include "data/audio/audio_io.h"
#include "data/audio/wavlm/wavlm_model.h"
#include "data/feature_matrix.h"

namespace sa {

struct WavLMFeatureOptions {
  int layer = -1;                // 0 = transformer input, i = layer i, -1 = the last
  double chunk_seconds = 20.0;   // frames kept per chunk
  double overlap_seconds = 2.0;  // context added on each side of a chunk
};

// [frames at 50 Hz, hidden_size] of 16 kHz `audio`.
FeatureMatrix wavlm_hidden_states(WavLMModel& model, const Audio& audio,
                                  const WavLMFeatureOptions& o = {});

// [round(duration * fps), hidden_size].
FeatureMatrix wavlm_features(WavLMModel& model, const Audio& audio, double fps,
                             const WavLMFeatureOptions& o = {});

}  // namespace sa
