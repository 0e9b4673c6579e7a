// Fallback audio features when no WavLM weights are present: an 80-band log-mel filterbank
// (25 ms windows, 10 ms hop, 16 kHz), log energy and onset strength, resampled linearly to
// the motion frame rate.
#pragma once

#include <vector>

#include "data/audio/audio_io.h"
#include "data/feature_matrix.h"

namespace sa {

struct MelOptions {
  int sample_rate = 16000;
  int n_fft = 512;
  int win_length = 400;  // 25 ms
  int hop_length = 160;  // 10 ms
  int n_mels = 80;
  double f_min = 0.0;
  double f_max = 8000.0;
};

// Features per audio frame: n_mels log-mel values, then log energy, then onset strength.
inline int mel_feature_dim(const MelOptions& o = {}) { return o.n_mels + 2; }

// The number of frames at `fps` covering `duration` seconds: round(duration * fps).
int aligned_frames(double duration, double fps);

// The centre frequencies (Hz) of the mel bands (HTK mel scale).
std::vector<double> mel_band_centers(const MelOptions& o = {});

// [n_frames_100Hz, mel_feature_dim] at the hop rate, of 16 kHz `audio`.
FeatureMatrix mel_features_at_hop(const Audio& audio, const MelOptions& o = {});

// [aligned_frames(duration, fps), mel_feature_dim] for `audio` at o.sample_rate.
FeatureMatrix mel_features(const Audio& audio, double fps, const MelOptions& o = {});

// Linear interpolation of rows sampled at `rate_in` Hz (row k at k / rate_in) to `frames`
// rows at `fps` (row i at i / fps); the last row holds past the end.
FeatureMatrix resample_rows(const FeatureMatrix& rows, double rate_in, int frames, double fps);

// Onset strength at the hop rate (the last column of mel_features_at_hop), for BeatAlign.
std::vector<float> onset_strength(const Audio& audio, const MelOptions& o = {});

}  // namespace sa
