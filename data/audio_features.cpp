#include "data/audio_features.h"

#include <fmt/format.h>

#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "core/fs_util.h"
#include "core/log.h"
#include "data/audio_io.h"
#include "data/mel_features.h"

namespace sa {
namespace {

constexpr int kCacheVersion = 1;

std::string cache_path(const std::string& path, int channel, const AudioFeatureOptions& o) {
  std::string key = fmt::format("{}|v{}|{}|sr{}|fps{}|ch{}", sha256_hex(read_file(path)),
                                kCacheVersion, o.kind, o.sample_rate, o.fps, channel);
  return o.cache_dir + "/" + sha256_hex(key).substr(0, 32) + ".f32";
}

bool load_cached(const std::string& file, FeatureMatrix& out) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return false;
  std::string bytes = read_file(file);
  int64_t dims[2];
  if (bytes.size() < sizeof(dims)) return false;
  std::memcpy(dims, bytes.data(), sizeof(dims));
  if (dims[0] < 0 || dims[1] <= 0 ||
      bytes.size() != sizeof(dims) + sizeof(float) * static_cast<size_t>(dims[0] * dims[1])) {
    return false;
  }
  out.resize(dims[0], dims[1]);
  std::memcpy(out.data(), bytes.data() + sizeof(dims), sizeof(float) * out.size());
  return true;
}

void store_cached(const std::string& file, const FeatureMatrix& m) {
  int64_t dims[2] = {m.rows(), m.cols()};
  std::string bytes(reinterpret_cast<const char*>(dims), sizeof(dims));
  bytes.append(reinterpret_cast<const char*>(m.data()), sizeof(float) * m.size());
  write_file_atomic(file, bytes);
}

}  // namespace

int audio_feature_dim(const AudioFeatureOptions& o) {
  if (o.kind == "mel") return mel_feature_dim();
  throw InputError(fmt::format("audio.features: unknown kind '{}'", o.kind));
}

FeatureMatrix audio_features(const std::string& path, int channel, const AudioFeatureOptions& o) {
  std::string cached = o.cache_dir.empty() ? "" : cache_path(path, channel, o);
  FeatureMatrix out;
  if (!cached.empty() && load_cached(cached, out)) {
    log::debug("audio features of {} from the cache", path);
    return out;
  }
  Audio audio = resample_audio(read_audio(path, channel), o.sample_rate);
  if (o.kind != "mel") audio_feature_dim(o);  // throws for an unknown kind
  MelOptions mel;
  mel.sample_rate = o.sample_rate;
  mel.f_max = o.sample_rate / 2.0;
  out = mel_features(audio, o.fps, mel);
  if (!cached.empty()) store_cached(cached, out);
  return out;
}

}  // namespace sa
