#include "data/audio_io.h"

#include <fmt/format.h>
#include <sndfile.h>
#include <soxr.h>

#include <cmath>

#include "core/errors.h"
#include "core/fs_util.h"

namespace sa {

Audio read_audio(const std::string& path, int channel) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (!f) throw InputError(fmt::format("{}: cannot read audio: {}", path, sf_strerror(nullptr)));
  struct Closer {
    SNDFILE* f;
    ~Closer() { sf_close(f); }
  } closer{f};
  if (info.frames <= 0 || info.channels <= 0) {
    throw InputError(fmt::format("{}: the audio file holds no samples", path));
  }
  if (channel >= info.channels) {
    throw InputError(fmt::format("{}: audio channel {} asked for, but the file has {} channel(s)",
                                 path, channel, info.channels));
  }
  std::vector<float> interleaved(static_cast<size_t>(info.frames) * info.channels);
  sf_count_t got = sf_readf_float(f, interleaved.data(), info.frames);
  if (got <= 0) throw InputError(fmt::format("{}: cannot decode audio samples", path));
  Audio a;
  a.sample_rate = info.samplerate;
  a.samples.resize(static_cast<size_t>(got));
  const int C = info.channels;
  for (sf_count_t i = 0; i < got; ++i) {
    const float* frame = interleaved.data() + static_cast<size_t>(i) * C;
    if (channel >= 0) {
      a.samples[i] = frame[channel];
    } else {
      float sum = 0;
      for (int c = 0; c < C; ++c) sum += frame[c];
      a.samples[i] = sum / C;
    }
    if (!std::isfinite(a.samples[i])) {
      throw InputError(fmt::format("{}: sample {} is not a finite number", path, i));
    }
  }
  return a;
}

Audio resample_audio(const Audio& in, int sample_rate) {
  if (in.sample_rate == sample_rate) return in;
  Audio out;
  out.sample_rate = sample_rate;
  size_t olen =
      static_cast<size_t>(std::llround(double(in.samples.size()) * sample_rate / in.sample_rate));
  out.samples.resize(olen);
  size_t done = 0;
  soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  soxr_quality_spec_t q = soxr_quality_spec(SOXR_HQ, 0);
  soxr_error_t err =
      soxr_oneshot(in.sample_rate, sample_rate, 1, in.samples.data(), in.samples.size(), nullptr,
                   out.samples.data(), olen, &done, &io, &q, nullptr);
  if (err) throw std::runtime_error(fmt::format("soxr: {}", err));
  out.samples.resize(done);
  out.samples.resize(olen, 0.0f);
  return out;
}

void write_wav_channels(const std::string& path, const std::vector<std::vector<float>>& channels,
                        int sample_rate) {
  const size_t C = channels.size(), n = C ? channels[0].size() : 0;
  std::vector<float> interleaved(C * n);
  for (size_t c = 0; c < C; ++c) {
    for (size_t i = 0; i < n; ++i) interleaved[i * C + c] = channels[c][i];
  }
  write_atomic_with(path, [&](const std::string& tmp) {
    SF_INFO info{};
    info.samplerate = sample_rate;
    info.channels = static_cast<int>(C);
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE* f = sf_open(tmp.c_str(), SFM_WRITE, &info);
    if (!f) throw InputError(fmt::format("{}: cannot write audio: {}", path, sf_strerror(nullptr)));
    sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(n));
    sf_close(f);
  });
}

void write_wav(const std::string& path, const Audio& audio) {
  write_wav_channels(path, {audio.samples}, audio.sample_rate);
}

}  // namespace sa
