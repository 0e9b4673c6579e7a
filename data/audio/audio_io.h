// Audio input: WAV/FLAC/... through libsndfile, channel selection, and resampling with
// libsoxr (high quality).
#pragma once

#include <string>
#include <vector>

namespace sa {

struct Audio {
  std::vector<float> samples;  // mono, [-1, 1]
  int sample_rate = 16000;

  double duration() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

// Reads one channel (`channel` >= 0) or the mean of all channels (-1). Throws InputError
// with the file name for unreadable, corrupt or empty files and a channel out of range.
Audio read_audio(const std::string& path, int channel = -1);

// Resamples with libsoxr's high-quality filter; returns the input when the rate matches.
Audio resample_audio(const Audio& audio, int sample_rate);

// Writes a mono 16-bit PCM WAV (atomically); for tests and tools.
void write_wav(const std::string& path, const Audio& audio);
// Writes equally long channels interleaved into one 16-bit PCM WAV (atomically).
void write_wav_channels(const std::string& path, const std::vector<std::vector<float>>& channels,
                        int sample_rate);

}  // namespace sa
