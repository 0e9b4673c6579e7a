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

// One person's speech: a file, and which of its channels is theirs (-1: the mean of all; a
// Photoreal session keeps both people in one stereo file, channel 0 and 1).
struct AudioTrack {
  std::string path;
  int channel = -1;

  bool empty() const { return path.empty(); }
  // "a.wav", or "a.wav (channel 1)": how messages name the track.
  std::string name() const;
};

// Reads one channel (`channel` >= 0) or the mean of all channels (-1). Throws InputError
// with the file name for unreadable, corrupt or empty files and a channel out of range.
Audio read_audio(const std::string& path, int channel = -1);
inline Audio read_audio(const AudioTrack& t) { return read_audio(t.path, t.channel); }

// Resamples with libsoxr's high-quality filter; returns the input when the rate matches.
Audio resample_audio(const Audio& audio, int sample_rate);

// A mono 16-bit PCM WAV file's bytes (for an upload of one channel).
std::string encode_wav(const Audio& audio);

// Writes a mono 16-bit PCM WAV (atomically); for tests and tools.
void write_wav(const std::string& path, const Audio& audio);
// Writes equally long channels interleaved into one 16-bit PCM WAV (atomically).
void write_wav_channels(const std::string& path, const std::vector<std::vector<float>>& channels,
                        int sample_rate);

}  // namespace sa
