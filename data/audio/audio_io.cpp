#include "data/audio/audio_io.h"

#include <fmt/format.h>
#include <sndfile.h>
#include <soxr.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "core/errors.h"
#include "core/fs_util.h"

namespace sa {
namespace {

uint32_t le32(const unsigned char* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24;
}

struct WavData {
  uint64_t declared = 0, held = 0;  // bytes
  uint32_t bytes_per_second = 0;
};

// For a RIFF/WAVE file: the bytes its `data` chunk declares and the bytes the file holds after
// the chunk's header (zeros when it is not one, or declares the streaming placeholders).
WavData wav_data_sizes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const uint64_t size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  unsigned char h[12];
  if (!in.read(reinterpret_cast<char*>(h), 12) || std::memcmp(h, "RIFF", 4) != 0 ||
      std::memcmp(h + 8, "WAVE", 4) != 0)
    return {};
  uint64_t pos = 12;
  uint32_t rate = 0;
  for (int chunks = 0; chunks < 1000 && pos + 8 <= size; ++chunks) {
    unsigned char c[8];
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(c), 8)) break;
    const uint64_t n = le32(c + 4);
    if (std::memcmp(c, "fmt ", 4) == 0 && n >= 12) {
      unsigned char fmt_chunk[12];
      if (in.read(reinterpret_cast<char*>(fmt_chunk), 12)) rate = le32(fmt_chunk + 8);
    }
    if (std::memcmp(c, "data", 4) == 0) {
      if (n == 0 || n == 0xFFFFFFFFu) return {};  // written while streaming
      return {n, size - (pos + 8), rate};
    }
    pos += 8 + n + (n & 1);
  }
  return {};
}

void put_le(std::string& out, uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

}  // namespace

std::string AudioTrack::name() const {
  return channel < 0 ? path : fmt::format("{} (channel {})", path, channel);
}

std::string encode_wav(const Audio& audio) {
  const uint32_t data_bytes = static_cast<uint32_t>(audio.samples.size() * 2);
  const uint32_t rate = static_cast<uint32_t>(audio.sample_rate);
  std::string out = "RIFF";
  put_le(out, 36 + data_bytes, 4);
  out += "WAVEfmt ";
  put_le(out, 16, 4);        // the format chunk's size
  put_le(out, 1, 2);         // PCM
  put_le(out, 1, 2);         // one channel
  put_le(out, rate, 4);      // samples per second
  put_le(out, rate * 2, 4);  // bytes per second
  put_le(out, 2, 2);         // bytes per frame
  put_le(out, 16, 2);        // bits per sample
  out += "data";
  put_le(out, data_bytes, 4);
  out.reserve(out.size() + data_bytes);
  for (float x : audio.samples) {
    const long v = std::lround(std::clamp(x, -1.0f, 1.0f) * 32767.0f);
    put_le(out, static_cast<uint32_t>(static_cast<uint16_t>(static_cast<int16_t>(v))), 2);
  }
  return out;
}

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
  // libsndfile reads a cut file up to where it ends; its header says how long it should be.
  const WavData wav = wav_data_sizes(path);
  if (wav.declared > wav.held && wav.bytes_per_second > 0) {
    throw InputError(fmt::format(
        "{}: truncated: the header declares {:.2f} s of audio, the file holds {:.2f} s", path,
        double(wav.declared) / wav.bytes_per_second, double(wav.held) / wav.bytes_per_second));
  }
  std::vector<float> interleaved(static_cast<size_t>(info.frames) * info.channels);
  sf_count_t got = sf_readf_float(f, interleaved.data(), info.frames);
  if (got <= 0) throw InputError(fmt::format("{}: cannot decode audio samples", path));
  if (got < info.frames) {
    throw InputError(fmt::format("{}: truncated: {} of the {} frames it declares could be read",
                                 path, got, info.frames));
  }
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
